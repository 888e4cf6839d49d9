// Two-level preconditioner for the pressure system: Jacobi smoothing on the particles and an exact
// solve on aggregates of them. Jacobi alone removes the error at the particle scale but the smooth,
// tank-sized part of it only one kernel radius per CG iteration, so the iterations grow with the tank's
// size in spacings; the aggregates (each a particle and its strongly coupled neighbours, built from the
// matrix graph, about 18 particles in 3D) carry the smooth part, and their small system
// A_c = P^T A P (P piecewise constant; its weakest couplings lumped onto the diagonal) is factorised
// once per matrix (coarse_cholesky.hpp: CHOLMOD's factor, our single-precision solve).
// One application is a symmetric V-cycle: z = S r; z += P A_c^-1 P^T (r - A z); z += S (r - A z),
// S = omega D^-1, so the preconditioner is symmetric positive definite and CG applies. The second
// residual is the first less (A P) e_c, with A P kept from the set-up: one product with A per cycle.
// Additive: z = S r + P A_c^-1 P^T r, symmetric too and without the product; CG then takes about twice
// the iterations, each a product with A cheaper (docs/performance.md: the 3D flood, whose pressure
// system has 160 000 rows and 72 neighbours per row, runs faster with it).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "symmetric_product.hpp"
#include "system_matrix.hpp"

namespace flotsam {

class TwoLevelPreconditioner {
 public:
  explicit TwoLevelPreconditioner(bool additive = false);
  ~TwoLevelPreconditioner();
  // Aggregates and the coarse factorisation for A; false if the coarse matrix is not positive definite.
  bool setup(const SystemMatrix& A);
  // z = M^-1 r; the product with A (the multiplicative form's) from A's compact copy
  void apply(const SystemMatrix& A, const SymmetricProduct& product, const std::vector<double>& r, std::vector<double>& z);
  std::size_t bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  void build_ap(const SystemMatrix& A);
  void build_coarse(const SystemMatrix& A);  // A_c = P^T A P, its weak couplings lumped
  void restrict_to_aggregates(const std::vector<double>& r);  // rc = P^T r
  std::vector<std::int32_t> aggregate_, joined_;  // per row: its aggregate; the one pass 2 joins it to
  // Blocks of rows aggregated in parallel. The rows next to a block's edge seed no aggregate across it,
  // and the cell order makes a block a slab: over the 3D flood's first 10 steps 2 blocks took 463 CG
  // iterations, 4 blocks 473, 16 blocks 2 706 (measured while pass 2 still left the rows out of pass 1's
  // reach on their own). Fixed, so that the aggregates do not depend on the thread count.
  static constexpr std::size_t aggregation_blocks = 2;
  std::vector<std::uint32_t> block_seeds_;  // aggregates seeded per block, then their offsets
  std::vector<std::uint32_t> member_start_, member_;  // the rows of each aggregate
  // A P, row by row, packed: the coarse correction's effect on the residual without a full product
  std::vector<std::size_t> ap_start_;
  std::vector<std::uint32_t> ap_count_;
  std::vector<std::int32_t> ap_aggregate_;
  std::vector<double> ap_value_;
  std::vector<double> t_;
  std::size_t coarse_ = 0;
  bool additive_;
};

}  // namespace flotsam
