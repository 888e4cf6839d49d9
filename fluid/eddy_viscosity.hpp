// Smagorinsky's eddy viscosity, a sub-particle-scale closure (Asai et al. 2012 discuss its effect on the
// relaxed ISPH of seed 000). Water's own viscosity cannot drain motion at the particle scale (at
// dx = 0.01 m and 0.1 m/s the particle Reynolds number is 1000), so the disordered motion that separation
// at a body's corners or a breaking front leaves behind would stay in the particles, where real water
// passes it on to smaller eddies and heat. The closure gives each particle
//     nu_t = (C_s dx)^2 |S|,   |S| = sqrt(2 S:S),   S = (grad u + grad u^T) / 2,
// with the corrected velocity gradient (exact for a linear field, also where the free surface cuts the
// support). Smooth flow has small |S| and keeps nearly the water's own viscosity.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "gradient_correction.hpp"
#include "kernel_pairs.hpp"
#include "parallel.hpp"
#include "particles.hpp"

namespace flotsam {

// Fills nu_t (m^2/s) for every particle (0 for walls and owned particles) and returns its largest value.
template <int Dim>
double smagorinsky_viscosity(const Particles<Dim>& p, const KernelPairs<Dim>& pairs,
                             const std::vector<GradientCorrection<Dim>>& correction, double cs, double dx,
                             std::vector<double>& nu_t) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  nu_t.resize(n);
  const double l2 = (cs * dx) * (cs * dx);
  return max_over_particles(n, 0.0, [&](std::ptrdiff_t i) {
    nu_t[i] = 0;
    if (p.kind[i] != ParticleKind::water) return 0.0;
    Eigen::Matrix<double, Dim, Dim> grad_u = Eigen::Matrix<double, Dim, Dim>::Zero();
    const Vec<Dim>& ui = p.velocity[i];
    for_each_pair(p, pairs, i, [&](std::uint32_t j, const Vec<Dim>& xij, double F) {
      add_outer_product(grad_u, 1.0, Vec<Dim>(p.velocity[j] - ui), Vec<Dim>(F * xij));
    });
    grad_u = p.volume * grad_u * correction[i].matrix();  // row a: grad of u_a, corrected
    const Eigen::Matrix<double, Dim, Dim> S = 0.5 * (grad_u + grad_u.transpose());
    nu_t[i] = l2 * std::sqrt(2.0 * S.squaredNorm());
    return nu_t[i];
  });
}

}  // namespace flotsam
