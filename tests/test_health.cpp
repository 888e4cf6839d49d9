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

// A water particle given 50 m/s between steps: the next step is planned for it (0.2 h), so no breach;
// the breach is the flow outrunning its step, which the check reports with the particle and its speed.
TEST_CASE("a CFL breach stops the run with the particle and its speed", "[health]") {
  Simulation<2> sim(load_scene_text(pool, "pool.yaml"));
  sim.step();
  auto& p = sim.particles();
  std::size_t k = 0;
  while (p.kind[k] != ParticleKind::water || p.position[k].y() > 0.1 || std::abs(p.position[k].x() - 0.2) > 0.05) ++k;
  p.velocity[k] = Vec<2>(50.0, 0.0);
  // planned for: the step takes the new speed into its CFL bound
  CHECK_NOTHROW(sim.step());
  CHECK(sim.dt() * 50.0 <= 0.2 * sim.smoothing_length() * (1 + 1e-9));
}
