// Incompressible SPH: projection with the relaxed density-invariance condition of Asai et al. (2012),
// seed 000 eq. (1). One step, in the order the run executes its stages:
//   neighbour_search -> particle_shifting -> density_and_free_surface -> predictor -> pressure_poisson_assembly
//   -> pressure_poisson_solve -> corrector
#pragma once
#include <memory>

#include "kernel.hpp"
#include "kernel_pairs.hpp"
#include "neighbour_list.hpp"
#include "particle_collisions.hpp"
#include "particle_shifting.hpp"
#include "particles.hpp"
#include "pressure_poisson.hpp"
#include "system_matrix.hpp"
#include "time_step.hpp"

namespace flotsam {

enum class PressureSolverType { cg, cholmod };

template <int Dim>
struct IsphParameters {
  double rho0 = 1000;                 // kg/m^3
  double nu = 1e-6;                   // kinematic viscosity, m^2/s
  Vec<Dim> gravity = Vec<Dim>::Zero();  // m/s^2
  double relaxation_time = 0.01;      // s: the density-invariance term's alpha is dt / relaxation_time, at most 1
  double beta = 0.95;                 // free surface where rho < beta rho0
  PressureSolverType solver = PressureSolverType::cg;
  bool two_level = true;              // cg: the two-level preconditioner, else Jacobi
  bool additive = false;              // the two-level preconditioner's additive form
  double tolerance = 1e-6;            // relative residual of the pressure system
  int max_iterations = 2000;
  TimeStepLimits time_step;
  bool shifting = true;  // Fickian particle shifting after each step
  double smagorinsky = 0;  // C_s of the eddy viscosity (eddy_viscosity.hpp); 0: none
  bool boundary_reactions = false;  // record the water's force on the boundary particles
  std::vector<std::uint8_t> walled_owners;  // per owner: 1 where its boundary holds water in or stands fixed (PressurePoisson::set_walled_owners)
  // per owner: the inertia its boundary meets an impact with, kg (2D: per metre of depth, as a water
  // particle's mass; infinite for one that never moves): its share of the impermeability's impulse (Isph::advance)
  std::vector<double> owner_inertia;
};

template <int Dim>
class Isph {
 public:
  Isph(Particles<Dim>& particles, const Kernel<Dim>& kernel, const IsphParameters<Dim>& par,
       double skin);

  void neighbour_search();
  // A checkpoint: what the model carries between steps beside the particles (the neighbour list, the
  // solve counters); restore() after the particles'.
  void save(StateArchive& a) const;
  void restore(const StateArchive& a);
  void particle_shifting(double last_dt);  // regularise the distribution moved in the last step
  void density_and_free_surface();
  void eddy_viscosity();  // Smagorinsky's nu_t from the velocity gradient (with smagorinsky > 0)
  double stable_time_step() const;
  void predictor(double dt);  // u* = u + dt (nu lap u + g)
  void pressure_poisson_assembly(double dt);
  void pressure_poisson_update_boundaries();  // the boundary rows' right-hand side for new trial accelerations
  void pressure_poisson_solve();  // throws if the solve does not converge
  void corrector(double dt);      // u = u* - dt grad P / rho0;  x += dt u: the two below
  void pressure_acceleration();   // -grad P / rho0 of the water (and the reactions on the boundaries)
  void pressure_reactions();      // the reactions on the boundaries only (for repeated solves of one step)
  void advance(double dt);        // u += dt a, free-surface impermeability, x += dt u
  // After the corrector: water pairs nearer than dx/2 parted (particle_collisions.hpp); how many.
  std::size_t particle_collisions() { return collisions_.apply(p_, neighbours_, fluid_count_, trapped_, 0.5 * dx_); }

  // The factor by which one projection at frozen positions raises the water's kinetic energy, for the
  // field it raises most (projection_gain.cpp): at most 1 for an exact projection, which only removes
  // the divergent part. Call between steps; the particles' velocities and pressures are kept.
  struct ProjectionGain {
    double factor = 0;          // kinetic energy after / before one projection, for the dominant field
    std::size_t particle = 0;   // the water particle that carries most of that field's energy
    double particle_share = 0;  // its share of the field's kinetic energy
  };
  ProjectionGain projection_energy_gain(double dt, int applications);

  const SolveReport& last_solve() const { return last_solve_; }
  std::size_t solves() const { return solves_; }
  std::size_t coarse_fallbacks() const { return coarse_fallbacks_; }  // solves that ran with Jacobi instead
  const PressurePoisson<Dim>& pressure_poisson() const { return ppe_; }
  // The bytes each part of the model holds, the particles first (docs/performance.md, "Where the bytes go").
  MemoryReport memory() const;
  const NeighbourList<Dim>& neighbours() const { return neighbours_; }
  const Kernel<Dim>& kernel() const { return kernel_; }
  const IsphParameters<Dim>& parameters() const { return par_; }
  // With boundary_reactions: the force (per unit depth in 2D) that the water exerted over the last step on
  // each boundary particle, the exact opposite of the viscous and pressure terms the water received from it;
  // on a water particle, the force its impermeability at a boundary took from its owner (reaction_owner,
  // else -1). Summed per owner outside the water.
  const std::vector<Vec<Dim>>& reaction() const { return reaction_; }
  const std::vector<std::int32_t>& reaction_owner() const { return reaction_owner_; }

 private:
  Particles<Dim>& p_;
  Kernel<Dim> kernel_;
  IsphParameters<Dim> par_;
  double dx_;  // particle spacing, V^(1/Dim)
  int trapped_;  // water with fewer fluid particles than this about it is trapped (sph.hpp)
  std::vector<std::uint16_t> fluid_count_;  // fluid particles within each one's support
  NeighbourList<Dim> neighbours_;
  KernelPairs<Dim> pairs_;  // built in density_and_free_surface, read until the corrector moves the water
  PressurePoisson<Dim> ppe_;
  std::unique_ptr<PressureSolver> solver_;
  SolveReport last_solve_;
  std::size_t solves_ = 0, coarse_fallbacks_ = 0;
  ParticleShifting<Dim> shifting_;
  ParticleCollisions<Dim> collisions_;
  std::vector<GradientCorrection<Dim>> correction_;  // of the pressure gradient, per particle
  std::vector<std::uint8_t> water_only_;  // per particle: all its neighbours are water (summation_density)
  std::vector<Vec<Dim>> reaction_, viscous_reaction_, pressure_acceleration_;
  std::vector<std::int32_t> reaction_owner_;
  std::vector<std::uint32_t> contacts_;  // per owner: free-surface water particles that ran into it this step
  std::vector<double> nu_t_;  // eddy viscosity per particle, m^2/s
  double largest_nu_t_ = 0;
  const std::vector<double>* eddy() const { return par_.smagorinsky > 0 ? &nu_t_ : nullptr; }  // null: none
};

}  // namespace flotsam
