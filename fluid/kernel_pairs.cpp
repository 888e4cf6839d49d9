#include "kernel_pairs.hpp"
#include "parallel.hpp"

namespace flotsam {

namespace {

// v sized n, taking new storage with an eighth of headroom only when n outgrows it: the wetted walls'
// lists grow step by step. The headroom is reserved, not written, so it is not resident until used.
template <class T>
void resize_with_headroom(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) {
    v = std::vector<T>();  // freed first: the old pairs need no copy
    v.reserve(n + n / 8);
  }
  v.resize(n);
}

}  // namespace

template <int Dim>
void KernelPairs<Dim>::count(const Particles<Dim>& p, const NeighbourList<Dim>& nl, const Kernel<Dim>& k) {
  kernel_ = k;
  volume_ = p.volume;
  const std::size_t n = p.size();
  const double s2 = nl.support() * nl.support();
  // Counted first, then packed: a count costs a distance, and about (2/2.1)^3 = 86 % of the candidates
  // are pairs in 3D with the skin of 0.1 h.
  start_.resize(n + 1);
  start_[0] = 0;
  for_each_neighbourhood(static_cast<std::ptrdiff_t>(n), [&](std::ptrdiff_t i) {
    const Vec<Dim>& xi = p.position[i];
    std::uint32_t c = 0;
    for (std::uint32_t j : nl.of(i)) c += (xi - p.position[j]).squaredNorm() < s2;
    start_[i + 1] = c;
  });
  for (std::size_t i = 0; i < n; ++i) start_[i + 1] += start_[i];
  resize_with_headroom(j_, start_[n]);
  resize_with_headroom(F_, start_[n]);
}

template class KernelPairs<2>;
template class KernelPairs<3>;

}  // namespace flotsam
