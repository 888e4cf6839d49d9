// The pressure Poisson equation of the ISPH projection, seed 000 eq. (1) (Asai et al. 2012):
//   lap(P)_i = rho0/dt div(u*)_i + alpha (rho0 - rho_i)/dt^2
// assembled as one symmetric positive definite system, a row per particle:
//   - interior water: the equation above;
//   - free-surface water: Dirichlet (eliminated, not a row), with the pressure of the half layer of water
//     between the particle and the surface it stands for (set_free_surface_pressure below);
//   - wall particles within the support of some water particle: the pressure extrapolated from the
//     water next to it with the wall's hydrostatic term (Adami et al. 2012),
//       P_w sum_f a_wf - sum_f a_wf P_f = rho0 (g - a_w) . sum_f a_wf (x_w - x_f)
//                                         + rho0 / dt max(0, v) sum_f a_wf (-n_w . (x_w - x_f)),
//     v = sum_f a_wf (u_w - u_f^n) . n_w / sum_f a_wf the mean speed at which the water arrives at the
//     wall: the impact part of the projection's Neumann condition dP/dn = rho (u* - u_w).n / dt,
//     averaged with the Laplacian pair weights a_wf rather than the kernel W, so that the wall row and
//     the water rows share their off-diagonal entries: the system stays a weighted graph Laplacian,
//     symmetric and positive definite once the Dirichlet rows are out (CG and Cholesky apply);
//     walls beyond the reach of water take no part.
// Particles solved as fluid of their own material density (kinds solid and rigid) are rows like
// interior water; a rigid one's pairs with walls and other owners' particles are left out (Particles::pressure_coupled). Every pair weight a_ij carries
// 2 rho0 / (rho_i + rho_j) (sph.hpp density_weight), the variable-density Laplacian rho0 div(grad P / rho),
// and is 1 between water particles.
// A connected part of the system with no free-surface neighbour (a closed tank full of water, a film
// of water pressed on a wall) is singular up to a constant: its highest particle is pinned to P = 0.
#pragma once
#include <cstdint>
#include <vector>

#include "gradient_correction.hpp"
#include "kernel.hpp"
#include "kernel_pairs.hpp"
#include "particles.hpp"
#include "system_matrix.hpp"

namespace flotsam {

template <int Dim>
class PressurePoisson {
 public:
  // `velocity` holds the predicted u* of the water and the prescribed velocity of the walls,
  // `acceleration` the walls' prescribed acceleration.
  void assemble(const Particles<Dim>& p, const KernelPairs<Dim>& pairs, double dt, double rho0, double alpha,
                const Vec<Dim>& gravity);
  // Free-surface particles sit dx/2 below the surface their volume reaches up to, so P = 0 on them puts
  // the whole water's pressure dx/2 too low (a floating box sank dx/2 deeper than Archimedes says). Their
  // Dirichlet value is the pressure of that half layer, dx/2 |grad P|, with the gradient of the pressure
  // the particles carry from the last step: the surface is an isobar, so grad P is along its normal, and
  // water in free fall (grad P = 0) keeps P = 0. Call before assemble(), once per step.
  void set_free_surface_pressure(Particles<Dim>& p, const KernelPairs<Dim>& pairs, const Kernel<Dim>& k,
                                 const std::vector<GradientCorrection<Dim>>& correction, double dx);
  // The right-hand side of the boundary rows again, for their owners' new trial accelerations (the matrix
  // depends on the positions only: repeated solves of one step reuse it, and its preconditioner).
  void update_moving_rows(const Particles<Dim>& p, const KernelPairs<Dim>& pairs, double rho0,
                          const Vec<Dim>& gravity);
  // The owners (by index) whose boundary holds water in or stands fixed, as a tank's walls do: their
  // rows (a container's, an obstacle's) take the walls' impact condition, without which a shoreline on a
  // container's tilted floor blew up (docs/methods.md).
  void set_walled_owners(std::vector<std::uint8_t> walled) { walled_ = std::move(walled); }
  // Solves, warm-started from the particles' current pressure, and writes the result back to them;
  // the water's tension clipped to 0 unless told otherwise (the projection's linear part, for
  // Isph::projection_energy_gain).
  SolveReport solve(PressureSolver& solver, Particles<Dim>& p, bool clip_tension = true);

  const SystemMatrix& matrix() const { return A_; }
  std::size_t rows() const { return A_.rows; }
  std::size_t pinned() const { return pinned_; }  // components pinned in the last assembly
  std::size_t bytes() const {
    return A_.bytes() + held_bytes(b_, x_, row_of_, particle_of_, touches_dirichlet_, parent_, component_state_, pin_,
                                   surface_pressure_, walled_, impact_);
  }

 private:
  void pin_floating_components(const Particles<Dim>& p);
  bool is_walled_row(const Particles<Dim>& p, std::size_t i) const {
    return p.kind[i] == ParticleKind::boundary && static_cast<std::size_t>(p.owner[i]) < walled_.size() && walled_[p.owner[i]];
  }

  SystemMatrix A_;
  std::vector<double> b_, x_;
  std::vector<std::int32_t> row_of_;       // particle -> row, -1 when not in the system
  std::vector<std::uint32_t> particle_of_;  // row -> particle
  std::vector<std::uint8_t> touches_dirichlet_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::int64_t> component_state_;
  std::vector<std::uint8_t> pin_;
  std::vector<double> surface_pressure_;  // scratch of set_free_surface_pressure
  std::vector<std::uint8_t> walled_;      // per owner: 1 where its boundary holds water in or stands fixed
  std::vector<double> impact_;            // per row: the impact condition's share of the right-hand side
  std::size_t pinned_ = 0;
};

}  // namespace flotsam
