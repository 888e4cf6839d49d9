// The pairs strictly inside the kernel support at the current positions, each with its kernel value
// W(r), F(r) = (dW/dr) / r and the Laplacian weight, evaluated once per step from the distance in double
// and held in single precision (16 bytes a pair, not 28; the sums over them stay in double). The
// incompressible step reads them in some ten passes between the summation density and the corrector,
// over unchanged positions; computed in every pass, the square root and the two divisions of a pair
// bounded those passes (the divider, not memory, was their limit in 3D). The Verlet list keeps its skin
// for the next steps.
#pragma once
#include <cstdint>
#include <vector>

#include "kernel.hpp"
#include "neighbour_list.hpp"
#include "particles.hpp"

namespace flotsam {

template <int Dim>
class KernelPairs {
 public:
  // From the neighbour list's candidates, for every particle that has a list (all of them).
  void build(const Particles<Dim>& p, const NeighbourList<Dim>& nl, const Kernel<Dim>& k);

  std::size_t capacity() const { return capacity_; }  // no particle has more pairs (the list's bound)
  std::size_t begin(std::size_t i) const { return start_[i]; }
  std::size_t end(std::size_t i) const { return start_[i] + count_[i]; }
  std::uint32_t neighbour(std::size_t c) const { return j_[c]; }
  double W(std::size_t c) const { return W_[c]; }
  double F(std::size_t c) const { return F_[c]; }
  double laplacian(std::size_t c) const { return lap_[c]; }  // laplacian_weight(k, V, r) of sph.hpp
  std::size_t bytes() const { return held_bytes(start_, count_, j_, W_, F_, lap_); }

 private:
  std::size_t capacity_ = 0;
  std::vector<std::size_t> start_;  // per particle: its first pair; room for all its candidates
  std::vector<std::uint32_t> count_, j_;
  std::vector<float> W_, F_, lap_;
};

// Calls f(j, x_ij, W, F, lap) for every neighbour j of i strictly inside the kernel support. x_ij from
// the positions, which must be those the pairs were built at.
template <int Dim, class Fn>
inline void for_each_pair(const Particles<Dim>& p, const KernelPairs<Dim>& pairs, std::size_t i, Fn&& f) {
  const Vec<Dim>& xi = p.position[i];
  for (std::size_t c = pairs.begin(i), e = pairs.end(i); c < e; ++c) {
    const std::uint32_t j = pairs.neighbour(c);
    const Vec<Dim> xij = xi - p.position[j];
    f(j, xij, pairs.W(c), pairs.F(c), pairs.laplacian(c));
  }
}

}  // namespace flotsam
