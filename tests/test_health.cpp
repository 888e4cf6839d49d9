// A run watches its own health (Simulation::check_health): water that moves more than h in a step planned
// for time.cfl h stops the run with the step, the time, the particle and the cause, and so do energy
// that grows in a closed tank and water leaking through a wall; a few particles behind a wall's surface
// are counted and the first named (docs/stability.md). The time step is planned for the fastest
// particle, water, wall or body.
#include <catch2/catch.hpp>
#include <fmt/format.h>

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

// Spray over a side wall's top: a water particle above the open tank's walls and two spacings beyond the
// right wall's surface has left the tank, and leaves the run before it can fall down outside the wall
// (where it would be water behind a wall, and then out of the domain).
TEST_CASE("water over a side wall's top leaves the run", "[health]") {
  Simulation<2> sim(load_scene_text(pool, "pool.yaml"));
  auto& p = sim.particles();
  std::size_t k = 0;
  while (p.kind[k] != ParticleKind::water) ++k;
  p.position[k] = Vec<2>(0.42, 0.41);
  p.velocity[k] = Vec<2>(0.5, -0.5);
  sim.step();
  CHECK(sim.spilled() == 1);
  CHECK(sim.through_walls().most == 0);
}

// A leak: eleven water particles put two spacings below the floor's surface at once, more than the
// health.through_walls share of the pool's 800 (0.1 %) and more than 10, stop the run, which says so.
TEST_CASE("water leaking through a wall stops the run", "[health]") {
  Simulation<2> sim(load_scene_text(pool, "pool.yaml"));
  auto& p = sim.particles();
  int moved = 0;
  for (std::size_t k = 0; k < p.size() && moved < 11; ++k)
    if (p.kind[k] == ParticleKind::water) {
      p.position[k] = Vec<2>(0.1 + 0.02 * moved++, -0.02);
      p.velocity[k] = Vec<2>::Zero();
    }
  CHECK_THROWS_WITH(sim.step(), Contains("unstable at step 1") &&
                                    Contains("11 water particles are more than a spacing behind the tank's walls") &&
                                    Contains("behind the bottom wall"));
}

// The same pool runs clean: the checks do not fire on water at rest.
TEST_CASE("water at rest passes the health checks", "[health]") {
  Simulation<2> sim(load_scene_text(pool, "pool.yaml"));
  CHECK_NOTHROW(sim.run(nullptr));
  CHECK(sim.through_walls().most == 0);
}

// Runs one step stage by stage, calling `before_health` just before the health check.
template <class F>
void step_with(Simulation<2>& sim, F before_health) {
  for (const auto& stage : sim.stages()) {
    if (stage.name == "health_check") before_health();
    stage.run();
  }
}

// The time step takes the fastest particle's speed, a moving wall's or a body's as well as the water's:
// a tank shaken at 300 rad/s by 2 cm has its walls at 6 m/s at the start, and the first step is planned
// for them (with steps of max_dt, 4 ms, the walls threw the water 3 h in the first step).
TEST_CASE("the time step takes the walls' and the bodies' speeds", "[health]") {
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
  Simulation<2> tank(load_scene_text(shaken, "shake.yaml"));
  tank.step();
  CHECK(tank.dt() == Approx(0.2 * tank.smoothing_length() / 6.0).epsilon(1e-9));
  // a circle thrown in at 10 m/s: the first step is planned for it
  const std::string thrown = std::string(pool) + "bodies:\n  - { name: ball, shape: { circle: 0.03 }, density: 1200, "
                                                 "position: [0.2, 0.3], velocity: [0, -10] }\n";
  Simulation<2> ball(load_scene_text(thrown, "thrown.yaml"));
  ball.step();
  CHECK(ball.dt() == Approx(0.2 * ball.smoothing_length() / 10.0).epsilon(1e-9));
}

// A water particle kicked within a step to three smoothing lengths of motion in it (the step planned for
// 0.2 h at rest): the health check stops the run naming the particle and the cause.
TEST_CASE("a CFL breach stops the run with the particle and its speed", "[health]") {
  Simulation<2> sim(load_scene_text(pool, "pool.yaml"));
  auto& p = sim.particles();
  std::uint64_t id = 0;
  std::string what;
  try {
    step_with(sim, [&] {  // after the step's re-sort: the particle found where it is now
      std::size_t k = 0;
      while (p.kind[k] != ParticleKind::water) ++k;
      id = p.id[k];
      p.velocity[k] = Vec<2>(3 * sim.smoothing_length() / sim.dt(), 0);
    });
  } catch (const std::exception& e) {
    what = e.what();
  }
  CHECK_THAT(what, Contains(fmt::format("unstable at step 1, t = {:.6g} s: water particle {} moved 3 h in one step",
                                        sim.dt(), id)) &&
                       Contains("a CFL breach: the step was planned for 0.2 h"));
}

// Water at rest given 1 m/s in a closed, fixed tank within one step: 0.5 J/kg, 51 % of the 0.98 J/kg it
// holds above the floor (g H / 2, H = 0.2 m), with no source, above the 25 % of health.energy_gain; the
// run stops and says so. The same pool left alone gains less than 0.1 %.
TEST_CASE("energy growing with no source stops the run", "[health]") {
  Simulation<2> sim(load_scene_text(pool, "pool.yaml"));
  auto& p = sim.particles();
  CHECK_THROWS_WITH(step_with(sim,
                              [&] {
                                for (std::size_t i = 0; i < p.size(); ++i)
                                  if (p.kind[i] == ParticleKind::water) p.velocity[i] = Vec<2>(0, 1.0);
                              }),
                    Contains("unstable at step 1") && Contains("energy grew by 5") &&
                        Contains("in a tank with no source of energy (the water gained"));
  Simulation<2> still(load_scene_text(pool, "pool.yaml"));
  still.run(nullptr);
  CHECK(still.energy_gain() < 1e-3);
}

// A box falling through the air above the pool for 0.1 s: what gravity takes from its potential energy
// goes to its kinetic, within the semi-implicit Euler step's loss of m g^2 dt^2 / 2 a step (about 1 % of
// the kinetic energy gained with 1 ms steps).
TEST_CASE("a falling body's energy is its kinetic and potential energy", "[health]") {
  const std::string falling = std::string(pool) + "bodies:\n  - { name: box, shape: { rectangle: [0.05, 0.05] }, "
                                                  "density: 500, position: [0.2, 0.33] }\n";
  Simulation<2> sim(load_scene_text(falling, "falling.yaml"));
  const double before = sim.bodies()->energy(0);
  sim.run(nullptr);
  const auto& b = sim.bodies()->bodies()[0];
  const double kinetic = 0.5 * b.mass * b.state.velocity.squaredNorm();
  CHECK(kinetic == Approx(0.5 * b.mass * std::pow(9.81 * sim.time(), 2)).epsilon(0.02));
  CHECK(sim.bodies()->energy(0) - before == Approx(0).margin(0.02 * kinetic));
  CHECK(sim.bodies()->energy(0) - before < 0);  // the step loses, never gains
}
