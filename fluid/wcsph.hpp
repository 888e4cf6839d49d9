// Weakly compressible SPH after seed 001 (Marsh et al.): density from the continuity equation
// (eq. (13)), pressure from Tait's equation of state, momentum with the symmetric pressure term and
// Cleary's viscosity (eq. (14)), time step of eq. (16). Optional for long runs: Monaghan's artificial
// viscosity and delta-SPH density diffusion. Integrated with the symplectic scheme (position Verlet,
// two evaluations of the rates per step), as in DualSPHysics:
//   half_step:  rates at n;      v, x, rho advanced by dt/2
//   full_step:  rates at n+1/2;  v^{n+1} = v^n + dt a;  x^{n+1} = x^{n+1/2} + dt/2 v^{n+1};
//               rho^{n+1} = rho^n (2 - e) / (2 + e), e = -dt (drho/dt / rho)^{n+1/2}
// Walls are the tank's particles, their pressure extrapolated from the water (wall_pressure.hpp).
#pragma once
#include <vector>

#include "equation_of_state.hpp"
#include "kernel.hpp"
#include "neighbour_list.hpp"
#include "particles.hpp"

namespace flotsam {

enum class DensityDiffusion { none, molteni_colagrossi, antuono };

template <int Dim>
struct WcsphParameters {
  TaitEquationOfState eos;
  double nu = 1e-6;                     // kinematic viscosity, m^2/s
  Vec<Dim> gravity = Vec<Dim>::Zero();  // m/s^2
  double zeta = 4.96333;                // Cleary's viscosity factor (seed 001, after eq. (14))
  double artificial_viscosity = 0;      // Monaghan's alpha; 0: off
  DensityDiffusion diffusion = DensityDiffusion::none;
  double delta = 0.1;                   // density diffusion coefficient
  double cfl = 0.4;                     // on eq. (16)
  double max_dt = 1e-3;
  bool boundary_reactions = false;          // record the water's force on the boundary particles
};

template <int Dim>
class Wcsph {
 public:
  Wcsph(Particles<Dim>& particles, const Kernel<Dim>& kernel, const WcsphParameters<Dim>& par, double skin);

  void neighbour_search();
  // A checkpoint: the neighbour list and the last rates' largest acceleration (the next step's limit)
  void save(StateArchive& a) const {
    neighbours_.save(a, "wcsph/neighbours_built_at");
    a.put("wcsph/max_acceleration", max_acceleration_);
  }
  void restore(const StateArchive& a) {
    neighbours_.restore(p_, a, "wcsph/neighbours_built_at");
    max_acceleration_ = a.real("wcsph/max_acceleration");
  }
  double stable_time_step() const;
  void half_step(double dt);
  void full_step(double dt);
  // Water at rest under gravity: P = rho0 |g| depth, rho from the equation of state; depth below the
  // top of the water of each particle's column (a union of boxes has a flat top per column).
  void hydrostatic_start();

  const NeighbourList<Dim>& neighbours() const { return neighbours_; }
  const WcsphParameters<Dim>& parameters() const { return par_; }
  // With boundary_reactions: the force (per unit depth in 2D) of the water on each boundary particle at the last
  // evaluation (full_step's, at n+1/2, the one the water's velocity update uses): the exact opposite of
  // the pair terms the water received from it, so that water and boundaries exchange momentum exactly.
  const std::vector<Vec<Dim>>& reaction() const { return reaction_; }
  const std::vector<std::int32_t>& reaction_owner() const { return p_.owner; }
  MemoryReport memory() const {
    return {{"particles", p_.bytes()},
            {"neighbour list", neighbours_.bytes()},
            {"per-particle terms", held_bytes(drho_, rho_n_, velocity_n_, density_gradient_, reaction_)}};
  }

 private:
  void rates();  // wall pressure, then drho/dt (drho_) and dv/dt (acceleration) of the water

  Particles<Dim>& p_;
  Kernel<Dim> kernel_;
  WcsphParameters<Dim> par_;
  double dx_;
  NeighbourList<Dim> neighbours_;
  std::vector<double> drho_, rho_n_;
  std::vector<Vec<Dim>> velocity_n_, density_gradient_, reaction_;
  double max_acceleration_ = 0;
};

}  // namespace flotsam
