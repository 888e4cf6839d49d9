// `flotsam study` (src/study.hpp): the study file's checks, the grid's combinations, the Pareto front,
// and a small study run end to end with the program itself, its CSV, markdown and plots read back.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "scene.hpp"
#include "study.hpp"
#include "svg_plot.hpp"

using namespace flotsam;
using Catch::Matchers::Contains;

namespace {

std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() / "flotsam_test_study";
  std::filesystem::create_directories(d);
  return d;
}

// A held box in still water whose height is known exactly: its validation entry's error is 0.01 / 0.31.
const char* scene_text = R"(name: held
dimension: 2
fluid: { model: isph, spacing: 0.02 }
time: { end: 0.02 }
tank: { size: [0.6, 0.4] }
water:
  - box: { min: [0, 0], max: [0.6, 0.2] }
bodies:
  - { name: box, shape: { rectangle: [0.1, 0.1] }, density: 500, position: [0.3, 0.3], held_until: 1 }
validation:
  - { name: height, quantity: { body: box, value: position, component: y }, reference: { formula: '0.31' }, tolerance: 0.05 }
)";

std::string write(const std::string& name, const std::string& text) {
  const auto path = temp_dir() / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string study_error(const std::string& text) {
  try {
    load_study(write("study.yaml", text));
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("a study's grid runs every combination, the first key slowest", "[study]") {
  write("held.yaml", scene_text);
  const Study s = load_study(write("study.yaml", "scene: held.yaml\ngrid:\n  fluid.spacing: [0.02, 0.01]\n"
                                                 "  coupling: [bullet, bullet-explicit]\nset: { time.end: 0.01 }\n"));
  const auto c = s.combinations();
  REQUIRE(c.size() == 4);
  CHECK(c[0] == std::vector<std::string>{"time.end=0.01", "fluid.spacing=0.02", "coupling=bullet"});
  CHECK(c[1] == std::vector<std::string>{"time.end=0.01", "fluid.spacing=0.02", "coupling=bullet-explicit"});
  CHECK(c[3] == std::vector<std::string>{"time.end=0.01", "fluid.spacing=0.01", "coupling=bullet-explicit"});
  CHECK(s.errors == std::vector<std::string>{"height"});  // all the scene's entries by default
  CHECK(s.name == "study");
}

TEST_CASE("study errors name the study file's line and key", "[study]") {
  write("held.yaml", scene_text);
  CHECK_THAT(study_error("grid:\n  fluid.spacing: [0.02]\n"), Contains("study.yaml:1:1: scene: required key is missing"));
  CHECK_THAT(study_error("scene: nowhere.yaml\ngrid: { fluid.spacing: [0.02] }\n"), Contains("scene: no such file"));
  CHECK_THAT(study_error("scene: held.yaml\ngrid:\n  fluid.spacing: 0.02\n"),
             Contains("study.yaml:3:18: grid.fluid.spacing: expected a list of values"));
  // a value the scene refuses stops the study before any run, at the key that gave it
  CHECK_THAT(study_error("scene: held.yaml\ngrid:\n  fluid.spacing: [0.02, fine]\n"),
             Contains("study.yaml:3:18: grid.fluid.spacing: the scene refuses the combination fluid.spacing=fine") &&
                 Contains("expected the particle spacing (m), got 'fine'"));
  CHECK_THAT(study_error("scene: held.yaml\ngrid: { fluid.spacing: [0.02] }\nerrors: [front]\n"),
             Contains("study.yaml:3:10: errors[0]: the scene") && Contains("has no validation entry 'front'"));
  CHECK_THAT(study_error("scene: held.yaml\ngrid: { fluid.spacing: [0.02] }\nthreds: 2\n"),
             Contains("study.yaml:3:1: threds: unknown key") && Contains("did you mean 'threads'"));
}

TEST_CASE("the Pareto front: the points no other beats in both", "[study]") {
  std::vector<PlotPoint> p{{1, 0.5, "a"}, {2, 0.2, "b"}, {3, 0.3, "c"}, {4, 0.1, "d"}, {2, 0.6, "e"}, {5, 0.1, "f"}};
  mark_pareto_front(p);
  CHECK(p[0].marked);
  CHECK(p[1].marked);
  CHECK_FALSE(p[2].marked);  // b is faster and better
  CHECK(p[3].marked);
  CHECK_FALSE(p[4].marked);
  CHECK_FALSE(p[5].marked);  // d is as good and faster
}

// Two runs of the held box at two spacings with the program itself: each row finished (status 0, the
// entry within its tolerance) with the entry's error in closed form, a plot per entry.
TEST_CASE("a study runs, and writes its CSV, table and plot", "[study]") {
  write("held.yaml", scene_text);
  const auto out = temp_dir() / "out";
  std::filesystem::remove_all(out);
  const Study s = load_study(write("small.yaml", "scene: held.yaml\ngrid: { fluid.spacing: [0.02, 0.01] }\n"
                                                 "threads: 1\nparallel: 2\noutput: " + out.string() + "\n"));
  CHECK(run_study(s, FLOTSAM_PROGRAM) == 0);
  const std::string csv = read(out / "study.csv");
  INFO(csv);
  CHECK_THAT(csv, Contains("run,fluid.spacing,status,wall_s,steps,peak_memory_mb,height_rms,height_max,height_passed"));
  std::istringstream rows(csv);
  std::string line;
  std::getline(rows, line);
  int n = 0;
  while (std::getline(rows, line)) {
    ++n;
    std::vector<std::string> cell;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cell.push_back(c);
    REQUIRE(cell.size() == 9);
    CHECK(cell[1] == (n == 1 ? "0.02" : "0.01"));
    CHECK(cell[2] == "0");                             // finished, every entry passed
    CHECK(std::stod(cell[3]) > 0);                     // wall time
    CHECK(std::stoi(cell[4]) >= 20);                   // steps: 0.02 s at dt <= 1e-3 s
    CHECK(std::stod(cell[5]) > 1);                     // peak memory, MB
    CHECK(std::stod(cell[6]) == Approx(0.01 / 0.31).epsilon(1e-4));
    CHECK(cell[8] == "1");
  }
  CHECK(n == 2);
  CHECK_THAT(read(out / "study.md"), Contains("| run | `fluid.spacing` | status |"));
  CHECK_THAT(read(out / "height.svg"), Contains("<svg") && Contains("Pareto front"));
  CHECK(std::filesystem::exists(out / "run_001.h5"));
  CHECK(std::filesystem::exists(out / "run_002.log"));
}
