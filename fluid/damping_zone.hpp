// Wave-absorbing zones, the numerical tank's beaches: inside a zone the water's velocity relaxes towards
// rest, the more the deeper into it, so that the waves a body radiates leave a finite tank as they would
// an open basin instead of sloshing in it for minutes (a tank's own viscous damping is that slow).
// A zone begins at the plane through `start` normal to end - start and reaches its full rate at `end`
// and beyond:  u <- u exp(-rate s^2 dt),  s = (x - start) . n / |end - start| clipped to [0, 1].
// The quadratic onset keeps the zone's edge from reflecting what it should absorb; the exponential
// cannot overshoot whatever the step. Only the water is damped; the mean level is left alone.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "particles.hpp"
#include "parallel.hpp"

namespace flotsam {

template <int Dim>
struct DampingZone {
  Vec<Dim> start = Vec<Dim>::Zero(), direction = Vec<Dim>::Zero();  // direction: unit, start -> end
  double length = 0;  // |end - start| (m)
  double rate = 0;    // full-strength relaxation rate (1/s)

  DampingZone(const Vec<Dim>& from, const Vec<Dim>& to, double r)
      : start(from), direction((to - from).normalized()), length((to - from).norm()), rate(r) {}

  // The factor on a particle's velocity over one step of dt at x (1 outside the zone).
  double factor(const Vec<Dim>& x, double dt) const {
    const double s = std::clamp((x - start).dot(direction) / length, 0.0, 1.0);
    return std::exp(-rate * s * s * dt);
  }
};

template <int Dim>
void damp_waves(Particles<Dim>& p, const std::vector<DampingZone<Dim>>& zones, double dt) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  for_each_particle(n, [&](std::ptrdiff_t i) {
    if (p.kind[i] != ParticleKind::water) return;
    double f = 1;
    for (const auto& z : zones) f *= z.factor(p.position[i], dt);
    if (f < 1) p.velocity[i] *= f;
  });
}

}  // namespace flotsam
