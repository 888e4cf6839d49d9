// Fickian particle shifting (Lind et al. 2012, J. Comput. Phys. 231; Skillen et al. 2013): each water
// particle moves down the gradient of particle concentration, dr = -D grad C, D = A h |u| dt, so that
// particles do not line up along streamlines or clump (the source of pressure noise and of spray in
// ISPH). At the free surface and next to it only the part along the surface is kept (shifting along
// the normal would pull the surface out); with the normal taken from this same gradient that part is
// nil, so the surface zone is not shifted (see apply). The velocity is carried to the new position by a
// first-order Taylor step. Walls count in C, so water is never shifted into a wall. Still water is not
// shifted.
#pragma once
#include <vector>

#include "kernel.hpp"
#include "neighbour_list.hpp"
#include "particles.hpp"

namespace flotsam {

struct ShiftingParameters {
  double A = 2.0;         // diffusion coefficient factor
  double max_shift = 0.1; // largest shift per step, in units of dx
};

template <int Dim>
class ParticleShifting {
 public:
  explicit ParticleShifting(ShiftingParameters par = {}) : par_(par) {}
  // Uses the free-surface flags of the last step; dt is the last step's time step.
  void apply(Particles<Dim>& p, const NeighbourList<Dim>& nl, const Kernel<Dim>& k, double dt, double dx);
  std::size_t bytes() const { return held_bytes(shift_, near_surface_); }

 private:
  ShiftingParameters par_;
  std::vector<Eigen::Matrix<float, Dim, 1>> shift_;  // single precision: rounded by 6e-8 of itself
  std::vector<std::uint8_t> near_surface_;
};

}  // namespace flotsam
