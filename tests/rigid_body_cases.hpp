// Cases that both body couplings are tested on (tests/test_bodies.cpp for Bullet, tests/test_passive_solid.cpp
// for the Koshizuka-Oka solid): each takes the scene's `coupling` key, so that the two run the same scene.
#pragma once
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "scene.hpp"
#include "simulation.hpp"

namespace flotsam::cases {

// Release from rest of a submerged 2D circle of density ratio s, ideal fluid: a = g (s - 1)/(s + C_a)
// downward, within `tolerance`, and every step's acceleration of the expected sign (no step-to-step
// oscillation). The tank is 12 radii wide and the circle 5 radii from the floor and the surface, where
// C_a = 1.044 (tools/added_mass_2d.py; 1 in an unbounded fluid). The acceleration is the slope of the
// body's velocity over the first 10 ms (10 steps).
inline void check_release(double s, const std::string& coupling, double tolerance = 0.15) {
  const std::string text = R"(name: release
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.01 }
tank: { size: [0.6, 0.8] }
coupling: )" + coupling + R"(
water:
  - box: { min: [0, 0], max: [0.6, 0.6] }
bodies:
  - { name: c, shape: { circle: 0.05 }, density: )" + std::to_string(1000 * s) + R"(, position: [0.3, 0.35] }
)";
  Simulation<2> sim(load_scene_text(text, "release.yaml"));
  std::vector<double> t, v;
  while (sim.time() < 0.01 - 1e-12) {
    sim.step();
    t.push_back(sim.time());
    v.push_back(sim.bodies()->bodies()[0].state.velocity.y());
  }
  double st = 0, sv = 0, stt = 0, stv = 0;
  const double n = static_cast<double>(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) st += t[k], sv += v[k], stt += t[k] * t[k], stv += t[k] * v[k];
  const double a = (n * stv - st * sv) / (n * stt - st * st), expected = -9.81 * (s - 1) / (s + 1.044);
  INFO(coupling << ", s = " << s << ": initial acceleration " << a << " m/s^2, ideal fluid " << expected);
  CHECK(a == Approx(expected).epsilon(tolerance));
  for (std::size_t k = 1; k < v.size(); ++k) CHECK((v[k] - v[k - 1]) * expected > 0);
}

// A 0.2 x 0.1 m box of density ratio 0.5 released with its bottom at the surface of water 0.3 m deep in a
// 0.6 m tank, with damping zones at the ends, the Smagorinsky eddy viscosity and the density term's
// relaxation time 0.02 s; 4 s.
// Its displaced 0.01 m^2 raises the level by 0.0167 m, so at rest its centre is at 0.3167 m.
inline std::string drop_scene(const std::string& coupling) {
  return R"(name: drop
dimension: 2
fluid: { model: isph, spacing: 0.01, turbulence: smagorinsky, pressure_poisson: { relaxation_time: 0.02 } }
time: { end: 4.0 }
tank: { size: [0.6, 0.5] }
coupling: )" + coupling + R"(
water:
  - box: { min: [0, 0], max: [0.6, 0.3] }
bodies:
  - { name: box, shape: { rectangle: [0.2, 0.1] }, density: 500, position: [0.3, 0.35] }
damping_zones:
  - { start: [0.12, 0], end: [0, 0], rate: 20 }
  - { start: [0.48, 0], end: [0.6, 0], rate: 20 }
probes:
  - { name: level_left, kind: water_level, position: [0.05, 0] }
  - { name: level_right, kind: water_level, position: [0.55, 0] }
)";
}

// How the dropped box sits over the last second (3-4 s): its centre's range, mean speed, and the mean
// draft read as an engineer would (the probes' level, in the zones where the box cannot drift over
// them, less the box's bottom).
struct Settling {
  double lowest = 1, highest = 0, speed = 0, draft = 0;
};
inline Settling run_drop(Simulation<2>& sim) {
  const auto& box = sim.bodies()->bodies()[0];
  Settling s;
  int samples = 0;
  while (sim.time() < 4.0 - 1e-12) {
    sim.step();
    if (sim.time() < 3.0) continue;
    const double y = box.state.position.y();
    s.speed += box.state.velocity.norm();
    s.lowest = std::min(s.lowest, y), s.highest = std::max(s.highest, y);
    s.draft += 0.5 * (sim.probe_values()[0] + sim.probe_values()[1]) - (y - 0.05);
    ++samples;
  }
  s.speed /= samples, s.draft /= samples;
  return s;
}

// A circle moving through a free blob of water (no walls, no gravity), with the scene's fluid block.
inline std::string momentum_scene(const std::string& fluid, double end, const std::string& coupling) {
  return "name: momentum\ndimension: 2\nfluid: " + fluid + "\ngravity: [0, 0]\ntime: { end: " + std::to_string(end) +
         " }\ntank: { size: [1.0, 1.0], walls: [] }\ncoupling: " + coupling +
         "\nwater:\n  - box: { min: [0.3, 0.3], max: [0.7, 0.7] }\n"
         "bodies:\n  - { name: c, shape: { circle: 0.05 }, density: 800, position: [0.5, 0.5], "
         "velocity: [0.5, 0.2], angular_velocity: 3 }\n";
}

inline Vec<2> water_momentum(const Simulation<2>& sim) {  // per metre of depth
  Vec<2> m = Vec<2>::Zero();
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::water) m += p.mass * p.velocity[i];
  return m;
}

// The circle of momentum_scene under ISPH for 0.1 s: a real exchange (the water takes much of the body's
// momentum), and water plus body lose at most `limit` of the body's initial momentum.
inline void check_momentum(const std::string& coupling, double limit) {
  Simulation<2> sim(load_scene_text(momentum_scene("{ model: isph, spacing: 0.01 }", 0.1, coupling), "momentum.yaml"));
  const auto& body = sim.bodies()->bodies()[0];
  const Vec<2> p0 = body.mass * body.state.velocity.head<2>();
  sim.run(nullptr);
  const Vec<2> pb = body.mass * body.state.velocity.head<2>(), pw = water_momentum(sim);
  INFO(coupling << ": body " << p0.transpose() << " -> " << pb.transpose() << ", water 0 -> " << pw.transpose()
                << "; lost " << (pw + pb - p0).norm() / p0.norm() * 100 << " % of the body's");
  CHECK((p0 - pb).norm() > 0.3 * p0.norm());
  CHECK((pw + pb - p0).norm() < limit * p0.norm());
}

}  // namespace flotsam::cases
