// Sensors read from the water, the way their instruments read a tank:
//  - pressure at a point: the kernel-weighted (Shepard) mean of the water's pressure around it, so a
//    point on a wall reads the water beside it; 0 where no water is within the kernel support; or its
//    mean over a segment, the face of a sensor of finite size;
//  - water level over a point of the floor: the highest point along -g above it where the water's
//    kernel sum of volume, sum_j V W, is still half its value in the bulk (the particle mass makes that
//    value 1; at a free surface half the support is water), measured from the point.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "kernel.hpp"
#include "parallel.hpp"
#include "particles.hpp"

namespace flotsam {

template <int Dim>
double probe_pressure(const Particles<Dim>& p, const Kernel<Dim>& k, const Vec<Dim>& x) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  const double s2 = k.support() * k.support();
  // s[0]: the kernel weights, s[1]: the weighted pressures
  const auto [sw, swp] = sums_over_particles<2>(n, [&](std::ptrdiff_t j, double* s) {
    if (p.kind[j] != ParticleKind::water) return;
    const double r2 = (p.position[j] - x).squaredNorm();
    if (r2 >= s2) return;
    const double w = k.W(std::sqrt(r2));
    s[0] += w, s[1] += w * p.pressure[j];
  });
  return sw > 0 ? swp / sw : 0.0;
}

// A sensor's face, the segment a..b: the mean of the point reads at most dx / 2 apart along it.
template <int Dim>
double probe_pressure_over(const Particles<Dim>& p, const Kernel<Dim>& k, const Vec<Dim>& a, const Vec<Dim>& b,
                           double dx) {
  const int n = std::max(2, static_cast<int>(std::ceil((b - a).norm() / (0.5 * dx))) + 1);
  double sum = 0;
  for (int s = 0; s < n; ++s) sum += probe_pressure(p, k, Vec<Dim>(a + (b - a) * (s / double(n - 1))));
  return sum / n;
}

// `column` is scratch (kept between calls so that sampling does not allocate after the first time).
template <int Dim>
double probe_water_level(const Particles<Dim>& p, const Kernel<Dim>& k, const Vec<Dim>& x, const Vec<Dim>& up,
                         std::vector<std::uint32_t>& column) {
  const double s = k.support();
  column.clear();
  double top = -1;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.kind[j] != ParticleKind::water) continue;
    const Vec<Dim> d = p.position[j] - x;
    const double along = d.dot(up);
    if ((d - along * up).squaredNorm() >= s * s || along < -s) continue;
    column.push_back(static_cast<std::uint32_t>(j));
    top = std::max(top, along);
  }
  if (column.empty()) return 0.0;
  // From above the highest water particle down, in steps of h / 8, to the first half-full point;
  // linear between the two samples that bracket it.
  const double step = k.h() / 8;
  double above = 0;
  for (double z = top + s; z > 0; z -= step) {
    const Vec<Dim> at = x + z * up;
    double sum = 0;
    for (std::uint32_t j : column) {
      const double r = (p.position[j] - at).norm();
      if (r < s) sum += p.volume * k.W(r);
    }
    if (sum >= 0.5) return z + step * (sum - 0.5) / std::max(sum - above, 1e-12);
    above = sum;
  }
  return 0.0;
}

}  // namespace flotsam
