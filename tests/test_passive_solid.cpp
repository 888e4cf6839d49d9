// The Koshizuka-Oka passively moving solid (bodies/passive_solid.hpp): the rigid projection on its own,
// then bodies that float, sink and spin with it in the ISPH water.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include "passive_solid.hpp"
#include "rigid_body_cases.hpp"
#include "scene.hpp"
#include "simulation.hpp"

using namespace flotsam;

namespace {
// An asymmetric cloud of points: a 5 x 3 x 2 lattice, sheared and shifted off its centroid by one point.
std::vector<Vec3> asymmetric_points() {
  std::vector<Vec3> q;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 2; ++k) q.emplace_back(0.01 * i + 0.003 * j, 0.01 * j, 0.01 * k + 0.002 * i);
  q.emplace_back(0.06, 0.025, -0.01);
  Vec3 c = Vec3::Zero();
  for (const auto& r : q) c += r;
  c /= static_cast<double>(q.size());
  for (auto& r : q) r -= c;
  return q;
}

SolidMoments moments(const std::vector<Vec3>& q, const std::vector<Vec3>& u) {
  SolidMoments m;
  for (std::size_t k = 0; k < q.size(); ++k) m.add(q[k], u[k]);
  return m;
}
}  // namespace

TEST_CASE("the rigid projection returns a rigid velocity field unchanged, in 3D with the inertia tensor",
          "[passive_solid]") {
  const auto q = asymmetric_points();
  const Vec3 T(0.3, -0.2, 0.1), omega(1.5, -0.7, 2.2);  // not along a principal axis
  std::vector<Vec3> u;
  for (const auto& r : q) u.push_back(T + omega.cross(r));
  const RigidMotion m = rigid_motion(moments(q, u), particle_inertia(q), false);
  CHECK((m.velocity - T).norm() < 1e-14);
  CHECK((m.angular_velocity - omega).norm() < 1e-12 * omega.norm());
  // the scalar form of eq. (2), sum q x u / sum |q|^2, is the 2D one: in 3D it gets this body wrong
  double q2 = 0;
  for (const auto& r : q) q2 += r.squaredNorm();
  CHECK((moments(q, u).angular_sum / q2 - omega).norm() > 0.1 * omega.norm());
}

TEST_CASE("the rigid projection keeps linear and angular momentum", "[passive_solid]") {
  const auto q = asymmetric_points();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Vec3> u;
  for (std::size_t k = 0; k < q.size(); ++k) u.emplace_back(U(rng), U(rng), U(rng));  // far from rigid
  const SolidMoments before = moments(q, u);
  const RigidMotion m = rigid_motion(before, particle_inertia(q), false);
  std::vector<Vec3> rigid;
  for (const auto& r : q) rigid.push_back(m.velocity + m.angular_velocity.cross(r));
  const SolidMoments after = moments(q, rigid);
  CHECK((after.velocity_sum - before.velocity_sum).norm() < 1e-12 * before.velocity_sum.norm());
  CHECK((after.angular_sum - before.angular_sum).norm() < 1e-12 * before.angular_sum.norm());
}

TEST_CASE("in 2D the rigid projection is seed 000 eq. (2)", "[passive_solid]") {
  std::vector<Vec3> q;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 3; ++j) q.emplace_back(0.01 * (i - 2.5), 0.01 * (j - 1), 0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Vec3> u;
  for (std::size_t k = 0; k < q.size(); ++k) u.emplace_back(U(rng), U(rng), 0);
  const RigidMotion m = rigid_motion(moments(q, u), particle_inertia(q), true);
  double num = 0, den = 0;
  Vec3 mean = Vec3::Zero();
  for (std::size_t k = 0; k < q.size(); ++k) {
    num += q[k].x() * u[k].y() - q[k].y() * u[k].x();
    den += q[k].squaredNorm();
    mean += u[k] / static_cast<double>(q.size());
  }
  CHECK((m.velocity - mean).norm() < 1e-14);
  CHECK(m.angular_velocity.z() == Approx(num / den).epsilon(1e-13));
  CHECK(m.angular_velocity.head<2>().norm() == 0.0);
}

TEST_CASE("a steady turn for a whole revolution comes back to the start", "[passive_solid]") {
  const Vec3 omega = Vec3(1, 2, -0.5).normalized() * 3.0;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const double period = 2 * std::acos(-1.0) / omega.norm();
  for (int k = 0; k < 1000; ++k) q = rotated(q, omega, period / 1000);
  CHECK(q.angularDistance(Eigen::Quaterniond::Identity()) < 1e-10);
  CHECK(q.norm() == Approx(1.0).epsilon(1e-14));
}

namespace {
// Euler's equations of a torque-free body in its own frame, I dw/dt = -w x I w, by RK4 in small steps.
Vec3 euler_free_rotation(const Eigen::Matrix3d& I, Vec3 w, double end, int steps) {
  const Eigen::Matrix3d Iinv = I.inverse();
  auto f = [&](const Vec3& v) { return Vec3(-Iinv * v.cross(I * v)); };
  const double h = end / steps;
  for (int s = 0; s < steps; ++s) {
    const Vec3 k1 = f(w), k2 = f(w + 0.5 * h * k1), k3 = f(w + 0.5 * h * k2), k4 = f(w + h * k3);
    w += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return w;
}
}  // namespace

// An asymmetric box (0.12 x 0.06 x 0.03 m) spinning off its principal axes with no gravity and no water
// near it: torque-free, so its angular momentum is kept and its angular velocity precesses by Euler's
// equations. The body keeps its angular momentum through each turn (bodies/rigid_bodies.cpp); keeping
// the angular velocity instead would leave omega fixed. Its particles sit on their body-local positions.
// Measured (0.5 s, 500 steps): omega precesses by 0.95 |omega_0|; the body-frame omega is 0.08 % of
// |omega_0| from Euler's (1.5 % when the turn took the start's angular velocity, not the mid-step's);
// the angular momentum changes by 0.07 % (the viscous and pressure terms at the body's surface).
TEST_CASE("a spinning asymmetric passive solid precesses by Euler's equations", "[passive_solid]") {
  const char* text = R"(name: spin
dimension: 3
fluid: { model: isph, spacing: 0.01 }
gravity: [0, 0, 0]
time: { end: 0.5 }
tank: { size: [0.6, 0.6, 0.6], walls: [] }
coupling: koshizuka-oka
water:
  - box: { min: [0, 0, 0], max: [0.05, 0.05, 0.05] }
bodies:
  - { name: brick, shape: { box: [0.12, 0.06, 0.03] }, density: 700, position: [0.35, 0.35, 0.35],
      angular_velocity: [4, 1, 6] }
)";
  Simulation<3> sim(load_scene_text(text, "spin.yaml"));
  REQUIRE_FALSE(sim.bodies()->has_bullet());
  const auto& b = sim.bodies()->bodies()[0];
  const double m = b.mass / static_cast<double>(b.particles);
  const Eigen::Matrix3d I = m * b.particle_inertia;
  const Vec3 w0 = b.state.angular_velocity, L0 = I * w0;  // starts in its body frame
  sim.run(nullptr);
  const Eigen::Matrix3d R = b.state.orientation.toRotationMatrix();
  const Vec3 L = R * I * R.transpose() * b.state.angular_velocity;
  const Vec3 w_body = R.transpose() * b.state.angular_velocity;
  const Vec3 expected = euler_free_rotation(I, w0, 0.5, 20000);
  INFO("angular momentum " << L0.transpose() << " -> " << L.transpose() << "; body-frame omega "
                           << w_body.transpose() << ", Euler's equations " << expected.transpose());
  CHECK((L - L0).norm() < 1e-3 * L0.norm());
  CHECK((expected - w0).norm() > 0.3 * w0.norm());  // it does precess
  CHECK((w_body - expected).norm() < 0.005 * w0.norm());
  // no particle drifts off its place in the body
  const auto& p = sim.particles();
  double drift = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::solid)
      drift = std::max(drift, (p.position[i] - (b.state.position + b.state.orientation * p.local_of(i))).norm());
  CHECK(drift < 1e-12);
}

// The floating box of the Bullet issue (tests/test_bodies.cpp), as a passive solid: the 0.2 x 0.1 m box of
// density ratio 0.5 dropped with its bottom at the surface of water 0.3 m deep, with the same zones and
// eddy viscosity, comes to rest at its Archimedes draft (within 5 %, as the Bullet box: its spread over
// round-off realisations is there) and height (0.3167 m). Measured over 3-4 s in 5 runs (pressure
// tolerances 0.8-1.2e-6, two builds, 1 thread): draft 0.0498-0.0522 m (-0.4 % to +4.3 %), mean centre
// 0.3169-0.3176 m, range 5.0-7.0 mm, mean speed 0.017-0.025 m/s; 21 s wall against 70 s for the Bullet
// box (no sub-iterations).
TEST_CASE("a passive solid box dropped from the surface comes to rest at its Archimedes draft", "[passive_solid][validation]") {
  Simulation<2> sim(load_scene_text(cases::drop_scene("koshizuka-oka"), "drop.yaml"));
  REQUIRE_FALSE(sim.bodies()->has_bullet());
  CHECK(sim.bodies()->bodies()[0].mass == Approx(10.0));
  const auto [lowest, highest, speed, draft] = cases::run_drop(sim);
  INFO("over 3-4 s: centre " << lowest << "-" << highest << " m (at rest 0.3167 m), mean speed " << speed
                             << " m/s, mean draft " << draft << " m (Archimedes 0.05 m)");
  CHECK(draft == Approx(0.05).epsilon(0.05));
  CHECK(0.5 * (lowest + highest) == Approx(0.3167).margin(0.0015));
  CHECK(highest - lowest < 0.01);
  CHECK(speed < 0.04);
}

// Release from rest of a submerged circle as a passive solid: the same scene and formula as the Bullet
// test, a = g (s - 1)/(s + C_a), C_a = 1, within 15 %, every step's acceleration of the expected sign.
// Measured: s = 1.5: -1.830 m/s^2 (-6.7 %); s = 0.5: 3.252 m/s^2 (-0.5 %).
TEST_CASE("release from rest of a heavy passive solid circle", "[passive_solid][validation]") { cases::check_release(1.5, "koshizuka-oka"); }
TEST_CASE("release from rest of a light passive solid circle", "[passive_solid][validation]") { cases::check_release(0.5, "koshizuka-oka"); }

TEST_CASE("the koshizuka-oka coupling is refused under WCSPH with file, line and key", "[passive_solid][scene]") {
  const char* text = "name: x\ndimension: 2\nfluid: { model: wcsph, spacing: 0.01 }\ntime: { end: 0.1 }\n"
                     "tank: { size: [0.6, 0.5] }\nwater:\n  - box: { min: [0, 0], max: [0.6, 0.3] }\nbodies:\n"
                     "  - { name: b, shape: { circle: 0.05 }, density: 500, position: [0.3, 0.3], coupling: koshizuka-oka }\n";
  CHECK_THROWS_WITH(load_scene_text(text, "ko.yaml"),
                    Catch::Contains("ko.yaml:9:") && Catch::Contains("bodies[0].coupling") && Catch::Contains("fluid.model: isph"));
}

// Water and a passive solid exchange momentum through the projection: a circle moving through a free blob
// of water (no walls, no gravity; the scene of the Bullet test in tests/test_bodies.cpp). The pressure
// acceleration is the corrected difference form for water and solid particles alike, which is not
// pairwise, so the total is kept only to the gradient's accuracy. Measured (0.1 s): the body passes 1.6 of
// its 3.4 kg m/s to the water, and water plus body lose 0.70 % of the body's initial momentum (the strongly
// coupled shell, whose water and body take different forms of the pressure force, loses 4.2 % on 2 threads).
TEST_CASE("water and a passive solid keep their total momentum to the gradient's accuracy", "[passive_solid]") {
  cases::check_momentum("koshizuka-oka", 0.02);
}

// A run that goes unstable says where and why; a body's particle names its body.
TEST_CASE("a passive solid thrown out of the tank stops the run naming the body", "[passive_solid]") {
  const char* text = R"(name: shot
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 1.0 }
tank: { size: [0.6, 0.5] }
coupling: koshizuka-oka
water:
  - box: { min: [0, 0], max: [0.6, 0.2] }
bodies:
  - { name: shot, shape: { circle: 0.03 }, density: 500, position: [0.3, 0.4], velocity: [0, 100] }
)";
  Simulation<2> sim(load_scene_text(text, "shot.yaml"));
  CHECK_THROWS_WITH(sim.run(nullptr), Catch::Contains("particle of body 'shot'") && Catch::Contains("left the domain"));
}
