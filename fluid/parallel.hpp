// The one place the particle loops meet the threads (OpenMP today): loops over particle indices, their
// work even (static blocks) or growing with the neighbours (dynamic chunks), and reductions. Another
// parallel back end changes this file. Each is deterministic for a fixed thread count.
#pragma once
#include <omp.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>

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

// f(i, t) for every i in [0, n), t the thread that runs it (0 .. threads() - 1), each thread taking the
// same block of indices on every call: for partial sums per thread, reduced afterwards in thread order.
template <class F>
void for_each_particle_by_thread(std::ptrdiff_t n, F&& f) {
#pragma omp parallel
  {
    const int t = omp_get_thread_num();
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) f(i, t);
  }
}

inline int threads() { return omp_get_max_threads(); }

// f(i, partial) for every i in [0, n) into a partial result per thread, started from `start`, then
// combine(result, partial) in the order the threads finish: for exact combinations only (min, max,
// counts), whose result does not depend on that order.
template <class T, class F, class C>
T reduce_over_particles(std::ptrdiff_t n, const T& start, F&& f, C&& combine) {
  T result = start;
#pragma omp parallel
  {
    T partial = start;
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t i = 0; i < n; ++i) f(i, partial);
#pragma omp critical
    combine(result, partial);
  }
  return result;
}

// The sum of f(i) over i in [0, n).
template <class F>
double sum_over_particles(std::ptrdiff_t n, F&& f) {
  double s = 0;
#pragma omp parallel for schedule(static) reduction(+ : s)
  for (std::ptrdiff_t i = 0; i < n; ++i) s += f(i);
  return s;
}

// The smallest of start and every f(i), i in [0, n); f(i) gives start for an i that does not count.
template <class F>
double min_over_particles(std::ptrdiff_t n, double start, F&& f) {
  double m = start;
#pragma omp parallel for schedule(static) reduction(min : m)
  for (std::ptrdiff_t i = 0; i < n; ++i) m = std::min(m, f(i));
  return m;
}

// The largest f(i) (a count), 0 for none, over i in [0, n), the work varying from one to the next;
// `chunk` consecutive i at a time per thread.
template <class F>
std::size_t max_over_neighbourhoods(std::ptrdiff_t n, F&& f, int chunk = 256) {
  std::size_t m = 0;
#pragma omp parallel for schedule(dynamic, chunk) reduction(max : m)
  for (std::ptrdiff_t i = 0; i < n; ++i) m = std::max(m, f(i));
  return m;
}

// The largest of f(b) (a size) over b in [0, n), each b a block of particles, one at a time per thread.
template <class F>
std::size_t max_over_blocks(std::ptrdiff_t n, F&& f) {
  return max_over_neighbourhoods(n, std::forward<F>(f), 1);
}

// The sum of f(i) (a count) over i in [0, n), the work varying from one to the next.
template <class F>
std::size_t count_over_neighbourhoods(std::ptrdiff_t n, F&& f) {
  std::size_t c = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : c)
  for (std::ptrdiff_t i = 0; i < n; ++i) c += f(i);
  return c;
}

// The sum of f(i, t) (a count) over i in [0, n), the work varying from one to the next; t is the thread
// that runs i (0 .. threads() - 1), for results kept per thread.
template <class F>
std::size_t count_over_neighbourhoods_by_thread(std::ptrdiff_t n, F&& f) {
  std::size_t c = 0;
#pragma omp parallel reduction(+ : c)
  {
    const int t = omp_get_thread_num();
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t i = 0; i < n; ++i) c += f(i, t);
  }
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
