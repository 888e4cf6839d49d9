// The one place the particle loops meet the threads (OpenMP today): loops over particle indices, their
// work even (static blocks) or growing with the neighbours (dynamic chunks), and reductions. Another
// parallel back end changes this file. Each is deterministic for a fixed thread count.
#pragma once
#include <algorithm>
#include <array>
#include <cstddef>

namespace flotsam {

// f(i) for every i in [0, n), each about the same work.
template <class F>
void for_each_particle(std::ptrdiff_t n, F&& f) {
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
}

// f(i) for every i in [0, n), the work varying from one to the next (a pass over its neighbours).
template <class F>
void for_each_neighbourhood(std::ptrdiff_t n, F&& f) {
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t i = 0; i < n; ++i) f(i);
}

// The sum of f(i) (a count) over i in [0, n), the work varying from one to the next.
template <class F>
std::size_t count_over_neighbourhoods(std::ptrdiff_t n, F&& f) {
  std::size_t c = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : c)
  for (std::ptrdiff_t i = 0; i < n; ++i) c += f(i);
  return c;
}

// The largest of start and every f(i), i in [0, n); f(i) gives start for an i that does not count.
template <class F>
double max_over_particles(std::ptrdiff_t n, double start, F&& f) {
  double m = start;
#pragma omp parallel for schedule(static) reduction(max : m)
  for (std::ptrdiff_t i = 0; i < n; ++i) m = std::max(m, f(i));
  return m;
}

// K sums over i in [0, n): f(i, s) adds its terms to s[0] .. s[K - 1].
template <int K, class F>
std::array<double, K> sums_over_particles(std::ptrdiff_t n, F&& f) {
  double s[K] = {};
#pragma omp parallel for schedule(static) reduction(+ : s[:K])
  for (std::ptrdiff_t i = 0; i < n; ++i) f(i, s);
  std::array<double, K> out;
  std::copy(s, s + K, out.begin());
  return out;
}

}  // namespace flotsam
