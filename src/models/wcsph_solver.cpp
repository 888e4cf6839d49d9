#include "wcsph_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace flotsam {

double reference_sound_speed(const Scene& s) {
  if (s.fluid.wcsph.sound_speed > 0) return s.fluid.wcsph.sound_speed;
  const int dim = s.dimension;
  double g2 = 0;
  for (double v : s.gravity) g2 += v * v;
  const double g = std::sqrt(g2);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  double container_height = 0;  // water in a container may fall from its rim to its floor
  for (const auto& b : s.water) {
    if (!b.container.empty()) {
      for (const auto& body : s.bodies)
        if (const auto* box = std::get_if<ContainerSpec>(&body.shape); box && body.name == b.container)
          container_height = std::max(container_height, box->inner[dim - 1]);
      continue;
    }
    double a = 0, z = 0;  // the box's extent along -g
    for (int d = 0; d < dim; ++d) {
      const double u = g > 0 ? -s.gravity[d] / g : 0;
      a += u * (u > 0 ? b.min[d] : b.max[d]);
      z += u * (u > 0 ? b.max[d] : b.min[d]);
    }
    lo = std::min(lo, a), hi = std::max(hi, z);
  }
  const double H = std::max({hi - lo, container_height, s.fluid.spacing});
  // a body thrown in faster than that sets the speed (the 10 m/s impact of scenes/stability/)
  double fastest = g > 0 ? std::sqrt(2 * g * H) : 0.0;
  for (const auto& body : s.bodies) {
    double v2 = 0;
    for (double v : body.velocity) v2 += v * v;
    fastest = std::max(fastest, std::sqrt(v2));
  }
  return 10 * fastest;
}

namespace {
template <int Dim>
WcsphParameters<Dim> wcsph_parameters(const RunContext<Dim>& run) {
  const Scene& scene = run.scene;
  // the scene's validation says so first, with the file and line
  if (run.bodies && (run.bodies->any(BodyCoupling::passive_solid) || run.bodies->any(BodyCoupling::projected)))
    throw std::runtime_error("the koshizuka-oka coupling and a body solved in the projection need fluid.model: isph");
  WcsphParameters<Dim> par;
  par.eos = {scene.fluid.density, reference_sound_speed(scene), 7.0};
  par.nu = scene.fluid.viscosity;
  for (int d = 0; d < Dim; ++d) par.gravity[d] = scene.gravity[d];
  par.artificial_viscosity = scene.fluid.wcsph.artificial_viscosity;
  const auto dd = scene.fluid.wcsph.density_diffusion;
  par.diffusion = dd == DensityDiffusionTerm::antuono              ? DensityDiffusion::antuono
                  : dd == DensityDiffusionTerm::molteni_colagrossi ? DensityDiffusion::molteni_colagrossi
                                                                   : DensityDiffusion::none;
  par.delta = scene.fluid.wcsph.diffusion_coefficient;
  par.cfl = scene.fluid.wcsph.cfl;
  par.max_dt = scene.time.max_dt;
  par.boundary_reactions = run.bodies && run.bodies->has_bullet();
  return par;
}
}  // namespace

template <int Dim>
WcsphSolver<Dim>::WcsphSolver(const RunContext<Dim>& run)
    : run_(run), f_(run.particles, run.kernel, wcsph_parameters(run), run.scene.fluid.neighbour_skin * run.kernel.h()) {}

template <int Dim>
std::string WcsphSolver<Dim>::plan() const {
  if (run_.scene.fluid.wcsph.sound_speed > 0) return {};
  return fmt::format("wcsph: sound speed c0 = {:.6g} m/s (the default: 10 times the fastest expected speed, "
                     "sqrt(2 |g| H) or a body's; fluid.wcsph.sound_speed sets it)", reference_sound_speed(run_.scene));
}

template <int Dim>
void WcsphSolver<Dim>::prepare() {
  f_.hydrostatic_start();
  f_.neighbour_search();
}

template <int Dim>
void WcsphSolver<Dim>::assemble() {
  auto& f = f_;
  auto& run = run_;
  const auto& wcsph = run.scene.fluid.wcsph;
  run.add_stage("neighbour_search", "cell list with Verlet skin; re-sort by cell on rebuild", [&f] { f.neighbour_search(); });
  run.add_stage("time_step", "seed 001 eq. (16) with the CFL factor; body-force limit", [&f, &run] {
    run.clock.dt = std::min(run.require_step(f.stable_time_step()), run.scene.time.end - run.clock.time);
  });
  const std::string extras =
      std::string(wcsph.artificial_viscosity > 0 ? " + artificial viscosity" : "") +
      (wcsph.density_diffusion != DensityDiffusionTerm::none ? " + " + name(wcsph.density_diffusion) + " density diffusion" : "");
  run.add_tank_stage("tank_motion", 0.0, 0.0);
  run.add_stage("half_step", "wall pressure (Adami); continuity, Tait EOS, momentum with Cleary viscosity" + extras +
                                 "; x, u, rho to n+1/2",
                [&f, &run] { f.half_step(run.clock.dt); });
  run.add_tank_stage("tank_half_step", 0.5, 0.5);  // the full step's rates are taken at n+1/2
  run.add_stage("full_step", "the same rates at n+1/2; symplectic update to n+1; clock advanced", [&f, &run] {
    f.full_step(run.clock.dt);
    run.clock.time += run.clock.dt;
    ++run.clock.steps;
  });
  run.add_tank_stage("tank_move", 0.0, 0.0);
  // Explicit: the water's force at n+1/2, which its own update used, handed to Bullet once.
  run.add_damping_stage();
  if (run.bodies) run.add_body_stages("the water's force on the body particles at n+1/2, summed per body");
  run.add_common_stages();
}

template class WcsphSolver<2>;
template class WcsphSolver<3>;

}  // namespace flotsam
