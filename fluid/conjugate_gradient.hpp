// Preconditioned conjugate gradients (Jacobi or two-level), warm-started from the previous step's pressure.
// Stops on the true relative residual |b - A x| / |b|: the recursive residual only proposes a stop.
// The products with A are taken from its compact single-precision copy (symmetric_product.hpp).
#pragma once
#include "symmetric_product.hpp"
#include "system_matrix.hpp"
#include "two_level_preconditioner.hpp"

namespace flotsam {

class ConjugateGradient final : public PressureSolver {
 public:
  // two_level: the two-level preconditioner (two_level_preconditioner.hpp) instead of Jacobi; additive:
  // its additive form
  ConjugateGradient(double tolerance, int max_iterations, bool two_level = false, bool additive = false)
      : tolerance_(tolerance), max_iterations_(max_iterations), two_level_(two_level), coarse_(additive) {}
  SolveReport solve(const SystemMatrix& A, const std::vector<double>& b,
                    std::vector<double>& x) override;
  std::size_t bytes() const override { return held_bytes(r_, z_, p_, q_) + product_.bytes() + coarse_.bytes(); }

 private:
  double tolerance_;
  int max_iterations_;
  bool two_level_;
  SymmetricProduct product_;  // the product with A, compact (symmetric_product.hpp)
  TwoLevelPreconditioner coarse_;
  std::uint64_t coarse_version_ = ~std::uint64_t{0};  // the matrix version coarse_ was set up for
  bool coarse_ok_ = false;
  std::vector<double> r_, z_, p_, q_;  // kept between solves: no allocation in the time step
};

}  // namespace flotsam
