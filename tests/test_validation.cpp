// Validation entries (src/validation.hpp): the formulas they are written in, the scene errors they can
// raise, and errors that a run reports against references whose error is known in closed form.
#include <H5Cpp.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "expression.hpp"
#include "scene_error.hpp"
#include "simulation.hpp"

using namespace flotsam;
using Catch::Matchers::Contains;

namespace {

double eval(const std::string& text, double t = 0, double g = 9.81) { return Expression(text, {"t", "g"}).evaluate({t, g}); }

std::string formula_error(const std::string& text) {
  try {
    Expression(text, {"t", "g"});
  } catch (const ExpressionError& e) {
    return std::string(e.what()) + " @" + std::to_string(e.column);
  }
  return "";
}

// A box held where it starts (held_until covers the run) in still water: its position is known exactly.
std::string held_scene(const std::string& validation) {
  return R"(name: held
dimension: 2
fluid: { model: isph, spacing: 0.02 }
time: { end: 0.03 }
tank: { size: [0.6, 0.4] }
water:
  - box: { min: [0, 0], max: [0.6, 0.2] }
bodies:
  - { name: box, shape: { rectangle: [0.1, 0.1] }, density: 500, position: [0.3, 0.3], held_until: 1 }
probes:
  - { name: level, kind: water_level, position: [0.05, 0] }
validation:
)" + validation;
}

std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() / "flotsam_test_validation";
  std::filesystem::create_directories(d);
  return d;
}

ValidationResult run_one(const std::string& text) {
  Simulation<2> sim(load_scene_text(text, (temp_dir() / "held.yaml").string()));
  sim.run(nullptr);
  const auto r = sim.validation().results();
  REQUIRE(r.size() == 1);
  return r[0];
}

}  // namespace

TEST_CASE("formulas: precedence, functions and pi", "[validation]") {
  CHECK(eval("1 + 2 * 3") == 7);
  CHECK(eval("(1 + 2) * 3") == 9);
  CHECK(eval("2 ^ 3 ^ 2") == 512);  // right-associative
  CHECK(eval("-2 ^ 2") == -4);
  CHECK(eval("2 ^ -1") == 0.5);
  CHECK(eval("0.5 * g * t^2", 2.0) == Approx(19.62));
  CHECK(eval("sqrt(0.2 / (2 * g))") == Approx(std::sqrt(0.2 / 19.62)));
  CHECK(eval("max(t, 1) + min(t, 1)", 3.0) == 4);
  CHECK(eval("atan2(1, 1)") == Approx(M_PI / 4));
  CHECK(eval("cos(pi)") == Approx(-1));
  CHECK(eval("1.5e-3 * exp(-t) * sin(2*pi*t)", 0.25) == Approx(1.5e-3 * std::exp(-0.25)));
  CHECK(Expression("1000 * g", {"t", "g"}).uses("t") == false);
  CHECK(Expression("t * g", {"t", "g"}).uses("t"));
}

TEST_CASE("formula errors say what and where", "[validation]") {
  CHECK_THAT(formula_error("1 + "), Contains("ends where a number") && Contains("@5"));
  CHECK_THAT(formula_error("2 * (t + 1"), Contains("'(' at column 5 is not closed"));
  CHECK_THAT(formula_error("0.5 * h * t"), Contains("unknown name 'h'") && Contains("@7"));
  CHECK_THAT(formula_error("sine(t)"), Contains("unknown function 'sine'") && Contains("@1"));
  CHECK_THAT(formula_error("max(t)"), Contains("max() takes two arguments"));
  CHECK_THAT(formula_error("t t"), Contains("unexpected 't'") && Contains("@3"));
  CHECK_THAT(formula_error(""), Contains("empty"));
}

TEST_CASE("validation entries: scene errors name the file, line and key", "[validation][scene]") {
  const std::string ok = "  - { name: y, quantity: { body: box, value: position, component: y }, "
                         "reference: { formula: '0.3' }, tolerance: 0.01 }\n";
  CHECK(testing::scene_error(held_scene(ok), "s.yaml").empty());
  CHECK_THAT(testing::scene_error(held_scene("  - { name: y, quantity: { body: boxx, value: speed }, reference: { formula: '0' }, tolerance: 1 }\n"), "s.yaml"),
             Contains("s.yaml:13:") && Contains("validation[0].quantity.body: no body is named 'boxx'"));
  CHECK_THAT(testing::scene_error(held_scene("  - { name: y, quantity: { front: x, probe: level }, reference: { formula: '0' }, tolerance: 1 }\n"), "s.yaml"),
             Contains("validation[0].quantity: expected exactly one of front, probe, body, draft, got front and probe"));
  CHECK_THAT(testing::scene_error(held_scene("  - { name: y, quantity: { front: x }, reference: { formula: '0.5 * h' }, tolerance: 1 }\n"), "s.yaml"),
             Contains("validation[0].reference.formula: unknown name 'h'") && Contains("at character 7 of '0.5 * h'"));
  CHECK_THAT(testing::scene_error(held_scene("  - { name: y, quantity: { front: x }, reference: { formula: 't' }, window: [0.5, 0.01], tolerance: 1 }\n"), "s.yaml"),
             Contains("validation[0].window: expected [from, to] with 0 <= from < to (s), got [0.5, 0.01]"));
  CHECK_THAT(testing::scene_error(held_scene("  - { name: y, quantity: { probe: level, component: x }, reference: { formula: '0' }, tolerance: 1 }\n"), "s.yaml"),
             Contains("validation[0].quantity.component: the water_level probe 'level' reads one value"));
  CHECK_THAT(testing::scene_error(held_scene("  - { name: y, quantity: { draft: box, levels: [box] }, reference: { formula: '0' }, tolerance: 1 }\n"), "s.yaml"),
             Contains("validation[0].quantity.levels[0]: no probe is named 'box'"));
  CHECK_THAT(testing::scene_error(held_scene("  - { name: y, quantity: { front: x }, reference: { file: nowhere.csv, time: t, value: v }, tolerance: 1 }\n"), "s.yaml"),
             Contains("validation[0].reference.file: cannot open the reference table"));
  CHECK_THAT(testing::scene_error(held_scene("  - { name: y, quantity: { front: x }, reference: { formula: '0' }, tolerance: 0 }\n"), "s.yaml"),
             Contains("validation[0].tolerance: expected"));
  CHECK_THAT(testing::scene_error(held_scene("  - { name: y, quantity: { front: x }, reference: { formula: '0' }, tolerance: 1, error: mean }\n"), "s.yaml"),
             Contains("validation[0].error: expected one of: rms, max"));
  CHECK_THAT(testing::scene_error(held_scene(ok + ok), "s.yaml"), Contains("validation[1].name: the name 'y' is used twice"));
  // a table: a missing column and a bad cell name the table's own line
  const auto csv = temp_dir() / "bad.csv";
  std::ofstream(csv) << "# a comment\nT,X\n0,0.3\n1,abc\n";
  const std::string table = "  - { name: y, quantity: { front: x }, reference: { file: " + csv.string() +
                            ", time: T, value: {}, time_scale: 0.01 }, tolerance: 1 }\n";
  auto with_value = [&](const std::string& v) {
    std::string t = table;
    return t.replace(t.find("{}"), 2, v);
  };
  CHECK_THAT(testing::scene_error(held_scene(with_value("Z")), "s.yaml"), Contains("bad.csv:2: no column 'Z' (the header names: T, X)"));
  CHECK_THAT(testing::scene_error(held_scene(with_value("X")), "s.yaml"), Contains("bad.csv:4: 'abc' in column 'X' is not a finite number"));
  // the resolved scene reads back to the same scene
  const Scene s = load_scene_text(held_scene(ok), "s.yaml");
  CHECK(to_yaml(load_scene_text(to_yaml(s), "again.yaml")) == to_yaml(s));
}

// The held box's height is 0.3 m exactly: against 0.3 the error is zero; against 0.31 every point is
// 0.01 m off, an RMS and a largest error of 0.01 / 0.31 relative, 0.01 m absolute.
TEST_CASE("a formula reference: errors known in closed form", "[validation]") {
  const auto exact = run_one(held_scene("  - { name: y, quantity: { body: box, value: position, component: y }, "
                                        "reference: { formula: '0.3' }, tolerance: 1e-9 }\n"));
  CHECK(exact.passed);
  CHECK(exact.rms < 1e-12);
  CHECK(exact.points >= 20);  // t = 0 and every step, dt <= 1e-3 s
  const auto off = run_one(held_scene("  - { name: y, quantity: { body: box, value: position, component: y }, "
                                      "reference: { formula: '0.3 + 0.01' }, window: [0.01, 0.03], tolerance: 0.03 }\n"));
  CHECK(off.rms == Approx(0.01 / 0.31).epsilon(1e-9));
  CHECK(off.max == Approx(0.01 / 0.31).epsilon(1e-9));
  CHECK_FALSE(off.passed);  // 3.2 % against 3 %
  CHECK(off.reference_time.front() > 0.0099);
  CHECK(off.reference_time.back() == Approx(0.03));
  const auto absolute = run_one(held_scene("  - { name: y, quantity: { body: box, value: position, component: y }, "
                                           "reference: { formula: '0.31' }, relative: false, error: max, tolerance: 0.0101 }\n"));
  CHECK(absolute.max == Approx(0.01).epsilon(1e-9));
  CHECK(absolute.passed);
  // a time-dependent formula: the held box against a fall from 0.3 m, error g t^2 / 2 at each sample
  const auto fall = run_one(held_scene("  - { name: y, quantity: { body: box, value: position, component: y }, "
                                       "reference: { formula: '0.3 - 0.5 * g * t^2' }, relative: false, error: max, tolerance: 1 }\n"));
  CHECK(fall.max == Approx(0.5 * 9.81 * 0.03 * 0.03).epsilon(1e-9));
}

// A table is met at its own rows, the run interpolated there: rows (T, X) = (0, 0.3), (1, 0.31),
// (2, 0.3) scaled by 0.01 s to t = 0, 0.01, 0.02 s; the box's x stays 0.3 m: errors 0, 0.01, 0 m.
TEST_CASE("a table reference: met at its rows, scaled", "[validation]") {
  const auto csv = temp_dir() / "steps.csv";
  std::ofstream(csv) << "# the box's x, in hundredths of a second\nT,X\n0,0.3\n1,0.31\n2,0.3\n5,0.3\n";
  const auto r = run_one(held_scene("  - { name: x, quantity: { body: box, value: position, component: x }, "
                                    "reference: { file: " + csv.string() + ", time: T, value: X, time_scale: '0.1 / 10' }, "
                                    "window: [0, 0.025], tolerance: 0.1 }\n"));
  REQUIRE(r.points == 3);
  CHECK(r.reference_time[1] == Approx(0.01));
  CHECK(r.rms == Approx(0.01 / std::sqrt(3.0) / 0.31).epsilon(1e-9));
  CHECK(r.max == Approx(0.01 / 0.31).epsilon(1e-9));
  CHECK(r.passed);
}

// An entry whose window the run does not reach fails and says why; its errors over what it covered stay.
TEST_CASE("a run that ends before the window's end fails the entry", "[validation]") {
  Simulation<2> sim(load_scene_text(held_scene("  - { name: y, quantity: { body: box, value: position, component: y }, "
                                               "reference: { formula: '0.3' }, tolerance: 1 }\n"),
                                    "held.yaml"));
  sim.run(nullptr, {}, 0.01);
  const auto r = sim.validation().results();
  REQUIRE(r.size() == 1);
  CHECK_FALSE(r[0].passed);
  CHECK_THAT(r[0].note, Contains("the run ended at t = 0.01 s, before the window's end (0.03 s)"));
}

// The draft of the held box: the waterline (0.2 m, the level probe) less its bottom (0.25 m): -0.05 m,
// within the level probe's reading of the surface (a quarter spacing).
TEST_CASE("a draft reads the waterline less the body's lowest point", "[validation]") {
  const auto r = run_one(held_scene("  - { name: d, quantity: { draft: box, levels: [level] }, "
                                    "reference: { formula: '-0.05' }, relative: false, error: max, tolerance: 0.005 }\n"));
  INFO("largest error " << r.max << " m");
  CHECK(r.passed);
}

// /validation/<name> in the run's file: the errors, the samples and the compared points.
TEST_CASE("validation results are written to /validation/<name>", "[validation][output]") {
  Simulation<2> sim(load_scene_text(held_scene("  - { name: y, quantity: { body: box, value: position, component: y }, "
                                               "reference: { formula: '0.31' }, tolerance: 0.05 }\n"),
                                    "held.yaml"));
  const std::string path = (temp_dir() / "validation.h5").string();
  {
    const Scene& scene = sim.scene();
    RunAttributes attr{"test", to_yaml(scene), "isph", 2, 1000.0, scene.fluid.spacing, sim.smoothing_length(), scene.gravity};
    Output out(path, attr, scene.output.fields);
    sim.declare_output(out);
    sim.run(&out);
    out.write_validation(sim.validation().results(), sim.wall_time(), sim.steps());
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  H5::Group g = f.openGroup("/validation/y");
  double error = 0, tolerance = 0;
  int passed = -1, steps = 0;
  g.openDataSet("error").read(&error, H5::PredType::NATIVE_DOUBLE);
  g.openAttribute("tolerance").read(H5::PredType::NATIVE_DOUBLE, &tolerance);
  g.openDataSet("passed").read(&passed, H5::PredType::NATIVE_INT);
  g.openDataSet("steps").read(&steps, H5::PredType::NATIVE_INT);
  CHECK(error == Approx(0.01 / 0.31).epsilon(1e-9));
  CHECK(tolerance == 0.05);
  CHECK(passed == 1);
  CHECK(steps == static_cast<int>(sim.steps()));
  H5::DataSet t = g.openDataSet("time");
  hsize_t n = 0;
  t.getSpace().getSimpleExtentDims(&n);
  CHECK(n == sim.steps() + 1);  // t = 0 and every step
}
