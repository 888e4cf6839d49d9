// Benchmark of the pressure system's product y = A x, the conjugate gradients' main cost in 3D
// (docs/performance.md): a Laplacian-like matrix on a cubic lattice in the neighbour order of the
// particles (cells of half the support), about as large as the 3D flood's (160 000 rows, ~72
// neighbours). Prints the median time of the compact product (SymmetricProduct) and of the ELLPACK
// product it replaced.
//   usage: product_bench [rows per side, 54] [repetitions, 60]   (threads: OMP_NUM_THREADS)
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "symmetric_product.hpp"
#include "system_matrix.hpp"

namespace {

template <class F>
double median_seconds(int repetitions, F&& f) {
  std::vector<double> t(static_cast<std::size_t>(repetitions));
  for (auto& s : t) {
    const auto a = std::chrono::steady_clock::now();
    f();
    s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int m = argc > 1 ? std::atoi(argv[1]) : 54;
  const int repetitions = argc > 2 ? std::atoi(argv[2]) : 60;
  const double radius = 2.6;  // the support 2h at h = 1.3 dx, in spacings
  const int reach = static_cast<int>(radius);
  // rows in the order of cells of two lattice spacings (half the support), as the neighbour list sorts them
  const int c = 2, cells = (m + c - 1) / c;
  std::vector<int> index(static_cast<std::size_t>(m) * m * m, -1);
  int rows = 0;
  for (int cz = 0; cz < cells; ++cz)
    for (int cy = 0; cy < cells; ++cy)
      for (int cx = 0; cx < cells; ++cx)
        for (int z = cz * c; z < std::min(m, cz * c + c); ++z)
          for (int y = cy * c; y < std::min(m, cy * c + c); ++y)
            for (int x = cx * c; x < std::min(m, cx * c + c); ++x) index[(static_cast<std::size_t>(z) * m + y) * m + x] = rows++;
  flotsam::SystemMatrix A;
  A.resize(static_cast<std::size_t>(rows), 96);
  for (int z = 0; z < m; ++z)
    for (int y = 0; y < m; ++y)
      for (int x = 0; x < m; ++x) {
        const auto i = static_cast<std::size_t>(index[(static_cast<std::size_t>(z) * m + y) * m + x]);
        const std::size_t o = A.start[i];
        std::uint32_t k = 0;
        double d = 1e-3;  // a little diagonal dominance, as the free surface gives
        for (int dz = -reach; dz <= reach; ++dz)
          for (int dy = -reach; dy <= reach; ++dy)
            for (int dx = -reach; dx <= reach; ++dx) {
              const double r = std::sqrt(double(dx * dx + dy * dy + dz * dz));
              const int X = x + dx, Y = y + dy, Z = z + dz;
              if (r == 0 || r >= radius || X < 0 || Y < 0 || Z < 0 || X >= m || Y >= m || Z >= m) continue;
              const double w = -std::pow(1 - r / radius, 3) / (r * r);
              A.column[o + k] = static_cast<std::uint32_t>(index[(static_cast<std::size_t>(Z) * m + Y) * m + X]);
              A.value[o + k++] = w;
              d -= w;
            }
        A.count[i] = k;
        A.diagonal[i] = d;
      }
  ++A.version;
  std::vector<double> x(A.rows), y(A.rows), z(A.rows);
  for (std::size_t i = 0; i < A.rows; ++i) x[i] = std::sin(0.001 * static_cast<double>(i));
  flotsam::SymmetricProduct product;
  product.update(A);
  double sink = 0;
  const double compact = median_seconds(repetitions, [&] { sink += product.multiply(x, y); });
  const double ellpack = median_seconds(repetitions, [&] { A.multiply(x, z); });
  double difference = 0, norm = 0;
  for (std::size_t i = 0; i < A.rows; ++i) difference = std::max(difference, std::abs(y[i] - z[i])), norm = std::max(norm, std::abs(z[i]));
  std::printf("rows %zu, entries %zu, threads %d\n", A.rows, A.nonzeros(), omp_get_max_threads());
  std::printf("compact product: %.3f ms (median of %d)\n", compact * 1e3, repetitions);
  std::printf("ELLPACK product: %.3f ms\n", ellpack * 1e3);
  std::printf("largest difference %.2e of %.2e (x . y %.6e)\n", difference, norm, sink / repetitions);
  return 0;
}
