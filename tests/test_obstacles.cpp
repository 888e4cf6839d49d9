// Fixed obstacles (issue 7): walls of particles and static Bullet shapes from one geometry; the water's
// force on them and the bodies' contact forces, as probes.
#include <catch2/catch.hpp>

#include <omp.h>

#include <string>

#include "scene.hpp"
#include "scene_error.hpp"
#include "simulation.hpp"

using namespace flotsam;

namespace {
const std::string submerged = R"(
name: obstacle-submerged
dimension: 2
fluid: {spacing: 0.01}
gravity: [0, -9.81]
time: {end: 0.5}
tank: {origin: [0, 0], size: [0.6, 0.4], walls: [left, right, bottom]}
water:
  - box: {min: [0, 0], max: [0.6, 0.3]}
obstacles:
  - {name: block, shape: {rectangle: [0.1, 0.1]}, position: [0.3, 0.12]}
probes:
  - {name: F, kind: force, obstacle: block}
output: {file: ""}
)";

// Two bodies on a plinth, in air: one resting, one sliding to a stop by friction.
const std::string plinth = R"(
name: obstacle-contact
dimension: 2
fluid: {spacing: 0.01}
gravity: [0, -9.81]
time: {end: 0.4}
tank: {origin: [0, 0], size: [1.0, 0.5], walls: [left, right, bottom]}
water: []
obstacles:
  - {name: plinth, shape: {rectangle: [0.6, 0.1]}, position: [0.5, 0.05]}
bodies:
  - {name: resting, shape: {rectangle: [0.1, 0.05]}, mass: 2, position: [0.3, 0.125]}
  - {name: sliding, shape: {rectangle: [0.1, 0.05]}, mass: 3, position: [0.6, 0.125], velocity: [1, 0], friction: 0.4}
probes:
  - {name: all, kind: contact, obstacle: plinth}
  - {name: rest, kind: contact, obstacle: plinth, body: resting}
  - {name: slide, kind: contact, obstacle: plinth, body: sliding}
output: {file: ""}
)";
}  // namespace

// A fixed block under water takes Archimedes' force, rho g V per metre of depth, upwards, and none
// sideways. Measured (dx = 0.01 m, 0.2-0.5 s): 99.1 N against 98.1 N, +1.1 % (at 4 ms steps too); sideways
// below 0.01 N.
// The water's wall condition at the block is a tank wall's: the same lattice offset gives the tank's
// hydrostatics within 0.4 % (docs/validation.md), and the block's four faces within 3 %.
TEST_CASE("a fixed obstacle under water takes Archimedes' force", "[obstacles]") {
  Simulation<2> sim(load_scene_text(submerged, "submerged.yaml"));
  const auto& block = sim.bodies()->bodies().back();
  REQUIRE(block.input.obstacle);
  CHECK(block.particles > 0);
  double fx = 0, fy = 0;
  int n = 0;
  while (sim.time() < 0.5 - 1e-12) {
    sim.step();
    if (sim.time() < 0.2) continue;
    fx += block.force.x(), fy += block.force.y(), ++n;
    // the probe reads the coupling's sum of the step before it was sampled
  }
  const double archimedes = 1000 * 9.81 * 0.1 * 0.1;
  CHECK(fy / n == Approx(archimedes).epsilon(0.04));
  CHECK(std::abs(fx / n) < 1e-3 * archimedes);
  // the obstacle does not move, and its particles neither
  CHECK(block.state.position.x() == 0.3);
  CHECK(block.state.velocity.norm() == 0);
}

// A pier standing on the floor under 0.1 m of still water is pressed down by rho g 0.1 m over its top,
// and evenly from both sides. Measured (dx = 0.02 m, 0.2-0.3 s): -59.23 N against -58.86 N, sideways
// below 0.05 N.
TEST_CASE("a fixed pier standing in still water is pressed down by the water over it", "[obstacles]") {
  const std::string text = R"(
name: pier
dimension: 2
fluid: { model: isph, spacing: 0.02 }
time: { end: 0.3 }
tank: { size: [0.6, 0.6] }
water:
  - box: { min: [0, 0], max: [0.6, 0.4] }
obstacles:
  - { name: pier, shape: { rectangle: [0.06, 0.3] }, position: [0.45, 0.15] }
output: { file: "" }
)";
  Simulation<2> sim(load_scene_text(text, "pier.yaml"));
  const auto& pier = sim.bodies()->bodies().back();
  double fx = 0, fy = 0;
  int n = 0;
  while (sim.time() < 0.3 - 1e-12) {
    sim.step();
    if (sim.time() < 0.2) continue;
    fx += pier.force.x(), fy += pier.force.y(), ++n;
  }
  const double expected = -1000 * 9.81 * 0.1 * 0.06;
  CHECK(fy / n == Approx(expected).epsilon(0.02));
  CHECK(std::abs(fx / n) < 0.01 * std::abs(expected));
}

// Bullet's contacts on a static obstacle, per body: a body at rest presses with its weight; a body
// sliding on it pulls it along with mu m g (the contact's coefficient is the product of both sides',
// the obstacle's 1 by default) until it stops, at v0 / (mu g).
TEST_CASE("an obstacle reports each body's contact force on it", "[obstacles][bodies]") {
  Simulation<2> sim(load_scene_text(plinth, "plinth.yaml"));
  const auto& bodies = sim.bodies()->bodies();
  const auto& obstacle = bodies.back();
  const double g = 9.81, stop = 1.0 / (0.4 * g);
  bool checked_sliding = false;
  while (sim.time() < 0.4 - 1e-12) {
    sim.step();
    if (sim.time() < 0.05) continue;  // settled onto the plinth
    const Vec3 rest = obstacle.contact_by_body[0], slide = obstacle.contact_by_body[1];
    // Bullet's iterative solver: within 2e-5 of the exact loads (1.5e-5 measured after the landing)
    CHECK(rest.y() == Approx(-2 * g).epsilon(1e-4));
    CHECK(std::abs(rest.x()) < 1e-6);
    CHECK(slide.y() == Approx(-3 * g).epsilon(1e-4));
    if (sim.time() < stop - 0.01) {
      CHECK(slide.x() == Approx(0.4 * 3 * g).epsilon(1e-4));  // dragged along the body's way
      checked_sliding = true;
    } else if (sim.time() > stop + 0.01) {
      CHECK(std::abs(slide.x()) < 1e-6);
      CHECK(std::abs(bodies[1].state.velocity.x()) < 1e-6);
    }
    CHECK((obstacle.contact_force - rest - slide).norm() < 1e-9);
    // as the body sees it: the opposite
    CHECK((bodies[1].contact_force + slide).norm() < 1e-6 * 3 * g);
    // the probes carry the same, three columns each: all, rest, slide
    const auto& v = sim.probe_values();
    REQUIRE(v.size() == 9);
  }
  CHECK(checked_sliding);
  CHECK(bodies[1].state.position.x() == Approx(0.6 + 1.0 * stop / 2).epsilon(0.01));
}

// 3D: a sphere dropped onto a cylindrical pier and one onto the STL pier of scenes/meshes come to rest
// on their tops, pressing with their weight.
TEST_CASE("3D obstacles: a cylinder and an STL mesh as static Bullet shapes", "[obstacles][meshes]") {
  const std::string text = R"(
name: piers
dimension: 3
fluid: {spacing: 0.02}
gravity: [0, 0, -9.81]
time: {end: 0.8}
tank: {size: [1.0, 0.5, 0.6]}
water: []
obstacles:
  - {name: round, shape: {cylinder: {radius: 0.06, length: 0.3}}, position: [0.25, 0.25, 0.15]}
  - {name: nosed, shape: {mesh: {file: )" FLOTSAM_SOURCE_DIR R"(/scenes/meshes/pier.stl}}, position: [0.7, 0.25, 0]}
bodies:
  - {name: a, shape: {sphere: 0.03}, mass: 0.5, position: [0.25, 0.25, 0.4]}
  - {name: b, shape: {sphere: 0.03}, mass: 0.7, position: [0.7, 0.25, 0.5]}
probes:
  - {name: round_contact, kind: contact, obstacle: round}
  - {name: nosed_contact, kind: contact, obstacle: nosed}
output: {file: ""}
)";
  Simulation<3> sim(load_scene_text(text, "piers.yaml"));
  sim.run(nullptr);
  const auto& bodies = sim.bodies()->bodies();
  // resting on the tops (0.3 and 0.4 m), within Bullet's margins (0.1 dx each)
  CHECK(bodies[0].state.position.z() == Approx(0.3 + 0.03).margin(0.005));
  CHECK(bodies[1].state.position.z() == Approx(0.4 + 0.03).margin(0.005));
  CHECK(bodies[0].state.velocity.norm() < 1e-3);
  CHECK(bodies[1].state.velocity.norm() < 1e-3);
  const auto& v = sim.probe_values();
  REQUIRE(v.size() == 6);
  CHECK(v[2] == Approx(-0.5 * 9.81).epsilon(1e-3));
  CHECK(v[5] == Approx(-0.7 * 9.81).epsilon(1e-3));
}

TEST_CASE("obstacle and force-probe keys are checked", "[obstacles][scene]") {
  using testing::scene_error;
  const auto error = [&](const std::vector<std::string>& set) { return scene_error(submerged, "o.yaml", set); };
  CHECK_THAT(error({"probes.0.obstacle=pier"}), Catch::Contains("probes[0].obstacle") &&
                                                    Catch::Contains("no obstacle is named 'pier'"));
  CHECK_THAT(error({"probes.0.position=[0.1, 0.1]"}), Catch::Contains("probes[0].position") && Catch::Contains("unknown key"));
  CHECK_THAT(error({"obstacles.0.shape={container: {inner: [0.1, 0.1], wall: 0.03}}"}),
             Catch::Contains("obstacles[0].shape") && Catch::Contains("a container is a body"));
  CHECK_THAT(error({"obstacles.0.position=[2, 0.1]"}), Catch::Contains("obstacles[0].position") && Catch::Contains("outside the tank"));
  CHECK_THAT(error({"obstacles.0.mass=3"}), Catch::Contains("obstacles[0].mass") && Catch::Contains("unknown key"));
  CHECK_THAT(error({"obstacles.0.shape={rectangle: [0.1, 0.01]}"}), Catch::Contains("less than two particle spacings"));
  CHECK_THAT(error({"tank.motion={kind: harmonic_translation, direction: [1, 0], amplitude: 0.01, angular_frequency: 3}"}),
             Catch::Contains("tank.motion") && Catch::Contains("obstacles stand still"));
  const std::string unknown = plinth.substr(0, plinth.find("output:")) + "  - {name: x, kind: contact, obstacle: plinth, body: nobody}\n";
  CHECK_THAT(scene_error(unknown, "p.yaml"), Catch::Contains("p.yaml:") && Catch::Contains("probes[3].body") && Catch::Contains("no body is named"));
  CHECK_THAT(scene_error(plinth, "p.yaml", {"probes.1.body=nobody"}), Catch::Contains("probes[1].body") && Catch::Contains("no body is named"));
  CHECK_THAT(scene_error(plinth, "p.yaml", {"obstacles.0.name=resting"}), Catch::Contains("obstacles[0].name") && Catch::Contains("a body's too"));
  // the resolved scene reads back to the same
  const Scene s = load_scene_text(plinth, "p.yaml");
  CHECK(to_yaml(load_scene_text(to_yaml(s), "again.yaml")) == to_yaml(s));
}

// The 2D flood (the demo) drives five light boxes into the wall, where they jam. On one thread its
// outcome is set by round-off, here the pressure tolerance: c9edf5a's code blew up at 7 of 10
// tolerances, from water through a body, water walled in between two bodies and Bullet's overlap
// correction (docs/stability.md, the 2D flood's debris jam). The first three realisations blew up on
// c9edf5a, 0.8e-6 also with an earlier form of the first fix; 0.95e-6 blew up on dc69150, with those
// three fixed, from a clump of water walled in between the stone and the wall (parted now: the water's
// collisions, fluid/particle_collisions.hpp).
TEST_CASE("the 2D flood's debris jam runs its 1.5 s", "[obstacles][bodies][stability]") {
  omp_set_num_threads(1);
  for (const std::string tolerance : {"0.8e-6", "0.9e-6", "1.1e-6", "0.95e-6"}) {
    INFO("fluid.pressure_poisson.tolerance=" << tolerance);
    Simulation<2> sim(load_scene(FLOTSAM_SOURCE_DIR "/scenes/flood_2d.yaml",
                                 {"fluid.pressure_poisson.tolerance=" + tolerance, "output.file="}));
    CHECK_NOTHROW(sim.run(nullptr));
    CHECK(sim.time() == Approx(1.5));
    CHECK(sim.energy_gain() < 0.05);  // it stops at 25 %; the demo's run rises by none
  }
}
