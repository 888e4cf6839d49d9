// Sparse Cholesky factor of the two-level preconditioner's coarse matrix, A_c = P^T L L^T P with P
// CHOLMOD's fill-reducing permutation: CHOLMOD orders and factorises (supernodal where the factor has
// dense blocks, else simplicial), the solves are our own, a simplicial factor's columns taken as
// supernodes of one column. The factor is applied in every CG iteration on one thread, so its
// supernodes are kept in single precision (half the memory to stream; L_f L_f^T is still symmetric
// positive definite) and solved by a plain loop over them: CHOLMOD's solve, a BLAS call per small
// supernode, took twice as long (docs/performance.md).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "memory.hpp"

struct cholmod_factor_struct;

namespace flotsam {

class CoarseCholesky {
 public:
  CoarseCholesky();
  ~CoarseCholesky();
  CoarseCholesky(const CoarseCholesky&) = delete;
  CoarseCholesky& operator=(const CoarseCholesky&) = delete;

  // The lower triangle of the n x n matrix in compressed columns (rows sorted, each column starting on
  // its diagonal). False if the matrix is not positive definite (CHOLMOD prints nothing).
  bool factorise(int n, const std::vector<int>& column_start, const std::vector<int>& row,
                 const std::vector<double>& value);
  // x = A_c^-1 b (x may alias b)
  void solve(const std::vector<double>& b, std::vector<double>& x) const;
  std::size_t factor_entries() const { return value_.size(); }
  bool supernodal() const { return supernodal_; }  // the last factor's kind
  std::size_t bytes() const;  // CHOLMOD's factor and our single-precision copy of it

 private:
  // CHOLMOD's AUTO choice: supernodal from this many flops per entry of L
  static constexpr double supernodal_flops_per_entry = 100;
  struct Impl;  // CHOLMOD's workspace and factor
  void keep_supernodes(const cholmod_factor_struct& L);
  void keep_columns(const cholmod_factor_struct& L);
  std::unique_ptr<Impl> impl_;
  int n_ = 0;
  bool supernodal_ = false;
  std::vector<int> first_column_, row_start_, value_start_, row_;  // per supernode; rows of all
  std::vector<int> permutation_;
  std::vector<float> value_;    // each supernode's columns, column-major, below and on the diagonal
  std::vector<double> inverse_diagonal_;
  mutable std::vector<double> y_;
};

}  // namespace flotsam
