#include "two_level_preconditioner.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <omp.h>

#include "coarse_cholesky.hpp"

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
  struct Scratch {  // per thread: its columns' entries (row, value), a slot per aggregate, the lumped sums
    std::vector<std::pair<std::int32_t, double>> entries, touched;
    std::vector<std::int32_t> slot;
    std::vector<double> lumped;
  };
  std::vector<Scratch> scratch;
  std::vector<std::uint32_t> cursor, column_count;
  std::vector<std::size_t> offset;  // where each thread's entries start in the coarse matrix
  std::vector<int> column_start, row;  // A_c's lower triangle, compressed columns
  std::vector<double> value;
  CoarseCholesky cholesky;
  std::vector<double> rc, ec, diagonal;
};

TwoLevelPreconditioner::TwoLevelPreconditioner(bool additive) : impl_(std::make_unique<Impl>()), additive_(additive) {}
TwoLevelPreconditioner::~TwoLevelPreconditioner() = default;

std::size_t TwoLevelPreconditioner::bytes() const {
  const Impl& im = *impl_;
  std::size_t s = held_bytes(aggregate_, joined_, block_seeds_, member_start_, member_, ap_start_, ap_count_, ap_aggregate_, ap_value_, t_) +
                  held_bytes(im.scratch, im.cursor, im.column_count, im.offset, im.column_start, im.row, im.value, im.rc,
                             im.ec, im.diagonal) +
                  im.cholesky.bytes();
  for (const auto& t : im.scratch) s += held_bytes(t.entries, t.touched, t.slot, t.lumped);
  return s;
}

bool TwoLevelPreconditioner::setup(const SystemMatrix& A) {
  const std::size_t n = A.rows;
  aggregate_.assign(n, -1);
  // Pass 1, in blocks of consecutive rows (a fixed count, so that the aggregates do not depend on the
  // thread count; one block for a small system): a row whose strong neighbours are all still free and in
  // its block seeds an aggregate of itself and them. Numbered per block, then offset.
  const std::size_t blocks = n > static_cast<std::size_t>(parallel_rows) ? aggregation_blocks : 1;
  block_seeds_.assign(blocks + 1, 0);
  const std::ptrdiff_t nb = static_cast<std::ptrdiff_t>(blocks);
#pragma omp parallel for schedule(dynamic, 1) if (blocks > 1)
  for (std::ptrdiff_t bl = 0; bl < nb; ++bl) {
    const std::size_t lo = n * bl / blocks, hi = n * (bl + 1) / blocks;
    std::int32_t next = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      if (aggregate_[i] >= 0) continue;
      const std::size_t o = A.start[i];
      double strongest = 0;
      for (std::uint32_t k = 0; k < A.count[i]; ++k) strongest = std::max(strongest, -double(A.value[o + k]));
      const double strong = strong_coupling * strongest;
      bool free = true;
      for (std::uint32_t k = 0; k < A.count[i] && free; ++k)
        if (-A.value[o + k] >= strong) {
          const std::uint32_t j = A.column[o + k];
          free = j >= lo && j < hi && aggregate_[j] < 0;
        }
      if (!free || A.count[i] == 0) continue;
      aggregate_[i] = next;
      for (std::uint32_t k = 0; k < A.count[i]; ++k)
        if (-A.value[o + k] >= strong) aggregate_[A.column[o + k]] = next;
      ++next;
    }
    block_seeds_[bl + 1] = static_cast<std::uint32_t>(next);
  }
  for (std::size_t bl = 0; bl < blocks; ++bl) block_seeds_[bl + 1] += block_seeds_[bl];
  const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(n);
  if (blocks > 1) {
#pragma omp parallel for schedule(dynamic, 1)
    for (std::ptrdiff_t bl = 0; bl < nb; ++bl)
      for (std::size_t i = n * bl / blocks; i < n * (bl + 1) / blocks; ++i)
        if (aggregate_[i] >= 0) aggregate_[i] += static_cast<std::int32_t>(block_seeds_[bl]);
  }
  // Pass 2: the rest join the aggregate they are most strongly coupled to, in row order (a row may join
  // one that a row before it joined); rows with none (isolated or pinned rows) make their own. In blocks,
  // first, in parallel, every row next to one of pass 1's aggregates; then the others, in row order.
  // (Left alone, the rows that pass 1's aggregates do not reach along the blocks' edge made single-row
  // aggregates, whose couplings fell under the coarse matrix's dropping threshold: a row with a zero row
  // sum, and 24 of the 3D flood's first 223 solves found the coarse matrix not positive definite.)
  auto strongest_aggregate = [&](std::size_t i) {
    const std::size_t o = A.start[i];
    double strongest = 0;
    std::int32_t best = -1;
    for (std::uint32_t k = 0; k < A.count[i]; ++k) {
      const std::int32_t a = aggregate_[A.column[o + k]];
      if (a >= 0 && -A.value[o + k] > strongest) strongest = -A.value[o + k], best = a;
    }
    return best;
  };
  if (blocks > 1) {
    joined_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < rows; ++i)
      joined_[i] = aggregate_[i] >= 0 ? aggregate_[i] : strongest_aggregate(static_cast<std::size_t>(i));
    aggregate_.swap(joined_);
  }
  std::int32_t next = static_cast<std::int32_t>(block_seeds_[blocks]);
  for (std::size_t i = 0; i < n; ++i)
    if (aggregate_[i] < 0) {
      const std::int32_t best = strongest_aggregate(i);
      aggregate_[i] = best >= 0 ? best : next++;
    }
  coarse_ = static_cast<std::size_t>(next);
  if (!additive_) build_ap(A);  // the multiplicative cycle's second residual
  build_coarse(A);
  if (coarse_ == 0) return true;
  auto& im = *impl_;
  bool ok = im.cholesky.factorise(static_cast<int>(coarse_), im.column_start, im.row, im.value);
  if (!ok) {
    // The lumping keeps the rows' sums, so a group of aggregates that the dropping cut off from every
    // row with a positive sum (the free surface's, a pinned row's) is singular. Without the lumping the
    // dropped couplings only add to the diagonal dominance: positive definite.
    for (std::size_t a = 0; a < coarse_; ++a) im.value[im.column_start[a]] = im.diagonal[a];
    ok = im.cholesky.factorise(static_cast<int>(coarse_), im.column_start, im.row, im.value);
  }
  t_.resize(n);
  im.rc.resize(coarse_);
  im.ec.resize(coarse_);
  return ok;
}

void TwoLevelPreconditioner::build_ap(const SystemMatrix& A) {
  // A P: row i's entries summed per aggregate (a row touches a few aggregates, against some 70 entries
  // of A's in 3D), packed: the aggregates each row touches counted first, then their sums filled in
  // parallel, in A's order. Each thread's slot per aggregate finds it in the row in one step: in the
  // count, the last row that met it; in the fill, its place in the row, valid if that place holds it.
  const std::size_t n = A.rows;
  const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(n);
  auto& im = *impl_;
  im.scratch.resize(omp_get_max_threads());
  ap_count_.resize(n);
  auto for_each_aggregate = [&](std::ptrdiff_t i, auto&& f) {  // f(a, v) for each entry's aggregate a
    f(aggregate_[i], A.diagonal[i]);
    const std::size_t o = A.start[i];
    for (std::uint32_t k = 0; k < A.count[i]; ++k) f(aggregate_[A.column[o + k]], A.value[o + k]);
  };
#pragma omp parallel if (rows > parallel_rows)
  {
    std::vector<std::int32_t>& last_row = im.scratch[omp_get_thread_num()].slot;
    last_row.assign(coarse_, -1);
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < rows; ++i) {
      std::uint32_t c = 0;
      for_each_aggregate(i, [&](std::int32_t a, double) {
        if (last_row[a] != i) last_row[a] = static_cast<std::int32_t>(i), ++c;
      });
      ap_count_[i] = c;
    }
  }
  ap_start_.resize(n + 1);
  ap_start_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) ap_start_[i + 1] = ap_start_[i] + ap_count_[i];
  if (ap_aggregate_.size() < ap_start_[n]) {
    const std::size_t room = ap_start_[n] + ap_start_[n] / 8;
    ap_aggregate_ = std::vector<std::int32_t>(), ap_value_ = std::vector<double>();
    ap_aggregate_.resize(room), ap_value_.resize(room);
  }
#pragma omp parallel if (rows > parallel_rows)
  {
    std::vector<std::int32_t>& place = im.scratch[omp_get_thread_num()].slot;
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < rows; ++i) {
      const std::size_t base = ap_start_[i];
      std::uint32_t c = 0;
      for_each_aggregate(i, [&](std::int32_t a, double v) {
        const std::int32_t e = place[a];
        if (e >= 0 && static_cast<std::uint32_t>(e) < c && ap_aggregate_[base + e] == a) {
          ap_value_[base + e] += v;
          return;
        }
        place[a] = static_cast<std::int32_t>(c);
        ap_aggregate_[base + c] = a;
        ap_value_[base + c] = v;
        ++c;
      });
    }
  }
}

void TwoLevelPreconditioner::build_coarse(const SystemMatrix& A) {
  // A_c = P^T A P, its lower triangle column by column: aggregate a's column gathers its member rows'
  // entries towards aggregates b >= a. Each thread builds a contiguous range of columns (static
  // schedule), so its entries, concatenated in thread order, are the matrix in column order.
  const std::size_t n = A.rows, nc = coarse_;
  auto& im = *impl_;
  member_start_.assign(nc + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++member_start_[aggregate_[i] + 1];
  for (std::size_t a = 0; a < nc; ++a) member_start_[a + 1] += member_start_[a];
  member_.resize(n);
  {
    std::vector<std::uint32_t>& next = im.cursor;
    next.assign(member_start_.begin(), member_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) member_[next[aggregate_[i]]++] = static_cast<std::uint32_t>(i);
  }
  const std::ptrdiff_t columns = static_cast<std::ptrdiff_t>(nc);
  im.diagonal.resize(nc);
  im.scratch.resize(omp_get_max_threads());
  for (auto& s : im.scratch) s.entries.clear(), s.lumped.clear();  // a thread that does not run adds nothing
  im.column_count.resize(nc);
#pragma omp parallel if (columns > parallel_rows / 16)
  {
    auto& s = im.scratch[omp_get_thread_num()];
    s.slot.assign(nc, -1);
#pragma omp for schedule(static)
    for (std::ptrdiff_t a = 0; a < columns; ++a) {
      s.touched.clear();
      double d = 0;
      for (std::uint32_t m = member_start_[a]; m < member_start_[a + 1]; ++m) {
        const std::uint32_t i = member_[m];
        d += A.diagonal[i];
        const std::size_t o = A.start[i];
        for (std::uint32_t k = 0; k < A.count[i]; ++k) {
          const std::int32_t b = aggregate_[A.column[o + k]];
          if (b <= a) {
            if (b == a) d += A.value[o + k];
            continue;
          }
          if (s.slot[b] < 0) {
            s.slot[b] = static_cast<std::int32_t>(s.touched.size());
            s.touched.push_back({b, 0.0});
          }
          s.touched[s.slot[b]].second += A.value[o + k];
        }
      }
      im.diagonal[a] = d;
      std::sort(s.touched.begin(), s.touched.end());
      s.entries.push_back({static_cast<std::int32_t>(a), 0.0});  // the diagonal, set below
      for (const auto& e : s.touched) s.slot[e.first] = -1, s.entries.push_back(e);
      im.column_count[a] = static_cast<std::uint32_t>(s.touched.size() + 1);
    }
#pragma omp barrier
    // Couplings weaker than weak_coarse_coupling of their diagonals' geometric mean are lumped onto
    // both diagonals (the rows' sums kept, so A_c stays a diagonally dominant M-matrix), now that all
    // diagonals are known; each thread compacts its own columns.
    s.lumped.assign(nc, 0.0);
    std::size_t kept = 0, e = 0;
#pragma omp for schedule(static)
    for (std::ptrdiff_t a = 0; a < columns; ++a) {
      const std::uint32_t count = im.column_count[a];
      std::uint32_t left = 0;
      for (std::uint32_t c = 0; c < count; ++c, ++e) {
        const auto [b, v] = s.entries[e];
        if (b != a && -v < weak_coarse_coupling * std::sqrt(im.diagonal[a] * im.diagonal[b])) {
          s.lumped[a] += v, s.lumped[b] += v;
          continue;
        }
        s.entries[kept++] = s.entries[e];
        ++left;
      }
      im.column_count[a] = left;
    }
    s.entries.resize(kept);
  }
  // Each thread's entries, in thread order, are the columns in order: copied to their offsets in parallel.
  const int threads = static_cast<int>(im.scratch.size());
  im.offset.assign(threads + 1, 0);
  for (int t = 0; t < threads; ++t) im.offset[t + 1] = im.offset[t] + im.scratch[t].entries.size();
  im.column_start.resize(nc + 1);
  im.row.resize(im.offset[threads]);
  im.value.resize(im.offset[threads]);
  int* outer = im.column_start.data();
  int* inner = im.row.data();
  double* value = im.value.data();
  outer[0] = 0;
  for (std::size_t a = 0; a < nc; ++a) outer[a + 1] = outer[a] + static_cast<int>(im.column_count[a]);
#pragma omp parallel for schedule(static, 1) if (columns > parallel_rows / 16)
  for (int t = 0; t < threads; ++t) {
    std::size_t e = im.offset[t];
    for (const auto& [b, v] : im.scratch[t].entries) inner[e] = b, value[e] = v, ++e;
  }
#pragma omp parallel for schedule(static) if (columns > parallel_rows / 16)
  for (std::ptrdiff_t a = 0; a < columns; ++a) {
    double lumped = 0;
    for (const auto& s : im.scratch)
      if (!s.lumped.empty()) lumped += s.lumped[a];
    value[outer[a]] = im.diagonal[a] + lumped;  // each column starts on its diagonal
  }
}

void TwoLevelPreconditioner::restrict_to_aggregates(const std::vector<double>& r) {
  // rc = P^T r: each aggregate sums its members, in parallel (the member lists are build_coarse's)
  std::vector<double>& rc = impl_->rc;
  const std::ptrdiff_t nc = static_cast<std::ptrdiff_t>(coarse_);
#pragma omp parallel for schedule(static) if (nc > parallel_rows / 16)
  for (std::ptrdiff_t a = 0; a < nc; ++a) {
    double s = 0;
    for (std::uint32_t m = member_start_[a]; m < member_start_[a + 1]; ++m) s += r[member_[m]];
    rc[a] = s;
  }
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
    restrict_to_aggregates(r);
    impl_->cholesky.solve(impl_->rc, impl_->ec);
    const std::vector<double>& ec = impl_->ec;
#pragma omp parallel for schedule(static) if (n > parallel_rows)
    for (std::ptrdiff_t i = 0; i < n; ++i) z[i] = omega * r[i] / A.diagonal[i] + ec[aggregate_[i]];
    return;
  }
#pragma omp parallel for schedule(static) if (n > parallel_rows)
  for (std::ptrdiff_t i = 0; i < n; ++i) z[i] = omega * r[i] / A.diagonal[i];
  residual();
  restrict_to_aggregates(t_);
  impl_->cholesky.solve(impl_->rc, impl_->ec);
  const std::vector<double>& ec = impl_->ec;
#pragma omp parallel for schedule(static) if (n > parallel_rows)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    z[i] += ec[aggregate_[i]];
    double s = 0;
    const std::size_t base = ap_start_[i];
    for (std::size_t e = base; e < base + ap_count_[i]; ++e) s += ap_value_[e] * ec[ap_aggregate_[e]];
    t_[i] -= s;  // r - A z after the coarse correction
  }
  smooth(t_);
}

}  // namespace flotsam
