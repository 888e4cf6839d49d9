// The strong coupling's quasi-Newton update on the map it models: a = c - K a + ..., affine with the
// added-mass Jacobian -(I + M^-1 M_added), its modes' factors from 1 (a dry body) to 10 (a light
// body deep in the water), where one relaxation factor fits one mode only.
#include <catch2/catch.hpp>

#include <cmath>

#include "interface_quasi_newton.hpp"

using namespace flotsam;

namespace {
// The fixed-point map x -> c - K x with K symmetric positive semi-definite (eigenvalues 0..9) in a
// rotated basis, so that the modes mix the unknowns.
struct AffineMap {
  Eigen::MatrixXd K;
  Eigen::VectorXd c;
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) const { return c - K * x; }
  Eigen::VectorXd fixed_point() const { return (Eigen::MatrixXd::Identity(c.size(), c.size()) + K).ldlt().solve(c); }
};

AffineMap affine_map(int n, double scale) {
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) Q(i, j) = std::sin(1.3 * (i + 1) * (j + 2));
  Q = Eigen::HouseholderQR<Eigen::MatrixXd>(Q).householderQ();
  Eigen::VectorXd modes(n);
  for (int i = 0; i < n; ++i) modes[i] = scale * 9.0 * i / (n - 1);
  AffineMap m;
  m.K = Q * modes.asDiagonal() * Q.transpose();
  m.c = Eigen::VectorXd::LinSpaced(n, -3.0, 5.0);
  return m;
}

// Sub-iterations until |A(x) - x| <= tol, as the coupling loop counts them (one map evaluation each).
int iterate(InterfaceQuasiNewton& qn, const AffineMap& map, Eigen::VectorXd& x, double tol, int limit = 50) {
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(x.size());
  qn.start_step();
  for (int k = 1; k <= limit; ++k) {
    const Eigen::VectorXd xt = map(x);
    if ((xt - x).cwiseAbs().maxCoeff() <= tol) return k;
    Eigen::VectorXd next;
    qn.next(x, xt, w, next);
    x = next;
  }
  return limit + 1;
}
}  // namespace

TEST_CASE("the coupling's quasi-Newton update solves an affine added-mass map, and reuses its pairs in later steps",
          "[bodies][coupling]") {
  const int n = 6;
  const double tol = 1e-9;
  InterfaceQuasiNewton qn(8);
  AffineMap map = affine_map(n, 1.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  // First step, no pairs: at most one evaluation per unknown beyond the first two (the secant model
  // spans one more direction per sub-iteration; Aitken's single factor needs dozens here).
  const int first = iterate(qn, map, x, tol);
  CHECK(first <= n + 2);
  CHECK((x - map.fixed_point()).norm() < 1e-8);
  // Later steps: the loads change (c), the Jacobian does not; the pairs kept give a Newton step at once.
  for (int step = 0; step < 5; ++step) {
    map.c += Eigen::VectorXd::Constant(n, 0.3 * (step + 1));
    const int k = iterate(qn, map, x, tol);
    INFO("step " << step << ": " << k << " evaluations");
    CHECK(k <= 3);
    CHECK((x - map.fixed_point()).norm() < 1e-8);
  }
}

TEST_CASE("the coupling's quasi-Newton update survives a change of regime and noisy evaluations", "[bodies][coupling]") {
  const int n = 6;
  InterfaceQuasiNewton qn(8);
  AffineMap stiff = affine_map(n, 1.0), loose = affine_map(n, 0.01);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int step = 0; step < 3; ++step) {
    stiff.c[0] += 0.5;
    iterate(qn, stiff, x, 1e-9);
  }
  // A contact opens (nearly no added mass), then closes again: the kept pairs model the other regime.
  loose.c = stiff.c;
  CHECK(iterate(qn, loose, x, 1e-9) <= n + 3);
  CHECK((x - loose.fixed_point()).norm() < 1e-8);
  CHECK(iterate(qn, stiff, x, 1e-9) <= n + 3);
  CHECK((x - stiff.fixed_point()).norm() < 1e-8);
  // Evaluations with noise (an inexact pressure solve) make secant pairs that imply long updates; no
  // update is ever longer than twice the residual, and the iterates settle at the noise's level.
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(n);
  double longest = 0;
  int seed = 1;
  for (int step = 0; step < 20; ++step) {
    stiff.c[step % n] += 0.2;
    qn.start_step();
    for (int k = 0; k < 15; ++k) {
      Eigen::VectorXd xt = stiff(x);
      for (int i = 0; i < n; ++i) {
        seed = (seed * 1103515245 + 12345) & 0x7fffffff;
        xt[i] += 1e-3 * (seed / double(0x7fffffff) - 0.5);
      }
      Eigen::VectorXd next;
      qn.next(x, xt, w, next);
      longest = std::max(longest, (next - x).norm() / (xt - x).norm());
      x = next;
    }
    CHECK((x - stiff.fixed_point()).cwiseAbs().maxCoeff() < 1e-2);
  }
  CHECK(longest <= 2.0 + 1e-12);
}
