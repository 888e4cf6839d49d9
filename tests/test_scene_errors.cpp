// Every kind of scene error names the file, the line and the key.
#include <catch2/catch.hpp>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "scene.hpp"
#include "scene_error.hpp"
#include "wcsph_solver.hpp"

using namespace flotsam;

namespace {
const char* good = R"(name: t
dimension: 2
fluid:
  model: isph
  spacing: 0.01
time:
  end: 0.1
tank:
  size: [0.5, 0.4]
water:
  - box: { min: [0, 0], max: [0.2, 0.2] }
)";

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  return testing::scene_error(text, "scene.yaml", sets);
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}
}  // namespace

TEST_CASE("a valid scene loads with its defaults", "[scene]") {
  const Scene s = load_scene_text(good, "scene.yaml");
  CHECK(s.fluid.spacing == 0.01);
  CHECK(s.fluid.pressure_poisson.solver == PoissonSolver::cg);
  CHECK(s.tank.walls == std::vector<std::string>{"left", "right", "bottom"});
  CHECK(s.gravity == std::vector<double>{0, -9.81});
  // the resolved scene reads back to the same scene
  const Scene again = load_scene_text(to_yaml(s), "resolved.yaml");
  CHECK(to_yaml(again) == to_yaml(s));
}

// A body thrown in faster than a fall through the water's height sets the default sound speed: ten times
// its 10 m/s, against 10 sqrt(2 g 0.2) = 19.8 m/s from the water alone.
TEST_CASE("a WCSPH scene's sound speed follows a fast body", "[scene]") {
  const Scene s = load_scene_text(std::string(good) + "bodies:\n  - { name: ball, shape: { circle: 0.02 }, density: 1200, "
                                                      "position: [0.3, 0.35], velocity: [0, -10] }\n",
                                  "scene.yaml", {"fluid.model=wcsph"});
  CHECK(s.fluid.wcsph.sound_speed == 0);  // the run's to derive
  CHECK(reference_sound_speed(s) == Approx(100));
}

TEST_CASE("scene errors name file, line, column and key", "[scene]") {
  using Catch::Matchers::Contains;
  // unknown key, with a suggestion
  CHECK_THAT(error_of(replace(good, "  spacing: 0.01", "  spacing: 0.01\n  spaceing: 0.02")),
             Contains("scene.yaml:6:3: fluid.spaceing: unknown key") && Contains("did you mean 'spacing'"));
  // wrong type
  CHECK_THAT(error_of(replace(good, "spacing: 0.01", "spacing: fine")),
             Contains("scene.yaml:5:12: fluid.spacing: expected the particle spacing (m), got 'fine'"));
  // missing required value
  CHECK_THAT(error_of(replace(good, "  end: 0.1\n", "  cfl: 0.1\n")),
             Contains("scene.yaml:7:3: time.end: required key is missing"));
  // out of range
  CHECK_THAT(error_of(replace(good, "dimension: 2", "dimension: 4")), Contains("scene.yaml:2:12: dimension"));
  // water outside the tank
  CHECK_THAT(error_of(replace(good, "max: [0.2, 0.2]", "max: [0.7, 0.2]")),
             Contains("scene.yaml:11:10: water[0].box: the box") && Contains("outside the tank"));
  // spacing larger than the tank
  CHECK_THAT(error_of(replace(good, "spacing: 0.01", "spacing: 0.3")),
             Contains("scene.yaml:5:12: fluid.spacing: the spacing 0.3 m leaves fewer than two particles"));
  // wrong list length
  CHECK_THAT(error_of(replace(good, "size: [0.5, 0.4]", "size: [0.5, 0.4, 1]")),
             Contains("scene.yaml:9:9: tank.size: expected the inner size of the tank (m) as a list of 2 numbers"));
  // unknown wall name
  CHECK_THAT(error_of(replace(good, "size: [0.5, 0.4]", "size: [0.5, 0.4]\n  walls: [left, front]")),
             Contains("scene.yaml:10:17: tank.walls[1]: expected one of: left, right, bottom, top"));
  // YAML syntax
  CHECK_THAT(error_of("dimension: [2\n"), Contains("scene.yaml:") && Contains("YAML syntax error"));
  // an unknown model
  CHECK_THAT(error_of(replace(good, "model: isph", "model: sph")),
             Contains("scene.yaml:4:10: fluid.model: expected one of: isph, wcsph, got 'sph'"));
  // the weakly compressible block
  CHECK_THAT(error_of(replace(good, "spacing: 0.01", "spacing: 0.01\n  wcsph: { density_diffusion: delta }")),
             Contains("scene.yaml:6:31: fluid.wcsph.density_diffusion: expected one of: none, molteni_colagrossi, antuono"));
  CHECK_THAT(error_of(replace(good, "spacing: 0.01", "spacing: 0.01\n  wcsph: { sound_speed: -3 }")),
             Contains("scene.yaml:6:25: fluid.wcsph.sound_speed: expected the reference speed of sound c0 (m/s) in (0"));
  // probes: a point outside the tank, a repeated name, an unknown kind
  const std::string probe = "\nprobes:\n  - { name: P1, kind: pressure, position: [0.5, 0.16] }\n";
  CHECK(error_of(good + probe).empty());
  CHECK_THAT(error_of(good + replace(probe, "0.5, 0.16", "0.7, 0.16")),
             Contains("scene.yaml:14:43: probes[0].position: component 0 (0.7 m) lies outside the tank, [0, 0.5] m"));
  CHECK_THAT(error_of(good + probe + "  - { name: P1, kind: water_level, position: [0.1, 0] }\n"),
             Contains("scene.yaml:15:13: probes[1].name: the name 'P1' is used twice"));
  CHECK_THAT(error_of(good + replace(probe, "kind: pressure", "kind: flow")),
             Contains("scene.yaml:14:23: probes[0].kind: expected one of: pressure, water_level, force, contact, got 'flow'"));
  CHECK_THAT(error_of(good + replace(probe, "kind: pressure", "kind: force")),
             Contains("scene.yaml:14:5: probes[0].obstacle: required key is missing"));
  // damping zones: outside the tank, too short, a rate that is not positive, a missing end
  const std::string zone = "\ndamping_zones:\n  - { start: [0.4, 0], end: [0.5, 0], rate: 20 }\n";
  CHECK(error_of(good + zone).empty());
  const Scene zoned = load_scene_text(good + zone, "scene.yaml");
  REQUIRE(zoned.damping_zones.size() == 1);
  CHECK(zoned.damping_zones[0].rate == 20);
  CHECK(to_yaml(load_scene_text(to_yaml(zoned), "resolved.yaml")) == to_yaml(zoned));
  CHECK_THAT(error_of(good + replace(zone, "end: [0.5, 0]", "end: [0.6, 0]")),
             Contains("scene.yaml:14:29: damping_zones[0].end: component 0 (0.6 m) lies outside the tank"));
  CHECK_THAT(error_of(good + replace(zone, "end: [0.5, 0]", "end: [0.405, 0]")),
             Contains("damping_zones[0].end: the zone is 0.005 m long, less than one particle spacing"));
  CHECK_THAT(error_of(good + replace(zone, "rate: 20", "rate: 0")),
             Contains("scene.yaml:14:45: damping_zones[0].rate: expected the full-strength relaxation rate (1/s) in (0"));
  CHECK_THAT(error_of(good + replace(zone, "end: [0.5, 0], ", "")),
             Contains("scene.yaml:14:5: damping_zones[0].end: required key is missing"));
}

TEST_CASE("a WCSPH scene resolves its sound speed and time-step factor", "[scene]") {
  const Scene s = load_scene_text(good, "scene.yaml", {"fluid.model=wcsph"});
  // 10 sqrt(2 g H) with the water's height H = 0.2 m
  CHECK(reference_sound_speed(s) == Approx(10 * std::sqrt(2 * 9.81 * 0.2)));
  CHECK(reference_sound_speed(load_scene_text(good, "scene.yaml", {"fluid.model=wcsph", "fluid.wcsph.sound_speed=50"})) == 50);
  CHECK(s.fluid.wcsph.cfl == 0.4);
  CHECK(s.time.cfl == 0.2);  // the incompressible model's, untouched
  CHECK(s.fluid.wcsph.density_diffusion == DensityDiffusionTerm::antuono);  // without it a dam break gained energy
  CHECK(s.fluid.wcsph.artificial_viscosity == 0);
  const Scene again = load_scene_text(to_yaml(s), "resolved.yaml");
  CHECK(to_yaml(again) == to_yaml(s));
}

TEST_CASE("command-line overrides (--set) change values and their errors say so", "[scene]") {
  using Catch::Matchers::Contains;
  const Scene s = load_scene_text(good, "scene.yaml", {"fluid.spacing=0.005", "fluid.pressure_poisson.solver=cholmod"});
  CHECK(s.fluid.spacing == 0.005);
  CHECK(s.fluid.pressure_poisson.solver == PoissonSolver::cholmod);
  CHECK(load_scene_text(good, "scene.yaml", {"water.0.box.max=[0.1, 0.1]"}).water[0].max[0] == 0.1);
  CHECK_THAT(error_of(good, {"fluid.spacing=-1"}), Contains("--set fluid.spacing: fluid.spacing: expected"));
  CHECK_THAT(error_of(good, {"fluid.spacng=0.1"}), Contains("--set fluid.spacng") && Contains("unknown key"));
  CHECK_THAT(error_of(good, {"fluid.spacing"}), Contains("expected key=value"));
}

// Without gravity the WCSPH sound speed has no default: a WCSPH scene must give it, an ISPH one (which
// does not use it) loads, and its resolved form reads back.
TEST_CASE("a scene without gravity: the sound speed only where WCSPH needs it", "[scene]") {
  using Catch::Matchers::Contains;
  const std::string isph = replace(good, "time:", "gravity: [0, 0]\ntime:");
  const Scene s = load_scene_text(isph, "scene.yaml");
  CHECK(reference_sound_speed(s) == 0);
  CHECK(to_yaml(load_scene_text(to_yaml(s), "resolved.yaml")) == to_yaml(s));
  CHECK_THAT(error_of(replace(isph, "model: isph", "model: wcsph")),
             Contains("fluid.wcsph.sound_speed: no gravity to set a default from"));
}

// Inputs the scene loader's fuzzer found (tools/fuzz.sh, docs/reliability.md), each once an error
// without the file and line (or a crash): every one is refused with file:line:column.
TEST_CASE("the fuzzer's findings are refused with file, line and column", "[scene]") {
  namespace fs = std::filesystem;
  std::size_t found = 0;
  for (const auto& entry : fs::directory_iterator(FLOTSAM_SOURCE_DIR "/tests/data/fuzz")) {
    const std::string path = entry.path().string();
    INFO(path);
    ++found;
    try {
      load_scene(path);
      FAIL("accepted");
    } catch (const SceneError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.rfind(path + ":", 0) == 0);
      CHECK(std::isdigit(static_cast<unsigned char>(what[path.size() + 1])));
    }
  }
  CHECK(found >= 1);
}

// What a careless or hostile file gets: the cause said plainly, with the file, line and key.
TEST_CASE("directories, binary files, tabs, duplicate keys and misspellings are said plainly", "[scene]") {
  const auto dir = std::filesystem::temp_directory_path() / ("flotsam_messages_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "a_directory");
  const auto load_error = [](const std::string& path) {
    try {
      load_scene(path);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(load_error((dir / "a_directory").string()) == (dir / "a_directory").string() + ": is a directory, not a scene file");
  const std::string binary = (dir / "binary.yaml").string();
  std::ofstream(binary, std::ios::binary) << std::string("\x7f" "ELF\x02\x01\x01\x00\x00", 9) << "name: x\n";
  CHECK(load_error(binary) == binary + ": this is not a text file (byte 0x7f at offset 0 is no UTF-8 text): a scene is YAML text");
  CHECK_THAT(error_of(std::string(good) + "probes: [\xff\xfe]\n"), Catch::Contains("byte 0xff at offset"));
  CHECK(error_of("name: t\n").find("a tab") == std::string::npos);
  CHECK(error_of(replace(good, "  spacing: 0.01", "\tspacing: 0.01")) == "scene.yaml:5:1: a tab in the indentation: YAML indents with spaces only");
  CHECK(error_of(replace(good, "name: t", "name: t   \t# a tab after the text is fine")).empty());
  CHECK(error_of(replace(good, "  spacing: 0.01", "  spacing: 0.01\n  spacing: 0.02")) ==
        "scene.yaml:6:3: fluid.spacing: given twice in this mapping, first at line 5");
  CHECK(error_of(std::string(good) + "bodies:\n  - { name: b, shape: { rectangle: [0.1, 0.05] }, densty: 800, position: [0.3, 0.3] }\n") ==
        "scene.yaml:13:51: bodies[0].densty: unknown key; did you mean 'density'?");
  CHECK_THAT(error_of(good, {"foo.bar=1"}), Catch::StartsWith("--set foo.bar: foo: unknown key"));
  // a motion table that is a directory
  std::ofstream((dir / "scene.yaml").string()) << replace(good, "  size: [0.5, 0.4]",
                                                         "  size: [0.5, 0.4]\n  motion: { kind: table, quantity: translation, file: a_directory }");
  CHECK_THAT(load_error((dir / "scene.yaml").string()), Catch::Contains("tank.motion.file: the motion table") &&
                                                            Catch::Contains("a_directory is a directory, not a file"));
  std::filesystem::remove_all(dir);
}

// time.max_dt: none leaves the step to the physics' limits, and reads back; without gravity and viscosity
// nothing would bound a step taken at rest, and the scene says so. A gravity that alone holds the step
// below the run's floor is refused at its key.
TEST_CASE("time.max_dt may be none where the physics bounds the step", "[scene]") {
  using Catch::Matchers::Contains;
  const std::string uncapped = replace(good, "end: 0.1", "end: 0.1\n  max_dt: none");
  const Scene s = load_scene_text(uncapped, "scene.yaml");
  CHECK(std::isinf(s.time.max_dt));
  CHECK(to_yaml(load_scene_text(to_yaml(s), "resolved.yaml")) == to_yaml(s));
  CHECK_THAT(error_of(replace(uncapped, "time:", "gravity: [0, 0]\ntime:"), {"fluid.viscosity=0"}),
             Contains("scene.yaml:9:11: time.max_dt: none needs gravity or viscosity"));
  CHECK_THAT(error_of(uncapped, {"time.max_dt=never"}), Contains("time.max_dt: expected the largest time step (s), or none"));
  CHECK_THAT(error_of(good, {"gravity=[0, -1e30]"}),
             Contains("--set gravity: gravity: its step limit") && Contains("is below 1e-9 of time.end = 0.1 s"));
}

// The density term's relaxation is a time (s), so that its rate does not follow the step; the fraction
// a step of before is refused with the conversion.
TEST_CASE("the density term's relaxation is a time, and the old fraction is refused with its conversion", "[scene]") {
  using Catch::Matchers::Contains;
  CHECK(load_scene_text(good, "scene.yaml").fluid.pressure_poisson.relaxation_time == 0.01);
  CHECK(load_scene_text(good, "scene.yaml", {"fluid.pressure_poisson.relaxation_time=0.02"})
            .fluid.pressure_poisson.relaxation_time == 0.02);
  CHECK_THAT(error_of(good, {"fluid.pressure_poisson.relaxation=0.1"}),
             Contains("fluid.pressure_poisson.relaxation: replaced by relaxation_time (s)") &&
                 Contains("relaxation_time: 0.01"));
  CHECK_THAT(error_of(good, {"fluid.pressure_poisson.relaxation_time=0"}),
             Contains("fluid.pressure_poisson.relaxation_time: expected the density term's relaxation time (s)"));
}

