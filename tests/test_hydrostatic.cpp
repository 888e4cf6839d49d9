// scenes/hydrostatic_2d.yaml: still water keeps p = rho g (H - y) within 2 % (least-squares slope of
// pressure on depth), stays at rest (speed below 1 % of sqrt(g H)) and keeps its volume.
#include <catch2/catch.hpp>

#include <cmath>

#include "simulation.hpp"

using namespace flotsam;

TEST_CASE("hydrostatic tank, 2D", "[validation][hydrostatic]") {
  const Scene scene = load_scene(FLOTSAM_SOURCE_DIR "/scenes/hydrostatic_2d.yaml", {"time.end=1.0"});
  Simulation<2> sim(scene);
  const double v0 = sim.water_volume();
  sim.run(nullptr);
  const auto& p = sim.particles();
  const double H = 0.3, rho = 1000, g = 9.81;
  // regression P = c0 + c1 (H - y) over the water
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0, vmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::water) continue;
    const double d = H - p.position[i][1];
    sx += d, sy += p.pressure[i], sxx += d * d, sxy += d * p.pressure[i], n += 1;
    vmax = std::max(vmax, p.velocity[i].norm());
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  CHECK(slope / (rho * g) == Approx(1.0).epsilon(0.02));
  CHECK(vmax < 0.01 * std::sqrt(g * H));
  CHECK(sim.water_volume() == Approx(v0).epsilon(0.01));
  CHECK(sim.time() == Approx(1.0));
}

// A tank closed on all sides and full of water has no free surface: the pressure is defined only up to
// a constant (the singular system is pinned at its highest particle). The water must stay at rest and
// the pressure must still rise as rho g depth.
TEST_CASE("closed tank full of water: the pressure null space", "[validation][hydrostatic]") {
  const char* text = R"(name: closed
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.3, max_dt: 2.0e-3 }
tank: { size: [0.2, 0.2], walls: [left, right, bottom, top] }
water:
  - box: { min: [0, 0], max: [0.2, 0.2] }
)";
  Simulation<2> sim(load_scene_text(text, "closed.yaml"));
  sim.run(nullptr);
  const auto& p = sim.particles();
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0, vmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::water) continue;
    const double d = 0.2 - p.position[i][1];
    sx += d, sy += p.pressure[i], sxx += d * d, sxy += d * p.pressure[i], n += 1;
    vmax = std::max(vmax, p.velocity[i].norm());
  }
  CHECK(sim.isph()->pressure_poisson().pinned() == 1);
  CHECK(sim.isph()->last_solve().converged);
  CHECK((n * sxy - sx * sy) / (n * sxx - sx * sx) / (1000 * 9.81) == Approx(1.0).epsilon(0.02));
  CHECK(vmax < 0.01 * std::sqrt(9.81 * 0.2));
}

// Still water for 16 s in an open tank 0.6 m long, 0.3 m deep, 15 particles deep (dx = 0.02 m), the
// stability suite's 20 s tank without its box. The walls' impact condition once averaged the approach
// of the water over a wall particle's whole support: the second column of water then drifted sideways
// in an odd-even zigzag that doubled every 2-3 s, and the tank sloshed from 11-12 s on (0.47 m/s by
// 12 s, 2.4 % of its energy above the floor by 30 s: docs/stability.md). Now only the water next to the
// wall counts. After the first second (the surface settles by half a millimetre at the start, at up to
// 23 mm/s) the largest speed measured (1 thread) was 1.5 mm/s up to 16 s and 2.1 mm/s up to 30 s (1.41 m/s
// to 16 s before), the energy never above its start. Held at 5 mm/s and 0.1 %.
TEST_CASE("still water in an open tank stays at rest for 16 s, ISPH", "[validation][hydrostatic][stability]") {
  const char* text = R"(name: still
dimension: 2
fluid: { model: isph, spacing: 0.02 }
time: { end: 16.0 }
tank: { size: [0.6, 0.5] }
water:
  - box: { min: [0, 0], max: [0.6, 0.3] }
)";
  Simulation<2> sim(load_scene_text(text, "still.yaml"));
  double fastest = 0;
  while (sim.time() < 16.0 - 1e-12) {
    sim.step();
    if (sim.time() < 1.0) continue;
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == ParticleKind::water) fastest = std::max(fastest, p.velocity[i].norm());
  }
  INFO("largest water speed after 1 s " << fastest << " m/s; largest energy rise " << sim.energy_gain() * 100 << " %");
  CHECK(fastest < 0.005);
  CHECK(sim.energy_gain() < 0.001);
}
