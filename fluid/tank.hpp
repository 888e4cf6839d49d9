// Box tanks: the walls as layers of wall particles that fill the kernel support, and the water as a
// union of boxes sampled on the lattice of the tank, x = origin + (i + 1/2) dx.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "kernel.hpp"
#include "particles.hpp"

namespace flotsam {

template <int Dim>
struct Box {
  Vec<Dim> min, max;
};

template <int Dim>
struct Tank {
  Vec<Dim> origin = Vec<Dim>::Zero();
  Vec<Dim> size = Vec<Dim>::Zero();
  // wall[2 d] is the wall at the low end of axis d, wall[2 d + 1] the one at the high end.
  std::array<bool, 2 * Dim> wall{};
  int layers = 3;
};

// The tank's length along an axis as a run builds it: the whole number of spacings nearest to the
// scene's, at least one, so that the walls' lattice continues the water's.
inline double lattice_length(double length, double dx) { return std::max(1.0, std::round(length / dx)) * dx; }

// Lattice cells along an axis of a tank `length` long (a double: a count reckoned before a run is built
// may exceed an int's range).
inline double lattice_cells(double length, double dx) { return std::floor(length / dx + 1e-9); }
inline int interior_cells(double length, double dx) { return static_cast<int>(lattice_cells(length, dx)); }

// The cells [first, last) of n whose centre (i + 1/2) dx lies in [lo, hi), both measured from the origin.
inline std::pair<double, double> cells_within(double lo, double hi, double n, double dx) {
  return {std::max(0.0, std::ceil(lo / dx - 0.5 - 1e-9)), std::min(n, std::ceil(hi / dx - 0.5 - 1e-9))};
}

// Number of wall layers that fills the kernel support seen from the water next to the wall.
inline int wall_layers_for(double support, double dx) {
  int n = 1;
  while (n * dx < support - 1e-9 * dx) ++n;
  return n;
}

// sum_j W(|x_j|) over an infinite lattice of spacing dx, the site itself included; the particle
// mass rho0 / sum makes the summation density of the resting lattice exactly rho0.
template <int Dim>
double lattice_kernel_sum(const Kernel<Dim>& k, double dx);

template <int Dim>
void add_tank_walls(Particles<Dim>& p, const Tank<Dim>& tank, double dx);

// Fills the union of the boxes (clipped to the tank) on the tank lattice; returns how many were added.
template <int Dim>
std::size_t add_water(Particles<Dim>& p, const Tank<Dim>& tank, const std::vector<Box<Dim>>& boxes,
                      double dx);

}  // namespace flotsam
