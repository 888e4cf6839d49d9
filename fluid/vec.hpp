// Fixed-size vectors for positions and velocities, templated on the dimension (2 or 3).
#pragma once
#include <Eigen/Core>

namespace flotsam {

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;

// Index of the "up" axis (against gravity for the usual scene): y in 2D, z in 3D.
template <int Dim>
constexpr int vertical_axis = Dim - 1;

}  // namespace flotsam

namespace flotsam {

// m += (s a) b^T, entry by entry. For the pair loops' sums of outer products: Eigen's `s * a *
// b.transpose()` builds its product on the stack in pieces that the following load spans, a
// store-forwarding stall that was a third of the summation density's time in 3D. Same rounding.
template <class M, class A, class B>
inline void add_outer_product(M& m, double s, const A& a, const B& b) {
  for (int r = 0; r < M::RowsAtCompileTime; ++r) {
    const double sa = s * a[r];
    for (int c = 0; c < M::ColsAtCompileTime; ++c) m(r, c) += sa * b[c];
  }
}

// m += s a a^T for a symmetric m, its lower triangle only (the entries r >= c, rounded as
// add_outer_product rounds them): a third (3 x 3) to three eighths (4 x 4) fewer multiplications in the
// pair loops that sum moments. mirror_lower(m) then copies the lower triangle to the upper, once the sum is complete.
template <class M, class A>
inline void add_symmetric_outer_product(M& m, double s, const A& a) {
  for (int r = 0; r < M::RowsAtCompileTime; ++r) {
    const double sa = s * a[r];
    for (int c = 0; c <= r; ++c) m(r, c) += sa * a[c];
  }
}
template <class M>
inline void mirror_lower(M& m) {
  for (int r = 0; r < M::RowsAtCompileTime; ++r)
    for (int c = r + 1; c < M::ColsAtCompileTime; ++c) m(r, c) = m(c, r);
}

}  // namespace flotsam
