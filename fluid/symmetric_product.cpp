#include "symmetric_product.hpp"

#include <omp.h>

#include <algorithm>

namespace flotsam {

void SymmetricProduct::update(const SystemMatrix& A) {
  if (A.version == version_ && A.rows == rows_) return;
  version_ = A.version;
  rows_ = A.rows;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(rows_);
  diagonal_.resize(rows_);
  start_.resize(rows_ + 1);
  // entries above the diagonal per row, then their offsets
#pragma omp parallel for schedule(static) if (n > parallel_rows)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const std::size_t o = A.start[i];
    std::uint32_t c = 0;
    for (std::uint32_t k = 0; k < A.count[i]; ++k)
      c += A.column[o + k] > static_cast<std::uint32_t>(i) && A.value[o + k] != 0.0f;
    start_[i + 1] = c;
  }
  start_[0] = 0;
  for (std::size_t i = 0; i < rows_; ++i) start_[i + 1] += start_[i];
  column_.resize(start_[rows_]);
  value_.resize(start_[rows_]);
#pragma omp parallel for schedule(static) if (n > parallel_rows)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const std::size_t o = A.start[i];
    std::uint32_t e = start_[i];
    for (std::uint32_t k = 0; k < A.count[i]; ++k)
      if (A.column[o + k] > static_cast<std::uint32_t>(i) && A.value[o + k] != 0.0f)
        column_[e] = A.column[o + k], value_[e++] = A.value[o + k];
    diagonal_[i] = A.diagonal[i];
  }
  // blocks of rows with equal entries, one per thread; a small system runs on one (system_matrix.hpp)
  const int threads = n > parallel_rows ? omp_get_max_threads() : 1;
  first_.resize(threads + 1);
  reach_.resize(threads);
  for (int t = 0; t <= threads; ++t) {
    const std::uint32_t target = static_cast<std::uint32_t>(static_cast<double>(start_[rows_]) * t / threads);
    first_[t] = t == threads ? rows_ : static_cast<std::size_t>(std::lower_bound(start_.begin(), start_.end() - 1, target) - start_.begin());
  }
  for (int t = 0; t < threads; ++t) {
    std::size_t reach = first_[t + 1];
    for (std::size_t k = start_[first_[t]]; k < start_[first_[t + 1]]; ++k) reach = std::max<std::size_t>(reach, column_[k] + 1);
    reach_[t] = reach;
  }
  scatter_.resize(threads);
  for (auto& w : scatter_)
    if (w.size() < rows_) w.resize(rows_);
}

double SymmetricProduct::multiply(const std::vector<double>& x, std::vector<double>& y) const {
  const int threads = static_cast<int>(reach_.size());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(rows_);
  double xy = 0;
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const int t = omp_get_thread_num();
    std::vector<double>& w = scatter_[t];
    const std::size_t lo = first_[t], hi = first_[t + 1];
    std::fill(w.begin() + static_cast<std::ptrdiff_t>(lo), w.begin() + static_cast<std::ptrdiff_t>(reach_[t]), 0.0);
    for (std::size_t i = lo; i < hi; ++i) {
      const double xi = x[i];
      // four partial sums: one chain of additions would wait on the adder's latency at every entry
      double s0 = diagonal_[i] * xi, s1 = 0, s2 = 0, s3 = 0;
      std::uint32_t k = start_[i];
      const std::uint32_t end = start_[i + 1];
      for (; k + 4 <= end; k += 4) {
        const std::uint32_t j0 = column_[k], j1 = column_[k + 1], j2 = column_[k + 2], j3 = column_[k + 3];
        const double v0 = value_[k], v1 = value_[k + 1], v2 = value_[k + 2], v3 = value_[k + 3];
        s0 += v0 * x[j0];
        s1 += v1 * x[j1];
        s2 += v2 * x[j2];
        s3 += v3 * x[j3];
        w[j0] += v0 * xi;  // the entries below the diagonal, (j, i)
        w[j1] += v1 * xi;
        w[j2] += v2 * xi;
        w[j3] += v3 * xi;
      }
      for (; k < end; ++k) {
        const std::uint32_t j = column_[k];
        const double v = value_[k];
        s0 += v * x[j];
        w[j] += v * xi;
      }
      y[i] = (s0 + s1) + (s2 + s3);
    }
#pragma omp barrier
#pragma omp for schedule(static) reduction(+ : xy)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      double s = 0;
      for (int u = 0; u < threads; ++u)
        if (static_cast<std::size_t>(i) >= first_[u] && static_cast<std::size_t>(i) < reach_[u]) s += scatter_[u][i];
      y[i] += s;
      xy += x[i] * y[i];
    }
  }
  return xy;
}

}  // namespace flotsam
