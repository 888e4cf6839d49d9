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

// A whole 1-D dataset.
template <class T>
std::vector<T> read_all(const H5::H5File& f, const std::string& name, const H5::PredType& type) {
  H5::DataSet ds = f.openDataSet(name);
  hsize_t n = 0;
  ds.getSpace().getSimpleExtentDims(&n);
  std::vector<T> v(n);
  if (n > 0) ds.read(v.data(), type);
  return v;
}

// Frame k's rows of a 1-D /frames dataset: rows offset[k] .. offset[k] + count[k].
template <class T>
std::vector<T> frame_rows(const H5::H5File& f, const std::string& field, std::size_t k, const H5::PredType& type) {
  const auto offset = read_all<std::uint64_t>(f, "/frames/offset", H5::PredType::NATIVE_UINT64);
  const auto count = read_all<std::uint64_t>(f, "/frames/count", H5::PredType::NATIVE_UINT64);
  const std::vector<T> all = read_all<T>(f, "/frames/" + field, type);
  return std::vector<T>(all.begin() + static_cast<std::ptrdiff_t>(offset.at(k)),
                        all.begin() + static_cast<std::ptrdiff_t>(offset.at(k) + count.at(k)));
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
  // frames at t = 0, 0.02, 0.04 and the end 0.05, one after the other in each dataset
  const auto times = read_all<double>(f, "/frames/time", H5::PredType::NATIVE_DOUBLE);
  const auto offset = read_all<std::uint64_t>(f, "/frames/offset", H5::PredType::NATIVE_UINT64);
  const auto count = read_all<std::uint64_t>(f, "/frames/count", H5::PredType::NATIVE_UINT64);
  REQUIRE(times.size() == 4);
  REQUIRE(offset.size() == 4);
  REQUIRE(count.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(count[k] == particles);
    CHECK(offset[k] == k * particles);
  }
  hsize_t dims[2] = {0, 0};
  f.openDataSet("/frames/position").getSpace().getSimpleExtentDims(dims);
  CHECK(dims[0] == 4 * particles);
  CHECK(dims[1] == 2);
  CHECK(f.nameExists("/frames/pressure"));
  CHECK(f.nameExists("/frames/kind"));
  CHECK_FALSE(f.nameExists("/frames/velocity"));  // not asked for, not written
  CHECK_FALSE(f.nameExists("/frames/density"));
  // the hydrostatic pressure of the last frame: the deepest water near rho0 g H (H = 0.1 m)
  const auto pressure = frame_rows<double>(f, "pressure", 3, H5::PredType::NATIVE_DOUBLE);
  CHECK(*std::max_element(pressure.begin(), pressure.end()) > 500.0);
  CHECK(times[0] == 0.0);
  CHECK(times[1] == Approx(0.02).margin(2e-3));
  CHECK(times.back() == Approx(0.05));
  // one statistics row per step
  for (const char* c : {"time", "dt", "wall_time", "kinetic_energy", "max_velocity", "ppe_iterations", "ppe_residual", "water_volume"}) {
    hsize_t n = 0;
    f.openDataSet(std::string("/stats/") + c).getSpace().getSimpleExtentDims(&n);
    CHECK(n == steps);
  }
  // every frame of the XDMF selects its own rows of an existing dataset of the declared dimensions
  std::ifstream x(std::filesystem::path(path).replace_extension(".xdmf"));
  REQUIRE(x);
  std::stringstream ss;
  ss << x.rdbuf();
  const std::string xml = ss.str();
  const std::regex item(
      R"re(<DataItem ItemType="HyperSlab" Dimensions="([0-9 ]+)" Type="HyperSlab"><DataItem Dimensions="3 [12]" Format="XML">([0-9 ]+)</DataItem><DataItem Dimensions="([0-9 ]+)"[^>]*>run\.h5:([^<]+)</DataItem></DataItem>)re");
  std::size_t items = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator(); ++it, ++items) {
    const std::string dataset = (*it)[4];
    INFO(dataset << ", item " << items);
    REQUIRE(f.nameExists(dataset));
    H5::DataSpace space = f.openDataSet(dataset).getSpace();
    std::vector<hsize_t> dims(space.getSimpleExtentNdims());
    space.getSimpleExtentDims(dims.data());
    std::string declared;
    for (std::size_t d = 0; d < dims.size(); ++d) {
      if (d) declared += ' ';
      declared += std::to_string(dims[d]);
    }
    CHECK(declared == std::string((*it)[3]));
    // start, stride and count: the frame's first row, every row, its particles
    std::istringstream select{std::string((*it)[2])};
    std::vector<std::uint64_t> v;
    for (std::uint64_t u; select >> u;) v.push_back(u);
    const std::size_t frame = items / 3;  // position, pressure, kind in each frame
    REQUIRE(!v.empty());
    CHECK(v[0] == offset[frame]);
    CHECK(v[v.size() == 3 ? 2 : 4] == count[frame]);
  }
  CHECK(items == 4 * 3);
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

// A run with a body and a probe: /bodies/<name> with a row per step and at t = 0, its attributes, the
// body index of each particle in the frames, the probe's series and the strong coupling's statistics.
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
  - { name: c, shape: { circle: 0.05 }, density: 1500, position: [0.3, 0.2], coupling: bullet-shell }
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
    body_particles = sim.particles().count(ParticleKind::boundary);
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  H5::Group g = f.openGroup("/bodies/c");
  CHECK(string_attribute(g, "coupling") == "bullet-shell");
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
  const auto index = frame_rows<std::int32_t>(f, "body", 0, H5::PredType::NATIVE_INT32);
  n = index.size();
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
  - { name: c, shape: { circle: 0.05 }, density: 1500, position: [0.2, 0.2], coupling: bullet-shell }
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
  const auto of = frame_rows<std::int32_t>(f, "body", 0, H5::PredType::NATIVE_INT32);
  hsize_t n = 0;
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
  const auto count = read_all<std::uint64_t>(f, "/frames/count", H5::PredType::NATIVE_UINT64);
  REQUIRE(count.size() > 1);
  const hsize_t first_n = count.front(), last_n = count.back();
  CHECK(first_n - last_n == spilled);
  std::ifstream x(std::filesystem::path(path).replace_extension(".xdmf"));
  const std::string xdmf((std::istreambuf_iterator<char>(x)), std::istreambuf_iterator<char>());
  CHECK(xdmf.find(fmt::format("NumberOfElements=\"{}\"", first_n)) != std::string::npos);
  CHECK(xdmf.find(fmt::format("NumberOfElements=\"{}\"", last_n)) != std::string::npos);
}
