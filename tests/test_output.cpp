// The HDF5 layout that tools rely on (docs/output.md), read back after a short run, and the XDMF
// sidecar pointing at datasets that exist with the shapes it declares.
#include <H5Cpp.h>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "simulation.hpp"

using namespace flotsam;

namespace {
std::string string_attribute(const H5::H5Object& o, const std::string& name) {
  H5::Attribute a = o.openAttribute(name);
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}

// Runs a 2D ISPH simulation to its end with its output (probes and bodies declared) in `path`,
// closed when this returns.
// A file of this name in the tests' output directory (made if missing).
// A directory of its own per file: ctest runs the cases as parallel processes, and one case removing a
// shared directory took another's file with it.
std::string output_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("flotsam_test_output_" + name);
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

void run_with_output(Simulation<2>& sim, const std::string& path) {
  const Scene& scene = sim.scene();
  RunAttributes attr{"test", to_yaml(scene), "isph", 2, 1000.0, scene.fluid.spacing, sim.smoothing_length(), scene.gravity};
  Output out(path, attr, scene.output.fields);
  sim.declare_output(out);
  sim.run(&out);
}
}  // namespace

TEST_CASE("HDF5 output layout and XDMF sidecar", "[output]") {
  const std::string path = output_file("run.h5");
  const Scene scene = load_scene(FLOTSAM_SOURCE_DIR "/scenes/hydrostatic_2d.yaml",
                                 {"time.end=0.05", "output.every=0.02", "output.fields=[position, pressure, kind]"});
  std::size_t steps = 0, particles = 0;
  {
    Simulation<2> sim(scene);
    RunAttributes attr{"test", to_yaml(scene), "isph", 2, 1000.0, scene.fluid.spacing, sim.smoothing_length(), scene.gravity};
    Output out(path, attr, scene.output.fields);
    sim.run(&out);
    steps = sim.steps();
    particles = sim.particles().size();
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  CHECK(string_attribute(f, "fluid_model") == "isph");
  CHECK(string_attribute(f, "scene").find("hydrostatic-2d") != std::string::npos);
  int dim = 0;
  f.openAttribute("dimension").read(H5::PredType::NATIVE_INT, &dim);
  CHECK(dim == 2);
  for (const char* a : {"water_density", "spacing", "smoothing_length", "gravity", "program_version"})
    CHECK(f.attrExists(a));
  // frames at t = 0, 0.02, 0.04 and the end 0.05
  H5::Group frames = f.openGroup("/frames");
  REQUIRE(frames.getNumObjs() == 4);
  std::vector<double> times;
  for (hsize_t k = 0; k < frames.getNumObjs(); ++k) {
    H5::Group g = frames.openGroup(frames.getObjnameByIdx(k));
    double t = -1;
    g.openAttribute("time").read(H5::PredType::NATIVE_DOUBLE, &t);
    times.push_back(t);
    hsize_t dims[2] = {0, 0};
    g.openDataSet("position").getSpace().getSimpleExtentDims(dims);
    CHECK(dims[0] == particles);
    CHECK(dims[1] == 2);
    CHECK(g.exists("pressure"));
    CHECK(g.exists("kind"));
    CHECK_FALSE(g.exists("velocity"));  // not asked for, not written
    CHECK_FALSE(g.exists("density"));
  }
  CHECK(times[0] == 0.0);
  CHECK(times[1] == Approx(0.02).margin(2e-3));
  CHECK(times.back() == Approx(0.05));
  // one statistics row per step
  for (const char* c : {"time", "dt", "wall_time", "kinetic_energy", "max_velocity", "ppe_iterations", "ppe_residual", "water_volume"}) {
    hsize_t n = 0;
    f.openDataSet(std::string("/stats/") + c).getSpace().getSimpleExtentDims(&n);
    CHECK(n == steps);
  }
  // every DataItem of the XDMF names an existing dataset with the declared dimensions
  std::ifstream x(std::filesystem::path(path).replace_extension(".xdmf"));
  REQUIRE(x);
  std::stringstream ss;
  ss << x.rdbuf();
  const std::string xml = ss.str();
  const std::regex item(R"re(<DataItem Dimensions="([0-9 ]+)"[^>]*>run\.h5:([^<]+)</DataItem>)re");
  std::size_t items = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator(); ++it, ++items) {
    const std::string dataset = (*it)[2];
    INFO(dataset);
    REQUIRE(f.nameExists(dataset));
    H5::DataSpace space = f.openDataSet(dataset).getSpace();
    std::vector<hsize_t> dims(space.getSimpleExtentNdims());
    space.getSimpleExtentDims(dims.data());
    std::string declared;
    for (std::size_t d = 0; d < dims.size(); ++d) {
      if (d) declared += ' ';
      declared += std::to_string(dims[d]);
    }
    CHECK(declared == std::string((*it)[1]));
  }
  CHECK(items == 4 * 3);  // position, pressure, kind in each frame
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

// A run with a body and a probe: /bodies/<name> with a row per step and at t = 0, its attributes, the
// body index of each particle in the frames, the probe's series and the coupling statistics.
TEST_CASE("HDF5 output of bodies and probes", "[output][bodies]") {
  const std::string path = output_file("bodies.h5");
  const char* text = R"(name: out
dimension: 2
fluid: { model: isph, spacing: 0.02 }
time: { end: 0.01 }
tank: { size: [0.6, 0.6] }
water:
  - box: { min: [0, 0], max: [0.6, 0.4] }
bodies:
  - { name: c, shape: { circle: 0.05 }, density: 1500, position: [0.3, 0.2] }
probes:
  - { name: floor, kind: pressure, position: [0.3, 0] }
output: { every: 0.005 }
)";
  const Scene scene = load_scene_text(text, "out.yaml");
  std::size_t steps = 0, body_particles = 0;
  {
    Simulation<2> sim(scene);
    run_with_output(sim, path);
    steps = sim.steps();
    body_particles = sim.particles().count(ParticleKind::body);
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  H5::Group g = f.openGroup("/bodies/c");
  CHECK(string_attribute(g, "coupling") == "bullet");
  CHECK(string_attribute(g, "shape") == "circle: [0.05] (radius)");
  double mass = 0;
  g.openAttribute("mass").read(H5::PredType::NATIVE_DOUBLE, &mass);
  CHECK(mass == Approx(1500 * 3.14159265358979 * 0.0025));
  const std::vector<std::pair<std::string, hsize_t>> columns{{"position", 3}, {"orientation", 4}, {"velocity", 3},
      {"angular_velocity", 3}, {"force", 3}, {"torque", 3}, {"contact_force", 3}};
  for (const auto& [name, width] : columns) {
    hsize_t dims[2] = {0, 0};
    g.openDataSet(name).getSpace().getSimpleExtentDims(dims);
    CHECK(dims[0] == steps + 1);
    CHECK(dims[1] == width);
  }
  hsize_t n = 0;
  g.openDataSet("time").getSpace().getSimpleExtentDims(&n);
  CHECK(n == steps + 1);
  f.openDataSet("/probes/floor/value").getSpace().getSimpleExtentDims(&n);
  CHECK(n == steps + 1);
  f.openDataSet("/stats/coupling_iterations").getSpace().getSimpleExtentDims(&n);
  CHECK(n == steps);
  // the body index in the frames: -1 but for the body's particles
  H5::DataSet body = f.openDataSet("/frames/000000/body");
  body.getSpace().getSimpleExtentDims(&n);
  std::vector<std::int32_t> index(n);
  body.read(index.data(), H5::PredType::NATIVE_INT32);
  CHECK(static_cast<std::size_t>(std::count(index.begin(), index.end(), 0)) == body_particles);
  CHECK(static_cast<std::size_t>(std::count(index.begin(), index.end(), -1)) == n - body_particles);
}

// An obstacle: /obstacles/<name> with its body index in the frames, and its force and contact probes
// as T x 3 tables beside a scalar probe, with kind and unit attributes.
TEST_CASE("HDF5 output of obstacles and vector probes", "[output][obstacles]") {
  const std::string path = output_file("obstacles.h5");
  const char* text = R"(name: out
dimension: 2
fluid: { model: isph, spacing: 0.02 }
time: { end: 0.01 }
tank: { size: [0.6, 0.6] }
water:
  - box: { min: [0, 0], max: [0.6, 0.4] }
bodies:
  - { name: c, shape: { circle: 0.05 }, density: 1500, position: [0.2, 0.2] }
obstacles:
  - { name: pier, shape: { rectangle: [0.06, 0.3] }, position: [0.45, 0.15] }
probes:
  - { name: floor, kind: pressure, position: [0.3, 0] }
  - { name: push, kind: force, obstacle: pier }
  - { name: hits, kind: contact, obstacle: pier, body: c }
output: { every: 0.005 }
)";
  const Scene scene = load_scene_text(text, "out.yaml");
  std::size_t steps = 0, obstacle_particles = 0;
  {
    Simulation<2> sim(scene);
    run_with_output(sim, path);
    steps = sim.steps();
    obstacle_particles = sim.bodies()->bodies()[1].particles;
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  CHECK(!f.exists("/bodies/pier"));
  H5::Group g = f.openGroup("/obstacles/pier");
  CHECK(string_attribute(g, "shape") == "rectangle: [0.06, 0.3]");
  int index = -1;
  g.openAttribute("body_index").read(H5::PredType::NATIVE_INT, &index);
  CHECK(index == 1);
  H5::DataSet body = f.openDataSet("/frames/000000/body");
  hsize_t n = 0;
  body.getSpace().getSimpleExtentDims(&n);
  std::vector<std::int32_t> of(n);
  body.read(of.data(), H5::PredType::NATIVE_INT32);
  CHECK(static_cast<std::size_t>(std::count(of.begin(), of.end(), 1)) == obstacle_particles);
  for (const char* name : {"push", "hits"}) {
    H5::DataSet v = f.openDataSet(std::string("/probes/") + name + "/value");
    CHECK(v.getSpace().getSimpleExtentNdims() == 2);
    hsize_t dims[2] = {0, 0};
    v.getSpace().getSimpleExtentDims(dims);
    CHECK(dims[0] == steps + 1);
    CHECK(dims[1] == 3);
    CHECK(string_attribute(f.openGroup(std::string("/probes/") + name), "unit") == "N");
  }
  f.openDataSet("/probes/floor/value").getSpace().getSimpleExtentDims(&n);
  CHECK(f.openDataSet("/probes/floor/value").getSpace().getSimpleExtentNdims() == 1);
  CHECK(n == steps + 1);
  CHECK(string_attribute(f.openGroup("/probes/floor"), "unit") == "Pa");
  f.openDataSet("/stats/coupling_residual").getSpace().getSimpleExtentDims(&n);
  CHECK(n == steps);
}

// Water thrown over the top of a wall leaves the tank (a flood's spray over a side wall): it is removed,
// counted, and the run goes on; frames after it hold fewer particles, in the order of their ids, and
// the XDMF gives each frame its own count. A tank 0.12 m high, 0.08 m of water, shaken at 0.05 m and
// 12 rad/s (7.2 m/s^2): the slosh throws water over the walls from about 0.66 s (15-26 particles by
// 1 s over pressure tolerances 0.9-1.1e-6). Water out of the domain below the walls' top still stops
// the run (the passive solid's test, test_passive_solid.cpp).
TEST_CASE("water that spills over a wall's top leaves the run, which goes on", "[output]") {
  const std::string path = output_file("spill.h5");
  const char* text = R"(name: spill
dimension: 2
fluid: { model: isph, spacing: 0.01 }
time: { end: 1.0 }
tank:
  size: [0.3, 0.12]
  walls: [left, right, bottom]
  motion: { kind: harmonic_translation, direction: [1, 0], amplitude: 0.05, angular_frequency: 12 }
water:
  - box: { min: [0, 0], max: [0.3, 0.08] }
output: { every: 0.1, fields: [position, kind] }
)";
  std::size_t water_before = 0, water_after = 0, spilled = 0;
  double first = -1;
  {
    Simulation<2> sim(load_scene_text(text, "spill.yaml"));
    water_before = sim.particles().count(ParticleKind::water);
    run_with_output(sim, path);
    water_after = sim.particles().count(ParticleKind::water);
    spilled = sim.spilled(), first = sim.first_spill();
    CHECK(sim.time() == Approx(1.0));
    // the ids stay a permutation of 0..n-1 (the frames are written in their order)
    std::vector<std::uint32_t> ids = sim.particles().id;
    std::sort(ids.begin(), ids.end());
    bool dense = true;
    for (std::size_t k = 0; k < ids.size(); ++k) dense = dense && ids[k] == k;
    CHECK(dense);
  }
  INFO("water " << water_before << " -> " << water_after << ", spilled " << spilled << " from t = " << first);
  CHECK(spilled > 0);
  CHECK(water_before - water_after == spilled);
  CHECK(first > 0.3);  // the slosh builds up first
  H5::H5File f(path, H5F_ACC_RDONLY);
  H5::Group frames = f.openGroup("/frames");
  hsize_t first_n = 0, last_n = 0;
  frames.openGroup("000000").openDataSet("kind").getSpace().getSimpleExtentDims(&first_n);
  const std::string last = fmt::format("{:06d}", frames.getNumObjs() - 1);
  frames.openGroup(last).openDataSet("kind").getSpace().getSimpleExtentDims(&last_n);
  CHECK(first_n - last_n == spilled);
  std::ifstream x(std::filesystem::path(path).replace_extension(".xdmf"));
  const std::string xdmf((std::istreambuf_iterator<char>(x)), std::istreambuf_iterator<char>());
  CHECK(xdmf.find(fmt::format("NumberOfElements=\"{}\"", first_n)) != std::string::npos);
  CHECK(xdmf.find(fmt::format("NumberOfElements=\"{}\"", last_n)) != std::string::npos);
}
