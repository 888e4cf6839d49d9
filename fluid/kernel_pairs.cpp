#include "kernel_pairs.hpp"
#include "parallel.hpp"

#include <cmath>

#include "sph.hpp"

namespace flotsam {

template <int Dim>
void KernelPairs<Dim>::build(const Particles<Dim>& p, const NeighbourList<Dim>& nl, const Kernel<Dim>& k) {
  const std::size_t n = p.size();
  start_.resize(n + 1);
  count_.resize(n);
  capacity_ = nl.capacity();
  // room for every candidate: one pass, no counting first (with the skin of 0.1 h, about (2/2.1)^3 = 86 % of them are pairs in 3D)
  start_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) start_[i + 1] = start_[i] + nl.of(i).size();
  const std::size_t room = start_[n];
  if (j_.size() < room) {  // grows rarely, with headroom: the wetted walls' lists grow step by step
    const std::size_t grown = room + room / 8;
    for (auto* v : {&W_, &F_, &lap_}) *v = std::vector<float>(), v->resize(grown);
    j_ = std::vector<std::uint32_t>(), j_.resize(grown);
  }
  const double s2 = nl.support() * nl.support();
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(n);
  for_each_neighbourhood(count, [&](std::ptrdiff_t i) {
    const Vec<Dim>& xi = p.position[i];
    std::size_t c = start_[i];
    for (std::uint32_t j : nl.of(i)) {  // as for_each_neighbour: the same r to the last bit
      const double r2 = (xi - p.position[j]).squaredNorm();
      if (r2 >= s2) continue;
      const double r = std::sqrt(r2);
      double W, F;
      k.W_and_F(r, W, F);
      j_[c] = j, W_[c] = static_cast<float>(W), F_[c] = static_cast<float>(F);
      lap_[c] = static_cast<float>(laplacian_weight(k, p.volume, r, F));
      ++c;
    }
    count_[i] = static_cast<std::uint32_t>(c - start_[i]);
  });
}

template class KernelPairs<2>;
template class KernelPairs<3>;

}  // namespace flotsam
