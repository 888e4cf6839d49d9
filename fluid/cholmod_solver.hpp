// Sparse Cholesky (SuiteSparse CHOLMOD through Eigen): the exact reference solver for small cases and
// tests. The sparsity pattern changes every step, so it factorises from scratch each call.
#pragma once
#include <memory>

#include "system_matrix.hpp"

namespace flotsam {

class CholmodSolver final : public PressureSolver {
 public:
  CholmodSolver();
  ~CholmodSolver() override;
  SolveReport solve(const SystemMatrix& A, const std::vector<double>& b,
                    std::vector<double>& x) override;
  std::size_t bytes() const override;  // its copy of A (CHOLMOD's factor not counted)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flotsam
