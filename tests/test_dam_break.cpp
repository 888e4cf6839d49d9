// scenes/dam_break_2d.yaml at a coarse spacing (a/20) against Martin & Moyce (1952),
// tests/data/martin_moyce_1952_surge_front_n2_2.csv, Z = x_front / a against T = t sqrt(2 g / a).
//
// What is asserted, and why:
//  - the front celerity dZ/dT over 1.5 <= T <= 3 (least-squares slope) within 10 % of the experiment's:
//    once the column has collapsed, the front speed is what the flood engineer needs;
//  - the front position within 25 % for 0.5 <= T <= 3. The target is 10 %; flotsam leads the
//    experiment by 15-21 % near T = 1.2 at every resolution tried (a/20, a/40, a/80, and in 3D), an
//    offset built up during the first instants, when the experiment's gate was still opening (see
//    docs/validation.md). This bound guards against regressions, it is not the target;
//  - with the experiment's time origin moved by a fixed dT = 0.25 (the lead above behaves as a delayed
//    start: the best shift is 0.23-0.28 at every resolution and in 3D), the front within 10 %;
//  - the water volume kept within 2 %.
#include <catch2/catch.hpp>

#include <cmath>

#include "reference_csv.hpp"
#include "simulation.hpp"

using namespace flotsam;

namespace {
struct Curve {
  std::vector<double> T, Z;
};

Curve martin_moyce() {  // columns: case (a in inches), T, Z
  const auto c = test::read_reference_csv(FLOTSAM_SOURCE_DIR "/tests/data/martin_moyce_1952_surge_front_n2_2.csv");
  REQUIRE(c.size() == 3);
  return {c[1], c[2]};
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  for (std::size_t k = 1; k < x.size(); ++k)
    if (x[k] >= at) return y[k - 1] + (y[k] - y[k - 1]) * (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y.back();
}

double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = static_cast<double>(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) sx += x[k], sy += y[k], sxx += x[k] * x[k], sxy += x[k] * y[k];
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void check_front_against_martin_moyce(const std::vector<std::string>& overrides) {
  const double a = 0.2, g = 9.81, Tscale = std::sqrt(2 * g / a);
  const Scene scene = load_scene(FLOTSAM_SOURCE_DIR "/scenes/dam_break_2d.yaml", overrides);
  Simulation<2> sim(scene);
  const double v0 = sim.water_volume();
  std::vector<double> T, Z;
  while (sim.time() * Tscale < 3.05) {
    sim.run(nullptr, {}, sim.time() + 1e-3);
    double front = 0;
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == ParticleKind::water) front = std::max(front, p.position[i][0]);
    T.push_back(sim.time() * Tscale);
    Z.push_back(front / a);
  }
  const Curve ref = martin_moyce();
  std::vector<double> Te, Ze, Zs;
  for (std::size_t k = 0; k < ref.T.size(); ++k)
    if (ref.T[k] >= 0.5 && ref.T[k] <= 3.0) {
      const double zs = interpolate(T, Z, ref.T[k]);
      INFO("T = " << ref.T[k] << ": Z_exp = " << ref.Z[k] << ", Z_sim = " << zs);
      CHECK(std::abs(zs - ref.Z[k]) / ref.Z[k] < 0.25);
      if (ref.T[k] >= 1.5) Te.push_back(ref.T[k]), Ze.push_back(ref.Z[k]), Zs.push_back(zs);
    }
  REQUIRE(Te.size() >= 4);
  const double shift = 0.25;
  for (std::size_t k = 0; k < ref.T.size(); ++k)
    if (ref.T[k] >= 0.5 && ref.T[k] <= 3.0) {
      const double zs = interpolate(T, Z, ref.T[k] - shift);
      INFO("time-shifted: T = " << ref.T[k] << ": Z_exp = " << ref.Z[k] << ", Z_sim(T - 0.25) = " << zs);
      CHECK(std::abs(zs - ref.Z[k]) / ref.Z[k] < 0.10);
    }
  const double c_exp = slope(Te, Ze), c_sim = slope(Te, Zs);
  INFO("front celerity dZ/dT over 1.5 <= T <= 3: experiment " << c_exp << ", flotsam " << c_sim);
  CHECK(c_sim == Approx(c_exp).epsilon(0.10));
  CHECK(sim.water_volume() == Approx(v0).epsilon(0.02));
  // The scene's validation entry, sampled every step, against this test's own reading every millisecond:
  // the RMS of Z_sim - Z_exp over 0.5 <= T <= 3 over the largest Z_exp there.
  double sum2 = 0, peak = 0;
  int points = 0;
  for (std::size_t k = 0; k < ref.T.size(); ++k)
    if (ref.T[k] >= 0.5 && ref.T[k] <= 3.0) {
      const double d = interpolate(T, Z, ref.T[k]) - ref.Z[k];
      sum2 += d * d, peak = std::max(peak, ref.Z[k]), ++points;
    }
  const auto results = sim.validation().results();
  REQUIRE(results.size() == 1);
  CHECK(results[0].points == static_cast<std::size_t>(points));
  CHECK(results[0].rms == Approx(std::sqrt(sum2 / points) / peak).epsilon(0.02));
  CHECK(results[0].passed);
}
}  // namespace

TEST_CASE("dam break 2D: surge front against Martin & Moyce, ISPH", "[validation][dam_break]") {
  check_front_against_martin_moyce({"fluid.spacing=0.01"});
}

// The weakly compressible model, with nothing in common with the ISPH solve but the kernel, the walls'
// particles and the neighbour search, leads the experiment by the same amount (docs/validation.md).
TEST_CASE("dam break 2D: surge front against Martin & Moyce, WCSPH", "[validation][dam_break][wcsph]") {
  check_front_against_martin_moyce({"fluid.spacing=0.01", "fluid.model=wcsph"});
}

// At the first instant the column is at rest, so the pressure solves Laplace's equation with P = 0 on the
// free top and face, dP/dy = -rho g on the floor and dP/dx = 0 on the back wall (potential flow). Its
// series solution, with k_n = (2n - 1) pi / (2H), is
//   P = rho g (H - y) - sum_n 2 rho g / (H k_n^2) cosh(k_n x) / cosh(k_n a) cos(k_n y).
// This checks the pressure solve, the free surface and the walls together, on the case's own geometry:
//  - the pressure within 2 % of rho g H (rms; measured 0.46 % at this a/20, 0.2 % at a/40);
//  - the rate of the water's mean horizontal velocity against the series' push of the back wall,
//    F / (rho a H), within 10 %: measured +7.6 % at a/20 and +4.0 % at a/40. The excess halves with the
//    spacing, the first-order error of the SPH gradient at the free surface.
TEST_CASE("dam break 2D: first-instant pressure against the potential-flow series", "[validation][dam_break]") {
  const double a = 0.2, H = 0.4, rho = 1000, g = 9.81, pi = std::acos(-1.0);
  const auto series = [&](double x, double y) {
    double P = rho * g * (H - y);
    for (int n = 1; n <= 4000; ++n) {
      const double k = (2 * n - 1) * pi / (2 * H);
      const double ratio = std::exp(k * (x - a)) * (1 + std::exp(-2 * k * x)) / (1 + std::exp(-2 * k * a));
      P -= 2 * rho * g / (H * k * k) * ratio * std::cos(k * y);
    }
    return P;
  };
  double force = rho * g * H * H / 2;  // on the back wall, per unit depth: the integral of P(0, y) dy
  for (int n = 1; n <= 4000; ++n) {
    const double k = (2 * n - 1) * pi / (2 * H);
    force -= 2 * rho * g / (H * k * k * k) * (n % 2 ? 1.0 : -1.0) * 2 / (std::exp(k * a) + std::exp(-k * a));
  }
  const Scene scene = load_scene(FLOTSAM_SOURCE_DIR "/scenes/dam_break_2d.yaml", {"fluid.spacing=0.01"});
  Simulation<2> sim(scene);
  const auto mean_ux = [&] {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i)
      if (sim.particles().kind[i] == ParticleKind::water) sum += sim.particles().velocity[i][0], ++count;
    return sum / static_cast<double>(count);
  };
  sim.run(nullptr, {}, 0.001);  // the first step starts from P = 0: measure the push after it
  const double t0 = sim.time(), ux0 = mean_ux();
  sim.run(nullptr, {}, 0.004);
  const auto& p = sim.particles();
  double sq = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::water) {
      const double e = p.pressure[i] - series(p.position[i][0], p.position[i][1]);
      sq += e * e, ++n;
    }
  const double rms = std::sqrt(sq / static_cast<double>(n)) / (rho * g * H);
  const double rate = (mean_ux() - ux0) / (sim.time() - t0), rate_series = force / (rho * a * H);
  INFO("rms pressure error / (rho g H) = " << rms << "; d<u_x>/dt " << rate << " against " << rate_series);
  CHECK(rms < 0.02);
  CHECK(rate == Approx(rate_series).epsilon(0.10));
}

// The energy budget (flotsam run --energy-budget) accounts for every joule: the stages' changes of the
// water's kinetic and potential energy add up to the run's. And the collapsing column turns potential
// energy into kinetic without creating energy: over the first 0.1 s gravity's work shows up as the
// predictor's kinetic gain and the corrector's potential loss, and the total falls (measured at a/20:
// kinetic +25.43 J, potential -25.60 J).
TEST_CASE("dam break 2D: the energy budget of the stages adds up", "[dam_break]") {
  const Scene scene = load_scene(FLOTSAM_SOURCE_DIR "/scenes/dam_break_2d.yaml", {"fluid.spacing=0.01", "time.end=0.1"});
  Simulation<2> sim(scene);
  sim.measure_energy(true);
  const double k0 = sim.kinetic_energy(), u0 = sim.potential_energy();
  sim.run(nullptr);
  const double dk = sim.kinetic_energy() - k0, du = sim.potential_energy() - u0;
  double k = 0, u = 0, predictor = 0, corrector = 0;
  for (const auto& s : sim.stages()) {
    k += s.kinetic, u += s.potential;
    if (s.name == "predictor") predictor = s.kinetic;
    if (s.name == "corrector") corrector = s.potential;
  }
  INFO("kinetic " << dk << " J (stages " << k << "), potential " << du << " J (stages " << u << ")");
  CHECK(k == Approx(dk).margin(1e-9 * std::abs(u0)));
  CHECK(u == Approx(du).margin(1e-9 * std::abs(u0)));
  CHECK(dk > 0);
  CHECK(du < 0);
  CHECK(dk + du < 0);  // no energy from nowhere in a dam break's first 0.1 s
  CHECK(predictor > 0);
  CHECK(corrector < 0);
}
