#include "cholmod_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <cmath>

namespace flotsam {

struct CholmodSolver::Impl {
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseMatrix<double> matrix;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
};

CholmodSolver::CholmodSolver() : impl_(std::make_unique<Impl>()) {}
CholmodSolver::~CholmodSolver() = default;

std::size_t CholmodSolver::bytes() const {
  const auto& M = impl_->matrix;
  return held_bytes(impl_->triplets) + static_cast<std::size_t>(M.nonZeros()) * (sizeof(double) + sizeof(int)) +
         static_cast<std::size_t>(M.outerSize() + 1) * sizeof(int);
}

SolveReport CholmodSolver::solve(const SystemMatrix& A, const std::vector<double>& b,
                                 std::vector<double>& x) {
  const std::size_t n = A.rows;
  auto& t = impl_->triplets;
  t.clear();
  for (std::size_t i = 0; i < n; ++i) {
    t.emplace_back(i, i, A.diagonal[i]);
    const std::size_t o = A.start[i];
    for (std::uint32_t k = 0; k < A.count[i]; ++k)
      if (A.column[o + k] > i) t.emplace_back(A.column[o + k], i, A.value[o + k]);  // lower part
  }
  auto& M = impl_->matrix;
  M.resize(n, n);
  M.setFromTriplets(t.begin(), t.end());
  SolveReport rep;
  if (n == 0) {
    rep.converged = true;
    return rep;
  }
  impl_->llt.compute(M);
  if (impl_->llt.info() != Eigen::Success) return rep;  // not positive definite
  Eigen::Map<const Eigen::VectorXd> bb(b.data(), n);
  Eigen::Map<Eigen::VectorXd> xx(x.data(), n);
  xx = impl_->llt.solve(bb);
  // The true residual, with the full symmetric matrix.
  std::vector<double> ax(n);
  A.multiply(x, ax);
  double r2 = 0, b2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    r2 += (b[i] - ax[i]) * (b[i] - ax[i]);
    b2 += b[i] * b[i];
  }
  rep.iterations = 1;
  rep.relative_residual = b2 > 0 ? std::sqrt(r2 / b2) : 0.0;
  rep.converged = std::isfinite(rep.relative_residual);
  return rep;
}

}  // namespace flotsam
