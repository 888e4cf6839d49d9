#include "isph_solver.hpp"

#include "coupling.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace flotsam {

namespace {
template <int Dim>
IsphParameters<Dim> isph_parameters(const RunContext<Dim>& run) {
  const Scene& scene = run.scene;
  IsphParameters<Dim> par;
  par.rho0 = scene.fluid.density;
  par.nu = scene.fluid.viscosity;
  for (int d = 0; d < Dim; ++d) par.gravity[d] = scene.gravity[d];
  par.relaxation_time = scene.fluid.pressure_poisson.relaxation_time;
  par.beta = scene.fluid.free_surface_threshold;
  par.solver = scene.fluid.pressure_poisson.solver == PoissonSolver::cholmod ? PressureSolverType::cholmod : PressureSolverType::cg;
  par.two_level = scene.fluid.pressure_poisson.preconditioner != Preconditioner::jacobi;
  par.additive = scene.fluid.pressure_poisson.preconditioner == Preconditioner::two_level_additive;
  par.tolerance = scene.fluid.pressure_poisson.tolerance;
  par.max_iterations = scene.fluid.pressure_poisson.max_iterations;
  par.time_step.cfl = scene.time.cfl;
  par.time_step.max_dt = scene.time.max_dt;
  par.shifting = scene.fluid.shifting;
  par.smagorinsky = scene.fluid.turbulence == Turbulence::smagorinsky ? scene.fluid.smagorinsky_constant : 0.0;
  par.boundary_reactions = run.bodies && run.bodies->has_bullet();
  for (const auto& b : scene.bodies) par.walled_owners.push_back(holds_water(b.shape));
  par.walled_owners.resize(scene.bodies.size() + scene.obstacles.size(), 1);  // obstacles are walls
  if (run.bodies)
    for (const auto& b : run.bodies->bodies())
      par.owner_inertia.push_back(b.input.obstacle ? std::numeric_limits<double>::infinity()
                                                 : b.mass / (Dim == 2 ? scene.depth : 1.0));
  return par;
}
}  // namespace

template <int Dim>
IsphSolver<Dim>::IsphSolver(const RunContext<Dim>& run)
    : run_(run), f_(run.particles, run.kernel, isph_parameters(run), run.scene.fluid.neighbour_skin * run.kernel.h()) {}

template <int Dim>
void IsphSolver<Dim>::prepare() {
  f_.neighbour_search();
  f_.density_and_free_surface();
}

template <int Dim>
std::string IsphSolver<Dim>::planned_motion_text() const {
  return fmt::format("{}", run_.scene.time.cfl);
}

template <int Dim>
void IsphSolver<Dim>::assemble() {
  auto& f = f_;
  auto& run = run_;
  run.add_stage("neighbour_search", "cell list with Verlet skin; re-sort by cell on rebuild", [&f] { f.neighbour_search(); });
  if (f.parameters().shifting)
    run.add_stage("particle_shifting", "Fickian shifting, tangential at the free surface (Lind et al. 2012)",
                  [&f, &run] { f.particle_shifting(run.clock.dt); });
  run.add_stage("density_free_surface", "summation density; free surface where rho < beta rho0",
                [&f] { f.density_and_free_surface(); });
  if (f.parameters().smagorinsky > 0)
    run.add_stage("eddy_viscosity", fmt::format("Smagorinsky: nu_t = (C_s dx)^2 |S|, C_s = {}", f.parameters().smagorinsky),
                  [&f] { f.eddy_viscosity(); });
  add_time_step_stage();
  // the projection solves for the end of the step: the walls' velocity and acceleration then
  run.add_tank_stage("tank_motion", 0.0, 1.0);
  run.add_stage("predictor",
                f.parameters().smagorinsky > 0 ? "u* = u + dt (div((nu + nu_t) grad u) + g)" : "u* = u + dt (nu lap u + g)",
                [&f, &run] { f.predictor(run.clock.dt); });
  bool solved = false;  // by a coupling that solves the pressure with its bodies
  for (const auto& c : *run.couplings) solved = c->add_pressure_solve(f, solve_what()) || solved;
  if (!solved) add_pressure_stages();
  run.add_stage("corrector", "u = u* - dt grad P / rho0; x += dt u; clock advanced", [&f, &run] {
    f.corrector(run.clock.dt);
    run.clock.time += run.clock.dt;
    ++run.clock.steps;
  });
  run.add_stage("particle_collisions",
                "water pairs nearer than dx/2 (not at the surface) parted, their approach stopped (MPS collisions)",
                [&f, &run] {
                  if (const std::size_t n = f.particle_collisions(); n > 0) run.count_collisions(n);
                });
  run.add_tank_stage("tank_move", 0.0, 0.0);  // the clock has advanced: the walls to where they are now
  run.add_damping_stage();
  if (run.bodies) run.add_body_stages("the water's force on the body particles, summed per body into force and torque");
  run.add_common_stages();
}

// Land on time.end without a sliver of a step: the density term scales as 1/dt^2, and a tiny last step
// would turn a small density error into a large velocity. A remainder between one and two steps is
// split in two; one that exceeds a step by round-off only is taken whole (halving the step at a fixed
// density error doubles the velocity the density term makes).
template <int Dim>
void IsphSolver<Dim>::add_time_step_stage() {
  run_.add_stage("time_step", "adaptive dt: CFL, viscous and body-force limits", [this] {
    const double stable = run_.require_step(f_.stable_time_step()), left = run_.scene.time.end - run_.clock.time;
    run_.clock.dt = left <= stable * (1 + 1e-6) ? left : left < 2 * stable ? 0.5 * left : stable;
  });
}

template <int Dim>
std::string IsphSolver<Dim>::solve_what() const {
  const auto& ppe = run_.scene.fluid.pressure_poisson;
  return ppe.solver == PoissonSolver::cholmod ? "sparse Cholesky (CHOLMOD)"
         : ppe.preconditioner == Preconditioner::two_level
             ? "CG with the two-level preconditioner (Jacobi, aggregates by CHOLMOD), warm-started"
         : ppe.preconditioner == Preconditioner::two_level_additive
             ? "CG with the additive two-level preconditioner (Jacobi + aggregates by CHOLMOD), warm-started"
             : "Jacobi-preconditioned CG, warm-started";
}

template <int Dim>
void IsphSolver<Dim>::add_pressure_stages() {
  auto& f = f_;
  run_.add_stage("pressure_poisson_assembly",
                 run_.bodies && run_.bodies->any(BodyCoupling::passive_solid)
                     ? "seed 000 eq. (1), one row per interior water and solid particle (variable density) and wetted wall particle"
                     : "seed 000 eq. (1), one row per interior water and wetted wall particle",
                 [this] { f_.pressure_poisson_assembly(run_.clock.dt); });
  run_.add_stage("pressure_poisson_solve", solve_what(), [&f] { f.pressure_poisson_solve(); });
}

template class IsphSolver<2>;
template class IsphSolver<3>;

}  // namespace flotsam
