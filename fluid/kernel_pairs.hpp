// The pairs strictly inside the kernel support at the current positions, each with F(r) = (dW/dr) / r
// evaluated once per step from the distance in double and held in single precision: 8 bytes a pair,
// packed without room for the list's candidates outside the support. The incompressible step reads
// them in some ten passes between the summation density and the corrector, over unchanged positions;
// F is the term that needs the square root and a division. The Laplacian weight is recomputed from F
// and r^2 (one division), W from r in the two passes that need it (docs/performance.md, "Memory").
// The Verlet list keeps its skin for the next steps.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "kernel.hpp"
#include "neighbour_list.hpp"
#include "parallel.hpp"
#include "particles.hpp"

namespace flotsam {

// Laplacian pair weight (Morris et al. 1997; Cummins & Rudman 1999):
// lap(phi)_i = sum_j a_ij (phi_j - phi_i), a_ij = -2 V F(r) r^2 / (r^2 + eta^2) >= 0, eta = 0.1 h.
template <int Dim>
inline double laplacian_weight(const Kernel<Dim>& k, double volume, double r2, double F) {
  const double eta2 = 0.01 * k.h() * k.h();
  return -2.0 * volume * F * r2 / (r2 + eta2);
}

template <int Dim>
class KernelPairs {
 public:
  // From the neighbour list's candidates, for every particle that has a list (all of them).
  void build(const Particles<Dim>& p, const NeighbourList<Dim>& nl, const Kernel<Dim>& k) {
    build(p, nl, k, [](std::size_t) { return NoSums{}; });
  }
  // The same, handing each pair as it is found, with its r, to sums_of(i), an accumulator with
  // add(j, x_ij, r, F) and finish(): a pass that needs W (the summation density) sums here, where r is
  // at hand, instead of going over the pairs again and recomputing it.
  template <class SumsOf>
  void build(const Particles<Dim>& p, const NeighbourList<Dim>& nl, const Kernel<Dim>& k, SumsOf&& sums_of);

  std::size_t begin(std::size_t i) const { return start_[i]; }
  std::size_t end(std::size_t i) const { return start_[i + 1]; }
  std::uint32_t neighbour(std::size_t c) const { return j_[c]; }
  double F(std::size_t c) const { return F_[c]; }
  // W and the Laplacian weight of a pair from its x_ij (and its F)
  double W(const Vec<Dim>& xij) const { return kernel_.W(std::sqrt(xij.squaredNorm())); }
  double laplacian(const Vec<Dim>& xij, double F) const { return laplacian_weight(kernel_, volume_, xij.squaredNorm(), F); }
  std::size_t bytes() const { return held_bytes(start_, j_, F_); }

 private:
  struct NoSums {
    void add(std::uint32_t, const Vec<Dim>&, double, double) {}
    void finish() {}
  };
  void count(const Particles<Dim>& p, const NeighbourList<Dim>& nl, const Kernel<Dim>& k);  // start_, room
  Kernel<Dim> kernel_{KernelType::cubic_spline, 1.0};  // the build's
  double volume_ = 0;
  std::vector<std::size_t> start_;  // per particle: its first pair; start_[n]: all pairs
  std::vector<std::uint32_t> j_;
  std::vector<float> F_;
};

template <int Dim>
template <class SumsOf>
void KernelPairs<Dim>::build(const Particles<Dim>& p, const NeighbourList<Dim>& nl, const Kernel<Dim>& k, SumsOf&& sums_of) {
  count(p, nl, k);
  const double s2 = nl.support() * nl.support();
  for_each_neighbourhood(static_cast<std::ptrdiff_t>(p.size()), [&](std::ptrdiff_t i) {
    auto sums = sums_of(static_cast<std::size_t>(i));
    const Vec<Dim>& xi = p.position[i];
    std::size_t c = start_[i];
    for (std::uint32_t j : nl.of(i)) {  // as for_each_neighbour and for_each_pair: the same x_ij and r to the last bit
      const Vec<Dim> xij = xi - p.position[j];
      const double r2 = xij.squaredNorm();
      if (r2 >= s2) continue;
      const double r = std::sqrt(r2);
      j_[c] = j, F_[c] = static_cast<float>(k.F(r));
      sums.add(j, xij, r, static_cast<double>(F_[c]));
      ++c;
    }
    sums.finish();
  });
}

// Calls f(j, x_ij, F) for every neighbour j of i strictly inside the kernel support. x_ij from the
// positions, which must be those the pairs were built at.
template <int Dim, class Fn>
inline void for_each_pair(const Particles<Dim>& p, const KernelPairs<Dim>& pairs, std::size_t i, Fn&& f) {
  const Vec<Dim>& xi = p.position[i];
  for (std::size_t c = pairs.begin(i), e = pairs.end(i); c < e; ++c) {
    const std::uint32_t j = pairs.neighbour(c);
    const Vec<Dim> xij = xi - p.position[j];
    f(j, xij, pairs.F(c));
  }
}

}  // namespace flotsam
