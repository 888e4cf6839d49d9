// The product with the pressure matrix, y = A x, from a compact copy of A: its strict upper triangle
// only (A is symmetric), rows packed (CSR), the entries A's own single-precision ones. The product is
// bound by memory: the full matrix moves 8 bytes per entry, this copy 4 (half the entries at 8 bytes),
// which is what the conjugate gradients spend most of their time on (docs/performance.md). The copy is
// A exactly: the assembly rounds each pair's coefficient before it enters the diagonal, so a row's sum,
// and A applied to a constant, are those of the single-precision entries (pressure_poisson.cpp).
// Built once per assembly (one pass); each thread takes a block of rows of equal work, and what its
// rows add below the diagonal to later rows it scatters into its own buffer, summed afterwards.
#pragma once
#include <cstdint>
#include <vector>

#include "system_matrix.hpp"

namespace flotsam {

class SymmetricProduct {
 public:
  // The copy of A, if A changed since the last call (its version).
  void update(const SystemMatrix& A);
  // y = A x; x and y sized A.rows at least, distinct. Returns x . y (CG's p . A p, in the same pass).
  double multiply(const std::vector<double>& x, std::vector<double>& y) const;
  std::size_t rows() const { return rows_; }
  std::size_t bytes() const {
    std::size_t s = held_bytes(diagonal_, start_, column_, value_, first_, reach_);
    for (const auto& v : scatter_) s += held_bytes(v);
    return s;
  }

 private:
  std::uint64_t version_ = ~std::uint64_t{0};
  std::size_t rows_ = 0;
  std::vector<double> diagonal_;
  std::vector<std::uint32_t> start_;  // rows_ + 1 offsets into column_ and value_
  std::vector<std::uint32_t> column_;
  std::vector<float> value_;
  // per thread: its rows [first_[t], first_[t + 1]) and the highest row its scatter reaches, reach_[t]
  std::vector<std::size_t> first_, reach_;
  mutable std::vector<std::vector<double>> scatter_;
};

}  // namespace flotsam
