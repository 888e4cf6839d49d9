// A run watches its own health (Simulation::check_health): water that moves more than h in a step planned
// for time.cfl h stops the run with the step, the time, the particle and the cause; water found behind a
// wall's surface is counted and the first named (the 3D flood leaks some through its floor: not a stop
// until that is fixed, docs/stability.md).
#include <catch2/catch.hpp>

#include "scene.hpp"
#include "simulation.hpp"

using namespace flotsam;
using Catch::Matchers::Contains;

namespace {
const char* pool = R"(name: pool
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.1 }
tank: { size: [0.4, 0.4] }
water:
  - box: { min: [0, 0], max: [0.4, 0.2] }
)";
}  // namespace

// A water particle put two spacings behind the floor's surface (inside the wall's layers, within the
// domain) is found there after the next step, and named.
TEST_CASE("water behind a wall's surface is counted and the first named", "[health]") {
  Simulation<2> sim(load_scene_text(pool, "pool.yaml"));
  auto& p = sim.particles();
  std::size_t k = 0;
  while (p.kind[k] != ParticleKind::water) ++k;
  const auto id = p.id[k];
  p.position[k] = Vec<2>(0.2, -0.02);
  p.velocity[k] = Vec<2>::Zero();
  sim.step();
  const auto& w = sim.through_walls();
  CHECK(w.most == 1);
  CHECK(w.first_particle == id);
  CHECK(w.first_wall == "bottom");
  CHECK(w.first_time == Approx(sim.time()));
}

// The same pool runs clean: the checks do not fire on water at rest.
TEST_CASE("water at rest passes the health checks", "[health]") {
  Simulation<2> sim(load_scene_text(pool, "pool.yaml"));
  CHECK_NOTHROW(sim.run(nullptr));
  CHECK(sim.through_walls().most == 0);
}

// A tank shaken at 300 rad/s by 2 cm (its walls at 6 m/s) with steps of 4 ms: the step is planned for the
// water at rest, the walls throw it at 10 m/s within the step, 3 h of motion; the run stops at step 1
// naming the particle. (The time step does not take the walls' speed: the check is what catches it.)
TEST_CASE("a CFL breach stops the run with the particle and its speed", "[health]") {
  const char* shaken = R"(name: shake
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.2, max_dt: 0.004 }
tank:
  size: [0.4, 0.4]
  motion: { kind: harmonic_translation, direction: [1, 0], amplitude: 0.02, angular_frequency: 300 }
water:
  - box: { min: [0, 0], max: [0.4, 0.2] }
)";
  Simulation<2> sim(load_scene_text(shaken, "shake.yaml"));
  CHECK_THROWS_WITH(sim.run(nullptr), Contains("unstable at step 1, t = 0.004 s: water particle") &&
                                          Contains("h in one step") && Contains("a CFL breach: the step was planned for 0.2 h"));
}
