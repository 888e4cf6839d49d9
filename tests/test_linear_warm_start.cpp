// The warm start of the strong coupling's repeated solves on the model it relies on: a solution affine
// in the trial, x(t) = x0 + S t (the pressure system's right-hand side is affine in the bodies' trial
// accelerations, its matrix fixed within a step).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "linear_warm_start.hpp"

using namespace flotsam;

namespace {
struct AffineSolution {
  Eigen::MatrixXd S;
  Eigen::VectorXd x0;
  std::vector<double> operator()(const Eigen::VectorXd& t) const {
    const Eigen::VectorXd x = x0 + S * t;
    return {x.data(), x.data() + x.size()};
  }
};

AffineSolution affine_solution(int rows, int unknowns) {
  AffineSolution a;
  a.S.resize(rows, unknowns);
  a.x0.resize(rows);
  for (int i = 0; i < rows; ++i) {
    a.x0[i] = 1e3 * std::cos(0.7 * i);
    for (int j = 0; j < unknowns; ++j) a.S(i, j) = std::sin(1.3 * (i + 1) * (j + 2)) * 10.0;
  }
  return a;
}

Eigen::VectorXd vector_of(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double e : v) x[i++] = e;
  return x;
}

double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}
}  // namespace

TEST_CASE("warm start: exact for a trial in the span of the step's earlier changes", "[coupling]") {
  const int rows = 200;
  const AffineSolution solution = affine_solution(rows, 6);
  LinearWarmStart warm;
  warm.start();
  const std::vector<Eigen::VectorXd> trials = {
      vector_of({0, 0, -9.81, 0, 0, 0}), vector_of({0.5, 0, -4, 0.1, 0, 0}), vector_of({0.2, 0.3, -6, 0, 0.2, 0})};
  std::vector<double> x(rows, 0.0);
  for (const auto& t : trials) {  // the first solves: the guess is the last solution (nothing to fit)
    const std::vector<double> before = x;
    warm.guess(t, x, rows);
    if (&t - trials.data() < 2) CHECK(largest_difference(x, before) == 0.0);
    x = solution(t);
    warm.record(x, rows);
  }
  // a trial in the affine span of the three: x0's part known exactly
  const Eigen::VectorXd next = trials[2] + 0.7 * (trials[2] - trials[1]) - 0.4 * (trials[1] - trials[0]);
  warm.guess(next, x, rows);
  const std::vector<double> exact = solution(next);
  CHECK(largest_difference(x, exact) < 1e-9 * 1e3);
  // the plain warm start (the last solution) is far off: the test measures something
  CHECK(largest_difference(solution(trials[2]), exact) > 1.0);
}

TEST_CASE("warm start: a trial outside the span keeps only its spanned part", "[coupling]") {
  const int rows = 100;
  const AffineSolution solution = affine_solution(rows, 3);
  LinearWarmStart warm;
  warm.start();
  std::vector<double> x(rows, 0.0);
  for (const auto& t : {vector_of({0, 0, 0}), vector_of({1, 0, 0})}) {
    warm.guess(t, x, rows);
    x = solution(t);
    warm.record(x, rows);
  }
  // (2, 0.5, 0): its change (1, 0.5, 0) from the newest has the spanned part (1, 0, 0)
  warm.guess(vector_of({2, 0.5, 0}), x, rows);
  CHECK(largest_difference(x, solution(vector_of({2, 0, 0}))) < 1e-9 * 1e3);
  // a new step forgets the old solutions: the guess is left as it is
  warm.start();
  std::vector<double> y(rows, 5.0);
  warm.guess(vector_of({3, 0, 0}), y, rows);
  CHECK(largest_difference(y, std::vector<double>(rows, 5.0)) == 0.0);
}
