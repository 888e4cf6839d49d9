// A scene's geometry checked before anything is built (src/body_inputs.hpp, the loader): bodies,
// obstacles and walls that overlap where the run starts are refused with both names, the depth and the
// key to change, unless the scene lists the contact in `overlaps`; bodies that touch (stacked boxes) stay
// legal; water regions that hold no particle are refused; a mesh whose shells overlap and a gravity far
// from Earth's are warned of.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "body_inputs.hpp"
#include "scene.hpp"
#include "simulation.hpp"

using namespace flotsam;
using Catch::Matchers::Contains;

namespace {
const char* tank_2d = R"(name: t
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.1 }
tank: { size: [0.6, 0.4] }
water:
  - box: { min: [0, 0], max: [0.6, 0.2] }
bodies:
  - { name: a, shape: { rectangle: [0.1, 0.05] }, density: 800, position: [0.2, 0.3] }
  - { name: b, shape: { rectangle: [0.1, 0.05] }, density: 800, position: [0.4, 0.3] }
)";

template <int Dim>
std::string overlap_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    require_no_overlaps<Dim>(load_scene_text(text, "t.yaml", sets));
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("bodies that overlap each other or a wall at the start are refused, with both names and the depth", "[geometry]") {
  CHECK(overlap_error<2>(tank_2d).empty());
  const std::string both = overlap_error<2>(tank_2d, {"bodies.1.position=[0.25, 0.3]"});
  CHECK_THAT(both, Contains("--set bodies[1].position: solids overlap where the run starts, by more than a quarter of the spacing (2.5 mm)") &&
                       Contains("body 'b' and body 'a' overlap by 50 mm") && Contains("move it (bodies[1].position)") &&
                       Contains("give it overlaps: [a]"));
  CHECK_THAT(overlap_error<2>(tank_2d, {"bodies.1.position=[0.58, 0.3]"}), Contains("body 'b' and the right wall overlap by 30 mm"));
  CHECK_THAT(overlap_error<2>(tank_2d, {"bodies.1.position=[0.4, 0.01]"}), Contains("body 'b' and the bottom wall overlap by 15 mm"));
  CHECK_THAT(overlap_error<2>(tank_2d, {"bodies.1.position=[0.6, 0.3]"}), Contains("body 'b' and the right wall overlap by 50 mm"));
  // larger than the tank: both walls named; the file's line where the body is given
  const std::string large = overlap_error<2>(tank_2d, {"bodies.1.shape.rectangle=[1.0, 0.05]"});
  CHECK_THAT(large, Contains("t.yaml:10:") && Contains("the right wall overlap by 300 mm") && Contains("the left wall overlap by 100 mm"));
}

TEST_CASE("bodies that touch stay legal, and a contact the scene means is allowed", "[geometry]") {
  CHECK(overlap_error<2>(tank_2d, {"bodies.1.position=[0.2, 0.35]"}).empty());     // stacked
  CHECK(overlap_error<2>(tank_2d, {"bodies.1.position=[0.2, 0.348]"}).empty());    // 2 mm in: within a quarter spacing
  CHECK_FALSE(overlap_error<2>(tank_2d, {"bodies.1.position=[0.2, 0.345]"}).empty());  // 5 mm in
  CHECK(overlap_error<2>(tank_2d, {"bodies.0.position=[0.2, 0.025]"}).empty());   // resting on the floor
  CHECK(overlap_error<2>(tank_2d, {"bodies.1.position=[0.25, 0.3]", "bodies.1.overlaps=[a]"}).empty());
  CHECK(overlap_error<2>(tank_2d, {"bodies.1.position=[0.25, 0.3]", "bodies.0.overlaps=[b]"}).empty());
  CHECK(overlap_error<2>(tank_2d, {"bodies.1.position=[0.4, 0.01]", "bodies.1.overlaps=[bottom]"}).empty());
  CHECK_THAT(overlap_error<2>(tank_2d, {"bodies.1.overlaps=[c]"}),
             Contains("--set bodies[1].overlaps: bodies[1].overlaps[0]: expected the name of another body, an obstacle or a wall") &&
                 Contains("got 'c'"));
  CHECK_THAT(overlap_error<2>(tank_2d, {"bodies.1.overlaps=[b]"}), Contains("got 'b'"));  // not itself
  // the key survives the resolved scene (a resume compares it)
  const Scene s = load_scene_text(tank_2d, "t.yaml", {"bodies.1.overlaps=[a, bottom]"});
  CHECK(load_scene_text(to_yaml(s), "again.yaml").bodies[1].overlaps == std::vector<std::string>{"a", "bottom"});
}

TEST_CASE("3D: a sphere in a box, an obstacle in the floor and a mesh through a wall are refused", "[geometry]") {
  const char* tank_3d = R"(name: t3
dimension: 3
fluid: { model: isph, spacing: 0.05 }
time: { end: 0.1 }
tank: { size: [1, 1, 1] }
water:
  - box: { min: [0, 0, 0], max: [1, 1, 0.3] }
bodies:
  - { name: ball, shape: { sphere: 0.1 }, density: 500, position: [0.3, 0.5, 0.6] }
  - { name: crate, shape: { box: [0.2, 0.2, 0.2] }, density: 500, position: [0.7, 0.5, 0.6] }
obstacles:
  - { name: pier, shape: { box: [0.1, 0.1, 0.4] }, position: [0.5, 0.2, 0.2] }
)";
  CHECK(overlap_error<3>(tank_3d).empty());
  CHECK_THAT(overlap_error<3>(tank_3d, {"bodies.0.position=[0.55, 0.5, 0.6]"}), Contains("body 'crate' and body 'ball' overlap by 50 mm"));
  CHECK_THAT(overlap_error<3>(tank_3d, {"obstacles.0.position=[0.5, 0.2, 0.15]"}),
             Contains("obstacle 'pier' and the bottom wall overlap by 50 mm") && Contains("obstacles[0].position"));
  CHECK(overlap_error<3>(tank_3d, {"obstacles.0.position=[0.5, 0.2, 0.15]", "obstacles.0.overlaps=[bottom]"}).empty());
  const std::string mesh = std::string(FLOTSAM_SOURCE_DIR) + "/scenes/meshes/log.obj";
  CHECK_THAT(overlap_error<3>(tank_3d, {"bodies.1.shape={mesh: {file: " + mesh + ", scale: 3}}", "bodies.1.position=[0.98, 0.5, 0.6]"}),
             Contains("body 'crate' and the right wall overlap by"));
}

TEST_CASE("water regions that hold no particle are refused unless the scene gives an empty list", "[geometry]") {
  // the only box of water lies inside a body
  const char* drowned = R"(name: w
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 0.1 }
tank: { size: [0.6, 0.4] }
water:
  - box: { min: [0.2, 0.1], max: [0.3, 0.15] }
bodies:
  - { name: a, shape: { rectangle: [0.2, 0.1] }, density: 800, position: [0.25, 0.12] }
)";
  CHECK_THROWS_WITH(Simulation<2>(load_scene_text(drowned, "w.yaml")),
                    Contains("w.yaml:7:") && Contains("water: its regions hold no water particle at spacing 0.01 m") &&
                        Contains("give water: [] for a scene that is meant to have none"));
  CHECK_NOTHROW(Simulation<2>(load_scene_text(drowned, "w.yaml", {"water=[]"})));
}

TEST_CASE("a mesh whose shells overlap and a gravity far from Earth's are warned of", "[geometry]") {
  const auto dir = std::filesystem::temp_directory_path() / ("flotsam_shells_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // two unit cubes, the second moved by half its side along x: their volume is 1.5, not 2
  std::ofstream obj((dir / "two_cubes.obj").string());
  for (double shift : {0.0, 0.5}) {
    for (int k = 0; k < 8; ++k) obj << "v " << shift + (k & 1) << ' ' << ((k >> 1) & 1) << ' ' << ((k >> 2) & 1) << "\n";
  }
  const int faces[12][3] = {{1, 3, 4}, {1, 4, 2}, {5, 6, 8}, {5, 8, 7}, {1, 2, 6}, {1, 6, 5},
                            {3, 7, 8}, {3, 8, 4}, {1, 5, 7}, {1, 7, 3}, {2, 4, 8}, {2, 8, 6}};
  for (int cube = 0; cube < 2; ++cube)
    for (const auto& f : faces) obj << "f " << f[0] + 8 * cube << ' ' << f[1] + 8 * cube << ' ' << f[2] + 8 * cube << "\n";
  obj.close();
  const std::string scene = (dir / "s.yaml").string();
  std::ofstream(scene) << R"(name: s
dimension: 3
fluid: { model: isph, spacing: 0.05 }
time: { end: 0.1 }
tank: { size: [1, 1, 1] }
water:
  - box: { min: [0, 0, 0], max: [1, 1, 0.3] }
bodies:
  - { name: cubes, shape: { mesh: { file: two_cubes.obj, scale: 0.1 } }, density: 500, position: [0.4, 0.4, 0.6] }
)";
  const Scene s = load_scene(scene);
  REQUIRE(s.warnings.size() == 1);
  CHECK_THAT(s.warnings[0], Contains("s.yaml:9:") && Contains("bodies[0].shape.mesh.file") &&
                                Contains("two of the mesh's closed shells overlap"));
  const std::string car = "bodies.0.shape.mesh.file=" + std::string(FLOTSAM_SOURCE_DIR) + "/scenes/meshes/car.stl";
  CHECK(load_scene(scene, {car, "bodies.0.shape.mesh.scale=1"}).warnings.empty());
  const auto warned = load_scene(scene, {car, "bodies.0.shape.mesh.scale=1", "gravity=[0, 0, -98.1]"}).warnings;
  REQUIRE(warned.size() == 1);
  CHECK_THAT(warned[0], Contains("gravity: |g| = 98.1 m/s^2, where Earth's is 9.78 to 9.83 m/s^2"));
  std::filesystem::remove_all(dir);
}
