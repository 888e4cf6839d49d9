#include "conjugate_gradient.hpp"

#include <cmath>

namespace flotsam {

namespace {
double dot(const std::vector<double>& a, const std::vector<double>& b, std::size_t n) {
  double s = 0;
  const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) reduction(+ : s) if (m > parallel_rows)
  for (std::ptrdiff_t i = 0; i < m; ++i) s += a[i] * b[i];
  return s;
}
}  // namespace

SolveReport ConjugateGradient::solve(const SystemMatrix& A, const std::vector<double>& b,
                                     std::vector<double>& x) {
  const std::size_t n = A.rows;
  const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(n);
  r_.resize(n);
  z_.resize(n);
  p_.resize(n);
  q_.resize(n);
  SolveReport rep;
  product_.update(A);
  const double bnorm = std::sqrt(dot(b, b, n));
  if (bnorm == 0) {
    std::fill(x.begin(), x.begin() + m, 0.0);
    rep.converged = true;
    return rep;
  }
  auto true_residual = [&] {
    product_.multiply(x, q_);
#pragma omp parallel for schedule(static) if (m > parallel_rows)
    for (std::ptrdiff_t i = 0; i < m; ++i) r_[i] = b[i] - q_[i];
    return std::sqrt(dot(r_, r_, n)) / bnorm;
  };
  double res = true_residual();
  if (two_level_ && A.version != coarse_version_) {  // repeated solves of one step reuse one matrix
    coarse_ok_ = coarse_.setup(A);
    coarse_version_ = A.version;
  }
  const bool two_level = two_level_ && coarse_ok_;  // Jacobi if the coarse matrix fails
  rep.coarse_failed = two_level_ && !coarse_ok_;
  auto precondition = [&] {
    if (two_level) {
      coarse_.apply(A, product_, r_, z_);
      return;
    }
#pragma omp parallel for schedule(static) if (m > parallel_rows)
    for (std::ptrdiff_t i = 0; i < m; ++i) z_[i] = r_[i] / A.diagonal[i];
  };
  precondition();
  p_ = z_;
  double rz = dot(r_, z_, n);
  int it = 0;
  while (res > tolerance_ && it < max_iterations_) {
    const double alpha = rz / product_.multiply(p_, q_);
    double rr = 0;
#pragma omp parallel for schedule(static) reduction(+ : rr) if (m > parallel_rows)
    for (std::ptrdiff_t i = 0; i < m; ++i) {
      x[i] += alpha * p_[i];
      r_[i] -= alpha * q_[i];
      rr += r_[i] * r_[i];
    }
    ++it;
    res = std::sqrt(rr) / bnorm;
    if (res <= tolerance_) {
      res = true_residual();  // confirm; if round-off drifted, carry on from the true residual
      if (res <= tolerance_) break;
    }
    precondition();
    const double rz_new = dot(r_, z_, n);
    const double beta = rz_new / rz;
    rz = rz_new;
#pragma omp parallel for schedule(static) if (m > parallel_rows)
    for (std::ptrdiff_t i = 0; i < m; ++i) p_[i] = z_[i] + beta * p_[i];
  }
  rep.iterations = it;
  rep.relative_residual = res;
  rep.converged = res <= tolerance_;
  return rep;
}

}  // namespace flotsam
