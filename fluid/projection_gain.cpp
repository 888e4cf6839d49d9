// Isph::projection_energy_gain: power iteration of the projection's linear part at frozen positions.
// One application maps a water velocity field u to u - dt grad P / rho, with P from the pressure
// equation for u alone: no gravity, no density-invariance term, walls at rest, the free surface at
// P = 0 and no tension clipping. An exact projection is orthogonal in the kinetic-energy norm and never
// raises the energy; a factor above 1 is a field that every step amplifies, whatever the time step
// (the velocity change dt grad P / rho does not depend on dt), so a run gains energy faster at
// smaller steps (docs/stability.md, perturbed still water).
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "conjugate_gradient.hpp"
#include "isph.hpp"
#include "sph.hpp"

namespace flotsam {

template <int Dim>
typename Isph<Dim>::ProjectionGain Isph<Dim>::projection_energy_gain(double dt, int applications) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p_.size());
  const std::vector<Vec<Dim>> velocity = p_.velocity, acceleration = p_.acceleration;
  const std::vector<double> pressure = p_.pressure;
  neighbour_search();
  density_and_free_surface();
  ConjugateGradient solver(1e-10, 20 * par_.max_iterations, par_.two_level, par_.additive);
  auto energy = [&] {
    double e = 0;
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (p_.kind[i] == ParticleKind::water) e += 0.5 * p_.mass * p_.velocity[i].squaredNorm();
    return e;
  };
  // Start from the run's own field plus a little noise, so that no mode starts at exactly zero.
  std::mt19937 random(12345);
  std::normal_distribution<double> noise(0.0, 1.0);
  double scale = 1e-3;
  for (std::ptrdiff_t i = 0; i < n; ++i) scale = std::max(scale, p_.velocity[i].norm());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    p_.acceleration[i].setZero();
    if (!is_fluid(p_.kind[i])) {
      p_.velocity[i].setZero();
      continue;
    }
    for (int d = 0; d < Dim; ++d) p_.velocity[i][d] += 1e-3 * scale * noise(random);
  }
  ProjectionGain gain;
  for (int k = 0; k < applications; ++k) {
    const double before = energy();
    if (!(before > 0)) break;
    const double normalise = 1.0 / std::sqrt(before);
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      if (is_fluid(p_.kind[i])) p_.velocity[i] *= normalise;
      if (is_fluid(p_.kind[i]) && p_.free_surface[i]) p_.pressure[i] = 0.0;
    }
    ppe_.assemble(p_, pairs_, dt, par_.rho0, 0.0, Vec<Dim>::Zero());
    if (!ppe_.solve(solver, p_, false).converged)
      throw std::runtime_error("projection_energy_gain: the pressure solve did not converge");
    pressure_acceleration();
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (is_fluid(p_.kind[i])) p_.velocity[i] += dt * pressure_acceleration_[i];
    gain.factor = energy();  // the field was normalised to unit energy
  }
  double largest = 0;
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double e = p_.kind[i] == ParticleKind::water ? 0.5 * p_.mass * p_.velocity[i].squaredNorm() : 0.0;
    if (e > largest) largest = e, gain.particle = static_cast<std::size_t>(i);
  }
  gain.particle_share = gain.factor > 0 ? largest / gain.factor : 0.0;
  p_.velocity = velocity, p_.acceleration = acceleration, p_.pressure = pressure;
  return gain;
}

template Isph<2>::ProjectionGain Isph<2>::projection_energy_gain(double, int);
template Isph<3>::ProjectionGain Isph<3>::projection_energy_gain(double, int);

}  // namespace flotsam
