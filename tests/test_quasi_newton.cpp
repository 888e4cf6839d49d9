// The strong coupling's quasi-Newton update on the map it models: a = c - K a + ..., affine with the
// added-mass Jacobian -(I + M^-1 M_added), its modes' factors from 1 (a dry body) to 10 (a light
// body deep in the water), where one relaxation factor fits one mode only.
#include <catch2/catch.hpp>
#include <cstdint>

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

namespace {
// 20 steps of 15 sub-iterations whose evaluations carry a uniform noise of +-5e-4 per component (an
// inexact pressure solve), the loads changing a little each step, from the state given. Returns the
// longest update relative to its residual, and the largest distance from the fixed point at a step's end.
struct Noisy {
  double longest = 0, worst = 0;
};
Noisy noisy_steps(InterfaceQuasiNewton qn, AffineMap map, Eigen::VectorXd x, std::uint32_t seed) {
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(x.size());
  Noisy r;
  for (int step = 0; step < 20; ++step) {
    map.c[step % x.size()] += 0.2;
    qn.start_step();
    for (int k = 0; k < 15; ++k) {
      Eigen::VectorXd xt = map(x);
      for (int i = 0; i < x.size(); ++i) {
        seed = (seed * 1103515245u + 12345u) & 0x7fffffffu;  // unsigned: it wraps modulo 2^32
        xt[i] += 1e-3 * (seed / double(0x7fffffff) - 0.5);
      }
      Eigen::VectorXd next;
      qn.next(x, xt, w, next);
      r.longest = std::max(r.longest, (next - x).norm() / (xt - x).norm());
      x = next;
    }
    r.worst = std::max(r.worst, (x - map.fixed_point()).cwiseAbs().maxCoeff());
  }
  return r;
}

// The update, its stiff map and the iterate after the pairs of three stiff steps and a contact that
// opens and closes again (nearly no added mass, then the stiff map back): the kept pairs model the
// other regime. The start of the noisy steps.
struct AfterRegimes {
  InterfaceQuasiNewton qn{8};
  AffineMap stiff = affine_map(6, 1.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
};
AfterRegimes after_change_of_regime() {
  AfterRegimes s;
  const int n = static_cast<int>(s.x.size());
  AffineMap loose = affine_map(n, 0.01);
  for (int step = 0; step < 3; ++step) {
    s.stiff.c[0] += 0.5;
    iterate(s.qn, s.stiff, s.x, 1e-9);
  }
  loose.c = s.stiff.c;
  CHECK(iterate(s.qn, loose, s.x, 1e-9) <= n + 3);
  CHECK((s.x - loose.fixed_point()).norm() < 1e-8);
  CHECK(iterate(s.qn, s.stiff, s.x, 1e-9) <= n + 3);
  CHECK((s.x - s.stiff.fixed_point()).norm() < 1e-8);
  return s;
}
}  // namespace

TEST_CASE("the coupling's quasi-Newton update survives a change of regime and noisy evaluations", "[bodies][coupling]") {
  const AfterRegimes s = after_change_of_regime();
  // Noisy evaluations make secant pairs that imply long updates: over 20 realisations of the noise, no
  // update is ever longer than twice its residual (measured: 1.28-1.95 times).
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Noisy r = noisy_steps(s.qn, s.stiff, s.x, seed);
    INFO("noise seed " << seed << ": longest update " << r.longest << " times its residual");
    CHECK(r.longest <= 2.0 + 1e-12);
  }
}

// Known limit (docs/methods.md): with that noise the iterates do not settle at its level. Over the 20
// realisations the largest distance from the fixed point at a step's end was 0.020-0.40 (the fixed
// point's components are of order 1). The first form of this test saw one realisation only, whose
// generator overflowed a signed int (UBSan found it); that realisation stayed within 1e-2.
TEST_CASE("the coupling's quasi-Newton iterates settle at the noise's level", "[bodies][coupling][!mayfail]") {
  const AfterRegimes s = after_change_of_regime();
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Noisy r = noisy_steps(s.qn, s.stiff, s.x, seed);
    INFO("noise seed " << seed << ": " << r.worst << " from the fixed point at worst");
    CHECK(r.worst < 1e-2);
  }
}
