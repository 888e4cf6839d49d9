// The projection's energy: Isph::projection_energy_gain applies the projection's linear part again and
// again at frozen positions (a power iteration) and reports the factor by which one application raises
// the kinetic energy of the field it raises most. An exact projection never raises it (factor <= 1).
// The tank of docs/stability.md's perturbed still water: 0.6 m wide, its water 0.3 m deep on the left
// half and 0.28 m on the right, dx 0.02 m.
#include <catch2/catch.hpp>

#include "simulation.hpp"

using namespace flotsam;

namespace {
Scene step_tank() {
  return load_scene_text(R"(name: step-tank
dimension: 2
fluid: { model: isph, spacing: 0.02 }
time: { end: 2.0 }
tank: { size: [0.6, 0.5] }
water:
  - box: { min: [0, 0], max: [0.3, 0.3] }
  - box: { min: [0.3, 0], max: [0.6, 0.28] }
)", "step_tank.yaml");
}
}  // namespace

// On the starting lattice the projection removes a field's divergent part and keeps the rest: measured
// 0.9997 after 200 applications (the factor tends to 1 from below as the field's divergence-free part
// is all that is left). The bound leaves room for the diagnostic's solve (relative residual 1e-10).
TEST_CASE("the projection does not raise the kinetic energy on the starting lattice", "[isph][stability]") {
  Simulation<2> sim(step_tank());
  const auto gain = sim.isph()->projection_energy_gain(1e-3, 200);
  INFO("factor " << gain.factor << ", at particle " << gain.particle << " (" << gain.particle_share << " of the energy)");
  CHECK(gain.factor > 0.99);
  CHECK(gain.factor <= 1.0 + 1e-6);
}

// Known defect (mayfail): once the water has moved, the projection amplifies a field carried by one or
// two particles at the free surface or by a wall, where the kernel's support is cut and the pressure
// gradient's difference form reads the particle's own pressure (docs/stability.md: 1.015 to 1.036 per
// application at 0.5-3 s without shifting; here, with it, 1.0105 at 2 s). Every step multiplies that
// field's energy by the factor, so the water gains energy faster at smaller steps.
TEST_CASE("the projection does not raise the kinetic energy once the water has moved", "[isph][stability][!mayfail]") {
  Simulation<2> sim(step_tank());
  sim.run(nullptr);
  const auto gain = sim.isph()->projection_energy_gain(1e-3, 1500);
  const auto& x = sim.particles().position[gain.particle];
  INFO("factor " << gain.factor << ", at particle " << gain.particle << " at (" << x.transpose() << ") ("
                 << gain.particle_share << " of the energy)");
  CHECK(gain.factor <= 1.0 + 1e-4);
}
