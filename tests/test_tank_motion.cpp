// Moving tanks (fluid/tank_motion.hpp): the spline of a motion table, the walls' kinematics, the scene
// keys, and water sloshing in a tank under forced sway against linear theory.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "cubic_spline.hpp"
#include "scene.hpp"
#include "scene_error.hpp"
#include "simulation.hpp"
#include "tank_motion.hpp"

using namespace flotsam;

TEST_CASE("a natural cubic spline interpolates a smooth motion with its rates", "[tank_motion]") {
  std::vector<double> t, y;
  const double pi = std::numbers::pi;
  for (int k = 0; k <= 400; ++k) t.push_back(2 * pi * k / 400), y.push_back(std::sin(t.back()));
  const CubicSpline s(t, y);
  double worst_v = 0, worst_s = 0, worst_c = 0;
  for (double x = 0.013; x < 2 * pi; x += 0.0371) {
    double v, sl, c;
    s.evaluate(x, v, sl, c);
    worst_v = std::max(worst_v, std::abs(v - std::sin(x)));
    worst_s = std::max(worst_s, std::abs(sl - std::cos(x)));
    worst_c = std::max(worst_c, std::abs(c + std::sin(x)));
  }
  INFO("largest errors: value " << worst_v << ", slope " << worst_s << ", curvature " << worst_c);
  CHECK(worst_v < 1e-7);  // h = 0.0157: h^4 / 384 = 1.6e-10 inside, the natural ends cost more
  CHECK(worst_s < 1e-5);
  CHECK(worst_c < 1e-3);
  // a straight line is reproduced exactly, with zero curvature
  const CubicSpline line({0, 1, 3}, {1, 3, 7});
  double v, sl, c;
  line.evaluate(2.2, v, sl, c);
  CHECK(v == Approx(5.4).epsilon(1e-14));
  CHECK(sl == Approx(2.0).epsilon(1e-14));
  CHECK(std::abs(c) < 1e-14);
}

namespace {
// A few wall particles of a 2D tank and their rest positions.
Particles<2> some_walls() {
  Particles<2> p;
  for (const auto& x : {Vec<2>(0, 0), Vec<2>(0.3, -0.02), Vec<2>(0.61, 0.4), Vec<2>(-0.01, 0.25)}) {
    p.add(x, ParticleKind::wall, Vec<2>::Zero(), Vec<2>(1, 0));
    p.set_local(p.size() - 1, x, Vec<2>(1, 0));
  }
  p.add(Vec<2>(0.2, 0.1), ParticleKind::water);  // water is not the walls' to move
  return p;
}

// The walls' velocity and acceleration are the time derivatives of their positions (central differences).
void check_kinematics(const TankMotion<2>& motion) {
  Particles<2> p = some_walls(), before = p, after = p;
  const double t = 0.37, h = 1e-4;
  motion.place_walls(p, t, t);
  motion.place_walls(before, t - h, t - h);
  motion.place_walls(after, t + h, t + h);
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Vec<2> v = (after.position[i] - before.position[i]) / (2 * h);
    const Vec<2> a = (after.position[i] - 2 * p.position[i] + before.position[i]) / (h * h);
    CHECK((p.velocity[i] - v).norm() < 1e-6);
    CHECK((p.acceleration[i] - a).norm() < 1e-4);
    CHECK((motion.frame(t).to_rest(p.position[i]) - p.local_of(i)).norm() < 1e-14);
  }
  CHECK(p.position.back() == Vec<2>(0.2, 0.1));
}
}  // namespace

TEST_CASE("a harmonic translation moves the walls with its velocity and acceleration", "[tank_motion]") {
  const auto m = TankMotion<2>::harmonic_translation(Vec<2>(3, 4), 0.01, 7.3996);
  check_kinematics(m);
  Particles<2> p = some_walls();
  m.place_walls(p, 0.2, 0.2);
  const double s = std::sin(7.3996 * 0.2);
  CHECK((p.position[0] - 0.01 * s * Vec<2>(0.6, 0.8)).norm() < 1e-15);
}

TEST_CASE("a harmonic rotation about a pivot turns the walls, their normals, with the centripetal term",
          "[tank_motion]") {
  const auto m = TankMotion<2>::harmonic_rotation(Vec<2>(0.17, -0.67), Eigen::Vector3d::UnitZ(), 0.28, 2.1);
  check_kinematics(m);
  Particles<2> p = some_walls();
  m.place_walls(p, 0.5, 0.5);
  const double theta = 0.28 * std::sin(2.1 * 0.5);
  CHECK(p.normal[0].x() == Approx(std::cos(theta)));
  CHECK(p.normal[0].y() == Approx(std::sin(theta)));
}

namespace {
std::string write_table(const std::string& name, const std::string& text) {
  const std::string path = std::string(FLOTSAM_BINARY_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

const char* tank_scene = R"(name: moving
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.5 }
tank: { size: [0.3, 0.2], motion: MOTION }
water:
  - box: { min: [0, 0], max: [0.3, 0.1] }
)";

std::string with_motion(const std::string& motion) {
  std::string s = tank_scene;
  s.replace(s.find("MOTION"), 6, motion);
  return s;
}

std::string error_of(const std::string& text) { return testing::scene_error(text, "moving.yaml"); }
}  // namespace

TEST_CASE("a rotation read from a table turns the tank as the table says", "[tank_motion]") {
  std::string csv = "# theta = 0.1 sin(2 t)\ntime,angle\n";
  std::ostringstream rows;
  rows.precision(17);
  for (int k = 0; k <= 120; ++k) rows << 0.005 * k << "," << 0.1 * std::sin(2 * 0.005 * k) << "\n";
  csv += rows.str();
  const std::string path = write_table("rotation_table.csv", csv);
  Simulation<2> sim(load_scene_text(
      with_motion("{ kind: table, quantity: rotation, pivot: [0.15, -0.3], file: " + path + " }"), "moving.yaml"));
  sim.run(nullptr, {}, 0.3725);  // between two rows of the table
  const auto frame = TankMotion<2>::harmonic_rotation(Vec<2>(0.15, -0.3), Eigen::Vector3d::UnitZ(), 0.1, 2.0)
                         .frame(sim.time());
  // a wall particle sits where the table's angle puts it
  const auto& p = sim.particles();
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::wall) worst = std::max(worst, (p.position[i] - frame.to_world(p.local_of(i))).norm());
  INFO("t = " << sim.time() << " s: walls within " << worst << " m of the exact turn");
  CHECK(worst < 1e-7);
}

TEST_CASE("tank motion keys are validated with file, line and key", "[tank_motion][scene]") {
  CHECK_THAT(error_of(with_motion("{ kind: shake }")),
             Catch::Contains("moving.yaml:5:") && Catch::Contains("tank.motion.kind: expected one of: harmonic_translation"));
  CHECK_THAT(error_of(with_motion("{ kind: harmonic_translation, direction: [0, 0], amplitude: 0.01, angular_frequency: 1 }")),
             Catch::Contains("tank.motion.direction: the direction is zero"));
  CHECK_THAT(error_of(with_motion("{ kind: harmonic_rotation, amplitude: 0.1, angular_frequency: 1 }")),
             Catch::Contains("tank.motion.pivot: required key is missing"));
  CHECK_THAT(error_of(with_motion("{ kind: harmonic_rotation, pivot: [0, 0], axis: [1, 0, 0], amplitude: 0.1, angular_frequency: 1 }")),
             Catch::Contains("tank.motion.axis: a 2D tank turns about z"));
  CHECK_THAT(error_of(with_motion("{ kind: harmonic_translation, direction: [1, 0], amplitude: -1, angular_frequency: 1 }")),
             Catch::Contains("tank.motion.amplitude: expected the amplitude (m) in (0, inf]"));
  // tables: the CSV's own file and line
  const std::string back = write_table("backwards.csv", "time,x,y\n0,0,0\n0.5,0.01,0\n0.4,0.02,0\n");
  CHECK_THAT(error_of(with_motion("{ kind: table, quantity: translation, file: " + back + " }")),
             Catch::Contains("tank.motion.file: " + back + ":4: time 0.4 s does not increase"));
  const std::string narrow = write_table("narrow.csv", "time,x,y\n0,0,0\n0.5,0.01\n");
  CHECK_THAT(error_of(with_motion("{ kind: table, quantity: translation, file: " + narrow + " }")),
             Catch::Contains(narrow + ":3: expected 3 numbers (time (s), x, y (m))"));
  const std::string brief = write_table("brief.csv", "time,x,y\n0,0,0\n0.3,0.01,0\n");
  CHECK_THAT(error_of(with_motion("{ kind: table, quantity: translation, file: " + brief + " }")),
             Catch::Contains("the table spans 0 to 0.3 s; it must cover the run, 0 to time.end = 0.5 s"));
  CHECK_THAT(error_of(with_motion("{ kind: table, quantity: rotation, pivot: [0, 0], file: nowhere.csv }")),
             Catch::Contains("cannot open the motion table"));
  // bodies of either coupling ride in a moving tank; damping zones cannot yet
  const std::string sway = "{ kind: harmonic_translation, direction: [1, 0], amplitude: 0.01, angular_frequency: 1 }";
  CHECK(error_of(with_motion(sway) + "bodies:\n  - { name: b, shape: { circle: 0.03 }, density: 500, position: [0.15, 0.1] }\n") == "");
  CHECK(error_of(with_motion(sway) + "bodies:\n  - { name: b, shape: { circle: 0.03 }, density: 500, position: [0.15, 0.1], "
                                     "coupling: koshizuka-oka }\n") == "");
  CHECK_THAT(error_of(with_motion(sway) + "damping_zones:\n  - { start: [0.1, 0], end: [0, 0], rate: 10 }\n"),
             Catch::Contains("tank.motion: damping zones stand still in space"));
  // the resolved scene reads back to itself
  const Scene s = load_scene_text(with_motion(sway), "moving.yaml");
  CHECK(to_yaml(load_scene_text(to_yaml(s), "again.yaml")) == to_yaml(s));
}

// A tank rolling through 0.2 rad about a pivot 0.5 m below it moves its walls by up to 0.14 m, far more
// than the margin of wall layers around the rest domain: the domain check is in the tank's frame, so the
// run goes on, and the water stays inside the tank, short of the walls' first row of particles (dx/2
// beyond the face). Measured: at 0.5 s, at the largest tilt while the tank decelerates fastest, one water
// particle is 1.0 mm beyond the right wall's face near the floor (under the 0.01 m sway of the test below
// the water stays 2.3 mm inside the faces over 4 s): the walls of a fast-turning tank hold the water
// less tightly than a standing one's; docs/validation.md.
TEST_CASE("water in a rolling tank stays in it, and the run does not stop", "[tank_motion]") {
  Simulation<2> sim(load_scene_text(
      with_motion("{ kind: harmonic_rotation, pivot: [0.15, -0.5], amplitude: 0.2, angular_frequency: 3 }"),
      "moving.yaml"));
  REQUIRE_NOTHROW(sim.run(nullptr));
  const auto frame = TankMotion<2>::harmonic_rotation(Vec<2>(0.15, -0.5), Eigen::Vector3d::UnitZ(), 0.2, 3.0).frame(0.5);
  const auto& p = sim.particles();
  double outside = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::water) continue;
    const Vec<2> x = frame.to_rest(p.position[i]);
    outside = std::max({outside, -x.x(), x.x() - 0.3, -x.y()});
  }
  INFO("the farthest water particle is " << outside << " m outside the tank's walls");
  CHECK(outside < 0.5 * 0.01);
}

namespace {
// Linear sloshing under forced sway x_T = A sin(w t) from rest (../shared/reference/README.md): the
// elevation at xi (from the left wall) of a tank of length L with water h deep.
double linear_sway_elevation(double xi, double t, double L, double h, double A, double w) {
  const double g = 9.81, pi = std::numbers::pi;
  double eta = 0;
  for (int n = 1; n < 200; n += 2) {
    const double k = n * pi / L, wn = std::sqrt(g * k * std::tanh(k * h)), K = 4 * L * wn * wn / (n * n * pi * pi * g);
    eta += K * A * w * (wn * std::sin(wn * t) - w * std::sin(w * t)) / (wn * wn - w * w) * std::cos(k * xi);
  }
  return eta;
}

// The 0.6 m tank with water 0.3 m deep and a water-level probe 0.05 m from each wall, moved by `motion`.
std::string sloshing_tank(double end, const std::string& motion) {
  return "name: slosh\ndimension: 2\nfluid: { model: isph, spacing: 0.01 }\ntime: { end: " + std::to_string(end) +
         " }\ntank: { size: [0.6, 0.5], motion: " + motion +
         " }\nwater:\n  - box: { min: [0, 0], max: [0.6, 0.3] }\nprobes:\n"
         "  - { name: left, kind: water_level, position: [0.05, 0] }\n"
         "  - { name: right, kind: water_level, position: [0.55, 0] }\n";
}
}  // namespace

// Forced sway far from resonance: a 0.6 m tank with water 0.3 m deep (first mode 6.86 rad/s) swayed at
// half that, 3.43 rad/s, by A = 0.01 m, from rest. The water level 0.05 m from each wall against the
// linear modal solution over the first 2.5 s (beyond one forcing period, where the forced and the free
// mode beat): the largest elevation within 10 % (issue 6), and the whole history within 20 % of it (RMS).
// Measured (dx = 0.01 m, 2 threads): largest elevation +5.1 % (left) and -2.3 % (right) of theory's
// 11.3 mm; RMS difference 5.4 % and 13.1 %. At dx = 0.005 m: +9.9 % and +9.0 %, RMS 6.7 % and 4.3 %.
TEST_CASE("forced sway far from resonance: the wall waves of linear theory, ISPH", "[tank_motion][validation]") {
  const std::string text = sloshing_tank(
      2.5, "{ kind: harmonic_translation, direction: [1, 0], amplitude: 0.01, angular_frequency: 3.43 }");
  Simulation<2> sim(load_scene_text(text, "sway.yaml"));
  const double xi[2] = {0.05, 0.55};
  double largest[2] = {0, 0}, largest_theory[2] = {0, 0}, square[2] = {0, 0};
  int samples = 0;
  while (sim.time() < 2.5 - 1e-12) {
    sim.step();
    for (int q = 0; q < 2; ++q) {
      const double eta = sim.probe_values()[q] - 0.3, theory = linear_sway_elevation(xi[q], sim.time(), 0.6, 0.3, 0.01, 3.43);
      largest[q] = std::max(largest[q], std::abs(eta));
      largest_theory[q] = std::max(largest_theory[q], std::abs(theory));
      square[q] += (eta - theory) * (eta - theory);
    }
    ++samples;
  }
  for (int q = 0; q < 2; ++q) {
    const double rms = std::sqrt(square[q] / samples);
    INFO((q ? "right" : "left") << ": largest elevation " << largest[q] << " m, linear theory " << largest_theory[q]
                                << " m; RMS difference " << rms << " m");
    CHECK(largest[q] == Approx(largest_theory[q]).epsilon(0.10));
    CHECK(rms < 0.2 * largest_theory[q]);
  }
}

// The first sloshing mode of a tank left to slosh freely: the 0.6 m tank with water 0.3 m deep is pushed
// by one smooth pulse, d = A (1 - cos(2 pi t / T)) / 2 for one linear period T = 2 pi / w_1 (A = 0.01 m),
// then stands still. The period of the free slosh, from the zero crossings of the difference of the two
// wall probes (odd modes only) over the first two periods after the pulse, against linear theory,
// w_1^2 = g k tanh(k h), k = pi / L: within 3 % (issue 6). Measured (1 thread, two builds): 0.9055 and
// 0.9064 s against 0.9154 s (-1.0 %), the wall-to-wall difference up to 40 mm.
TEST_CASE("the first sloshing mode of a free-oscillating tank has the period of linear theory", "[tank_motion][validation]") {
  const double pi = std::numbers::pi, L = 0.6, h = 0.3, k = pi / L, w1 = std::sqrt(9.81 * k * std::tanh(k * h));
  const double T = 2 * pi / w1, end = 5 * T;
  std::ostringstream rows;
  rows.precision(17);
  rows << "time,x,y\n";
  for (int s = 0; s <= 440; ++s) {  // a little beyond the end: the scene's time.end is rounded
    const double t = end * s / 400;
    rows << t << "," << (t < T ? 0.005 * (1 - std::cos(2 * pi * t / T)) : 0.0) << ",0\n";
  }
  const std::string path = write_table("pulse.csv", rows.str());
  const std::string text = sloshing_tank(end, "{ kind: table, quantity: translation, file: " + path + " }");
  Simulation<2> sim(load_scene_text(text, "free.yaml"));
  // Zero crossings both ways, each counted once the difference has been 3 mm on the other side since the
  // last one (the probes' levels are noisy at the millimetre scale): half periods, over the first two
  // periods after the pulse. The slosh decays, and the later crossings shift with the round-off: from
  // all the upward ones two realisations gave 0.904 and 0.943 s, from the first five crossings both
  // 0.906 s.
  std::vector<double> crossings;
  double last = 0, last_t = 0, largest = 0;
  int side = 0;  // -1 or +1 once the difference has been beyond 3 mm that way
  while (sim.time() < end - 1e-12) {
    sim.step();
    const double odd = sim.probe_values()[0] - sim.probe_values()[1];
    if (sim.time() > T) {
      largest = std::max(largest, std::abs(odd));
      if (side < 0 && last < 0 && odd >= 0) crossings.push_back(last_t + (sim.time() - last_t) * (-last) / (odd - last)), side = 0;
      if (side > 0 && last > 0 && odd <= 0) crossings.push_back(last_t + (sim.time() - last_t) * last / (last - odd)), side = 0;
      if (odd < -0.003) side = -1;
      if (odd > 0.003) side = 1;
    }
    last = odd, last_t = sim.time();
  }
  REQUIRE(crossings.size() >= 5);
  const double period = (crossings[4] - crossings[0]) / 2;
  std::ostringstream at;
  for (double c : crossings) at << " " << c;
  INFO("crossings at" << at.str() << " s");
  INFO(crossings.size() << " crossings; free period " << period << " s, linear theory " << T
                        << " s; largest left - right difference " << largest << " m");
  CHECK(period == Approx(T).epsilon(0.03));
  CHECK(largest > 0.005);  // it does slosh: the pulse is no small push
}

// A heavy box on the floor of a swayed tank rides with it: Bullet's tank walls are kinematic and move with
// the tank, so friction (0.5) carries the box; the floor's largest acceleration, A w^2 = 0.29 m/s^2, is far
// below mu g. Measured: it strays 0.45 mm from its place on the floor; with the Bullet walls left standing
// (the move_tank call taken out) it stayed behind by 20.0 mm, the whole amplitude.
TEST_CASE("a heavy body on the floor of a swayed tank rides with it (Bullet's walls move)", "[tank_motion][bodies]") {
  const char* text = R"(name: ride
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 1.0 }
tank: { size: [0.6, 0.3], motion: { kind: harmonic_translation, direction: [1, 0], amplitude: 0.02, angular_frequency: 3.8 } }
water:
  - box: { min: [0, 0], max: [0.6, 0.1] }
bodies:
  - { name: brick, shape: { rectangle: [0.1, 0.04] }, density: 3000, position: [0.3, 0.02] }
)";
  Simulation<2> sim(load_scene_text(text, "ride.yaml"));
  REQUIRE(sim.bodies()->has_bullet());
  const auto& brick = sim.bodies()->bodies()[0];
  double behind = 0, lowest = 1;
  while (sim.time() < 1.0 - 1e-12) {
    sim.step();
    const double tank_x = 0.02 * std::sin(3.8 * sim.time());
    behind = std::max(behind, std::abs(brick.state.position.x() - (0.3 + tank_x)));
    lowest = std::min(lowest, brick.state.position.y());
  }
  INFO("the brick strays at most " << behind << " m from its place on the moving floor; lowest centre " << lowest << " m");
  CHECK(behind < 0.004);
  CHECK(lowest > 0.02 - 0.002);  // on the floor, not through it
}

// In 3D a tank turns about any axis: the walls' velocity and acceleration are still the time derivatives
// of their positions, and the normals turn with them.
TEST_CASE("a 3D tank rolling about a tilted axis moves its walls consistently", "[tank_motion]") {
  const auto m = TankMotion<3>::harmonic_rotation(Vec<3>(0.2, 0.1, -0.4), Eigen::Vector3d(1, 2, 0.5), 0.3, 2.5);
  Particles<3> p;
  for (const auto& x : {Vec<3>(0, 0, 0), Vec<3>(0.4, 0.3, 0.1), Vec<3>(-0.01, 0.2, 0.35)}) {
    p.add(x, ParticleKind::wall, Vec<3>::Zero(), Vec<3>(0, 0, 1));
    p.set_local(p.size() - 1, x, Vec<3>(0, 0, 1));
  }
  Particles<3> before = p, after = p;
  const double t = 0.61, h = 1e-4;
  m.place_walls(p, t, t);
  m.place_walls(before, t - h, t - h);
  m.place_walls(after, t + h, t + h);
  const auto frame = m.frame(t);
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK((p.velocity[i] - (after.position[i] - before.position[i]) / (2 * h)).norm() < 1e-6);
    CHECK((p.acceleration[i] - (after.position[i] - 2 * p.position[i] + before.position[i]) / (h * h)).norm() < 1e-4);
    CHECK((frame.to_rest(p.position[i]) - p.local_of(i)).norm() < 1e-14);
    CHECK((p.normal[i] - frame.R * Vec<3>(0, 0, 1)).norm() < 1e-14);
  }
}

// A table may start the tank turned (the sloshing absorber is released from 16 degrees): the water is then
// the turned tank's lattice cut level by the world's water box. A tank held at 0.1 rad: its surface is
// level across the tank and stays so over 0.5 s. The cut leaves a staircase of particles along the surface,
// and the ISPH surface's known noise (docs/validation.md) then grows from it: measured mean speed 0.011 m/s
// at 0.25 s, 0.013 at 0.5 s, 0.040 at 1.5 s (largest 0.35 m/s), where the same tank held at rest stays
// below 3e-4 m/s. The test bounds the mean at 0.5 s to catch a worse start.
TEST_CASE("a tank that starts turned holds still water with a level surface", "[tank_motion]") {
  const std::string held = write_table("held.csv", "time,angle\n0,0.1\n1,0.1\n");
  const std::string text = "name: turned\ndimension: 2\nfluid: { model: isph, spacing: 0.01 }\ntime: { end: 0.5 }\n"
                           "tank: { size: [0.4, 0.3], motion: { kind: table, quantity: rotation, pivot: [0.2, 0], file: " +
                           held + " } }\nwater:\n  - box: { min: [-0.1, -0.1], max: [0.5, 0.12] }\n";
  Simulation<2> sim(load_scene_text(text, "turned.yaml"));
  const auto& p = sim.particles();
  const std::size_t water = p.count(ParticleKind::water);
  sim.run(nullptr);
  double fastest = 0, mean = 0, top_left = -1, top_right = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::water) continue;
    fastest = std::max(fastest, p.velocity[i].norm());
    mean += p.velocity[i].norm() / static_cast<double>(water);
    const double x = p.position[i].x();
    if (x > 0.08 && x < 0.12) top_left = std::max(top_left, p.position[i].y());
    if (x > 0.28 && x < 0.32) top_right = std::max(top_right, p.position[i].y());
  }
  INFO(water << " water particles; after 0.5 s mean speed " << mean << " m/s, fastest " << fastest
             << " m/s; surface at x = 0.1 m: " << top_left
             << " m, at x = 0.3 m: " << top_right << " m");
  CHECK(mean < 0.02);
  CHECK(fastest < 0.3);
  CHECK(std::abs(top_left - top_right) < 0.01);  // level within a spacing (the tank's floor drops 0.02 m)
  CHECK(top_left == Approx(0.115).margin(0.01));
}
