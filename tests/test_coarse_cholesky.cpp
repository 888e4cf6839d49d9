// The coarse Cholesky factor of the two-level preconditioner (CHOLMOD's supernodal or simplicial factor,
// our solve in single precision) against 3D graph Laplacians with a known solution, and its refusal of
// an indefinite matrix.
#include <catch2/catch.hpp>

#include <cmath>

#include "coarse_cholesky.hpp"

using namespace flotsam;

namespace {
// The 7-point Laplacian of an m^3 grid with a Dirichlet layer around it (diagonal 6 on every row),
// lower triangle in compressed columns, and y = A x for checking.
struct Grid {
  int n;
  std::vector<int> start, row;
  std::vector<double> value;
  explicit Grid(int m, double diagonal = 6.0) : n(m * m * m) {
    start.push_back(0);
    for (int k = 0; k < m; ++k)
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) {
          const int c = i + m * (j + m * k);
          row.push_back(c), value.push_back(diagonal);
          if (i + 1 < m) row.push_back(c + 1), value.push_back(-1.0);
          if (j + 1 < m) row.push_back(c + m), value.push_back(-1.0);
          if (k + 1 < m) row.push_back(c + m * m), value.push_back(-1.0);
          start.push_back(static_cast<int>(row.size()));
        }
  }
  std::vector<double> multiply(const std::vector<double>& x) const {
    std::vector<double> y(n, 0.0);
    for (int c = 0; c < n; ++c)
      for (int e = start[c]; e < start[c + 1]; ++e) {
        y[row[e]] += value[e] * x[c];
        if (row[e] != c) y[c] += value[e] * x[row[e]];
      }
    return y;
  }
};
}  // namespace

TEST_CASE("coarse Cholesky: solves a 3D Laplacian to single-precision accuracy", "[ppe]") {
  const Grid A(20);  // 8000 unknowns, supernodes of all sizes
  std::vector<double> exact(A.n);
  for (int r = 0; r < A.n; ++r) exact[r] = 1.0 + std::sin(0.01 * r) + 0.1 * (r % 5);
  const std::vector<double> b = A.multiply(exact);
  CoarseCholesky chol;
  REQUIRE(chol.factorise(A.n, A.start, A.row, A.value));
  CHECK(chol.supernodal());  // a large 3D grid's factor has dense blocks
  CHECK(chol.factor_entries() > static_cast<std::size_t>(A.start[A.n]));  // fill-in
  std::vector<double> x(A.n);
  chol.solve(b, x);
  double err = 0, norm = 0;
  for (int r = 0; r < A.n; ++r) err = std::max(err, std::abs(x[r] - exact[r])), norm = std::max(norm, std::abs(exact[r]));
  // The factor's entries are rounded to float (relative 6e-8); the grid's condition number is about
  // 10^2, so the solution is good to about 1e-5 and an unrelated or mis-permuted solve to nothing.
  CHECK(err / norm < 1e-4);
  CHECK(err / norm > 0.0);
  // aliasing: the result may overwrite the right-hand side
  std::vector<double> y = b;
  chol.solve(y, y);
  for (int r = 0; r < A.n; ++r) REQUIRE(y[r] == x[r]);
  // factorised again (another matrix, the same object): the earlier factor is replaced; a small
  // grid's factor is simplicial, its columns solved as supernodes of one column
  const Grid B(7, 7.0);
  REQUIRE(chol.factorise(B.n, B.start, B.row, B.value));
  CHECK_FALSE(chol.supernodal());
  std::vector<double> ones(B.n, 1.0), z(B.n);
  chol.solve(B.multiply(ones), z);
  for (double v : z) REQUIRE(v == Approx(1.0).epsilon(1e-5));
}

TEST_CASE("coarse Cholesky: an indefinite matrix is refused", "[ppe]") {
  const Grid A(6, 2.0);  // diagonal 2 < the Laplacian's largest eigenvalue: indefinite
  CoarseCholesky chol;
  CHECK_FALSE(chol.factorise(A.n, A.start, A.row, A.value));
}
