#include "two_level_preconditioner.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>

namespace flotsam {

namespace {
constexpr double omega = 2.0 / 3.0;  // Jacobi weight: damps the particle-scale error of a graph Laplacian
// An aggregate's seed takes its strong neighbours only, those coupled by at least this fraction of the
// row's strongest coupling: in 3D about 18 particles within some 2 spacings instead of all 70 within the
// kernel's support. The smaller aggregates carry more of the smooth error: over the 3D flood's first 10 steps CG
// took 466 iterations instead of 1265 (docs/performance.md).
constexpr double strong_coupling = 0.1;
// Coarse couplings weaker than this fraction of their rows' geometric mean diagonal are dropped and
// lumped onto both diagonals (the rows' sums kept, so A_c stays a diagonally dominant M-matrix): the
// smaller aggregates' coarse matrix filled in under the factorisation, which cost more than CG saved;
// dropping these 60 % of its entries made the factorisation 2.6 times faster for 8 % more iterations.
constexpr double weak_coarse_coupling = 0.03;
}

struct TwoLevelPreconditioner::Impl {
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseMatrix<double> coarse;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
  Eigen::VectorXd rc, ec, lumped;
};

TwoLevelPreconditioner::TwoLevelPreconditioner(bool additive) : impl_(std::make_unique<Impl>()), additive_(additive) {}
TwoLevelPreconditioner::~TwoLevelPreconditioner() = default;

bool TwoLevelPreconditioner::setup(const SystemMatrix& A) {
  const std::size_t n = A.rows;
  aggregate_.assign(n, -1);
  std::int32_t next = 0;
  // Pass 1: a row whose strong neighbours are all still free seeds an aggregate of itself and them.
  for (std::size_t i = 0; i < n; ++i) {
    if (aggregate_[i] >= 0) continue;
    const std::size_t o = i * A.stride;
    double strongest = 0;
    for (std::uint32_t k = 0; k < A.count[i]; ++k) strongest = std::max(strongest, -A.value[o + k]);
    const double strong = strong_coupling * strongest;
    bool free = true;
    for (std::uint32_t k = 0; k < A.count[i] && free; ++k)
      if (-A.value[o + k] >= strong) free = aggregate_[A.column[o + k]] < 0;
    if (!free || A.count[i] == 0) continue;
    aggregate_[i] = next;
    for (std::uint32_t k = 0; k < A.count[i]; ++k)
      if (-A.value[o + k] >= strong) aggregate_[A.column[o + k]] = next;
    ++next;
  }
  // Pass 2: the rest join the aggregate they are most strongly coupled to; rows with no aggregated
  // neighbour (isolated or pinned rows) make their own.
  for (std::size_t i = 0; i < n; ++i) {
    if (aggregate_[i] >= 0) continue;
    const std::size_t o = i * A.stride;
    double strongest = 0;
    std::int32_t best = -1;
    for (std::uint32_t k = 0; k < A.count[i]; ++k) {
      const std::int32_t a = aggregate_[A.column[o + k]];
      if (a >= 0 && -A.value[o + k] > strongest) strongest = -A.value[o + k], best = a;
    }
    aggregate_[i] = best >= 0 ? best : next++;
  }
  coarse_ = static_cast<std::size_t>(next);
  // A P: row i's entries summed per aggregate (a row touches a few aggregates), one slot per entry of
  // A's row at most, filled in parallel
  ap_stride_ = A.stride + 1;
  ap_count_.resize(n);
  if (ap_aggregate_.size() < n * ap_stride_) {
    ap_aggregate_.resize(n * ap_stride_);
    ap_value_.resize(n * ap_stride_);
  }
  const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (rows > parallel_rows)
  for (std::ptrdiff_t i = 0; i < rows; ++i) {
    const std::size_t base = static_cast<std::size_t>(i) * ap_stride_;
    std::uint32_t c = 0;
    auto add = [&](std::int32_t a, double v) {
      for (std::uint32_t e = 0; e < c; ++e)
        if (ap_aggregate_[base + e] == a) {
          ap_value_[base + e] += v;
          return;
        }
      ap_aggregate_[base + c] = a;
      ap_value_[base + c] = v;
      ++c;
    };
    add(aggregate_[i], A.diagonal[i]);
    const std::size_t o = static_cast<std::size_t>(i) * A.stride;
    for (std::uint32_t k = 0; k < A.count[i]; ++k) add(aggregate_[A.column[o + k]], A.value[o + k]);
    ap_count_[i] = c;
  }
  // A_c = P^T (A P), lower triangle: row i's entry for aggregate a adds to (a_i, a) when a_i >= a.
  auto& t = impl_->triplets;
  t.clear();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t e = i * ap_stride_; e < i * ap_stride_ + ap_count_[i]; ++e)
      if (aggregate_[i] >= ap_aggregate_[e]) t.emplace_back(aggregate_[i], ap_aggregate_[e], ap_value_[e]);
  auto& C = impl_->coarse;
  C.resize(static_cast<Eigen::Index>(coarse_), static_cast<Eigen::Index>(coarse_));
  C.setFromTriplets(t.begin(), t.end());
  if (coarse_ == 0) return true;
  // weak couplings lumped onto the diagonal (C holds the lower triangle: each coupling once)
  impl_->lumped.setZero(static_cast<Eigen::Index>(coarse_));
  const Eigen::VectorXd d = C.diagonal();
  for (Eigen::Index col = 0; col < C.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(C, col); it; ++it)
      if (it.row() != it.col() && -it.value() < weak_coarse_coupling * std::sqrt(d[it.row()] * d[it.col()])) {
        impl_->lumped[it.row()] += it.value(), impl_->lumped[it.col()] += it.value();
        it.valueRef() = 0.0;
      }
  C.prune(0.0, 0.0);
  for (Eigen::Index a = 0; a < C.outerSize(); ++a) C.coeffRef(a, a) += impl_->lumped[a];
  impl_->llt.compute(C);
  t_.resize(n);
  impl_->rc.resize(static_cast<Eigen::Index>(coarse_));
  return impl_->llt.info() == Eigen::Success;
}

void TwoLevelPreconditioner::apply(const SystemMatrix& A, const SymmetricProduct& product, const std::vector<double>& r,
                                   std::vector<double>& z) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(A.rows);
  auto smooth = [&](const std::vector<double>& res) {  // z += S (res - A z), with res - A z in t_
#pragma omp parallel for schedule(static) if (n > parallel_rows)
    for (std::ptrdiff_t i = 0; i < n; ++i) z[i] += omega * res[i] / A.diagonal[i];
  };
  auto residual = [&] {  // t_ = r - A z
    product.multiply(z, t_);
#pragma omp parallel for schedule(static) if (n > parallel_rows)
    for (std::ptrdiff_t i = 0; i < n; ++i) t_[i] = r[i] - t_[i];
  };
  if (additive_) {  // z = S r + P A_c^-1 P^T r: no product with A
    Eigen::VectorXd& rc = impl_->rc;
    rc.setZero();
    for (std::ptrdiff_t i = 0; i < n; ++i) rc[aggregate_[i]] += r[i];
    impl_->ec = impl_->llt.solve(rc);
    const Eigen::VectorXd& ec = impl_->ec;
#pragma omp parallel for schedule(static) if (n > parallel_rows)
    for (std::ptrdiff_t i = 0; i < n; ++i) z[i] = omega * r[i] / A.diagonal[i] + ec[aggregate_[i]];
    return;
  }
#pragma omp parallel for schedule(static) if (n > parallel_rows)
  for (std::ptrdiff_t i = 0; i < n; ++i) z[i] = omega * r[i] / A.diagonal[i];
  residual();
  Eigen::VectorXd& rc = impl_->rc;
  rc.setZero();
  for (std::ptrdiff_t i = 0; i < n; ++i) rc[aggregate_[i]] += t_[i];
  impl_->ec = impl_->llt.solve(rc);
  const Eigen::VectorXd& ec = impl_->ec;
#pragma omp parallel for schedule(static) if (n > parallel_rows)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    z[i] += ec[aggregate_[i]];
    double s = 0;
    const std::size_t base = static_cast<std::size_t>(i) * ap_stride_;
    for (std::size_t e = base; e < base + ap_count_[i]; ++e) s += ap_value_[e] * ec[ap_aggregate_[e]];
    t_[i] -= s;  // r - A z after the coarse correction
  }
  smooth(t_);
}

}  // namespace flotsam
