#include "strong_coupling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flotsam {

template <int Dim>
bool StrongCoupling<Dim>::add_pressure_solve(Isph<Dim>& f, const std::string& solver) {
  run_.add_stage("strong_coupling",
                 "sub-iterations: PPE (seed 000 eq. (1)) assembled and solved with the bodies' trial accelerations, "
                 "fluid wrench, quasi-Newton update (IQN-ILS with the last steps' pairs), until the accelerations agree; " +
                     solver,
                 [this, &f] { iterate(f); });
  return true;
}

template <int Dim>
void StrongCoupling<Dim>::iterate(Isph<Dim>& f) {
  RigidBodies<Dim>& bodies = *run_.bodies;
  CouplingRecord& record = run_.coupling;
  // The coupling changes little from one step to the next: the quasi-Newton model keeps the secant pairs
  // of the last steps (docs/methods.md, "Rigid bodies").
  iteration_ = 0;
  quasi_newton_.start_step();
  record.ppe_iterations = 0;
  // in units of |g|; without gravity, of the standard gravity (a zero tolerance never converges)
  const double g = f.parameters().gravity.norm();
  const double tolerance = run_.scene.coupling_tolerance * (g > 0 ? g : 9.80665);
  for (int k = 0;; ++k) {
    // the matrix depends on the positions only: assembled once, then the body rows' sources
    if (k == 0) f.pressure_poisson_assembly(run_.clock.dt);
    else f.pressure_poisson_update_boundaries();
    solve(f);
    f.pressure_reactions();  // the water's own pressure acceleration once, in the corrector
    bodies.gather_wrench(run_.particles, f.reaction(), f.reaction_owner());
    const double residual = relax();
    record.iterations = k + 1;
    record.residual = residual;
    if (residual <= tolerance) break;
    if (!std::isfinite(residual))
      throw std::runtime_error(fmt::format(
          "strong coupling diverged at t = {:.6g} s: body '{}' has a non-finite acceleration residual after {} "
          "sub-iterations; use coupling: bullet-explicit for it, or a finer fluid.spacing",
          run_.clock.time, bodies.bodies()[worst_].input.name, k + 1));
    if (k + 1 >= run_.scene.coupling_iterations) {
      // The step goes on with its best iterate, its pressure solved again, as implicit coupling codes go
      // on at their limit, and the run says so at the end (docs/methods.md, "Rigid bodies").
      const double best = restore_best();
      f.pressure_poisson_update_boundaries();
      solve(f);
      f.pressure_reactions();
      bodies.gather_wrench(run_.particles, f.reaction(), f.reaction_owner());
      record.residual = best;
      record.shortfall.add(run_.clock.time, best, bodies.bodies()[worst_].input.name);
      break;
    }
  }
}

template <int Dim>
void StrongCoupling<Dim>::solve(Isph<Dim>& f) {
  f.pressure_poisson_solve();
  run_.coupling.ppe_iterations += f.last_solve().iterations;
}

// The unknowns, stacked per body: (a, alpha * gyration), all in m/s^2; zero for bodies that are not
// strongly coupled (their trial and implied accelerations are both what they are).
template <int Dim>
double StrongCoupling<Dim>::relax() {
  const RigidBodies<Dim>& bodies = *run_.bodies;
  const std::size_t nb = bodies.bodies().size();
  trial_.setZero(6 * nb), residual_.setZero(6 * nb);
  double largest = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    const auto& body = bodies.bodies()[b];
    if (body.coupling != BodyCoupling::strong_shell) continue;
    const Vec3 a = bodies.implied_acceleration(b), alpha = bodies.implied_angular_acceleration(b);
    const double gyration = std::sqrt(body.inertia.maxCoeff() / body.mass);
    trial_.template segment<3>(6 * b) = body.acceleration;
    trial_.template segment<3>(6 * b + 3) = body.angular_acceleration * gyration;
    residual_.template segment<3>(6 * b) = a - body.acceleration;
    residual_.template segment<3>(6 * b + 3) = (alpha - body.angular_acceleration) * gyration;
    const double r = residual_.template segment<6>(6 * b).cwiseAbs().maxCoeff();
    if (r > largest) largest = r, worst_ = b;
  }
  if (iteration_ == 0 || largest < best_residual_) best_residual_ = largest, best_trial_ = trial_;
  if (weight_.size() != trial_.size()) {  // the mass-weighted norm of the quasi-Newton update
    double heaviest = 0;
    for (const auto& body : bodies.bodies()) heaviest = std::max(heaviest, body.mass);
    weight_.resize(trial_.size());
    for (std::size_t b = 0; b < nb; ++b) weight_.template segment<6>(6 * b).setConstant(bodies.bodies()[b].mass / heaviest);
  }
  ++iteration_;
  x_tilde_ = trial_ + residual_;
  quasi_newton_.next(trial_, x_tilde_, weight_, next_trial_);
  trial_.swap(next_trial_);
  give_trial();
  return largest;
}

template <int Dim>
double StrongCoupling<Dim>::restore_best() {
  trial_ = best_trial_;
  give_trial();
  return best_residual_;
}

template <int Dim>
void StrongCoupling<Dim>::give_trial() {
  RigidBodies<Dim>& bodies = *run_.bodies;
  for (std::size_t b = 0; b < bodies.bodies().size(); ++b) {
    const auto& body = bodies.bodies()[b];
    if (body.coupling != BodyCoupling::strong_shell) continue;
    const double gyration = std::sqrt(body.inertia.maxCoeff() / body.mass);
    bodies.set_acceleration(b, trial_.template segment<3>(6 * b), trial_.template segment<3>(6 * b + 3) / gyration);
  }
  bodies.set_particle_accelerations(run_.particles);
}

template <int Dim>
void StrongCoupling<Dim>::save(StateArchive& a) const {
  a.put("strong_coupling/trial", trial_), a.put("strong_coupling/residual", residual_);
  a.put("strong_coupling/best_trial", best_trial_), a.put("strong_coupling/x_tilde", x_tilde_);
  a.put("strong_coupling/next_trial", next_trial_), a.put("strong_coupling/best_residual", best_residual_);
  a.put_integer("strong_coupling/iteration", iteration_);
  a.put_integer("strong_coupling/worst", static_cast<std::int64_t>(worst_));
  quasi_newton_.save(a, "strong_coupling/quasi_newton");
}

template <int Dim>
void StrongCoupling<Dim>::restore(const StateArchive& a) {
  a.get("strong_coupling/trial", trial_), a.get("strong_coupling/residual", residual_);
  a.get("strong_coupling/best_trial", best_trial_), a.get("strong_coupling/x_tilde", x_tilde_);
  a.get("strong_coupling/next_trial", next_trial_);
  best_residual_ = a.real("strong_coupling/best_residual");
  iteration_ = static_cast<int>(a.integer("strong_coupling/iteration"));
  worst_ = static_cast<std::size_t>(a.integer("strong_coupling/worst"));
  quasi_newton_.restore(a, "strong_coupling/quasi_newton");
}

template class StrongCoupling<2>;
template class StrongCoupling<3>;

}  // namespace flotsam
