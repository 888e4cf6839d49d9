// A regular block of water particles for operator tests.
#pragma once
#include "kernel.hpp"
#include "kernel_pairs.hpp"
#include "neighbour_list.hpp"
#include "particles.hpp"
#include "tank.hpp"

namespace flotsam::test {

template <int Dim>
struct Lattice {
  Kernel<Dim> kernel;
  Particles<Dim> particles;
  NeighbourList<Dim> neighbours;
  KernelPairs<Dim> pairs;  // of the lattice, which does not move
  double dx;

  Lattice(KernelType type, int n, double dx_, double ratio = 1.3)
      : kernel(type, ratio * dx_), neighbours(kernel.support(), 0.3 * kernel.h()), dx(dx_) {
    Tank<Dim> tank;
    tank.size = Vec<Dim>::Constant(n * dx);
    std::vector<Box<Dim>> boxes{{Vec<Dim>::Zero(), tank.size}};
    add_water(particles, tank, boxes, dx);
    particles.mass = 1000.0 / lattice_kernel_sum(kernel, dx);
    particles.volume = particles.mass / 1000.0;
    neighbours.rebuild(particles);
    pairs.build(particles, neighbours, kernel);
  }
  // The particle nearest the block's centre: its support lies inside the block.
  std::size_t centre() const {
    Vec<Dim> mid = Vec<Dim>::Zero();
    for (const auto& x : particles.position) mid += x;
    mid /= static_cast<double>(particles.size());
    std::size_t best = 0;
    for (std::size_t i = 1; i < particles.size(); ++i)
      if ((particles.position[i] - mid).norm() < (particles.position[best] - mid).norm()) best = i;
    return best;
  }
};

}  // namespace flotsam::test
