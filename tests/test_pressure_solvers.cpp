// The pressure system of a real particle configuration (water block in a tank) is solved by CG and by
// CHOLMOD to a manufactured solution, and is symmetric; CG with the two-level preconditioner agrees.
#include <catch2/catch.hpp>

#include "cholmod_solver.hpp"
#include "conjugate_gradient.hpp"
#include "pressure_poisson.hpp"
#include "sph.hpp"
#include "tank.hpp"

using namespace flotsam;

template <int Dim>
void check_solvers() {
  const double dx = Dim == 2 ? 0.01 : 0.02;
  Kernel<Dim> k(KernelType::cubic_spline, 1.3 * dx);
  Particles<Dim> p;
  Tank<Dim> tank;
  tank.size = Vec<Dim>::Constant(0.2);
  tank.wall.fill(true);
  tank.wall[2 * Dim - 1] = false;  // open top
  tank.layers = 3;
  Vec<Dim> top = tank.size;
  top[Dim - 1] = 0.12;
  add_water(p, tank, {{Vec<Dim>::Zero(), top}}, dx);
  add_tank_walls(p, tank, dx);
  p.mass = 1000.0 / lattice_kernel_sum(k, dx);
  p.volume = p.mass / 1000.0;
  NeighbourList<Dim> nl(k.support(), 0.3 * k.h());
  nl.rebuild(p);
  KernelPairs<Dim> pairs;
  pairs.build(p, nl, k);
  summation_density(p, pairs, k);
  mark_free_surface(p, 1000.0, 0.95);
  Vec<Dim> g = Vec<Dim>::Zero();
  g[Dim - 1] = -9.81;
  PressurePoisson<Dim> ppe;
  ppe.assemble(p, pairs, 1e-3, 1000.0, 0.01, g);
  const SystemMatrix& A = ppe.matrix();
  REQUIRE(A.rows > 100);
  // symmetry: every (i, j, v) has its (j, i, v)
  std::size_t asymmetric = 0;
  for (std::size_t i = 0; i < A.rows; ++i)
    for (std::uint32_t c = 0; c < A.count[i]; ++c) {
      const std::uint32_t j = A.column[A.start[i] + c];
      bool ok = false;
      for (std::uint32_t e = 0; e < A.count[j]; ++e)
        ok = ok || (A.column[A.start[j] + e] == i && A.value[A.start[j] + e] == A.value[A.start[i] + c]);
      asymmetric += !ok;
    }
  CHECK(asymmetric == 0);
  // manufactured solution
  std::vector<double> exact(A.rows), b(A.rows), x(A.rows, 0.0);
  for (std::size_t r = 0; r < A.rows; ++r) exact[r] = 1.0 + std::sin(3.0 * r / A.rows) + 0.01 * (r % 7);
  A.multiply(exact, b);
  ConjugateGradient cg(1e-10, 5000);
  const SolveReport rc = cg.solve(A, b, x);
  CHECK(rc.converged);
  CHECK(rc.relative_residual <= 1e-10);
  double err = 0, norm = 0;
  for (std::size_t r = 0; r < A.rows; ++r) err = std::max(err, std::abs(x[r] - exact[r])), norm = std::max(norm, std::abs(exact[r]));
  CHECK(err / norm < 1e-6);
  // warm start from the answer converges at once
  const SolveReport warm = cg.solve(A, b, x);
  CHECK(warm.iterations <= 1);
  // the two-level preconditioner: the same answer in fewer iterations (measured 2D: 27 against 61,
  // 3D: 21 against 45, from zero to 1e-10, in this small tank; 133 -> 13 on the floating box)
  std::vector<double> x2(A.rows, 0.0);
  ConjugateGradient cg2(1e-10, 5000, true);
  const SolveReport r2 = cg2.solve(A, b, x2);
  INFO("iterations: Jacobi " << rc.iterations << ", two-level " << r2.iterations);
  CHECK(r2.converged);
  double err2 = 0;
  for (std::size_t r = 0; r < A.rows; ++r) err2 = std::max(err2, std::abs(x2[r] - exact[r]));
  CHECK(err2 / norm < 1e-6);
  CHECK(r2.iterations < 0.6 * rc.iterations);
  // the additive form: the same answer, in more iterations than the multiplicative one's but fewer than Jacobi's
  std::vector<double> x3(A.rows, 0.0);
  ConjugateGradient cg3(1e-10, 5000, true, true);
  const SolveReport r3 = cg3.solve(A, b, x3);
  INFO("additive two-level " << r3.iterations);
  CHECK(r3.converged);
  double err3 = 0;
  for (std::size_t r = 0; r < A.rows; ++r) err3 = std::max(err3, std::abs(x3[r] - exact[r]));
  CHECK(err3 / norm < 1e-6);
  CHECK(r3.iterations < rc.iterations);
  std::vector<double> y(A.rows, 0.0);
  CholmodSolver chol;
  const SolveReport rd = chol.solve(A, b, y);
  CHECK(rd.converged);
  CHECK(rd.relative_residual < 1e-12);
  double diff = 0;
  for (std::size_t r = 0; r < A.rows; ++r) diff = std::max(diff, std::abs(y[r] - exact[r]));
  CHECK(diff / norm < 1e-9);
}

TEST_CASE("pressure system: symmetric, solved by CG and CHOLMOD", "[ppe]") {
  check_solvers<2>();
  check_solvers<3>();
}

// Two chains of rows joined by a coupling 1e-4 of their others, only the first with a Dirichlet row (a
// positive row sum): the coarse matrix's dropping cuts the second chain's aggregates off, and lumped
// (rows' sums kept) they are singular. The preconditioner then builds its coarse matrix without the
// lumping, which stays positive definite, instead of falling back to Jacobi.
TEST_CASE("two-level preconditioner: a coarse block cut off by the dropping stays positive definite", "[ppe]") {
  const std::size_t half = 30, n = 2 * half;
  const double weak = 1e-4;
  SystemMatrix A;
  A.resize(n, 2);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    double diag = 0;
    auto couple = [&](std::size_t j, double a) {
      A.column[A.start[i] + c] = static_cast<std::uint32_t>(j), A.value[A.start[i] + c] = -a, ++c, diag += a;
    };
    if (i % half > 0 || i == half) couple(i - 1, i == half ? weak : 1.0);
    if (i % half < half - 1 || i == half - 1) couple(i + 1, i == half - 1 ? weak : 1.0);
    A.count[i] = c;
    A.diagonal[i] = diag + (i == 0 ? 1.0 : 0.0);  // row 0 touches the free surface
  }
  std::vector<double> exact(n), b(n), x(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) exact[i] = 1.0 + 0.1 * std::sin(0.3 * static_cast<double>(i));
  A.multiply(exact, b);
  ConjugateGradient cg(1e-10, 5000, true, true);
  const SolveReport rep = cg.solve(A, b, x);
  CHECK(rep.converged);
  CHECK_FALSE(rep.coarse_failed);
  double err = 0;
  for (std::size_t i = 0; i < n; ++i) err = std::max(err, std::abs(x[i] - exact[i]));
  CHECK(err < 1e-4);  // the system's condition number is about 1e8
}
