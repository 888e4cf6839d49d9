#include "linear_warm_start.hpp"

#include <algorithm>

#include "system_matrix.hpp"

namespace flotsam {

void LinearWarmStart::guess(const Eigen::VectorXd& trial, std::vector<double>& x, std::size_t rows) {
  pending_ = trial;  // same size every solve of a run: no allocation after the first
  const int known = std::min(count_, kept);
  if (known < 2) return;
  auto slot = [&](int age) { return (count_ - 1 - age) % kept; };  // age 0: the newest solve
  const int changes = known - 1;
  const Eigen::Index m = trial.size();
  if (dt_.rows() != m) dt_.resize(m, kept - 1);
  for (int c = 0; c < changes; ++c) dt_.col(c) = trial_[slot(c)] - trial_[slot(c + 1)];
  target_ = trial - trial_[slot(0)];
  if (target_.squaredNorm() == 0) return;
  // Least squares on the normal equations, rank-revealing: the changes of a converging iteration are
  // often nearly parallel, and a combination with large cancelling weights would amplify the earlier
  // solves' own errors.
  gram_ = dt_.leftCols(changes).transpose() * dt_.leftCols(changes);
  rhs_ = dt_.leftCols(changes).transpose() * target_;
  Eigen::CompleteOrthogonalDecomposition<Small> fit;
  fit.setThreshold(1e-8);  // singular values of the changes below 1e-4 of the largest
  fit.compute(gram_);
  gamma_ = fit.solve(rhs_);
  if (!gamma_.allFinite()) return;
  const std::vector<double>& newest = solution_[slot(0)];
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(rows);
  int s[kept];
  for (int c = 0; c <= changes; ++c) s[c] = slot(c);
#pragma omp parallel for schedule(static) if (n > parallel_rows)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double v = newest[i];
    for (int c = 0; c < changes; ++c) v += gamma_[c] * (solution_[s[c]][i] - solution_[s[c + 1]][i]);
    x[i] = v;
  }
}

void LinearWarmStart::record(const std::vector<double>& x, std::size_t rows) {
  const int s = count_ % kept;
  trial_[s] = pending_;
  if (solution_[s].size() < rows) solution_[s].resize(rows);
  std::copy(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(rows), solution_[s].begin());
  ++count_;
}

}  // namespace flotsam
