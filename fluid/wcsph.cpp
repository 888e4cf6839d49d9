#include "wcsph.hpp"
#include "parallel.hpp"

#include <cmath>
#include <map>

#include "sph.hpp"
#include "wall_pressure.hpp"

namespace flotsam {

template <int Dim>
Wcsph<Dim>::Wcsph(Particles<Dim>& particles, const Kernel<Dim>& kernel, const WcsphParameters<Dim>& par,
                  double skin)
    : p_(particles), kernel_(kernel), par_(par), dx_(std::pow(particles.volume, 1.0 / Dim)),
      neighbours_(kernel.support(), skin) {}

template <int Dim>
void Wcsph<Dim>::neighbour_search() {
  neighbours_.update(p_);
}

template <int Dim>
void Wcsph<Dim>::hydrostatic_start() {
  // Column of a particle: its lattice cell in the plane normal to gravity.
  const double g = par_.gravity.norm();
  if (g == 0) {  // no weight: the water starts at the reference density everywhere
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (p_.kind[i] == ParticleKind::water) p_.density[i] = par_.eos.rho0, p_.pressure[i] = 0;
    return;
  }
  const Vec<Dim> up = -par_.gravity / g;
  Eigen::Matrix<double, Dim, Dim> plane = Eigen::Matrix<double, Dim, Dim>::Identity() - up * up.transpose();
  auto column = [&](const Vec<Dim>& x) {
    const Vec<Dim> q = plane * x / dx_;
    std::array<long, Dim> key{};
    for (int d = 0; d < Dim; ++d) key[d] = std::lround(std::floor(q[d]));
    return key;
  };
  std::map<std::array<long, Dim>, double> top;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.kind[i] != ParticleKind::water) continue;
    const double height = up.dot(p_.position[i]) + 0.5 * dx_;
    auto [it, fresh] = top.try_emplace(column(p_.position[i]), height);
    if (!fresh) it->second = std::max(it->second, height);
  }
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.kind[i] != ParticleKind::water) continue;
    const double depth = top[column(p_.position[i])] - up.dot(p_.position[i]);
    p_.pressure[i] = par_.eos.rho0 * g * depth;
    p_.density[i] = par_.eos.density(p_.pressure[i]);
  }
}

template <int Dim>
double Wcsph<Dim>::stable_time_step() const {
  // Eq. (16), dt = 0.5 h / (c + 2 zeta nu / h), with the signal speed c = c_local + |u| and the CFL factor;
  // bounded by the body-force limit 0.25 sqrt(h / |a|) and the scene's maximum.
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p_.size());
  const double rho0 = par_.eos.rho0;
  const double rho_max = max_over_particles(
      n, rho0, [&](std::ptrdiff_t i) { return p_.kind[i] == ParticleKind::water ? p_.density[i] : rho0; });
  const double h = kernel_.h();
  const double signal = par_.eos.sound_speed(rho_max) + max_particle_speed(p_) + 2 * par_.zeta * par_.nu / h;
  double dt = std::min(par_.max_dt, par_.cfl * 0.5 * h / signal);
  const double a = std::max(max_acceleration_, par_.gravity.norm());
  if (a > 0) dt = std::min(dt, 0.25 * std::sqrt(h / a));
  return dt;
}

template <int Dim>
void Wcsph<Dim>::rates() {
  auto& p = p_;
  const auto& k = kernel_;
  const auto& nl = neighbours_;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  drho_.resize(n);
  extrapolate_wall_pressure(p, nl, k, par_.gravity, par_.eos);

  const double h = k.h(), eta2 = 0.01 * h * h, m = p.mass, c0 = par_.eos.c0;
  const bool antuono = par_.diffusion == DensityDiffusion::antuono;
  const double diffusion = par_.diffusion == DensityDiffusion::none ? 0.0 : par_.delta * h * c0;
  if (antuono) {
    // Renormalised density gradient, L_i sum_j V (rho_j - rho_i) grad_i W_ij with L_i = M_i^-1 (sph.hpp's
    // gradient correction), both sums in one pass over the neighbours; walls carry their EOS density.
    using M = Eigen::Matrix<double, Dim, Dim>;
    density_gradient_.resize(n);
    for_each_particle(n, [&](std::ptrdiff_t i) {
      Vec<Dim> grad = Vec<Dim>::Zero();
      M moment = M::Zero();
      if (p.kind[i] == ParticleKind::water)
        for_each_neighbour(p, nl, i, [&](std::uint32_t j, const Vec<Dim>& xij, double r) {
          const double VF = p.volume * k.F(r);
          grad += (p.density[j] - p.density[i]) * VF * xij;
          add_outer_product(moment, -VF, xij, xij);
        });
      density_gradient_[i] = correction_of<Dim>(moment) * grad;
    });
  }

  // The pair bracket of eq. (14): pressure, Cleary's viscosity and the artificial viscosity, symmetric in
  // i and j, so that m [..] grad_i W_ij is what i receives from j and minus what j receives from i.
  const auto bracket = [&](std::size_t i, std::size_t j, double vx, double r) {
    const double rhoi = p.density[i], rhoj = p.density[j];
    double b = p.pressure[i] / (rhoi * rhoi) + p.pressure[j] / (rhoj * rhoj);
    // Cleary's viscosity, zeta / (rho_i rho_j) 4 mu_i mu_j / (mu_i + mu_j) with mu = rho nu
    b -= par_.zeta * 4 * par_.nu / (rhoi + rhoj) * vx / (r * r + eta2);
    if (par_.artificial_viscosity > 0 && vx < 0)
      b += -par_.artificial_viscosity * c0 * h * vx / (r * r + eta2) / (0.5 * (rhoi + rhoj));
    return b;
  };
  const double amax = max_over_particles(n, 0.0, [&](std::ptrdiff_t i) {
    if (p.kind[i] != ParticleKind::water) return 0.0;
    const Vec<Dim>& vi = p.velocity[i];
    const double rhoi = p.density[i];
    double drho = 0;
    Vec<Dim> a = Vec<Dim>::Zero();
    for_each_neighbour(p, nl, i, [&](std::uint32_t j, const Vec<Dim>& xij, double r) {
      const double F = k.F(r), rhoj = p.density[j];
      const double vx = (vi - p.velocity[j]).dot(xij);
      drho += m * F * vx;  // eq. (13): sum_j m v_ij . grad_i W_ij
      a -= m * bracket(i, j, vx, r) * F * xij;
      if (diffusion > 0 && p.kind[j] == ParticleKind::water) {
        double psi = 2 * (rhoj - rhoi);
        if (antuono) psi += (density_gradient_[i] + density_gradient_[j]).dot(xij);  // - (gi + gj) . x_ji
        drho += diffusion * psi * (-F) * (m / rhoj);
      }
    });
    drho_[i] = drho;
    p.acceleration[i] = a + par_.gravity;
    return a.norm();
  });
  if (par_.boundary_reactions) {
    reaction_.resize(n);
    for_each_particle(n, [&](std::ptrdiff_t j) {
      reaction_[j] = Vec<Dim>::Zero();
      if (p.kind[j] != ParticleKind::boundary) return;
      for_each_neighbour(p, nl, j, [&](std::uint32_t i, const Vec<Dim>& xji, double r) {
        if (p.kind[i] != ParticleKind::water) return;
        const double vx = (p.velocity[i] - p.velocity[j]).dot(-xji);
        reaction_[j] -= m * m * bracket(i, j, vx, r) * k.F(r) * xji;  // i received -m^2 [..] F x_ij
      });
    });
  }
  max_acceleration_ = amax;
}

template <int Dim>
void Wcsph<Dim>::half_step(double dt) {
  rates();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p_.size());
  velocity_n_.resize(n);
  rho_n_.resize(n);
  for_each_particle(n, [&](std::ptrdiff_t i) {
    if (p_.kind[i] != ParticleKind::water) return;
    velocity_n_[i] = p_.velocity[i];
    rho_n_[i] = p_.density[i];
    p_.position[i] += 0.5 * dt * p_.velocity[i];
    p_.velocity[i] += 0.5 * dt * p_.acceleration[i];
    p_.density[i] += 0.5 * dt * drho_[i];
    p_.pressure[i] = par_.eos.pressure(p_.density[i]);
  });
}

template <int Dim>
void Wcsph<Dim>::full_step(double dt) {
  rates();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p_.size());
  for_each_particle(n, [&](std::ptrdiff_t i) {
    if (p_.kind[i] != ParticleKind::water) return;
    p_.velocity[i] = velocity_n_[i] + dt * p_.acceleration[i];
    p_.position[i] += 0.5 * dt * p_.velocity[i];
    const double e = -dt * drho_[i] / p_.density[i];
    p_.density[i] = rho_n_[i] * (2 - e) / (2 + e);
    p_.pressure[i] = par_.eos.pressure(p_.density[i]);
  });
}

template class Wcsph<2>;
template class Wcsph<3>;

}  // namespace flotsam
