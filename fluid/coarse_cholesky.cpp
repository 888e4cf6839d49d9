#include "coarse_cholesky.hpp"

#include <cholmod.h>

namespace flotsam {

struct CoarseCholesky::Impl {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  Impl() {
    cholmod_start(&common);
    common.print = 0;              // a failed factorisation is reported by factorise(), not on the terminal
    common.error_handler = nullptr;
    // Supernodal where the flops per entry of L are many, else simplicial: a BLAS call per small
    // supernode costs more than it saves (docs/performance.md, "Time per step").
    common.supernodal = CHOLMOD_AUTO;
    common.supernodal_switch = supernodal_flops_per_entry;
    common.final_ll = true;  // a simplicial factor as L L^T, packed, columns in order: what solve() reads
    common.final_pack = true;
    common.final_monotonic = true;
  }
  ~Impl() {
    if (factor) cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
};

CoarseCholesky::CoarseCholesky() : impl_(std::make_unique<Impl>()) {}
CoarseCholesky::~CoarseCholesky() = default;

std::size_t CoarseCholesky::bytes() const {
  std::size_t s = held_bytes(first_column_, row_start_, value_start_, row_, permutation_, value_, inverse_diagonal_, y_);
  if (const cholmod_factor* L = impl_->factor) {
    if (L->is_super)  // values, row patterns and the per-supernode arrays
      s += L->xsize * sizeof(double) + L->ssize * sizeof(int) + (4 * L->nsuper + 3 * L->n) * sizeof(int);
    else  // values, rows, and per column its start, count, neighbours and permutation
      s += L->nzmax * (sizeof(double) + sizeof(int)) + (6 * L->n + 3) * sizeof(int);
  }
  return s;
}

bool CoarseCholesky::factorise(int n, const std::vector<int>& column_start, const std::vector<int>& row,
                               const std::vector<double>& value) {
  auto& im = *impl_;
  n_ = n;
  if (im.factor) cholmod_free_factor(&im.factor, &im.common);
  if (n == 0) return true;
  cholmod_sparse A{};  // a view of the caller's arrays
  A.nrow = A.ncol = static_cast<std::size_t>(n);
  A.nzmax = static_cast<std::size_t>(column_start[n]);
  A.p = const_cast<int*>(column_start.data());
  A.i = const_cast<int*>(row.data());
  A.x = const_cast<double*>(value.data());
  A.stype = -1;  // the lower triangle
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  im.factor = cholmod_analyze(&A, &im.common);
  if (!im.factor) return false;
  cholmod_factorize(&A, im.factor, &im.common);
  const cholmod_factor& L = *im.factor;
  // not positive definite: the factorisation stopped at column minor (a warning, status > 0, else fine)
  if (im.common.status < CHOLMOD_OK || L.minor < L.n) return false;
  supernodal_ = L.is_super;
  if (L.is_super) {
    keep_supernodes(L);
  } else {
    if (!L.is_ll || !L.is_monotonic) return false;
    keep_columns(L);
  }
  permutation_.assign(static_cast<const int*>(L.Perm), static_cast<const int*>(L.Perm) + n);
  y_.resize(n);
  return true;
}

void CoarseCholesky::keep_supernodes(const cholmod_factor& L) {
  // The supernodes in our own arrays: their first columns, row patterns and values (in float)
  const int ns = static_cast<int>(L.nsuper);
  const int* super = static_cast<const int*>(L.super);
  const int* pi = static_cast<const int*>(L.pi);
  const int* px = static_cast<const int*>(L.px);
  const int* s = static_cast<const int*>(L.s);
  const double* x = static_cast<const double*>(L.x);
  first_column_.assign(super, super + ns + 1);
  row_start_.assign(pi, pi + ns + 1);
  value_start_.assign(px, px + ns + 1);
  row_.assign(s, s + pi[ns]);
  value_.resize(static_cast<std::size_t>(px[ns]));
  for (std::size_t k = 0; k < value_.size(); ++k) value_[k] = static_cast<float>(x[k]);
  inverse_diagonal_.resize(L.n);
  for (int sn = 0; sn < ns; ++sn) {
    const int k1 = super[sn], columns = super[sn + 1] - k1, rows = pi[sn + 1] - pi[sn];
    for (int j = 0; j < columns; ++j)
      inverse_diagonal_[k1 + j] = 1.0 / static_cast<double>(value_[px[sn] + j * rows + j]);
  }
}

void CoarseCholesky::keep_columns(const cholmod_factor& L) {
  // A simplicial factor: each column a supernode of its own, its diagonal first (CHOLMOD's order), the
  // columns copied without the room CHOLMOD may leave after them
  const int n = static_cast<int>(L.n);
  const int* p = static_cast<const int*>(L.p);
  const int* count = static_cast<const int*>(L.nz);
  const int* i = static_cast<const int*>(L.i);
  const double* x = static_cast<const double*>(L.x);
  first_column_.resize(n + 1);
  row_start_.resize(n + 1);
  row_start_[0] = 0;
  for (int k = 0; k < n; ++k) first_column_[k] = k, row_start_[k + 1] = row_start_[k] + count[k];
  first_column_[n] = n;
  value_start_ = row_start_;
  row_.resize(static_cast<std::size_t>(row_start_[n]));
  value_.resize(row_.size());
  inverse_diagonal_.resize(n);
  for (int k = 0; k < n; ++k) {
    for (int e = 0; e < count[k]; ++e)
      row_[row_start_[k] + e] = i[p[k] + e], value_[row_start_[k] + e] = static_cast<float>(x[p[k] + e]);
    inverse_diagonal_[k] = 1.0 / static_cast<double>(value_[row_start_[k]]);
  }
}

void CoarseCholesky::solve(const std::vector<double>& b, std::vector<double>& x) const {
  const int ns = static_cast<int>(first_column_.size()) - 1;
  if (n_ == 0 || ns <= 0) return;
  double* y = y_.data();
  for (int k = 0; k < n_; ++k) y[k] = b[permutation_[k]];
  // L y = P b, supernode by supernode: each column's value, then its update of the rows below
  for (int sn = 0; sn < ns; ++sn) {
    const int k1 = first_column_[sn], columns = first_column_[sn + 1] - k1;
    const int rows = row_start_[sn + 1] - row_start_[sn];
    const int* r = row_.data() + row_start_[sn];
    const float* X = value_.data() + value_start_[sn];
    for (int j = 0; j < columns; ++j) {
      const float* c = X + static_cast<std::ptrdiff_t>(j) * rows;
      const double yj = y[k1 + j] * inverse_diagonal_[k1 + j];
      y[k1 + j] = yj;
      for (int i = j + 1; i < columns; ++i) y[k1 + i] -= c[i] * yj;
      for (int i = columns; i < rows; ++i) y[r[i]] -= c[i] * yj;
    }
  }
  // L^T y' = y, in reverse
  for (int sn = ns - 1; sn >= 0; --sn) {
    const int k1 = first_column_[sn], columns = first_column_[sn + 1] - k1;
    const int rows = row_start_[sn + 1] - row_start_[sn];
    const int* r = row_.data() + row_start_[sn];
    const float* X = value_.data() + value_start_[sn];
    for (int j = columns - 1; j >= 0; --j) {
      const float* c = X + static_cast<std::ptrdiff_t>(j) * rows;
      double sum = y[k1 + j];
      for (int i = j + 1; i < columns; ++i) sum -= c[i] * y[k1 + i];
      for (int i = columns; i < rows; ++i) sum -= c[i] * y[r[i]];
      y[k1 + j] = sum * inverse_diagonal_[k1 + j];
    }
  }
  for (int k = 0; k < n_; ++k) x[permutation_[k]] = y[k];
}

}  // namespace flotsam
