// Adaptive time step of the incompressible model: advective CFL, viscous diffusion and body-force
// limits, bounded by the scene's maximum.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

namespace flotsam {

struct TimeStepLimits {
  double cfl = 0.2;       // dt <= cfl h / |u|max
  double max_dt = 1e-3;   // the scene's bound; infinity: none
};

inline double isph_time_step(const TimeStepLimits& lim, double h, double max_speed, double nu,
                             double g) {
  double dt = lim.max_dt;
  if (max_speed > 0) dt = std::min(dt, lim.cfl * h / max_speed);
  if (nu > 0) dt = std::min(dt, 0.125 * h * h / nu);
  if (g > 0) dt = std::min(dt, 0.25 * std::sqrt(h / g));
  return dt;
}

}  // namespace flotsam
