#include "isph.hpp"
#include "parallel.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <stdexcept>

#include "cholmod_solver.hpp"
#include "conjugate_gradient.hpp"
#include "eddy_viscosity.hpp"
#include "sph.hpp"

namespace flotsam {

template <int Dim>
Isph<Dim>::Isph(Particles<Dim>& particles, const Kernel<Dim>& kernel,
                const IsphParameters<Dim>& par, double skin)
    : p_(particles),
      kernel_(kernel),
      par_(par),
      dx_(std::pow(particles.volume, 1.0 / Dim)),
      trapped_(trapped_water_count(kernel, std::pow(particles.volume, 1.0 / Dim))),
      neighbours_(kernel.support(), skin) {
  if (par.solver == PressureSolverType::cholmod)
    solver_ = std::make_unique<CholmodSolver>();
  else
    solver_ = std::make_unique<ConjugateGradient>(par.tolerance, par.max_iterations, par.two_level, par.additive);
  ppe_.set_walled_owners(par.walled_owners);
}

template <int Dim>
void Isph<Dim>::neighbour_search() {
  neighbours_.update(p_);
}

template <int Dim>
void Isph<Dim>::save(StateArchive& a) const {
  neighbours_.save(a, "isph/neighbours_built_at");
  a.put_integers("isph/solves", std::vector<std::size_t>{solves_, coarse_fallbacks_});
}

template <int Dim>
void Isph<Dim>::restore(const StateArchive& a) {
  neighbours_.restore(p_, a, "isph/neighbours_built_at");
  std::vector<std::size_t> n;
  a.get_integers("isph/solves", n);
  solves_ = n.at(0), coarse_fallbacks_ = n.at(1);
}

template <int Dim>
void Isph<Dim>::particle_shifting(double last_dt) {
  shifting_.apply(p_, neighbours_, kernel_, last_dt, dx_);
}

template <int Dim>
void Isph<Dim>::density_and_free_surface() {
  // the pairs stay until the corrector moves the water; the summation density and the gradient correction
  // are summed as they are found
  pairs_.build(p_, neighbours_, kernel_, DensitySums<Dim>(p_, kernel_, &fluid_count_, &correction_, &water_only_));
  mark_free_surface(p_, par_.rho0, par_.beta, &fluid_count_, trapped_);
  ppe_.set_free_surface_pressure(p_, pairs_, kernel_, correction_, dx_);
}

template <int Dim>
void Isph<Dim>::eddy_viscosity() {
  largest_nu_t_ = smagorinsky_viscosity(p_, pairs_, correction_, par_.smagorinsky, dx_, nu_t_);
}

template <int Dim>
double Isph<Dim>::stable_time_step() const {
  // the explicit viscous term's limit holds for the largest eddy viscosity as for the water's own
  return isph_time_step(par_.time_step, kernel_.h(), max_particle_speed(p_), par_.nu + largest_nu_t_,
                        par_.gravity.norm());
}

template <int Dim>
void Isph<Dim>::predictor(double dt) {
  viscous_and_gravity(p_, pairs_, par_.nu, par_.gravity, eddy());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p_.size());
  if (par_.boundary_reactions) {
    // The viscous reaction on each boundary particle: -sum_i m nu a_ij (u_j - u_i), from its side so
    // that every particle's sum is written by one thread.
    reaction_.resize(n);
    viscous_reaction_.resize(n);
    reaction_owner_.resize(n);
    const double m = p_.mass;
    // dynamic: the boundary particles, the only ones with work here, sit together in the cell order
    for_each_neighbourhood(n, [&](std::ptrdiff_t j) {
      viscous_reaction_[j] = Vec<Dim>::Zero();
      if (p_.kind[j] != ParticleKind::boundary) return;
      for_each_pair(p_, pairs_, j, [&](std::uint32_t i, const Vec<Dim>& xji, double F) {
        if (p_.kind[i] != ParticleKind::water) return;
        const double lap = pairs_.laplacian(xji, F);
        const double nu = pair_viscosity(p_, par_.nu, eddy(), i, j);  // as i saw it
        viscous_reaction_[j] -= m * nu * lap * (p_.velocity[j] - p_.velocity[i]);
      });
    });
  }
  for_each_particle(n, [&](std::ptrdiff_t i) { if (is_fluid(p_.kind[i])) p_.velocity[i] += dt * p_.acceleration[i]; });
}

template <int Dim>
void Isph<Dim>::pressure_poisson_assembly(double dt) {
  // alpha a step, not a fixed fraction: a fixed one corrects faster the shorter the step (docs/methods.md)
  const double alpha = std::min(1.0, dt / par_.relaxation_time);
  ppe_.assemble(p_, pairs_, dt, par_.rho0, alpha, par_.gravity);
}

template <int Dim>
void Isph<Dim>::pressure_poisson_update_boundaries() {
  ppe_.update_moving_rows(p_, pairs_, par_.rho0, par_.gravity);
}

template <int Dim>
void Isph<Dim>::pressure_poisson_solve() {
  last_solve_ = ppe_.solve(*solver_, p_);
  ++solves_;
  coarse_fallbacks_ += last_solve_.coarse_failed;
  if (!last_solve_.converged)
    throw std::runtime_error(fmt::format(
        "pressure Poisson solve did not converge: relative residual {:.3e} after {} iterations "
        "({} unknowns); raise fluid.pressure_poisson.max_iterations or check the scene",
        last_solve_.relative_residual, last_solve_.iterations, ppe_.rows()));
}

template <int Dim>
void Isph<Dim>::corrector(double dt) {
  pressure_acceleration();
  advance(dt);
}

template <int Dim>
void Isph<Dim>::pressure_acceleration() {
  // Difference form grad P_i = L_i sum_j V (P_j - P_i) grad_i W_ij with the kernel-gradient correction
  // L_i: exact for a linear pressure even where the free surface cuts the kernel support. The symmetric
  // form (P_i + P_j) is not, and pushes the particles below the surface outward with about 2 g.
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p_.size());
  // Kept apart from the particles' acceleration, which still holds the predictor's (the wall rows of the
  // pressure system read u^n = u* - dt a from it when one step is solved again).
  pressure_acceleration_.resize(n);
  for_each_neighbourhood(n, [&](std::ptrdiff_t i) {
    if (is_fluid(p_.kind[i]))  // applied in advance(); a solid's particle: over its own density
      pressure_acceleration_[i] =
          -pressure_gradient(p_, pairs_, kernel_, correction_[i].matrix(), i, water_only_[i]) / p_.material_density[i];
  });
  pressure_reactions();
}

template <int Dim>
void Isph<Dim>::pressure_reactions() {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p_.size());
  if (par_.boundary_reactions) {
    // The water's pressure on a boundary: the symmetric pair form, -m c (P_i + P_j) grad_j W_ji per pair,
    // whose sum over an owner's boundary is the discrete surface integral of the pressure (buoyancy included). The
    // water's own update keeps the corrected difference form, whose split among the neighbours carries no
    // force meaning (it gave a tenth of the buoyancy of a submerged circle), so this pair of forces is not
    // exactly opposite: docs/methods.md.
    const double m = p_.mass, c = p_.volume / par_.rho0;
    for_each_neighbourhood(n, [&](std::ptrdiff_t j) {  // as the viscous reaction's
      reaction_[j] = viscous_reaction_[j];
      reaction_owner_[j] = p_.kind[j] == ParticleKind::boundary ? p_.owner[j] : -1;  // not a passive solid's
      if (p_.kind[j] != ParticleKind::boundary) return;
      const double Pj = p_.pressure[j];
      for_each_pair(p_, pairs_, j, [&](std::uint32_t i, const Vec<Dim>& xji, double F) {
        if (p_.kind[i] != ParticleKind::water) return;
        reaction_[j] -= m * c * (p_.pressure[i] + Pj) * F * xji;
      });
    });
  }
}

template <int Dim>
void Isph<Dim>::advance(double dt) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p_.size());
  // Free-surface particles carry a known pressure, so the projection cannot keep them out of a wall: for them the
  // impermeability u.n >= u_w.n is imposed directly once they are closer to the wall surface than the
  // first row of water at rest (dx / 2), i.e. the Neumann condition where no pressure is solved.
  const double dx = dx_;
  // The water's lost momentum goes to the boundary it ran into. Of the surface water running into an
  // owner of inertia M this step, m_c in all, each particle loses s of its relative normal velocity and the
  // owner takes that momentum: s = M / (M + m_c) (an inelastic meeting) where the water outweighs it,
  // s = M / (M + m_c^2 / M) -> 1 where it is much heavier, continuous at m_c = M; fixed ones are
  // walls, s = 1. With s = 1 light owners blew up, with the plain share heavy ones gained energy
  // (docs/methods.md, the shell's coupling).
  auto meets_inelastically = [&](std::uint32_t j) {
    return par_.boundary_reactions && p_.kind[j] == ParticleKind::boundary && !std::isinf(par_.owner_inertia[p_.owner[j]]);
  };
  // water of velocity u at x_i - x_j = xij runs into the wall particle j: within dx / 2 of its surface
  // and approaching it; the relative normal velocity (negative), else 0
  auto approach = [&](const Vec<Dim>& u, std::uint32_t j, const Vec<Dim>& xij) {
    const Vec<Dim>& nw = p_.normal[j];
    if (nw.dot(xij) - 0.5 * dx >= 0.5 * dx) return 0.0;
    return std::min((u - p_.velocity[j]).dot(nw), 0.0);
  };
  contacts_.assign(par_.owner_inertia.size(), 0);
  if (par_.boundary_reactions) {
    for_each_neighbourhood(n, [&](std::ptrdiff_t i) {
      if (p_.kind[i] != ParticleKind::water || !p_.free_surface[i]) return;
      const Vec<Dim> u = p_.velocity[i] + dt * pressure_acceleration_[i];  // as the loop below sees it
      std::int32_t counted[4] = {-1, -1, -1, -1};  // the owners this particle runs into, each once
      for_each_neighbour(p_, neighbours_, i, [&](std::uint32_t j, const Vec<Dim>& xij, double) {
        if (!meets_inelastically(j) || approach(u, j, xij) == 0) return;
        const std::int32_t b = p_.owner[j];
        int k = 0;
        while (k < 4 && counted[k] >= 0 && counted[k] != b) ++k;
        if (k < 4 && counted[k] == b) return;
        if (k < 4) counted[k] = b;
        std::atomic_ref<std::uint32_t>(contacts_[b]).fetch_add(1, std::memory_order_relaxed);
      });
    });
  }
  // A solid's particles (kinds solid and rigid) take the projected velocity too (their owner then makes it
  // rigid, or moves them as it moves); being fluid to the projection, they are not walls to the water here.
  for_each_neighbourhood(n, [&](std::ptrdiff_t i) {
    if (!is_fluid(p_.kind[i])) return;
    p_.velocity[i] += dt * pressure_acceleration_[i];
    if (p_.kind[i] != ParticleKind::water) return;
    if (p_.free_surface[i]) {
      // every wall within reach counts: in a corner, both walls' normals (and the corner diagonal)
      for_each_neighbour(p_, neighbours_, i, [&](std::uint32_t j, const Vec<Dim>& xij, double) {
        if (is_fluid(p_.kind[j])) return;
        const double un = approach(p_.velocity[i], j, xij);
        if (un == 0) return;
        const Vec<Dim>& nw = p_.normal[j];
        double s = 1;
        if (meets_inelastically(j)) {
          const double M = par_.owner_inertia[p_.owner[j]], m_c = p_.mass * contacts_[p_.owner[j]];
          s = M / (M + m_c * std::min(1.0, m_c / M));
        }
        p_.velocity[i] -= s * un * nw;
        if (par_.boundary_reactions && p_.kind[j] == ParticleKind::boundary) {  // what the water lost, the owner took
          reaction_[i] += p_.mass * s * un / dt * nw;
          reaction_owner_[i] = p_.owner[j];
        }
      });
    }
    p_.position[i] += dt * p_.velocity[i];
  });
}

template <int Dim>
MemoryReport Isph<Dim>::memory() const {
  return {{"particles", p_.bytes()},
          {"neighbour list", neighbours_.bytes()},
          {"kernel pairs", pairs_.bytes()},
          {"pressure system", ppe_.bytes()},
          {"pressure solver", solver_->bytes()},
          {"per-particle terms", held_bytes(fluid_count_, correction_, water_only_, reaction_, viscous_reaction_,
                                            pressure_acceleration_, reaction_owner_, contacts_, nu_t_) +
                                     shifting_.bytes() + collisions_.bytes()}};
}

template class Isph<2>;
template class Isph<3>;

}  // namespace flotsam
