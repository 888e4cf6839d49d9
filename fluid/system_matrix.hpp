// Sparse symmetric matrix of the pressure system: the diagonal apart (for the Jacobi preconditioner)
// and the off-diagonal entries in a fixed stride per row (ELLPACK), so that rows are assembled in
// parallel, one row per particle, without a prefix sum, and reused step after step without allocation.
#pragma once
#include <cstdint>
#include <vector>

namespace flotsam {

// Below this many rows the pressure solve runs on one thread: with OMP_WAIT_POLICY=passive, waking the
// team for each of the ~6 vector operations of a CG iteration costs more than the work itself.
inline constexpr std::ptrdiff_t parallel_rows = 20000;

struct SystemMatrix {
  std::size_t rows = 0;
  std::size_t stride = 0;
  std::vector<double> diagonal;
  std::vector<std::uint32_t> count;  // off-diagonal entries of each row
  std::vector<std::uint32_t> column;
  std::vector<double> value;
  std::uint64_t version = 0;  // changed by every assembly: solvers keep what they derived from one version

  void resize(std::size_t n, std::size_t row_stride) {
    rows = n;
    stride = row_stride;
    diagonal.resize(n);
    count.resize(n);
    if (column.size() < n * stride) {  // with headroom: the wetted walls add rows step after step
      const std::size_t capacity = n * stride + n * stride / 4;
      column = std::vector<std::uint32_t>(capacity);  // not resize(): the old entries need no copy
      value = std::vector<double>(capacity);
    }
  }

  std::size_t nonzeros() const {
    std::size_t s = rows;
    for (std::size_t i = 0; i < rows; ++i) s += count[i];
    return s;
  }

  // y = A x
  void multiply(const std::vector<double>& x, std::vector<double>& y) const {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(rows);
#pragma omp parallel for schedule(static) if (n > parallel_rows)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      double s = diagonal[i] * x[i];
      const std::size_t o = static_cast<std::size_t>(i) * stride;
      for (std::uint32_t k = 0; k < count[i]; ++k) s += value[o + k] * x[column[o + k]];
      y[i] = s;
    }
  }
};

struct SolveReport {
  int iterations = 0;
  double relative_residual = 0;  // |b - A x| / |b|, computed from the true residual
  bool converged = false;
  bool coarse_failed = false;  // the two-level preconditioner's coarse matrix was not positive definite: Jacobi
};

// A solver of A x = b for the symmetric positive definite pressure system; x holds the initial guess.
class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual SolveReport solve(const SystemMatrix& A, const std::vector<double>& b,
                            std::vector<double>& x) = 0;
};

}  // namespace flotsam
