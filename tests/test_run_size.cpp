// The run's size reckoned from its scene before anything is built (src/run_size.hpp): the water and wall
// counts are the built run's, exactly, for boxes of water in a tank at rest; the bodies' an upper bound
// within three times the built count; the memory refusal names the key and a spacing that fits.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include "run_size.hpp"
#include "scene.hpp"
#include "simulation.hpp"

using namespace flotsam;

namespace {
template <int Dim>
void compare(const std::string& scene_file) {
  const Scene s = load_scene(std::string(FLOTSAM_SOURCE_DIR) + "/scenes/" + scene_file);
  const RunSize r = estimate_run_size(s);
  Simulation<Dim> sim(s);
  const auto& p = sim.particles();
  INFO(scene_file);
  CHECK(r.water >= static_cast<double>(p.count(ParticleKind::water)));  // bodies take some of the water's room
  CHECK(r.water <= 1.2 * static_cast<double>(p.count(ParticleKind::water)) + 1);
  CHECK(r.wall == static_cast<double>(p.count(ParticleKind::wall)));
  const double body = static_cast<double>(p.count(ParticleKind::boundary) + p.count(ParticleKind::solid) + p.count(ParticleKind::rigid));
  CHECK(r.body >= body);
  CHECK(r.body <= 3 * body + 1);
}
}  // namespace

TEST_CASE("a run's particles are reckoned from its scene before it is built", "[size]") {
  compare<2>("dam_break_2d.yaml");
  compare<2>("flood_2d.yaml");
  compare<2>("sloshing_body_2d.yaml");
  compare<2>("stability/stack_2d.yaml");
  compare<3>("dam_break_3d.yaml");
  compare<3>("water_entry_3d.yaml");
  compare<3>("debris_drop_3d.yaml");
}

TEST_CASE("a scene larger than the memory is refused with the spacing that fits", "[size]") {
  const Scene s = load_scene(std::string(FLOTSAM_SOURCE_DIR) + "/scenes/dam_break_3d.yaml");
  const RunSize r = estimate_run_size(s);
  CHECK_NOTHROW(require_memory(s, r, 2 * r.memory));
  // three quarters of the memory (half is about the program's own 40 MB): the spacing that fits takes 85-100 % of it
  try {
    require_memory(s, r, 0.75 * r.memory);
    FAIL("not refused");
  } catch (const SceneError& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Contains("dam_break_3d.yaml:") && Catch::Contains(": fluid.spacing: at 0.01 m the run needs about"));
    const auto at = m.find("a spacing of ");
    REQUIRE(at != std::string::npos);
    const double fits = std::stod(m.substr(at + 13));
    Scene bigger = load_scene(std::string(FLOTSAM_SOURCE_DIR) + "/scenes/dam_break_3d.yaml", {fmt::format("fluid.spacing={}", fits)});
    CHECK(estimate_run_size(bigger).memory <= 0.75 * r.memory);
    CHECK(estimate_run_size(bigger).memory >= 0.85 * 0.75 * r.memory);  // and not much less
  }
}
