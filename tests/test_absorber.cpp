// The tuned sloshing absorber of seed 001 (issue 6): a container body on a structure, hinged with a
// spring and a damper, water standing in it; a stop holds it; the fixed joint.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "scene.hpp"
#include "scene_error.hpp"
#include "simulation.hpp"

using namespace flotsam;

namespace {
constexpr double pi = std::numbers::pi;

// scenes/tld_fsi_empty.yaml on a coarser spacing (walls of 3 spacings), released from `angle` (rad)
Scene empty_structure(double angle, double end) {
  const double floor = 0.67 + 0.0099;  // the inner floor above the pivot, walls 0.0099 m thick
  return load_scene(FLOTSAM_SOURCE_DIR "/scenes/tld_fsi_empty.yaml",
                    {"fluid.spacing=0.0033", "bodies.0.shape.container.wall=0.0099",
                     "bodies.0.structure.center_of_mass=[0, " + std::to_string(0.335 - floor) + "]",
                     "bodies.0.orientation=" + std::to_string(-angle),
                     "bodies.0.position=[" + std::to_string(floor * std::sin(angle)) + ", " +
                         std::to_string(floor * std::cos(angle)) + "]",
                     "time.end=" + std::to_string(end), "output.file="});
}

struct Swing {
  std::vector<double> peak_t, peak_a;
};

// The peaks of |angle| between zero crossings of a history sampled by `advance` until `end`.
Swing peaks(const std::function<double()>& advance, const std::function<double()>& clock, double end) {
  Swing s;
  double best = 0, best_t = 0, last = 0;
  while (clock() < end - 1e-12) {
    const double angle = advance();
    if (last != 0 && angle * last < 0) {
      s.peak_t.push_back(best_t), s.peak_a.push_back(best);
      best = 0;
    }
    if (std::abs(angle) > std::abs(best)) best = angle, best_t = clock();
    last = angle;
  }
  return s;
}

double damped_frequency(const Swing& s) {
  return pi * (s.peak_a.size() - 1) / (s.peak_t.back() - s.peak_t.front());
}
}  // namespace

// The mass properties that the scene's keys give: the container's walls and the structure, 16.6 kg and
// 3.2 kg m^2 about the pivot, the centre 0.3684 m above it (tools/tld_structure.py prints the same).
TEST_CASE("a container with a structure has the structure's mass, centre and inertia", "[absorber][bodies]") {
  Simulation<2> sim(load_scene(FLOTSAM_SOURCE_DIR "/scenes/tld_fsi_empty.yaml", {"time.end=0.01", "output.file="}));
  const auto& b = sim.bodies()->bodies()[0];
  const double l = b.state.position.norm();  // from the pivot at the origin
  CHECK(b.mass == Approx(16.6).epsilon(1e-12));
  CHECK(l == Approx(0.3684).epsilon(1e-3));
  CHECK(b.inertia.z() + b.mass * l * l == Approx(3.2).epsilon(1e-5));  // the keys carry 6 digits
  // turned by 16 degrees about the pivot, the centre is on the arm
  CHECK(std::atan2(-b.state.position.x(), b.state.position.y()) == Approx(-0.27925268).epsilon(1e-5));
}

// The empty structure is the inverted pendulum I theta'' + c theta' + k theta - M g l sin(theta) = 0:
// released from 1 degree, the damped oscillator of its linear constants within 1 % in frequency and in the
// damping ratio of every cycle (issue 6); released from the paper's 16 degrees, the swing of the nonlinear
// equation (RK4), peaks within 1 %.
// Measured (spacing 0.0033 m): 1 degree, 12 s: frequency +0.02 % of the linear oscillator's, damping
// ratio per cycle within 0.04 %; 16 degrees, 22 s: frequency +0.009 % of the nonlinear equation's, peaks
// within 0.001 % of the release angle.
TEST_CASE("the absorber's empty structure is the damped inverted pendulum of its constants", "[absorber][joints][validation]") {
  const Scene base = empty_structure(0.0, 1.0);
  const auto& joint = base.bodies[0].joint;
  const double k = joint.stiffness, c = joint.damping, g = 9.81;
  for (const double theta0 : {pi / 180, 0.27925268}) {
    const double end = theta0 < 0.1 ? 12.0 : 22.0;
    Simulation<2> sim(empty_structure(theta0, end));
    const auto& b = sim.bodies()->bodies()[0];
    const double M = b.mass, l = b.state.position.norm(), I = b.inertia.z() + M * l * l;
    const Swing s = peaks(
        [&] {
          sim.step();
          return 2 * std::atan2(b.state.orientation.z(), b.state.orientation.w());
        },
        [&] { return sim.time(); }, end);
    REQUIRE(s.peak_a.size() >= 6);
    // the nonlinear equation by RK4, the same peaks
    double th = -theta0, w = 0, t = 0;
    const double h = 1e-4;
    auto f = [&](double a, double v) { return (-c * v - k * a + M * g * l * std::sin(a)) / I; };
    const Swing ode = peaks(
        [&] {
          const double k1 = f(th, w), v1 = w;
          const double k2 = f(th + h / 2 * v1, w + h / 2 * k1), v2 = w + h / 2 * k1;
          const double k3 = f(th + h / 2 * v2, w + h / 2 * k2), v3 = w + h / 2 * k2;
          const double k4 = f(th + h * v3, w + h * k3), v4 = w + h * k3;
          th += h / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
          w += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
          t += h;
          return th;
        },
        [&] { return t; }, end);
    const double wn = std::sqrt((k - M * g * l) / I), zeta = c / (2 * std::sqrt((k - M * g * l) * I));
    const double wd = wn * std::sqrt(1 - zeta * zeta);
    double worst_zeta = 0, worst_peak = 0;
    for (std::size_t i = 2; i < s.peak_a.size(); ++i) {
      const double delta = std::log(std::abs(s.peak_a[i - 2] / s.peak_a[i]));
      worst_zeta = std::max(worst_zeta, std::abs(delta / std::sqrt(4 * pi * pi + delta * delta) / zeta - 1));
    }
    for (std::size_t i = 0; i < std::min(s.peak_a.size(), ode.peak_a.size()); ++i)
      worst_peak = std::max(worst_peak, std::abs(s.peak_a[i] - ode.peak_a[i]) / theta0);
    INFO("released from " << theta0 * 180 / pi << " deg: " << s.peak_a.size() << " peaks; damped frequency "
                          << damped_frequency(s) << " rad/s, linear " << wd << ", nonlinear " << damped_frequency(ode)
                          << "; damping ratio per cycle within " << 100 * worst_zeta << " % of " << zeta
                          << "; peaks within " << 100 * worst_peak << " % of the release angle of the nonlinear swing's");
    CHECK(damped_frequency(s) == Approx(damped_frequency(ode)).epsilon(0.01));
    CHECK(worst_peak < 0.01);
    if (theta0 < 0.1) {  // small: the linear damped oscillator
      CHECK(damped_frequency(s) == Approx(wd).epsilon(0.01));
      CHECK(worst_zeta < 0.01);
    }
  }
}

// Water in a tilted container: as much as the upright one holds at that depth, below a level surface,
// inside the cavity.
TEST_CASE("water stands level in a tilted container", "[absorber][bodies]") {
  Scene s = load_scene(FLOTSAM_SOURCE_DIR "/scenes/tld_fsi_22mm.yaml",
                       {"fluid.spacing=0.0022", "bodies.0.shape.container.wall=0.0066", "time.end=0.1", "output.file="});
  Simulation<2> sim(s);
  const auto& p = sim.particles();
  const auto& b = sim.bodies()->bodies()[0];
  const Vec<2> cavity = dynamic_cast<const ContainerShape<2>&>(*b.shape.shape).inner_half();
  std::size_t water = 0;
  double lo = 1e9, hi = -1e9, top_row = -1e9;
  const Eigen::Quaterniond to_body = b.state.orientation.conjugate();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::water) continue;
    ++water;
    const Vec3 q = to_body * (Vec3(p.position[i].x(), p.position[i].y(), 0) - b.state.position);
    const Vec<2> shape = Vec<2>(q.x(), q.y()) + b.shape.centre_of_mass;  // the container's own frame
    lo = std::min(lo, std::abs(shape.x()) - cavity.x());
    hi = std::max(hi, p.position[i].y());
    top_row = std::max(top_row, -shape.y());
  }
  const std::size_t expected = static_cast<std::size_t>(std::floor(0.3399 / 0.0022 + 1e-9)) * 10;  // 22 mm: 10 rows
  CHECK(water == expected);
  CHECK(lo < -0.0011 + 1e-9);      // every particle at least dx/2 inside the side walls
  CHECK(top_row < -0.0011 + 1e-9);  // and above the floor
  // the surface is level: the highest particle is within a spacing of the level that holds that much
  // water (a wedge in the corner: its height d with d^2 / (2 sin cos) = the water's area)
  const Vec3 corner = b.state.position + b.state.orientation * Vec3(cavity.x() - b.shape.centre_of_mass.x(), -b.shape.centre_of_mass.y(), 0);
  const double area = expected * 0.0022 * 0.0022, a = 0.27925268;
  CHECK(hi == Approx(corner.y() + std::sqrt(2 * area * std::sin(a) * std::cos(a))).margin(0.0022));
}

// At 16 degrees with 5.5 mm of water the spring's torque (20.3 N m) beats the structure's weight's
// (16.5 N m) and the water's (about 1.3 N m): released, the container swings back, anticlockwise.
TEST_CASE("a stop holds the container until it lets go", "[absorber][bodies]") {
  Simulation<2> sim(load_scene(FLOTSAM_SOURCE_DIR "/scenes/tld_fsi_5_5mm.yaml",
                               {"bodies.0.held_until=0.05", "time.end=0.1", "output.file="}));
  const auto& b = sim.bodies()->bodies()[0];
  const Vec3 start = b.state.position;
  while (sim.time() < 0.05 - 1e-9) sim.step();
  CHECK((b.state.position - start).norm() < 1e-12);
  CHECK(b.state.angular_velocity.norm() == 0);
  while (sim.time() < 0.1 - 1e-9) sim.step();
  INFO("angular velocity 0.05 s after the release: " << b.state.angular_velocity.z() << " rad/s");
  CHECK(b.state.angular_velocity.z() > 0.02);
}

TEST_CASE("a fixed joint holds a body where it starts", "[absorber][joints]") {
  Simulation<2> sim(load_scene_text(R"(name: weld
dimension: 2
fluid: { model: isph, spacing: 0.01 }
gravity: [0, -9.81]
time: { end: 0.2, max_dt: 0.002 }
tank: { size: [1.0, 1.0], walls: [] }
water: []
bodies:
  - { name: beam, shape: { rectangle: [0.3, 0.05] }, mass: 4, position: [0.5, 0.8], orientation: 0.3, joint: { kind: fixed } }
)", "weld.yaml"));
  const auto& b = sim.bodies()->bodies()[0];
  const Vec3 start = b.state.position;
  while (sim.time() < 0.2 - 1e-9) sim.step();
  INFO("moved " << (b.state.position - start).norm() << " m");
  CHECK((b.state.position - start).norm() < 1e-4);
  CHECK(2 * std::atan2(b.state.orientation.z(), b.state.orientation.w()) == Approx(0.3).margin(1e-4));
}

TEST_CASE("container, structure, stop and container water keys are validated with file, line and key", "[absorber][scene]") {
  const std::string head = "name: c\ndimension: 2\nfluid: { model: isph, spacing: 0.002 }\ntime: { end: 0.1 }\n"
                           "tank: { size: [0.6, 0.5] }\n";
  auto error_of = [&](const std::string& rest) { return testing::scene_error(head + rest, "c.yaml"); };
  const std::string water = "water:\n  - container: { body: box, depth: 0.01 }\n";
  const std::string body = "bodies:\n  - { name: box, shape: { container: { inner: [0.2, 0.1], wall: 0.006 } }, mass: 1, position: [0.3, 0.2] }\n";
  CHECK(error_of(water + body).empty());
  CHECK_THAT(error_of(water + "bodies:\n  - { name: box, shape: { container: { inner: [0.2, 0.1], wall: 0.005 } }, mass: 1, position: [0.3, 0.2] }\n"),
             Catch::Contains("c.yaml:9:") && Catch::Contains("bodies[0].shape.container.wall: the wall is 0.005 m thick: give a whole number of spacings"));
  CHECK_THAT(error_of("water:\n  - container: { body: lid, depth: 0.01 }\n" + body),
             Catch::Contains("c.yaml:7:") && Catch::Contains("water[0].container.body: no body is named 'lid'"));
  CHECK_THAT(error_of(water + "bodies:\n  - { name: box, shape: { rectangle: [0.2, 0.1] }, mass: 1, position: [0.3, 0.2] }\n"),
             Catch::Contains("water[0].container.body: body 'box' is a rectangle, not a container"));
  CHECK_THAT(error_of("water:\n  - container: { body: box, depth: 0.2 }\n" + body),
             Catch::Contains("water[0].container.depth: 0.2 m of water is more than container 'box' holds (0.1 m high)"));
  CHECK_THAT(error_of("water:\n  - container: { depth: 0.01 }\n" + body),
             Catch::Contains("water[0].container.body: required key is missing"));
  CHECK_THAT(error_of(water + "bodies:\n  - { name: box, shape: { container: { inner: [0.2, 0.1], wall: 0.006 } }, mass: 1, position: [0.3, 0.2], "
                              "coupling: koshizuka-oka, structure: { mass: 2, center_of_mass: [0, -0.1] } }\n"),
             Catch::Contains("bodies[0].structure: a koshizuka-oka body is its particles"));
  CHECK_THAT(error_of(water + "bodies:\n  - { name: box, shape: { container: { inner: [0.2, 0.1], wall: 0.006 } }, mass: 1, position: [0.3, 0.2], "
                              "structure: { mass: 2 } }\n"),
             Catch::Contains("bodies[0].structure.center_of_mass: required key is missing"));
  CHECK_THAT(error_of(water + "bodies:\n  - { name: box, shape: { container: { inner: [0.2, 0.1], wall: 0.006 } }, mass: 1, position: [0.3, 0.2], "
                              "held_until: -1 }\n"),
             Catch::Contains("bodies[0].held_until: expected the time a stop holds the body"));
  CHECK_THAT(error_of("water: []\n"), Catch::Contains("water: no water and no bodies"));
  // 3D: the structure's centre on one of the shape's axes
  const std::string head3 = "name: c\ndimension: 3\nfluid: { model: isph, spacing: 0.01 }\ntime: { end: 0.1 }\n"
                            "tank: { size: [0.6, 0.6, 0.5] }\nwater: []\nbodies:\n";
  CHECK_THAT(testing::scene_error(head3 + "  - { name: b, shape: { box: [0.1, 0.1, 0.1] }, mass: 1, position: [0.3, 0.3, 0.3], "
                                          "structure: { mass: 1, center_of_mass: [0.1, 0.1, 0] } }\n", "c3.yaml"),
             Catch::Contains("c3.yaml:8:") &&
                 Catch::Contains("bodies[0].structure.center_of_mass: in 3D the structure's centre of mass must lie on one of the shape's axes"));
  // the keys come back from the resolved scene
  const Scene s = load_scene_text(head + water + "bodies:\n  - { name: box, shape: { container: { inner: [0.2, 0.1], wall: 0.006 } }, mass: 1, "
                                  "position: [0.3, 0.2], held_until: 0.5, structure: { mass: 2, center_of_mass: [0, -0.1], inertia: 0.01 }, "
                                  "joint: { kind: fixed } }\n", "c.yaml");
  CHECK(to_yaml(load_scene_text(to_yaml(s), "again.yaml")) == to_yaml(s));
}

// The same container in 3D: its volume is the outer box's less the cavity's, its centre of mass is
// the walls' (below the middle: the floor), and upright it holds its depth of water, inside it.
TEST_CASE("a 3D container: volume, centre of mass, and the water it holds", "[absorber][bodies]") {
  Simulation<3> sim(load_scene_text(R"(name: box3
dimension: 3
fluid: { model: isph, spacing: 0.01 }
gravity: [0, 0, -9.81]
time: { end: 0.01 }
tank: { size: [0.6, 0.4, 0.4], walls: [] }
water:
  - container: { body: tub, depth: 0.03 }
bodies:
  - { name: tub, shape: { container: { inner: [0.2, 0.1, 0.1], wall: 0.03 } }, density: 1000, position: [0.3, 0.2, 0.2] }
)", "box3.yaml"));
  const auto& b = sim.bodies()->bodies()[0];
  const double outer = 0.26 * 0.16 * 0.13, cavity = 0.2 * 0.1 * 0.1;
  CHECK(b.volume == Approx(outer - cavity).epsilon(1e-12));
  CHECK(b.mass == Approx(1000 * (outer - cavity)).epsilon(1e-12));
  // centre of mass above the inner floor (z = 0 of the shape): the outer box's minus the cavity's
  const double z = (outer * (0.13 / 2 - 0.03) - cavity * 0.05) / (outer - cavity);
  CHECK(b.state.position.z() == Approx(0.2 + z).epsilon(1e-12));
  CHECK(b.state.position.x() == Approx(0.3).epsilon(1e-12));
  std::size_t water = 0, outside = 0;
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::water) continue;
    ++water;
    const Vec<3>& x = p.position[i];
    outside += std::abs(x.x() - 0.3) > 0.1 || std::abs(x.y() - 0.2) > 0.05 || x.z() < 0.2 || x.z() > 0.23;
  }
  CHECK(water == 20 * 10 * 3);
  CHECK(outside == 0);
}
