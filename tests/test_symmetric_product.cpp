// The compact product with the pressure matrix (its upper triangle) against the matrix's own row-wise
// product: a weighted graph Laplacian on a 3D lattice, large enough that the
// product runs on two threads with their scatter buffers, with Dirichlet and isolated rows.
#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>

#include "symmetric_product.hpp"

using namespace flotsam;

namespace {
// A 7-point Laplacian on an m^3 lattice with irregular weights, rounded to single precision before they
// enter the diagonal as the assembly rounds them, and rows on the lattice's bottom face that also couple
// to a Dirichlet neighbour (a larger diagonal).
SystemMatrix lattice_laplacian(int m) {
  SystemMatrix A;
  A.resize(static_cast<std::size_t>(m) * m * m, 6);
  const auto id = [m](int x, int y, int z) { return static_cast<std::uint32_t>((z * m + y) * m + x); };
  const auto weight = [](std::uint32_t a, std::uint32_t b) {  // symmetric in (a, b)
    return 1.0 + 0.37 * std::sin(0.001 * (a + b)) + 1e-3 / 3.0 * ((a * b) % 11);
  };
  for (int z = 0; z < m; ++z)
    for (int y = 0; y < m; ++y)
      for (int x = 0; x < m; ++x) {
        const std::uint32_t i = id(x, y, z);
        double diag = z == 0 ? 0.5 : 0.0;  // the Dirichlet neighbour below
        std::uint32_t c = 0;
        const int nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z}, {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= m || q[1] >= m || q[2] >= m) continue;
          const std::uint32_t j = id(q[0], q[1], q[2]);
          const double w = static_cast<float>(weight(std::min(i, j), std::max(i, j)));
          A.column[A.start[i] + c] = j;
          A.value[A.start[i] + c] = -w;
          diag += w;
          ++c;
        }
        A.count[i] = c;
        A.diagonal[i] = diag;
      }
  A.count[7] = 0, A.diagonal[7] = 1.0;  // an isolated (pinned) row, as pin_floating_components makes
  for (std::size_t i = 0; i < A.rows; ++i)
    for (std::uint32_t k = 0; k < A.count[i]; ++k)
      if (A.column[A.start[i] + k] == 7) A.value[A.start[i] + k] = 0.0;
  ++A.version;
  return A;
}

void check_against_rows(const SystemMatrix& A, int threads) {
  omp_set_num_threads(threads);
  SymmetricProduct product;
  product.update(A);
  REQUIRE(product.rows() == A.rows);
  std::vector<double> x(A.rows), ye(A.rows), yc(A.rows);
  // a hydrostatic-like pressure (large, smooth) with a rough part on top
  for (std::size_t i = 0; i < A.rows; ++i) x[i] = 5000.0 * (1.0 + 1e-3 * static_cast<double>(i % 97)) + std::cos(0.3 * i);
  A.multiply(x, ye);
  product.multiply(x, yc);
  // the same entries summed in another order: within a few double roundings of the terms' magnitude
  double worst = 0;
  for (std::size_t i = 0; i < A.rows; ++i) {
    double s = std::abs(A.diagonal[i] * x[i]);
    for (std::uint32_t k = 0; k < A.count[i]; ++k) s += std::abs(A.value[A.start[i] + k] * x[A.column[A.start[i] + k]]);
    worst = std::max(worst, std::abs(yc[i] - ye[i]) / s);
  }
  INFO("threads " << threads << ": worst row error over the row's sum of |terms| " << worst);
  CHECK(worst < 1e-14);
  // a constant is mapped to the row sums the entries make (zero in a row with no Dirichlet or pinned
  // neighbour: its diagonal was summed from the rounded weights)
  std::fill(x.begin(), x.end(), 5000.0);
  product.multiply(x, yc);
  double constant = 0;
  for (std::size_t i = 0; i < A.rows; ++i) {
    double sum = A.diagonal[i];
    for (std::uint32_t k = 0; k < A.count[i]; ++k) sum += A.value[A.start[i] + k];
    constant = std::max(constant, std::abs(yc[i] - 5000.0 * sum) / (5000.0 * A.diagonal[i]));
  }
  CHECK(constant < 1e-13);
  A.multiply(x, ye);
  // the same matrix version is not copied again; a new one is
  SystemMatrix B = A;
  B.value[1] *= 2;  // only row 0's entry: the test reads the copy's use of it
  product.update(B);
  product.multiply(x, yc);
  CHECK(std::abs(yc[0] - ye[0]) < 1e-9 * 5000.0 * A.diagonal[0]);
  ++B.version;
  product.update(B);
  product.multiply(x, yc);
  CHECK(std::abs(yc[0] - ye[0]) > 0.1);
}
}  // namespace

TEST_CASE("the compact symmetric product agrees with the matrix's own product, on one and two threads", "[solver]") {
  const int threads = omp_get_max_threads();
  const SystemMatrix A = lattice_laplacian(32);  // 32 768 rows: above the parallel threshold
  REQUIRE(A.rows > static_cast<std::size_t>(parallel_rows));
  check_against_rows(A, 1);
  check_against_rows(A, 2);
  check_against_rows(lattice_laplacian(12), 2);  // below it: one thread whatever is asked
  omp_set_num_threads(threads);
}
