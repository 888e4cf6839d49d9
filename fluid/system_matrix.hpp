// Sparse symmetric matrix of the pressure system: the diagonal apart (for the Jacobi preconditioner)
// and the off-diagonal entries of row i from start[i], with room for as many as the caller gives it
// (a particle's kernel pairs), so that rows are assembled in parallel, one row per particle, and the
// buffers are reused step after step without allocation (a fixed stride per row, the most crowded
// row's, filled memory with empty room: docs/performance.md).
#pragma once
#include <concepts>
#include <cstdint>
#include <vector>

#include "memory.hpp"

namespace flotsam {

// Below this many rows the pressure solve runs on one thread: with OMP_WAIT_POLICY=passive, waking the
// team for each of the ~6 vector operations of a CG iteration costs more than the work itself.
inline constexpr std::ptrdiff_t parallel_rows = 20000;

struct SystemMatrix {
  std::size_t rows = 0;
  std::vector<double> diagonal;
  std::vector<std::size_t> start;    // rows + 1: where each row's room begins in column and value
  std::vector<std::uint32_t> count;  // off-diagonal entries of each row
  std::vector<std::uint32_t> column;
  std::vector<float> value;  // single precision, as the kernel pairs' Laplacian weights it is made of
  std::uint64_t version = 0;  // changed by every assembly: solvers keep what they derived from one version

  // n rows, row i with room for room(i) off-diagonal entries.
  template <std::invocable<std::size_t> Room>
  void resize(std::size_t n, Room&& room) {
    rows = n;
    diagonal.resize(n);
    count.resize(n);
    start.resize(n + 1);
    start[0] = 0;
    for (std::size_t i = 0; i < n; ++i) start[i + 1] = start[i] + room(i);
    if (column.size() < start[n]) {  // with headroom: the wetted walls add rows step after step
      const std::size_t capacity = start[n] + start[n] / 8;
      column = std::vector<std::uint32_t>();  // freed first: the old entries need no copy
      value = std::vector<float>();
      column.resize(capacity), value.resize(capacity);
    }
  }
  void resize(std::size_t n, std::size_t row_room) {  // the same room in every row
    resize(n, [=](std::size_t) { return row_room; });
  }

  std::size_t bytes() const { return held_bytes(diagonal, start, count, column, value); }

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
      const std::size_t o = start[i];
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
  virtual std::size_t bytes() const = 0;  // what it keeps between solves (its copies of A, its factors)
};

}  // namespace flotsam
