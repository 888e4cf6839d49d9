// Rigid bodies: shapes, their particles and mass properties, the scene keys, and Bullet's contact with
// the tank under water.
#include <catch2/catch.hpp>

#include <string>

#include <btBulletDynamicsCommon.h>
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "bullet_world.hpp"
#include "scene.hpp"
#include "scene_error.hpp"
#include "body_shape.hpp"
#include "shape_spec.hpp"
#include "rigid_body_cases.hpp"
#include "simulation.hpp"

using namespace flotsam;

namespace {
// A 2D body's turn about z, from its orientation quaternion (rad).
double angle_about_z(const Quaternion& q) { return 2 * std::atan2(q.z(), q.w()); }
}  // namespace

TEST_CASE("body shapes: volume, inertia from Bullet, signed distance", "[bodies]") {
  constexpr double pi = std::numbers::pi;
  const auto box = BodyShape<3>{make_shape<3>(BoxSpec{{0.2, 0.1, 0.4}})};
  CHECK(box.volume(1) == Approx(0.008));
  const auto I = BulletWorld::local_inertia(*box.bullet_shape(1, 0.001), 2.0);
  CHECK(I[0] == Approx(2.0 * (0.1 * 0.1 + 0.4 * 0.4) / 12));
  CHECK(I[2] == Approx(2.0 * (0.2 * 0.2 + 0.1 * 0.1) / 12));
  Vec<3> n;
  CHECK(box.signed_distance(Vec<3>(0, 0, 0.18), &n) == Approx(-0.02));
  CHECK(n.isApprox(Vec<3>(0, 0, 1)));
  CHECK(box.signed_distance(Vec<3>(0.13, 0.09, 0)) == Approx(std::hypot(0.03, 0.04)));

  const auto circle = BodyShape<2>{make_shape<2>(SphereSpec{0.05})};
  CHECK(circle.volume(0.5) == Approx(pi * 0.0025 * 0.5));
  const auto Ic = BulletWorld::local_inertia(*circle.bullet_shape(1, 0.001), 3.0);
  CHECK(Ic[2] == Approx(3.0 * 0.0025 / 2));  // a disc about its axis
  const auto cyl = BodyShape<3>{make_shape<3>(CylinderSpec{0.1, 0.6})};
  CHECK(cyl.volume(1) == Approx(pi * 0.01 * 0.6));
  CHECK(cyl.signed_distance(Vec<3>(0.05, 0, 0.2)) == Approx(-0.05));
  CHECK(cyl.signed_distance(Vec<3>(0, 0, 0.31)) == Approx(0.01));
  const auto sphere = BodyShape<3>{make_shape<3>(SphereSpec{0.1})};
  CHECK(sphere.volume(1) == Approx(4.0 / 3.0 * pi * 0.001));
}

TEST_CASE("body particles fill the support below the surface, on the fluid's spacing", "[bodies]") {
  const auto rect = BodyShape<2>{make_shape<2>(BoxSpec{{0.2, 0.1}})};
  std::vector<Vec<2>> points, normals;
  sample_body(rect, 0.01, 0.026, points, normals);
  // a 20 x 10 lattice, of which the 14 x 4 core lies deeper than 0.026 below every face
  CHECK(points.size() == 20u * 10u - 14u * 4u);
  for (std::size_t k = 0; k < points.size(); ++k) {
    CHECK(rect.signed_distance(points[k]) < 0);
    CHECK(normals[k].norm() == Approx(1.0));
  }
  // outer row dx/2 inside the faces
  double xmax = 0;
  for (const auto& q : points) xmax = std::max(xmax, q[0]);
  CHECK(xmax == Approx(0.095));
}

TEST_CASE("body keys are validated with file, line and key", "[bodies][scene]") {
  const std::string base = R"(name: t
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.1 }
tank: { size: [0.5, 0.4] }
water:
  - box: { min: [0, 0], max: [0.5, 0.2] }
bodies:
)";
  auto error_of = [&](const std::string& body) { return testing::scene_error(base + body, "scene.yaml"); };
  CHECK(error_of("  - { name: a, shape: { circle: 0.05 }, density: 500, position: [0.2, 0.2] }\n").empty());
  CHECK_THAT(error_of("  - { name: a, shape: { sphere: 0.05 }, density: 500, position: [0.2, 0.2] }\n"),
             Catch::Contains("scene.yaml:9:25: bodies[0].shape.sphere: unknown key (expected one of: rectangle, circle, container)"));
  CHECK_THAT(error_of("  - { name: a, shape: { circle: 0.05 }, density: 500, mass: 2, position: [0.2, 0.2] }\n"),
             Catch::Contains("bodies[0].mass: give exactly one of density (kg/m^3) or mass (kg)"));
  CHECK_THAT(error_of("  - { name: a, shape: { rectangle: [0.1, 0.015] }, mass: 2, position: [0.2, 0.2] }\n"),
             Catch::Contains("bodies[0].shape.rectangle: the body is 0.015 m thin, less than two particle spacings"));
  CHECK_THAT(error_of("  - { name: a, shape: { circle: 0.05 }, density: 500, position: [0.7, 0.2] }\n"),
             Catch::Contains("scene.yaml:9:65: bodies[0].position: component 0 (0.7 m) lies outside the tank"));
  CHECK_THAT(error_of("  - { name: a, shape: { circle: 0.05 }, density: 500, position: [0.2, 0.2], coupling: glue }\n"),
             Catch::Contains("bodies[0].coupling: expected one of: bullet, bullet-explicit, bullet-shell, koshizuka-oka, got 'glue'"));
}

// A circle of density ratio 1.5 released in a tank sinks to the floor, and Bullet's contact holds it at
// its radius above the floor (within a tenth of the spacing, the collision margin): it never passes into
// the floor, and it stays where it landed. The radius is 5 spacings: at 2.5 (dx = 0.02 m) the circle
// drifts and spins while it sinks (up to 4 rad/s) and rolls on along the floor. Measured (dx = 0.01 m):
// lands at 0.57 s, then within 8.5 mm of where it landed, mean speed over the last 0.3 s 0.033 m/s
// (12.8 mm and 0.035 m/s since the gradient's fitted surface pressure)
// (it jiggles: the water's force on a body on a floor is noisy, peaks 0.13 m/s; docs/validation.md).
// Before the impact's impulse was kept out of the next step's wall condition it bounced back up
// 0.14 m off the floor and spun at 16 rad/s. After landing it rises by round-off-driven jiggle only:
// 0.6-2.0 mm over pressure tolerances 0.9-1.1e-6 (the same code), 0.8-3.1 mm with the compact
// single-precision product alone and 1.2-2.0 mm with the smaller aggregates alone, 1.2 mm with both at
// 1e-6; "no bounce" is held at a tenth of the radius, 5 mm. The mean speed after 0.7 s is round-off
// driven too: 0.048-0.051 m/s over pressure tolerances 0.9-1.1e-6 (2 threads) before the coarse solve in
// single precision, 0.040-0.061 m/s after (4.3 mm the highest rise); it is held at 0.08 m/s, against the
// bounce's 0.14 m and 16 rad/s. How far it rolls from where it landed is round-off driven as well:
// 5.0, 6.9, 16.4 and 21.7 mm in four realisations of db68523 (1 and 2 threads, tolerances 0.9-1.1e-6),
// 18.7 and 18.8 mm (1 and 2 threads) with the impermeability's share at bodies (Isph::advance), 18.7
// and 25.4 mm with the product's partial sums (symmetric_product.cpp). A circle has no rolling
// resistance, and the water's noise walks it about: held at its radius, 50 mm, which still tells the
// failure it guards against (the bounce's 16 rad/s would roll it 0.24 m in the last 0.3 s).
// Over five realisations (tolerances 0.8-1.2e-6, 1 thread) with the water's collisions
// (fluid/particle_collisions.hpp): highest rise 2.2-4.6 mm, mean speed after 0.7 s 0.034-0.092 m/s,
// rolled 3-11 mm; without them 1.8-6.9 mm and 0.040-0.125 m/s (two of the five above both bounds),
// with water squeezed into the floor under the circle (five particles 0.1-0.95 dx deep at 1450-1650
// kg/m3, 60 kPa in the step that gave it 1068 N/m) jolting it with up to 22 times its weight (2567 N/m
// at 1.0e-6 after 0.7 s).
TEST_CASE("a heavy body sinks to the floor and stays on it", "[bodies][validation]") {
  const char* text = R"(name: sink
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 1.0 }
tank: { size: [0.6, 0.5] }
water:
  - box: { min: [0, 0], max: [0.6, 0.4] }
bodies:
  - { name: heavy, shape: { circle: 0.05 }, density: 1500, position: [0.3, 0.2] }
)";
  Simulation<2> sim(load_scene_text(text, "sink.yaml"));
  REQUIRE(sim.bodies() != nullptr);
  const auto& body = sim.bodies()->bodies()[0];
  CHECK(body.mass == Approx(1500 * std::numbers::pi * 0.0025));
  double lowest = 1, highest_after_landing = 0, landed_x = -1, farthest = 0, speed_sum = 0;
  int late = 0;
  while (sim.time() < 1.0 - 1e-12) {
    sim.step();
    const Vec3& x = body.state.position;
    lowest = std::min(lowest, x.y());
    if (landed_x < 0 && x.y() < 0.0505) landed_x = x.x();
    if (landed_x >= 0) {
      highest_after_landing = std::max(highest_after_landing, x.y());
      farthest = std::max(farthest, std::abs(x.x() - landed_x));
    }
    if (sim.time() > 0.7) speed_sum += body.state.velocity.norm(), ++late;
  }
  INFO("lowest " << lowest << " m, highest after landing " << highest_after_landing << " m, farthest from landing "
                 << farthest << " m, mean speed after 0.7 s " << speed_sum / late << " m/s");
  REQUIRE(landed_x >= 0);  // it reached the floor
  CHECK(lowest > 0.05 - 0.001);
  CHECK(highest_after_landing < 0.05 + 0.005);  // no bounce
  CHECK(farthest < 0.05);                       // its radius
  CHECK(speed_sum / late < 0.08);
}

// Archimedes (issue 4): a 0.2 x 0.1 m box of density ratio 0.5 released at its Archimedes draft, 0.05 m,
// in water 0.3 m deep. The water it displaces is removed at the start, so the level stays at 0.3 m. It
// must stay there, upright and at rest, with the draft read as an engineer would (the level from the
// water-level probes, less the box's bottom) within 3 % of 0.05 m over 0.5-1.5 s. Before the free
// surface carried the pressure of its half layer (dx/2 |grad P|) it settled dx/2 too deep (+10 %).
// The drop from the surface is the next test.
TEST_CASE("a floating box stays at its Archimedes draft", "[bodies][validation]") {
  const char* text = R"(name: archimedes
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 1.5 }
tank: { size: [0.6, 0.5] }
water:
  - box: { min: [0, 0], max: [0.6, 0.3] }
bodies:
  - { name: box, shape: { rectangle: [0.2, 0.1] }, density: 500, position: [0.3, 0.3] }
probes:
  - { name: level_left, kind: water_level, position: [0.05, 0] }
  - { name: level_right, kind: water_level, position: [0.55, 0] }
)";
  Simulation<2> sim(load_scene_text(text, "archimedes.yaml"));
  const auto& box = sim.bodies()->bodies()[0];
  double draft_sum = 0, fastest = 0, steepest = 0, farthest = 0;
  int samples = 0;
  while (sim.time() < 1.5 - 1e-12) {
    sim.step();
    fastest = std::max(fastest, box.state.velocity.norm());
    farthest = std::max(farthest, (box.state.position - Vec3(0.3, 0.3, 0)).norm());
    steepest = std::max(steepest, std::abs(angle_about_z(box.state.orientation)));
    if (sim.time() < 0.5) continue;
    const double level = 0.5 * (sim.probe_values()[0] + sim.probe_values()[1]);
    draft_sum += level - (box.state.position.y() - 0.05);
    ++samples;
  }
  const double draft = draft_sum / samples;
  INFO("mean draft " << draft << " m (Archimedes 0.05 m), fastest " << fastest << " m/s, farthest " << farthest
                      << " m, steepest " << steepest << " rad");
  CHECK(draft == Approx(0.05).epsilon(0.03));
  CHECK(farthest < 0.0025);  // stays within 5 % of the draft (dx / 4) of where it started
  CHECK(fastest < 0.02);
  CHECK(steepest < 0.01);
}

// A strong coupling held to one sub-iteration cannot converge while the box plunges: each such step
// goes on with its best iterate (its pressure solved again), is counted, and the run is not stopped.
TEST_CASE("a strong coupling that reaches its limit goes on with its best iterate and says so", "[bodies]") {
  const char* text = R"(name: limit
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.05 }
tank: { size: [0.6, 0.5] }
water:
  - box: { min: [0, 0], max: [0.6, 0.3] }
coupling_iterations: 1
coupling: bullet-shell
bodies:
  - { name: box, shape: { rectangle: [0.2, 0.1] }, density: 500, position: [0.3, 0.35] }
)";
  Simulation<2> sim(load_scene_text(text, "limit.yaml"));
  sim.run(nullptr);
  const auto& c = sim.coupling_shortfall();
  CHECK(sim.time() == Approx(0.05));
  CHECK(c.steps > 0);
  CHECK(c.steps <= sim.steps());
  CHECK(c.body == "box");
  CHECK(c.worst > 1e-3 * 9.81);
  CHECK(std::isfinite(sim.bodies()->bodies()[0].state.position.y()));
}

// Archimedes after a drop (issue 4): the same box released with its bottom at the surface of water 0.3 m
// deep in a 0.6 m tank plunges, heaves and comes to rest. Its displaced 0.01 m^2 raises the level by
// 0.0167 m, so at rest its centre is at 0.3167 m. The drop sends waves to the ends, where damping zones take
// them out, and sheds eddies at the corners, which the Smagorinsky eddy viscosity drains
// (scenes/floating_box_2d.yaml does the same in a 1 m tank, also with the density term's relaxation time
// at 0.02 s, which feeds the surface's noise less). Over the last second the box must hold its height to 8 mm
// about the Archimedes height, its range's middle within 2.5 mm, at a mean speed below 0.05 m/s, with the
// mean draft from the probes (in the zones, where the box cannot drift over them) within 5 % (2.5 mm, a
// quarter spacing) too.
// It is not still: the noise of the free surface near its sides jiggles it, and how much depends on the
// round-off (a change in the 1e-15th place grows to 10 % of the water's energy by 1 s). Measured over 14
// runs (pressure tolerances 0.8-1.2e-6, the solver before and after the coarse matrix was built by
// aggregates, 1 thread): draft 0.0490-0.0520 m (-2 % to +3.9 %), range 1.2-5.6 mm, mean centre
// 0.3165-0.3179 m, mean speed 0.009-0.046 m/s. A later build (half-radius neighbour cells, the
// particles in another order) gave centre 0.3168-0.3205 m, its middle 1.9 mm high, draft 0.0486 m
// (-2.9 %), speed 0.041 m/s: the middle's earlier bound of 1.5 mm was tighter than the draft's. Without
// zones and eddy viscosity the box heaves by 2 cm at 0.06-0.1 m/s mean after 3 s in the 1 m tank
// (docs/validation.md).
TEST_CASE("a floating box dropped from the surface comes to rest at its Archimedes draft", "[bodies][validation]") {
  Simulation<2> sim(load_scene_text(cases::drop_scene("bullet"), "drop.yaml"));
  const auto [lowest, highest, speed, draft] = cases::run_drop(sim);
  INFO("over 3-4 s: centre " << lowest << "-" << highest << " m (at rest 0.3167 m), mean speed " << speed
                             << " m/s, mean draft " << draft << " m (Archimedes 0.05 m)");
  CHECK(highest - lowest < 0.008);
  CHECK(speed < 0.05);
  CHECK(draft == Approx(0.05).epsilon(0.05));
  CHECK(0.5 * (lowest + highest) == Approx(0.3167).margin(0.0025));  // 5 % of the draft
}

// Two heavy boxes dropped onto each other in water come to rest stacked (issue 4): Bullet's contacts hold
// the lower one on the floor and the upper one on it. What holds whatever the round-off, tested on three
// realisations of it (pressure tolerances 0.9, 1.0 and 1.1e-6): the run is stable (its own health
// checks), the boxes never pass through each other, and the lower box lands flat on the floor and stays
// there at rest. Where the upper one ends is the next test's (the water between the boxes kicks it).
// "Never through": no corner of either box more than a quarter spacing (5 mm) inside the other; passing
// through is 6 cm. Measured with the water's collisions (fluid/particle_collisions.hpp), tolerances 0.8,
// 0.9, ..., 1.3e-6: on 1 thread all six ran with an energy rise of 2.13 % (the landing), the lower box
// at y = 0.0400 m and flat, at most 4.7 mm/s up or down after 0.8 s (the deepest corner 0.4-0.7 mm in
// this test's three); the upper box ended flat on it in three, tilted by 0.30-0.88 rad on its edge in
// the other three. On 2 threads the same for the lower box; the upper one ended flat on it in two,
// tilted in three, and at 0.9e-6 was thrown off it (in the air beside it at 1.2 s, the energy 11.5 %
// up). Without the collisions (1 thread), 0.8 and 1.1e-6 blew up (water squeezed into the floor under
// the lower box, a clump of three particles at one point: docs/stability.md), and the lower box rose
// by up to 35 mm at 1.0e-6.
namespace {
struct Stack {
  Vec3 lower, upper, lower_at_08, upper_at_08;
  double lower_angle, upper_angle, lower_vy, upper_vy;
  double deepest_corner = 0;  // the deepest any corner of one box went into the other (m)
  double energy_gain = 0;     // Simulation::energy_gain at the end
};
// How far the corners of a w x h box at x turned by a lie inside the box W x H at X turned by A (m; 0 if
// none does).
double corner_depth(const Vec3& x, double a, double w, double h, const Vec3& X, double A, double W, double H) {
  double deepest = 0;
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector2d local((c & 1 ? 0.5 : -0.5) * w, (c & 2 ? 0.5 : -0.5) * h);
    const Eigen::Vector2d corner = x.head<2>() + Eigen::Rotation2Dd(a) * local;
    const Eigen::Vector2d q = Eigen::Rotation2Dd(-A) * Eigen::Vector2d(corner - X.head<2>());
    const double inside = std::min(0.5 * W - std::abs(q.x()), 0.5 * H - std::abs(q.y()));
    deepest = std::max(deepest, inside);
  }
  return deepest;
}
Stack drop_stack(double tolerance = 1e-6, const std::string& coupling = "bullet-shell") {
  const std::string text = fmt::format(R"(name: stack
dimension: 2
fluid: {{ model: isph, spacing: 0.02, pressure_poisson: {{ tolerance: {} }} }}
coupling: {}
time: {{ end: 1.2 }}
tank: {{ size: [0.6, 1.0] }}
water:
  - box: {{ min: [0, 0], max: [0.6, 0.4] }}
bodies:
  - {{ name: lower, shape: {{ rectangle: [0.16, 0.08] }}, density: 2000, position: [0.3, 0.12] }}
  - {{ name: upper, shape: {{ rectangle: [0.12, 0.06] }}, density: 2000, position: [0.31, 0.24] }}
)", tolerance, coupling);
  Simulation<2> sim(load_scene_text(text, "stack.yaml"));
  const auto& lower = sim.bodies()->bodies()[0];
  const auto& upper = sim.bodies()->bodies()[1];
  Stack s;
  while (sim.time() < 1.2 - 1e-12) {
    sim.step();
    const Vec3 &xl = lower.state.position, &xu = upper.state.position;
    const double al = angle_about_z(lower.state.orientation), au = angle_about_z(upper.state.orientation);
    s.deepest_corner = std::max({s.deepest_corner, corner_depth(xu, au, 0.12, 0.06, xl, al, 0.16, 0.08),
                                 corner_depth(xl, al, 0.16, 0.08, xu, au, 0.12, 0.06)});
    if (sim.time() < 0.8) s.lower_at_08 = lower.state.position, s.upper_at_08 = upper.state.position;
  }
  s.lower = lower.state.position, s.upper = upper.state.position;
  s.lower_angle = angle_about_z(lower.state.orientation), s.upper_angle = angle_about_z(upper.state.orientation);
  s.lower_vy = lower.state.velocity.y(), s.upper_vy = upper.state.velocity.y();
  s.energy_gain = sim.energy_gain();
  return s;
}
}  // namespace

TEST_CASE("two bodies dropped onto each other come to rest stacked", "[bodies][validation]") {
  for (const double tolerance : {0.9e-6, 1.0e-6, 1.1e-6}) {
    const Stack s = drop_stack(tolerance);
    INFO("tolerance " << tolerance << ": lower " << s.lower.transpose() << ", upper " << s.upper.transpose()
                      << ", angles " << s.lower_angle << " " << s.upper_angle << ", deepest corner "
                      << s.deepest_corner << " m, energy gain " << s.energy_gain);
    CHECK(s.deepest_corner < 0.005);                   // never through each other
    CHECK(s.lower.y() == Approx(0.04).margin(0.002));  // on the floor
    CHECK(std::abs(s.lower_angle) < 0.01);              // flat
    CHECK(std::abs(s.lower_vy) < 0.005);
  }
}

// Solved in the projection, with walls and bodies met through Bullet's contacts only, the two come to rest
// stacked and flat (measured at 0.9e-6: the upper box at 0.1100 m, at most 5.7 mm/s after 0.8 s).
TEST_CASE("two bodies dropped onto each other come to rest stacked, solved in the projection", "[bodies][projected][validation]") {
  const Stack s = drop_stack(0.9e-6, "bullet");
  INFO("lower " << s.lower.transpose() << ", upper " << s.upper.transpose() << ", angles " << s.lower_angle << " "
                << s.upper_angle << ", deepest corner " << s.deepest_corner << " m, energy gain " << s.energy_gain);
  CHECK(s.deepest_corner < 0.005);
  CHECK(s.lower.y() == Approx(0.04).margin(0.002));
  CHECK(s.upper.y() == Approx(0.11).margin(0.002));  // on the lower box
  CHECK(std::abs(s.lower_angle) < 0.01);
  CHECK(std::abs(s.upper_angle) < 0.01);
  CHECK(std::abs(s.lower_vy) < 0.005);
  CHECK(std::abs(s.upper_vy) < 0.005);
}

// Known defect (mayfail): the upper box does not stay at rest on the lower one. Water between the two
// boxes, three or four particles partly inside the lower box's surface (2-9 mm under its top, less than
// the dx/2 past which they are put back out: RigidBodies::keep_water_out) and at 1500-1660 kg/m3 with
// the body's particles about them, takes some 25 kPa and pushes the upper box up with 840-1260 N/m for
// a few steps, against a weight of 141 N/m (1.0e-6: at 0.59 s and 1.12-1.15 s). It hops, and lands
// flat, tilted or over the lower box's edge as the round-off goes: over tolerances 0.8-1.3e-6 (with the
// water's collisions, 1 thread) it drifted 0.9-92 mm from 0.8 s to 1.2 s and ended flat in three of six;
// on 2 threads flat in two, and at 0.9e-6 thrown off the lower box (11.5 % energy).
// Before the collisions the lower box was kicked about as well (up to 35 mm) and two of six blew up.
// The assertions are the ones a resting stack must meet; they report when they fail.
TEST_CASE("the upper of two stacked bodies stays at rest on the lower one", "[bodies][validation][!mayfail]") {
  const Stack s = drop_stack();
  INFO("lower " << s.lower.transpose() << ", upper " << s.upper.transpose() << ", upper's angle " << s.upper_angle << ", energy gain " << s.energy_gain);
  CHECK(s.energy_gain < 0.05);
  CHECK(s.upper.y() > 0.04 + 0.04);                                 // on the lower box, not beside it
  CHECK(s.upper.y() == Approx(0.04 + 0.04 + 0.03).margin(0.002));  // on the lower box, flat
  CHECK(std::abs(s.upper_angle) < 0.01);
  CHECK(std::abs(s.upper.x() - s.lower.x()) < 0.08);  // its centre over the lower box
  CHECK(std::abs(s.upper_vy) < 0.005);
  CHECK((s.upper - s.upper_at_08).norm() < 0.004);
  CHECK((s.lower - s.lower_at_08).norm() < 0.004);
}

// Release from rest of a submerged 2D circle, ideal fluid: a = g (s - 1)/(s + C_a) downward, C_a = 1
// (issue 4: within 15 %, with no step-to-step sign oscillation). The tank is 12 radii wide and the circle
// 5 radii from the floor and the surface; walls raise the added mass a little. The acceleration is the
// slope of the body's velocity over the first 10 ms (10 steps). With the strongly coupled shell
// it holds for s = 1.5 and for s = 0.5, where the explicit hand-off blows up (docs/validation.md).
// The case itself is tests/rigid_body_cases.hpp's, shared with the passive solid.
TEST_CASE("release from rest of a heavy circle, strongly coupled shell", "[bodies][validation]") { cases::check_release(1.5, "bullet-shell"); }
TEST_CASE("release from rest of a light circle, strongly coupled shell", "[bodies][validation]") { cases::check_release(0.5, "bullet-shell"); }

// Water and a body exchange momentum exactly under WCSPH, whose pair terms are symmetric: a circle moving
// through a free blob of water (no walls, no gravity) with Bullet integrating it; the total momentum of
// water and body is kept to round-off. (Under ISPH the water's pressure term is the corrected difference
// form, which is not pairwise: docs/methods.md.)
TEST_CASE("water and a body keep their total momentum, WCSPH", "[bodies][wcsph]") {
  Simulation<2> sim(load_scene_text(
      cases::momentum_scene("{ model: wcsph, spacing: 0.01, wcsph: { sound_speed: 10, artificial_viscosity: 0.05 } }", 0.02, "bullet"),
      "momentum.yaml"));
  const auto& body = sim.bodies()->bodies()[0];
  auto total = [&] { return Vec<2>(cases::water_momentum(sim) + body.mass * body.state.velocity.head<2>()); };
  const Vec<2> p0 = total();
  sim.run(nullptr);
  const double scale = body.mass * 0.5;
  INFO("momentum before " << p0.transpose() << ", after " << total().transpose() << "; body velocity "
                          << body.state.velocity.transpose());
  CHECK((total() - p0).norm() < 1e-10 * scale);
  CHECK(body.state.velocity.x() < 0.5);  // the water did push back
}

// The same under ISPH, where the pair forces are not exactly opposite (the water keeps the corrected
// difference form of the gradient, the body takes the symmetric pair form: docs/methods.md), so water
// plus body lose momentum at the rate of the gradient's error. Measured (0.1 s, dx = 0.01 m): the body
// passes 1.6 of its 3.4 kg m/s to the water and the total falls by 4.4 % of the body's initial momentum
// (2.7 % of it in the first 10 ms, the water's impulsive start, measured before the gradient's fitted
// surface pressure, with which the total was 4.3 %; 4.2 % on 2 threads with this build). Without gravity the strong
// coupling's tolerance is in units of the standard gravity (with |g| = 0 it never converged).
TEST_CASE("water and a body keep their total momentum to the gradient's accuracy, ISPH", "[bodies]") {
  cases::check_momentum("bullet-shell", 0.06);  // lost to the gradient's error, measured 4.4 %
}

// The light cube of the stability suite (scenes/stability/density_ratio_3d.yaml at a density ratio of
// 0.05: 50 g, five particles across, its waterline some 20 water particles of 8 g). The water that runs
// into it at the free surface meets it inelastically (Isph::advance); handed the whole impulse after
// its coupled solve, it rocked with a sign-alternating angular velocity sixteen times larger each step
// and the run stopped at step 11 with 175 % more energy. Now it floats: the energy within a few percent.
TEST_CASE("a cube twenty times lighter than water floats in 3D with the strong coupling", "[bodies][stability]") {
  const char* text = R"(name: light-cube
dimension: 3
fluid: { model: isph, spacing: 0.02 }
time: { end: 0.1 }
tank: { size: [0.5, 0.5, 0.5] }
water:
  - box: { min: [0, 0, 0], max: [0.5, 0.5, 0.3] }
bodies:
  - { name: box, shape: { box: [0.1, 0.1, 0.1] }, density: 50, position: [0.25, 0.25, 0.3], coupling: bullet-shell }
)";
  // Released at half its height in the water, ten times its weight in buoyancy throws it out at
  // 1.3 m/s; the exit sets it turning (up to 93 rad/s for a few steps at 0.015 s, five particles across
  // against the water's impulses), and it leaves the water turning at 4-5 rad/s.
  Simulation<3> sim(load_scene_text(text, "light_cube.yaml"));
  double late_turn = 0;
  while (sim.time() < 0.1 - 1e-12) {
    sim.step();
    if (sim.time() > 0.05) late_turn = std::max(late_turn, sim.bodies()->bodies()[0].state.angular_velocity.norm());
  }
  INFO("energy gain " << sim.energy_gain() << ", fastest turn after 0.05 s " << late_turn << " rad/s");
  CHECK(sim.energy_gain() < 0.05);
  CHECK(late_turn < 10.0);  // before: 184 rad/s at step 10, growing sixteen-fold a step
}

TEST_CASE("an impact of surface water moves the body but is left out of its next trial acceleration when strongly coupled", "[bodies]") {
  // A 0.2 x 0.1 m box of 500 kg/m^3 (10 kg per metre of depth) in mid-air, far from the walls. Its wrench
  // gathers a body particle's pressure force (0, 20) N and a surface water particle's impact (30, 0) N:
  // Bullet takes both, but the next solve's first trial is the loads it is expected to keep, the impact
  // not among them (Isph::advance gives it once).
  RigidBodyInput in;
  in.name = "box", in.shape = BoxSpec{{0.2, 0.1}}, in.coupling = CouplingModel::bullet;
  in.density = 500, in.position = Vec3(1, 1, 0), in.velocity = in.angular_velocity = Vec3::Zero();
  in.orientation = Quaternion::Identity();
  const Vec<2> g(0, -9.81);
  RigidBodies<2> bodies({in}, g, 1.0, 0.01, Vec<2>(0, 0), Vec<2>(2, 2), {true, true, true, true});
  const double mass = bodies.bodies()[0].mass;
  REQUIRE(mass == Approx(10.0));
  Particles<2> p;
  p.add(Vec<2>(1, 1.05), ParticleKind::boundary);  // on the box's top face
  p.owner[0] = 0;
  p.add(Vec<2>(1.1, 1.0), ParticleKind::water);  // ran into its right face
  const std::vector<Vec<2>> reaction{Vec<2>(0, 20), Vec<2>(30, 0)};
  const std::vector<std::int32_t> reaction_owner{0, 0};
  bodies.gather_wrench(p, reaction, reaction_owner);
  const auto& body = bodies.bodies()[0];
  CHECK(body.force.x() == Approx(30.0));
  CHECK(body.force.y() == Approx(20.0));
  CHECK(body.impact_force.x() == Approx(30.0));
  CHECK(body.impact_force.y() == Approx(0.0).margin(1e-12));
  CHECK(body.impact_torque.z() == Approx(0.0).margin(1e-12));  // the water particle is level with the centre
  const double dt = 1e-3;
  bodies.step(dt, dt);
  // Bullet moved it with the impact: 3 m/s^2 along x over the step
  CHECK(body.state.velocity.x() == Approx(3.0 * dt).epsilon(1e-6));
  // the trial: gravity and the pressure force only
  CHECK(body.acceleration.x() == Approx(0.0).margin(1e-9));
  CHECK(body.acceleration.y() == Approx(20.0 / mass - 9.81).epsilon(1e-9));
  // An explicitly coupled body's next solve takes its prediction as it is: the impact stays in it.
  in.coupling = CouplingModel::bullet_explicit;
  RigidBodies<2> explicit_bodies({in}, g, 1.0, 0.01, Vec<2>(0, 0), Vec<2>(2, 2), {true, true, true, true});
  explicit_bodies.gather_wrench(p, reaction, reaction_owner);
  explicit_bodies.step(dt, dt);
  CHECK(explicit_bodies.bodies()[0].acceleration.x() == Approx(30.0 / mass).epsilon(1e-9));
}

TEST_CASE("water found past a body's first particles is put back to their depth, its velocity into the body taken off", "[bodies]") {
  // A 0.1 x 0.1 m box turned by 0.3 rad, moving at (0.5, 0) m/s and turning at 2 rad/s. Three water
  // particles run into its right face: one 7 mm inside it (past its first particles, dx/2 under the
  // face), one 3 mm inside (the pressure still holds it) and one dx/2 outside, where water at rest
  // stands. Only the first is moved, back to the first particles' depth (dx/2 under the face).
  RigidBodyInput in;
  in.name = "box", in.shape = BoxSpec{{0.1, 0.1}}, in.coupling = CouplingModel::bullet;
  in.density = 500, in.position = Vec3(0.5, 0.5, 0), in.velocity = Vec3(0.5, 0, 0), in.angular_velocity = Vec3(0, 0, 2);
  in.orientation = Quaternion(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  const double dx = 0.01;
  RigidBodies<2> bodies({in}, Vec<2>(0, -9.81), 1.0, dx, Vec<2>(0, 0), Vec<2>(1, 1), {true, true, true, true});
  Particles<2> p;
  bodies.add_particles(p, 2.6 * dx);
  bodies.place_particles(p);
  const Vec<2> centre(0.5, 0.5), right(std::cos(0.3), std::sin(0.3)), up(-std::sin(0.3), std::cos(0.3));
  const Vec<2> u(-1.0, 0.3);
  const std::vector<Vec<2>> start{centre + 0.043 * right + 0.01 * up, centre + 0.047 * right - 0.02 * up,
                                  centre + 0.055 * right + 0.03 * up};
  for (const auto& x : start) p.add(x, ParticleKind::water, u);
  const std::uint32_t first = p.id.back() - 2;
  NeighbourList<2> nl(2.6 * dx, 0.13 * dx);
  nl.rebuild(p);  // re-sorts the particles: found again by their ids
  CHECK(bodies.keep_water_out(p, nl) == 1);
  int seen = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::water) continue;
    const std::uint32_t k = p.id[i] - first;
    ++seen;
    if (k == 0) {
      const Vec<2> r = p.position[i] - centre;
      CHECK(r.dot(right) == Approx(0.045).epsilon(1e-12));  // dx/2 under the face
      CHECK(r.dot(up) == Approx(0.01).epsilon(1e-12));     // moved along its normal only
      const Vec<2> surface = Vec<2>(0.5, 0) + 2 * Vec<2>(-r.y(), r.x());
      CHECK((p.velocity[i] - surface).dot(right) == Approx(0).margin(1e-12));  // no longer into the body
      CHECK((p.velocity[i] - u).dot(up) == Approx(0).margin(1e-12));          // its slip along the face kept
    } else {
      CHECK((p.position[i] - start[k]).norm() < 1e-15);
      CHECK((p.velocity[i] - u).norm() < 1e-15);
    }
  }
  CHECK(seen == 3);
}
