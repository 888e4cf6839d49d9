// The bullet coupling of a free body under ISPH: a Bullet body filled with particles that the projection
// solves as fluid of the body's density; their change over the step, beyond gravity, is the water's force
// on the body, which Bullet integrates with its contacts (bodies/rigid_bodies.hpp, docs/coupling.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "rigid_body_cases.hpp"
#include "scene.hpp"
#include "simulation.hpp"

using namespace flotsam;

TEST_CASE("release from rest of a heavy circle, solved in the projection", "[bodies][projected][validation]") { cases::check_release(1.5, "bullet", 0.02); }  // measured 0.7 %
TEST_CASE("release from rest of a light circle, solved in the projection", "[bodies][projected][validation]") { cases::check_release(0.5, "bullet", 0.02); }  // measured 0.06 %

// The force is the volume integral of the pressure gradient over the body, the same corrected gradient
// the water takes, so a body held in still water feels its buoyancy whatever gap the water keeps from its
// particles. (The strongly coupled shell's pair sum read 23 % high on this block at dx = 1 mm:
// docs/coupling.md.) The 49 x 24 mm block of density 800 held at mid-depth in 52 mm of water, dx 2 mm;
// the mean force over 0.02-0.05 s, after the start from zero pressure.
TEST_CASE("a held block solved in the projection feels its buoyancy in still water", "[bodies][projected][validation]") {
  const char* text = R"(name: held
dimension: 2
fluid: { model: isph, spacing: 0.002 }
time: { end: 0.05 }
tank: { size: [0.2, 0.08] }
water:
  - box: { min: [0, 0], max: [0.2, 0.052] }
bodies:
  - { name: block, shape: { rectangle: [0.048, 0.024] }, density: 800, position: [0.1, 0.026], held_until: 1 }
)";
  Simulation<2> sim(load_scene_text(text, "held.yaml"));
  const auto& block = sim.bodies()->bodies()[0];
  double sum = 0, sum_x = 0;
  int n = 0;
  while (sim.time() < 0.05 - 1e-12) {
    sim.step();
    if (sim.time() < 0.02) continue;
    sum += block.force.y(), sum_x += block.force.x(), ++n;
  }
  const double buoyancy = 1000 * 9.81 * 0.048 * 0.024;
  INFO("mean force " << sum_x / n << ", " << sum / n << " N/m against the buoyancy " << buoyancy);
  CHECK(sum / n == Approx(buoyancy).epsilon(0.03));
  CHECK(std::abs(sum_x / n) < 0.01 * buoyancy);
}

// Walls and other bodies meet a rigid particle through Bullet's contacts only: a steel slab resting on the
// floor takes its weight on its contacts (through the pressure, it took none, had no friction and slid),
// less the water's lift, and stays where it is (scenes/stability/heavy_resting_2d.yaml, 1 s). With no
// water under it the water would push it down (its top's pressure, 392 N/m); with a film under it, lift
// it by its buoyancy (98.1 N/m); the pressure carried on through its particles, measured 58 N/m up.
TEST_CASE("a slab solved in the projection, resting on the floor, stands on its contacts", "[bodies][projected]") {
  Scene scene = load_scene(std::string(FLOTSAM_SOURCE_DIR) + "/scenes/stability/heavy_resting_2d.yaml");
  scene.time.end = 1.0;
  Simulation<2> sim(scene);
  const auto& slab = sim.bodies()->bodies()[0];
  const Vec3 start = slab.state.position;
  double contact = 0;
  int n = 0;
  while (sim.time() < 1.0 - 1e-12) {
    sim.step();
    if (sim.time() > 0.5) contact += slab.contact_force.y(), ++n;
  }
  const double weight = 7850 * 9.81 * 0.2 * 0.05, buoyancy = 1000 * 9.81 * 0.2 * 0.05;
  const double lift = weight - contact / n;
  INFO("contact " << contact / n << " N/m, the water's lift " << lift << " N/m against the buoyancy " << buoyancy
                  << "; moved " << (slab.state.position - start).transpose());
  CHECK(lift > 0.5 * buoyancy);
  CHECK(lift < 1.05 * buoyancy);
  CHECK((slab.state.position - start).norm() < 1e-4);
}

// Water and the body exchange momentum through the projection, as with the passive solid: the total is
// kept to the corrected gradient's accuracy (the blob of tests/test_bodies.cpp, 0.1 s).
// (measured 0.69 % in 0.1 s on 2 threads, as the passive solid's, the same projection; 1.01 % on 1 thread)
TEST_CASE("water and a body solved in the projection keep their total momentum to the gradient's accuracy", "[bodies][projected]") {
  cases::check_momentum("bullet", 0.02);
}

// Under WCSPH a bullet body is the shell, and so is a jointed one or one with a structure under ISPH; the
// free one is filled; bullet-shell asks for the shell.
TEST_CASE("which bullet bodies are solved in the projection", "[bodies][projected]") {
  const std::string head = "name: x\ndimension: 2\nfluid: { model: FLUID, spacing: 0.02 }\ntime: { end: 0.1 }\n"
                           "tank: { size: [0.6, 0.5] }\nwater:\n  - box: { min: [0, 0], max: [0.6, 0.3] }\nbodies:\n";
  auto kinds = [&](const std::string& fluid, const std::string& extra) {
    std::string s = head;
    s.replace(s.find("FLUID"), 5, fluid);
    Simulation<2> sim(load_scene_text(s + "  - { name: b, shape: { circle: 0.06 }, density: 500, position: [0.3, 0.3]" + extra + " }\n", "k.yaml"));
    const auto& p = sim.particles();
    return std::pair{p.count(ParticleKind::rigid), p.count(ParticleKind::boundary)};
  };
  CHECK(kinds("isph", "").first > 0);
  CHECK(kinds("isph", "").second == 0);
  CHECK(kinds("isph", ", coupling: bullet-shell").first == 0);
  CHECK(kinds("isph", ", joint: { kind: hinge, pivot: [0.3, 0.4] }").first == 0);
  CHECK(kinds("isph", ", structure: { mass: 2, center_of_mass: [0, 0.1] }").first == 0);
  CHECK(kinds("wcsph", "").first == 0);
  CHECK(kinds("wcsph", "").second > 0);
}

// Issue 33's debris stack in 2D (scenes/debris_stack_2d.yaml at dx 0.03 m, to 1.2 s): the flow arrives at
// about 0.65 s and pushes the bottom square out; the two above fall, the top one from 0.375 m to the bed
// (measured 0.104-0.114 m at 1.2 s over threads and tolerances, 0.087-0.106 m at dx 0.015 m, where the
// strongly coupled shell slides the three together and the top one stays at 0.375 m: docs/validation.md).
TEST_CASE("a stack of three squares hit by a flood topples", "[bodies][projected][validation]") {
  Scene scene = load_scene(std::string(FLOTSAM_SOURCE_DIR) + "/scenes/debris_stack_2d.yaml");
  scene.fluid.spacing = 0.03;
  scene.time.end = 1.2;
  Simulation<2> sim(scene);
  sim.run(nullptr);
  const auto& top = sim.bodies()->bodies()[2];
  INFO("the top square's centre at 1.2 s: " << top.state.position.transpose());
  CHECK(top.state.position.y() < 0.16);
}

// A box twenty times as dense as water, dropped from the surface, lands on the floor at 1.7 m/s and stays
// (scenes/stability/density_ratio_2d.yaml). The water squeezed out from under it is in a gap between two
// solids; counted as compressed, the density term stored the squeeze and threw the box back at 1.77 m/s,
// 0.15 m up (docs/methods.md). Measured: at most 1.7 mm above its resting height, at most 0.13 m/s up.
TEST_CASE("a box twenty times as dense as water lands on the floor and stays there", "[bodies][projected][stability]") {
  Scene scene = load_scene(std::string(FLOTSAM_SOURCE_DIR) + "/scenes/stability/density_ratio_2d.yaml");
  scene.bodies[0].density = 20000;
  scene.time.end = 0.45;
  Simulation<2> sim(scene);
  const auto& box = sim.bodies()->bodies()[0];
  double landing = 0, highest = 0, rising = 0;
  while (sim.time() < scene.time.end - 1e-12) {
    sim.step();
    const double y = box.state.position.y(), v = box.state.velocity.y();
    if (landing == 0 && y < 0.052) landing = sim.time();
    if (landing > 0) highest = std::max(highest, y), rising = std::max(rising, v);
  }
  INFO("landed at " << landing << " s; afterwards its centre at most " << highest << " m (0.05 at rest), rising at most "
                    << rising << " m/s");
  CHECK(landing > 0);
  CHECK(highest < 0.055);
  CHECK(rising < 0.3);
}
