// Joints of Bullet bodies (scene key bodies[].joint): a hinge to the world with a torsional spring and a
// viscous damper.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "scene.hpp"
#include "scene_error.hpp"
#include "simulation.hpp"

using namespace flotsam;

// The empty structure of a sloshing absorber, without gravity: a 0.34 x 0.1 m block of 16.6 kg whose
// centre is 0.67 m from a hinge, with a spring k = 20 N m/rad and a damper c = 0.3 N m s/rad, released
// from 16 degrees, no water near it. It is the damped oscillator I theta'' + c theta' + k theta = 0 with
// I = I_c + m l^2 about the hinge: w_n = sqrt(k / I), zeta = c / (2 sqrt(k I)), and its peaks must give
// that frequency and that damping ratio (logarithmic decrement over each full cycle) within 1 % (issue 6).
// Measured (dt = 4 ms, 12 s, 6 peaks): 1.6207 rad/s against 1.6194 (+0.08 %), the damping ratio of every
// cycle within 0.05 % of 0.01215, the hinge holding the centre on its arm within 5.3 micrometres.
TEST_CASE("a hinged body with a spring and a damper is the damped oscillator of its constants", "[joints][bodies]") {
  const char* text = R"(name: empty
dimension: 2
fluid: { model: isph, spacing: 0.01 }
gravity: [0, 0]
time: { end: 12, max_dt: 0.004 }
tank: { size: [1.0, 1.0], walls: [] }
water:
  - box: { min: [0, 0], max: [0.05, 0.05] }
bodies:
  - { name: structure, shape: { rectangle: [0.34, 0.1] }, mass: 16.6, position: [0.5, 0.8], orientation: 0.27925268,
      joint: { kind: hinge, pivot: [0.5, 0.13], stiffness: 20, damping: 0.3 } }
)";
  Simulation<2> sim(load_scene_text(text, "empty.yaml"));
  const auto& b = sim.bodies()->bodies()[0];
  const double I = b.inertia.z() + 16.6 * 0.67 * 0.67, wn = std::sqrt(20 / I), zeta = 0.3 / (2 * std::sqrt(20 * I));
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  // the peaks of |angle| between zero crossings
  std::vector<double> peak_t, peak_a;
  double best = 0, best_t = 0, last = 0, farthest = 0;
  const Vec3 pivot(0.5, 0.13, 0);
  while (sim.time() < 12 - 1e-12) {
    sim.step();
    const double angle = 2 * std::atan2(b.state.orientation.z(), b.state.orientation.w());
    farthest = std::max(farthest, std::abs((b.state.position - pivot).norm() - 0.67));
    if (last != 0 && angle * last < 0) {
      peak_t.push_back(best_t), peak_a.push_back(best);
      best = 0;
    }
    if (std::abs(angle) > std::abs(best)) best = angle, best_t = sim.time();
    last = angle;
  }
  REQUIRE(peak_a.size() >= 5);
  const double measured_wd = std::numbers::pi * (peak_a.size() - 1) / (peak_t.back() - peak_t.front());
  double worst = 0;
  for (std::size_t k = 2; k < peak_a.size(); ++k) {
    const double delta = std::log(std::abs(peak_a[k - 2] / peak_a[k]));
    worst = std::max(worst, std::abs(delta / std::sqrt(4 * std::numbers::pi * std::numbers::pi + delta * delta) / zeta - 1));
  }
  INFO(peak_a.size() << " peaks; damped frequency " << measured_wd << " rad/s against " << wd
                     << "; damping ratio per cycle within " << 100 * worst << " % of " << zeta
                     << "; the hinge held the centre within " << farthest << " m of its 0.67 m arm");
  CHECK(measured_wd == Approx(wd).epsilon(0.01));
  CHECK(worst < 0.01);
  CHECK(farthest < 1e-3);
  CHECK(std::abs(peak_a.front()) == Approx(0.27925268).epsilon(0.01));
}

TEST_CASE("joint keys are validated with file, line and key", "[joints][scene]") {
  const std::string head = "name: j\ndimension: 2\nfluid: { model: isph, spacing: 0.01 }\ntime: { end: 0.1 }\n"
                           "tank: { size: [0.6, 0.5] }\nwater:\n  - box: { min: [0, 0], max: [0.6, 0.2] }\nbodies:\n";
  auto error_of = [&](const std::string& body) { return testing::scene_error(head + body, "j.yaml"); };
  CHECK_THAT(error_of("  - { name: b, shape: { circle: 0.03 }, density: 500, position: [0.3, 0.3], joint: { kind: weld } }\n"),
             Catch::Contains("j.yaml:9:") && Catch::Contains("bodies[0].joint.kind: expected one of: hinge"));
  CHECK_THAT(error_of("  - { name: b, shape: { circle: 0.03 }, density: 500, position: [0.3, 0.3], joint: { kind: hinge } }\n"),
             Catch::Contains("bodies[0].joint.pivot: required key is missing"));
  CHECK_THAT(error_of("  - { name: b, shape: { circle: 0.03 }, density: 500, position: [0.3, 0.3], "
                      "joint: { kind: hinge, pivot: [0.3, 0.1], stiffness: -1 } }\n"),
             Catch::Contains("bodies[0].joint.stiffness: expected the torsional spring's stiffness (N m/rad) in [0, inf]"));
  CHECK_THAT(error_of("  - { name: b, shape: { circle: 0.03 }, density: 500, position: [0.3, 0.3], coupling: koshizuka-oka, "
                      "joint: { kind: hinge, pivot: [0.3, 0.1] } }\n"),
             Catch::Contains("bodies[0].joint: a joint is a Bullet constraint"));
  const Scene s = load_scene_text(head + "  - { name: b, shape: { circle: 0.03 }, density: 500, position: [0.3, 0.3], "
                                         "joint: { kind: hinge, pivot: [0.3, 0.1], stiffness: 5, damping: 0.1 } }\n", "j.yaml");
  CHECK(to_yaml(load_scene_text(to_yaml(s), "again.yaml")) == to_yaml(s));
}
