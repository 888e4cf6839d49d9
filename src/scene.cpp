// Strict scene reader: every key is declared where it is read, an unknown key, a wrong type, a
// missing value or an impossible geometry stops with file:line:column, the key and what was expected.
#include "scene.hpp"

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <numeric>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "checked_yaml.hpp"
#include "cubic_spline.hpp"
#include "expression.hpp"
#include "time_step.hpp"

namespace flotsam {

const std::vector<std::string>& wall_names(int dimension) {
  static const std::vector<std::string> two{"left", "right", "bottom", "top"};
  static const std::vector<std::string> three{"left", "right", "front", "back", "bottom", "top"};
  return dimension == 2 ? two : three;
}

namespace {

using namespace checked_yaml;

// A direction: `dim` numbers, not all zero, made unit.
std::vector<double> unit_vector(Map& m, const std::string& key, int dim, const std::string& what,
                                const std::vector<double>& fallback = {}) {
  std::vector<double> v = vector(m, key, dim, what, fallback);
  double n2 = 0;
  for (double x : v) n2 += x * x;
  if (n2 < 1e-24) fail(m.context(), m.node()[key], m.path(key), "the " + key + " is zero");
  for (double& x : v) x /= std::sqrt(n2);
  return v;
}

// The axis a `who` (tank, body) turns about: a 3D scene's `axis` key (default z), made unit; in 2D it
// turns about z and has no such key.
std::vector<double> rotation_axis(Map& m, int dim, const std::string& what, const std::string& who) {
  if (dim == 3) return unit_vector(m, "axis", 3, what, {0, 0, 1});
  if (m.has("axis")) fail(m.context(), m.node()["axis"], m.path("axis"), "a 2D " + who + " turns about z: axis is a 3D key");
  return {0, 0, 1};
}

// A motion table (CSV): lines starting with '#' and a header line of names are skipped; then rows of
// `columns` numbers, time strictly increasing. Errors name the file and line.
std::vector<std::vector<double>> read_motion_table(const std::string& path, std::size_t columns,
                                                   const std::string& names) {
  if (std::filesystem::is_directory(path)) throw std::runtime_error(fmt::format("the motion table {} is a directory, not a file", path));
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot open the motion table {}", path));
  std::vector<std::vector<double>> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    bool numeric = true;
    while (std::getline(ss, cell, ',')) {
      try {
        std::size_t used = 0;
        row.push_back(std::stod(cell, &used));
        if (cell.find_first_not_of(" \t\r", used) != std::string::npos) numeric = false;
      } catch (const std::exception&) {
        numeric = false;
      }
    }
    if (!numeric && rows.empty()) continue;  // the header
    if (!numeric || row.size() != columns)
      throw std::runtime_error(fmt::format("{}:{}: expected {} numbers ({}), got '{}'", path, number, columns, names, line));
    for (double v : row)
      if (!std::isfinite(v)) throw std::runtime_error(fmt::format("{}:{}: a value is not finite", path, number));
    if (!rows.empty() && row[0] <= rows.back()[0])
      throw std::runtime_error(fmt::format("{}:{}: time {} s does not increase (the row before: {} s)", path, number,
                                           row[0], rows.back()[0]));
    rows.push_back(std::move(row));
  }
  if (rows.size() < 2) throw std::runtime_error(fmt::format("{}: the motion table needs at least two rows", path));
  return rows;
}

// tank.motion: what moves the tank, checked against the run's time span.
// A key choosing one of `allowed` by their names in scene files: `fallback` (a name) when not given,
// required when that is empty.
template <class E>
E choose_among(Map& m, const std::string& key, const std::vector<E>& allowed, const std::string& fallback) {
  std::vector<std::string> options;
  for (E e : allowed) options.push_back(name(e));
  const std::string picked = choice(m, key, options, fallback);
  for (E e : allowed)
    if (picked == name(e)) return e;
  return allowed.front();  // choice() returns one of the options or fails
}

template <class E>
E choose(Map& m, const std::string& key, E fallback) {  // any of the enum's values
  std::vector<E> all;
  for (const auto& n : names(fallback)) all.push_back(n.value);
  return choose_among(m, key, all, name(fallback));
}

template <class E>
E choose(Map& m, const std::string& key, std::initializer_list<E> allowed, E fallback) {
  return choose_among(m, key, std::vector<E>(allowed), name(fallback));
}

template <class E>
E choose(Map& m, const std::string& key, std::initializer_list<E> allowed) {  // required
  return choose_among(m, key, std::vector<E>(allowed), "");
}

void read_tank_motion(const Context& c, Map& tank, Scene& s) {
  auto& mo = s.tank.motion;
  if (!tank.has("motion")) {
    tank["motion"];
    return;
  }
  const int dim = s.dimension;
  Map m(c, tank["motion"], "tank.motion");
  mo.kind = choose(m, "kind", {TankMotionKind::harmonic_translation, TankMotionKind::harmonic_rotation, TankMotionKind::table});
  auto rotation_keys = [&] {
    mo.pivot = vector(m, "pivot", dim, "the point the tank turns about (m)");
    mo.axis = rotation_axis(m, dim, "the axis the tank turns about", "tank");
  };
  if (mo.kind == TankMotionKind::harmonic_translation) {
    mo.direction = unit_vector(m, "direction", dim, "the direction of the motion");
    mo.amplitude = number(m, "amplitude", "the amplitude (m)", positive);
    mo.angular_frequency = number(m, "angular_frequency", "the angular frequency (rad/s)", positive);
  } else if (mo.kind == TankMotionKind::harmonic_rotation) {
    rotation_keys();
    mo.amplitude = number(m, "amplitude", "the amplitude of the angle (rad)", positive);
    mo.angular_frequency = number(m, "angular_frequency", "the angular frequency (rad/s)", positive);
  } else {
    mo.quantity = choose(m, "quantity", {TableQuantity::translation, TableQuantity::rotation});
    if (mo.quantity == TableQuantity::rotation) rotation_keys();
    if (!m.has("file")) m.missing("file", "the CSV table, relative to the scene file");
    mo.file = text(m, "file", "");
    std::filesystem::path where(mo.file);
    if (where.is_relative()) where = std::filesystem::path(c.file).parent_path() / where;
    mo.file_path = where.lexically_normal().string();
    const bool rot = mo.quantity == TableQuantity::rotation;
    const std::string names = rot ? "time (s), angle (rad)" : dim == 2 ? "time (s), x, y (m)" : "time (s), x, y, z (m)";
    try {
      mo.rows = read_motion_table(mo.file_path, rot ? 2 : 1 + dim, names);
    } catch (const std::runtime_error& e) {
      fail(c, m.node()["file"], "tank.motion.file", e.what());
    }
    if (mo.rows.front()[0] > 0 || mo.rows.back()[0] < s.time.end)
      fail(c, m.node()["file"], "tank.motion.file",
           fmt::format("the table spans {} to {} s; it must cover the run, 0 to time.end = {} s", mo.rows.front()[0],
                       mo.rows.back()[0], s.time.end));
    // where the tank stands at t = 0, by the spline the run moves it with
    std::vector<double> t;
    for (const auto& r : mo.rows) t.push_back(r[0]);
    for (std::size_t col = 1; col < mo.rows.front().size(); ++col) {
      std::vector<double> y;
      for (const auto& r : mo.rows) y.push_back(r[col]);
      double value, slope, curvature;
      CubicSpline(t, y).evaluate(0.0, value, slope, curvature);
      mo.starts_off_rest = mo.starts_off_rest || value != 0;
    }
  }
  m.finish();
}

// The `name` of a list entry that names an HDF5 group (`/probes/<name>`, `/bodies/<name>`): present,
// made of letters, digits, '_' and '-', and unique among the entries read so far.
template <class Entries>
std::string group_name(Map& m, const std::string& group, const Entries& earlier) {
  const std::string name = text(m, "name", "");
  if (name.empty()) m.missing("name", "a name for " + group + "/<name>");
  const auto ok = [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'; };
  if (!std::all_of(name.begin(), name.end(), ok))
    fail(m.context(), m.node()["name"], m.path("name"),
         "expected letters, digits, '_' or '-' (it names an HDF5 group), got '" + name + "'");
  for (const auto& other : earlier)
    if (other.name == name) fail(m.context(), m.node()["name"], m.path("name"), "the name '" + name + "' is used twice");
  return name;
}

// A mesh shape's file, relative to the scene file: read, checked closed, its overlapping shells warned of.
MeshSpec read_mesh(const Context& c, Map& mm, const std::string& sp, Scene& s) {
  MeshSpec mesh;
  if (!mm.has("file")) mm.missing("file", "the mesh file, .stl (binary or ASCII) or .obj, relative to the scene file");
  mesh.file = text(mm, "file", "");
  mesh.scale = number(mm, "scale", "the factor from the file's units to metres", positive, 1.0);
  mm.finish();
  std::filesystem::path where(mesh.file);
  if (where.is_relative()) where = std::filesystem::path(c.file).parent_path() / where;
  mesh.path = where.lexically_normal().string();
  try {
    if (const auto at = mesh.load())
      s.warnings.push_back(fmt::format(
          "{}: {}.file: {}: two of the mesh's closed shells overlap (near [{:.4g}, {:.4g}, {:.4g}] m in the file's "
          "frame): its volume, and the mass and inertia taken from it, count their common part twice; join the "
          "shells into one closed surface",
          location(c, mm.node()["file"], sp + ".file"), sp, mesh.path, at->x(), at->y(), at->z()));
  } catch (const std::runtime_error& e) {
    fail(c, mm.node()["file"], sp + ".file", e.what());
  }
  return mesh;
}

// The spec of a shape of the given kind (sp: the path of its size, e.g. "bodies[2].shape.box").
ShapeSpec read_shape_spec(const Context& c, Map& sm, const std::string& kind, const std::string& sp, Scene& s) {
  const int dim = s.dimension;
  if (kind == "box" || kind == "rectangle") return BoxSpec{vector(sm, kind, dim, "the full lengths along the body's axes (m)")};
  if (kind == "sphere" || kind == "circle") return SphereSpec{number(sm, kind, "the radius (m)", positive)};
  if (kind == "container") {
    Map cm(c, sm[kind], sp);
    ContainerSpec box{vector(cm, "inner", dim, "the inner lengths along the body's axes, the last the walls' height (m)"),
                      number(cm, "wall", "the thickness of the floor and the walls (m)", positive)};
    cm.finish();
    return box;
  }
  if (kind == "mesh") {
    Map mm(c, sm[kind], sp);
    return read_mesh(c, mm, sp, s);
  }
  Map cyl(c, sm[kind], sp);
  CylinderSpec cylinder{number(cyl, "radius", "the radius (m)", positive),
                        number(cyl, "length", "the length along the body's z axis (m)", positive)};
  cyl.finish();
  return cylinder;
}

// A container's walls are a body's particles: a whole number of spacings thick, and thick enough that
// the water inside sees a full kernel support of them.
void require_whole_wall(const Context& c, Map& sm, const std::string& sp, const Scene& s, const ContainerSpec& box) {
  const double t = box.wall, layers = t / s.fluid.spacing;
  const double support = 2 * s.fluid.smoothing_ratio * s.fluid.spacing;
  if (std::abs(layers - std::round(layers)) > 1e-6 || t < support - 1e-9 * t)
    fail(c, sm.node()["container"]["wall"], sp + ".wall",
         fmt::format("the wall is {} m thick: give a whole number of spacings ({} m) of at least the kernel's "
                     "support ({} m), so that the water inside meets a full wall",
                     t, s.fluid.spacing, support));
}

// The `shape` of a body or an obstacle (p: its path, e.g. "bodies[2]"): its kind and size, a mesh read and
// checked, and no thinner than two particle spacings.
void read_shape(const Context& c, Map& m, const std::string& p, Scene& s, BodySpec& b) {
  const int dim = s.dimension;
  // shape: a mapping with exactly one key, the shape's kind
  if (!m.has("shape")) m.missing("shape", dim == 2 ? "{rectangle: [lx, ly]} or {circle: r}" : "{box: [lx, ly, lz]}, {sphere: r}, {cylinder: {radius: r, length: l}} or {mesh: {file: F}}");
  const YAML::Node shape = m["shape"];
  const std::vector<std::string> kinds = dim == 2 ? std::vector<std::string>{"rectangle", "circle", "container"}
                                                  : std::vector<std::string>{"box", "sphere", "cylinder", "mesh", "container"};
  if (!shape.IsMap() || shape.size() != 1)
    fail(c, shape, p + ".shape", fmt::format("expected one of {} with its size, e.g. {}", fmt::join(kinds, ", "),
                                             dim == 2 ? "{rectangle: [0.1, 0.05]}" : "{box: [0.1, 0.1, 0.05]}"));
  Map sm(c, shape, p + ".shape");
  const std::string kind = shape.begin()->first.as<std::string>();
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
    for (const auto& k : kinds) sm[k];
    sm.finish();  // reports the unknown kind with the ones a scene of this dimension has
  }
  const std::string sp = p + ".shape." + kind;
  b.shape = read_shape_spec(c, sm, kind, sp, s);
  sm.finish();
  const auto* box = std::get_if<BoxSpec>(&b.shape);
  const auto* container = std::get_if<ContainerSpec>(&b.shape);
  for (double l : box ? box->lengths : container ? container->inner : std::vector<double>{thinnest(b.shape)})
    if (l <= 0) fail(c, shape, sp, "expected positive lengths (m)");
  if (container) require_whole_wall(c, sm, sp, s, *container);
  if (thinnest(b.shape) < 2 * s.fluid.spacing)
    fail(c, shape, sp, fmt::format("the body is {} m thin, less than two particle spacings ({} m): refine fluid.spacing "
                                   "or thicken the body", thinnest(b.shape), 2 * s.fluid.spacing));
}

// A reference table (CSV) of a validation entry: lines starting with '#' skipped, then a header of column
// names, then rows of numbers; the two named columns, scaled. Errors name the file and line.
std::vector<std::array<double, 2>> read_reference_table(const std::string& path, const std::string& time_column,
                                                        const std::string& value_column, double time_scale,
                                                        double value_scale) {
  if (std::filesystem::is_directory(path)) throw std::runtime_error(fmt::format("the reference table {} is a directory, not a file", path));
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot open the reference table {}", path));
  std::vector<std::string> header;
  std::size_t ti = 0, vi = 0;
  std::vector<std::array<double, 2>> rows;
  std::string line;
  auto cells = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
      out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    }
    return out;
  };
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> row = cells(line);
    if (header.empty()) {
      header = row;
      for (const auto& [name, index] : {std::pair{time_column, &ti}, std::pair{value_column, &vi}}) {
        const auto at = std::find(header.begin(), header.end(), name);
        if (at == header.end())
          throw std::runtime_error(fmt::format("{}:{}: no column '{}' (the header names: {})", path, number, name,
                                               fmt::join(header, ", ")));
        *index = static_cast<std::size_t>(at - header.begin());
      }
      continue;
    }
    if (row.size() != header.size())
      throw std::runtime_error(
          fmt::format("{}:{}: {} values where the header names {} columns", path, number, row.size(), header.size()));
    std::array<double, 2> tv{};
    for (int k = 0; k < 2; ++k) {
      const std::string& cell = row[k == 0 ? ti : vi];
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(cell, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cell.size() || !std::isfinite(v))
        throw std::runtime_error(fmt::format("{}:{}: '{}' in column '{}' is not a finite number", path, number, cell,
                                             k == 0 ? time_column : value_column));
      tv[k] = v * (k == 0 ? time_scale : value_scale);
    }
    rows.push_back(tv);  // in any order: an experiment's repeats are points of one curve
  }
  if (header.empty()) throw std::runtime_error(fmt::format("{}: no header line (column names)", path));
  if (rows.empty()) throw std::runtime_error(fmt::format("{}: no rows under the header", path));
  return rows;
}

// A number given as such or as a formula of g (`sqrt(0.2 / (2 * g))`), evaluated once.
double scale_number(Map& m, const std::string& key, const std::string& what, double g) {
  if (!m.has(key)) {
    m[key];
    return 1.0;
  }
  const YAML::Node n = m[key];
  double v = 0;
  if (n.IsScalar()) {
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      try {
        v = Expression(n.Scalar(), {"g"}).evaluate({g});
      } catch (const ExpressionError& e) {
        fail(m.context(), n, m.path(key), fmt::format("{} at character {} of '{}'", e.what(), e.column, n.Scalar()));
      }
    }
  }
  if (!n.IsScalar() || !std::isfinite(v) || v <= 0)
    fail(m.context(), n, m.path(key), fmt::format("expected {} (a positive number or a formula of g), got {}", what, show(n)));
  return v;
}

// validation: the entries, each a quantity, a reference, a window and a tolerance (docs/scene-files.md).
// The names of a scene's axes.
std::vector<std::string> axis_names(int dim) {
  return dim == 2 ? std::vector<std::string>{"x", "y"} : std::vector<std::string>{"x", "y", "z"};
}

int axis_index(const std::vector<std::string>& axes, const std::string& a) {
  return static_cast<int>(std::find(axes.begin(), axes.end(), a) - axes.begin());
}

const Probe& find_probe(const Context& c, Map& m, const std::string& key, const std::string& name, const Scene& s) {
  for (const auto& p : s.probes)
    if (p.name == name) return p;
  fail(c, m.node()[key], m.path(key), fmt::format("no probe is named '{}'", name));
}

// A draft's water_level probes, whose mean is the waterline.
void read_draft_levels(const Context& c, Map& q, const Scene& s, ValidationSpec& v) {
  const YAML::Node levels = q["levels"];
  if (!q.has("levels")) q.missing("levels", "the water_level probes whose mean is the waterline");
  if (!levels.IsSequence() || levels.size() == 0)
    fail(c, levels, q.path("levels"), "expected a list of water_level probe names, got " + show(levels));
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const std::string lp = fmt::format("{}[{}]", q.path("levels"), k);
    if (!levels[k].IsScalar()) fail(c, levels[k], lp, "expected a probe's name, got " + show(levels[k]));
    const std::string name = levels[k].Scalar();
    const auto probe = std::find_if(s.probes.begin(), s.probes.end(), [&](const Probe& pr) { return pr.name == name; });
    if (probe == s.probes.end()) fail(c, levels[k], lp, fmt::format("no probe is named '{}'", name));
    if (probe->kind != ProbeKind::water_level)
      fail(c, levels[k], lp, fmt::format("the probe '{}' is a {} probe; a draft reads water_level probes", name,
                                         flotsam::name(probe->kind)));
    v.levels.push_back(name);
  }
}

// The quantity a validation entry compares: exactly one of front, probe, body, draft.
void read_validation_quantity(const Context& c, Map& m, const std::string& p, const Scene& s, ValidationSpec& v) {
  const int dim = s.dimension;
  const std::vector<std::string> axes = axis_names(dim);
  if (!m.has("quantity")) m.missing("quantity", "a mapping with one of front, probe, body, draft");
  Map q(c, m["quantity"], p + ".quantity");
  std::vector<std::string> given;
  for (const auto& n : names(ValidationQuantity{}))
    if (q.has(n.name)) given.push_back(n.name), v.quantity = n.value;
  if (given.size() != 1)
    fail(c, q.node(), p + ".quantity", fmt::format("expected exactly one of front, probe, body, draft, got {}",
                                              given.empty() ? "none" : fmt::format("{}", fmt::join(given, " and "))));
  if (v.quantity == ValidationQuantity::front) {
    v.axis = axis_index(axes, choice(q, "front", axes, ""));  // the water's largest coordinate, from the tank's origin
  } else if (v.quantity == ValidationQuantity::probe) {
    v.probe = text(q, "probe", "");
    const Probe& probe = find_probe(c, q, "probe", v.probe, s);
    if (probe.reads_force()) {
      std::vector<ForceComponent> options{ForceComponent::x, ForceComponent::y};
      if (s.dimension == 3) options.push_back(ForceComponent::z);
      options.push_back(ForceComponent::magnitude);
      v.component = choose_among(q, "component", options, "magnitude");
    } else if (q.has("component")) {
      fail(c, q.node()["component"], q.path("component"),
           fmt::format("the {} probe '{}' reads one value: component is for force and contact probes", name(probe.kind),
                       probe.name));
    }
  } else {
    const std::string key = name(v.quantity);
    v.body = text(q, key, "");
    if (std::none_of(s.bodies.begin(), s.bodies.end(), [&](const BodySpec& b) { return b.name == v.body; }))
      fail(c, q.node()[key], q.path(key), fmt::format("no body is named '{}'", v.body));
    if (v.quantity == ValidationQuantity::body) {
      v.value = choose(q, "value", {BodyValue::position, BodyValue::velocity, BodyValue::speed, BodyValue::angle});
      if (v.value == BodyValue::position || v.value == BodyValue::velocity) {
        v.axis = axis_index(axes, choice(q, "component", axes, ""));
      } else if (q.has("component")) {
        fail(c, q.node()["component"], q.path("component"), "a body's " + name(v.value) + " has no component");
      }
      if (v.value == BodyValue::angle) v.angle_axis = rotation_axis(q, dim, "the axis the angle is measured about", "body");
    } else {  // draft: the waterline from water-level probes, less the body's lowest point
      read_draft_levels(c, q, s, v);
    }
  }
  q.finish();
}

// The reference a validation entry is compared with: a CSV table, or a formula of t and g.
void read_validation_reference(const Context& c, Map& m, const std::string& p, const Scene& s, ValidationSpec& v) {
  double g = 0;
  for (double x : s.gravity) g += x * x;
  g = std::sqrt(g);
  if (!m.has("reference")) m.missing("reference", "a mapping with file (a CSV table) or formula");
  Map r(c, m["reference"], p + ".reference");
  if (r.has("file") == r.has("formula"))
    fail(c, r.node(), p + ".reference", "expected one of file (a CSV table) and formula (of t and g)");
  if (r.has("formula")) {
    v.formula = text(r, "formula", "");
    try {
      Expression(v.formula, {"t", "g"});
    } catch (const ExpressionError& e) {
      fail(c, r.node()["formula"], r.path("formula"),
           fmt::format("{} at character {} of '{}'", e.what(), e.column, v.formula));
    }
  } else {
    v.file = text(r, "file", "");
    std::filesystem::path where(v.file);
    if (where.is_relative()) where = std::filesystem::path(c.file).parent_path() / where;
    v.file_path = where.lexically_normal().string();
    v.time_column = text(r, "time", "");
    if (v.time_column.empty()) r.missing("time", "the name of the table's time column");
    v.value_column = text(r, "value", "");
    if (v.value_column.empty()) r.missing("value", "the name of the table's value column");
    v.time_scale = scale_number(r, "time_scale", "the factor from the time column to seconds", g);
    v.value_scale = scale_number(r, "value_scale", "the factor from the value column to the quantity's unit", g);
    try {
      v.table = read_reference_table(v.file_path, v.time_column, v.value_column, v.time_scale, v.value_scale);
    } catch (const std::runtime_error& e) {
      fail(c, r.node()["file"], r.path("file"), e.what());
    }
  }
  r.finish();
}

// The time window a validation entry is compared over, its error measure and its tolerance.
void read_validation_window(const Context& c, Map& m, const std::string& p, const Scene& s, ValidationSpec& v) {
  const YAML::Node w = m["window"];
  const std::vector<double> window =
      m.has("window") ? vector(c, w, p + ".window", 2, "the time window [from, to] (s)")
                      : std::vector<double>{0.0, s.time.end};
  v.from = window[0], v.to = window[1];
  // a window past time.end is kept (a shortened run, --set time.end): the entry then fails, saying why
  if (v.from < 0 || v.to <= v.from)
    fail(c, m.has("window") ? w : m.node(), p + ".window",
         fmt::format("expected [from, to] with 0 <= from < to (s), got [{}, {}]", v.from, v.to));
  if (!v.table.empty()) {
    const auto inside = std::count_if(v.table.begin(), v.table.end(),
                                      [&](const auto& row) { return row[0] >= v.from && row[0] <= v.to; });
    const auto [lo, hi] = std::minmax_element(v.table.begin(), v.table.end(),
                                              [](const auto& a, const auto& b) { return a[0] < b[0]; });
    if (inside == 0)
      fail(c, m.has("window") ? w : m.node(), p + ".window",
           fmt::format("no row of {} lies in the window [{}, {}] s (the table spans {:.6g} to {:.6g} s, scaled)",
                       v.file, v.from, v.to, (*lo)[0], (*hi)[0]));
  }
  v.measure = choose(m, "error", ErrorMeasure::rms);
  v.relative = boolean(m, "relative", true);
  v.tolerance = number(m, "tolerance", v.relative ? "the largest error, relative to the reference's peak"
                                                  : "the largest error, in the quantity's unit",
                       positive);
}

void read_validation(const Context& c, Map& top, Scene& s) {
  if (!top.has("validation")) {
    top["validation"];
    return;
  }
  const YAML::Node list = top["validation"];
  if (!list.IsSequence()) fail(c, list, "validation", "expected a list of entries, got " + show(list));
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string p = fmt::format("validation[{}]", i);
    Map m(c, list[i], p);
    ValidationSpec v;
    v.name = group_name(m, "/validation", s.validation);
    read_validation_quantity(c, m, p, s, v);
    read_validation_reference(c, m, p, s, v);
    read_validation_window(c, m, p, s, v);
    m.finish();
    s.validation.push_back(std::move(v));
  }
}

// A point (a body's centre, a probe) must lie in the tank, its walls' faces included.
void require_in_tank(const Context& c, const YAML::Node& n, const std::string& path, const std::vector<double>& x,
                     const Scene& s) {
  for (std::size_t d = 0; d < x.size(); ++d) {
    const double lo = s.tank.origin[d], hi = lo + s.tank.size[d], eps = 1e-9 * s.tank.size[d];
    if (x[d] < lo - eps || x[d] > hi + eps)
      fail(c, n, path, fmt::format("component {} ({} m) lies outside the tank, [{}, {}] m", d, x[d], lo, hi));
  }
}

// The orientation of a body or an obstacle: 2D an angle about z (rad), 3D a quaternion w, x, y, z (made unit).
std::vector<double> read_orientation(const Context& c, Map& m, const std::string& p, int dim) {
  if (dim == 2) {
    const double angle = number(m, "orientation", "the angle about z (rad)", {}, 0.0);
    return {std::cos(angle / 2), 0, 0, std::sin(angle / 2)};
  }
  std::vector<double> q = vector(m, "orientation", 4, "the orientation as a quaternion w, x, y, z", {1, 0, 0, 0});
  double q2 = 0;
  for (double v : q) q2 += v * v;
  if (q2 < 1e-12) fail(c, m.node()["orientation"], p + ".orientation", "the quaternion is zero");
  for (double& v : q) v /= std::sqrt(q2);
  return q;
}

// The names a body or an obstacle is meant to start overlapping; checked against the scene's names once
// all are read (check_overlap_names)
std::vector<std::string> read_overlaps(const Context& c, Map& m, const std::string& p) {
  const YAML::Node n = m["overlaps"];
  if (!m.has("overlaps")) return {};
  if (!n.IsSequence()) fail(c, n, p + ".overlaps", "expected a list of names (bodies, obstacles or walls), got " + show(n));
  std::vector<std::string> out;
  for (std::size_t k = 0; k < n.size(); ++k) {
    if (!n[k].IsScalar()) fail(c, n[k], fmt::format("{}.overlaps[{}]", p, k), "expected a name, got " + show(n[k]));
    out.push_back(n[k].Scalar());
  }
  return out;
}

// Each name in a body's or an obstacle's overlaps is another body's, an obstacle's or a wall's.
void check_overlap_names(const Context& c, const YAML::Node& top, const Scene& s) {
  std::vector<std::string> names = s.tank.walls;
  for (const auto* list : {&s.bodies, &s.obstacles})
    for (const auto& b : *list) names.push_back(b.name);
  for (const auto* list : {&s.bodies, &s.obstacles}) {
    const std::string group = list == &s.bodies ? "bodies" : "obstacles";
    for (std::size_t i = 0; i < list->size(); ++i)
      for (std::size_t k = 0; k < (*list)[i].overlaps.size(); ++k) {
        const std::string& x = (*list)[i].overlaps[k];
        if (x != (*list)[i].name && std::find(names.begin(), names.end(), x) != names.end()) continue;
        fail(c, top[group][i]["overlaps"][k], fmt::format("{}[{}].overlaps[{}]", group, i, k),
             fmt::format("expected the name of another body, an obstacle or a wall, one of: {}; got '{}'",
                         fmt::join(names, ", "), x));
      }
  }
}

// A body's or an obstacle's position must lie in the tank; a mesh's places the file's origin, and its
// centroid is what must lie there.
void require_shape_in_tank(const Context& c, Map& m, const std::string& p, const Scene& s, const BodySpec& b) {
  if (const auto* mesh = std::get_if<MeshSpec>(&b.shape)) {
    const Eigen::Quaterniond q(b.orientation[0], b.orientation[1], b.orientation[2], b.orientation[3]);
    const Eigen::Vector3d centroid = Eigen::Vector3d(b.position[0], b.position[1], b.position[2]) + q * mesh->centroid();
    require_in_tank(c, m.node()["position"], p + ".position", {centroid.x(), centroid.y(), centroid.z()}, s);
  } else {
    require_in_tank(c, m.node()["position"], p + ".position", b.position, s);
  }
}

std::string message_path(const std::string& dotted) {
  // water.0.box.min -> water[0].box.min
  std::string out, token;
  std::stringstream ss(dotted);
  while (std::getline(ss, token, '.')) {
    const bool index = !token.empty() && std::all_of(token.begin(), token.end(), ::isdigit);
    if (index)
      out += "[" + token + "]";
    else
      out += (out.empty() ? "" : ".") + token;
  }
  return out;
}

void apply_override(YAML::Node root, const std::string& kv, Context& c) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError(fmt::format("--set {}: expected key=value, for example --set fluid.spacing=0.005", kv));
  const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
  YAML::Node v;
  try {
    v = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw SceneError(fmt::format("--set {}: the value is not valid YAML: {}", key, e.msg));
  }
  std::vector<std::string> tokens;
  std::stringstream ss(key);
  for (std::string t; std::getline(ss, t, '.');) tokens.push_back(t);
  YAML::Node cur = root;
  for (std::size_t k = 0; k + 1 < tokens.size(); ++k) {
    const std::string& t = tokens[k];
    const bool index = std::all_of(t.begin(), t.end(), ::isdigit) && !t.empty();
    YAML::Node next;
    if (cur.IsSequence()) {
      if (!index || std::stoul(t) >= cur.size())
        throw SceneError(fmt::format("--set {}: '{}' is not an index of the list {}", key, t,
                                     message_path(key.substr(0, key.find(t) - 1))));
      next = cur[std::stoul(t)];
    } else {
      if (!cur[t].IsDefined() || cur[t].IsNull()) cur[t] = YAML::Node(YAML::NodeType::Map);
      next = cur[t];
    }
    cur.reset(next);
  }
  if (cur.IsSequence()) {
    const std::string& t = tokens.back();
    if (!std::all_of(t.begin(), t.end(), ::isdigit) || t.empty() || std::stoul(t) >= cur.size())
      throw SceneError(fmt::format("--set {}: '{}' is not an index of the list", key, t));
    cur[std::stoul(t)] = v;
  } else {
    if (!cur.IsMap() && !cur.IsNull())
      throw SceneError(fmt::format("--set {}: the parent of '{}' is not a mapping", key, tokens.back()));
    cur[tokens.back()] = v;
  }
  c.overridden.push_back(message_path(key));
}

// The coupling models a scene or a body may ask for (docs/coupling.md compares them).
// the couplings a scene may choose (obstacle is the loader's own)
constexpr std::initializer_list<CouplingModel> couplings = {CouplingModel::bullet, CouplingModel::bullet_explicit,
                                                           CouplingModel::bullet_shell, CouplingModel::koshizuka_oka};

// The fluid model and its numerics (fluid:).
void read_fluid(const Context& c, Map& top, Scene& s) {
  if (!top.has("fluid")) top.missing("fluid", "a mapping with model, spacing, ...");
  Map fluid(c, top["fluid"], "fluid");
  s.fluid.model = choose(fluid, "model", s.fluid.model);
  s.fluid.density = number(fluid, "density", "the water density (kg/m^3)", positive, 1000.0);
  s.fluid.viscosity = number(fluid, "viscosity", "the kinematic viscosity (m^2/s)", non_negative, 1e-6);
  s.fluid.spacing = number(fluid, "spacing", "the particle spacing (m)", positive);
  s.where["fluid.spacing"] = location(c, fluid.node()["spacing"], "fluid.spacing");
  s.fluid.smoothing_ratio = number(fluid, "smoothing_ratio", "h / spacing", {1.0, 2.0}, 1.3);
  s.fluid.kernel = choose(fluid, "kernel", s.fluid.kernel);
  s.fluid.free_surface_threshold =
      number(fluid, "free_surface_threshold", "the free-surface density ratio beta", {0.5, 1.0, false, true}, 0.95);
  s.fluid.neighbour_skin = number(fluid, "neighbour_skin", "the Verlet skin in units of h", {0.0, 2.0}, 0.1);
  s.fluid.shifting = boolean(fluid, "shifting", true);
  s.fluid.turbulence = choose(fluid, "turbulence", s.fluid.turbulence);
  s.fluid.smagorinsky_constant =
      number(fluid, "smagorinsky_constant", "Smagorinsky's constant C_s", {0.0, 0.5, true, false}, 0.12);
  if (fluid.has("pressure_poisson")) {
    Map ppe(c, fluid["pressure_poisson"], "fluid.pressure_poisson");
    auto& p = s.fluid.pressure_poisson;
    p.solver = choose(ppe, "solver", p.solver);
    p.preconditioner = choose(ppe, "preconditioner", p.preconditioner);
    if (ppe.has("relaxation"))
      fail(c, ppe["relaxation"], "fluid.pressure_poisson.relaxation",
           "replaced by relaxation_time (s), the time over which the density term takes out a density error: "
           "alpha = dt / relaxation_time each step (alpha 0.1 at 1 ms steps is relaxation_time: 0.01)");
    p.relaxation_time = number(ppe, "relaxation_time", "the density term's relaxation time (s)", positive, p.relaxation_time);
    p.tolerance = number(ppe, "tolerance", "the relative residual", {0.0, 1e-2, true, false}, p.tolerance);
    p.max_iterations = integer(ppe, "max_iterations", "the iteration limit", 1, 1000000, p.max_iterations);
    ppe.finish();
  } else {
    fluid["pressure_poisson"];
  }
  if (fluid.has("wcsph")) {
    Map w(c, fluid["wcsph"], "fluid.wcsph");
    auto& p = s.fluid.wcsph;
    p.sound_speed = number(w, "sound_speed", "the reference speed of sound c0 (m/s)", positive, 0.0);
    p.artificial_viscosity =
        number(w, "artificial_viscosity", "Monaghan's artificial viscosity alpha", {0.0, 1.0}, p.artificial_viscosity);
    p.density_diffusion = choose(w, "density_diffusion", p.density_diffusion);
    p.diffusion_coefficient = number(w, "diffusion_coefficient", "the density diffusion delta", {0.0, 1.0}, 0.1);
    p.cfl = number(w, "cfl", "the factor on the acoustic time step (above 1: beyond eq. (16)'s limit)", {0.0, 2.0, true, false}, 0.4);
    w.finish();
  } else {
    fluid["wcsph"];
  }
  fluid.finish();
}

// The gravity vector, with a warning where it is not Earth's.
void read_gravity(const Context& c, Map& top, Scene& s) {
  const int dim = s.dimension;
  s.gravity = vector(top, "gravity", dim, "the gravity vector (m/s^2)",
                     dim == 2 ? std::vector<double>{0, -9.81} : std::vector<double>{0, 0, -9.81});
  s.where["gravity"] = location(c, top.node()["gravity"], "gravity");
  if (const double g = gravity_magnitude(s); g < 9.7 || g > 9.9)  // Earth's is 9.78 to 9.83 m/s^2
    s.warnings.push_back(fmt::format("{}: gravity: |g| = {:.4g} m/s^2, where Earth's is 9.78 to 9.83 m/s^2{}; ignore this "
                                     "if it is meant",
                                     s.where["gravity"], g, g == 0 ? " (the water will not settle)" : ""));
}

// time.max_dt: a positive number of seconds, or none for the physics' limits alone, which need gravity or
// viscosity to bound a step taken at rest.
double step_cap(const Context& c, Map& time, const Scene& s) {
  if (!(time.has("max_dt") && time["max_dt"].IsScalar() && time["max_dt"].Scalar() == "none"))
    return number(time, "max_dt", "the largest time step (s), or none", positive, 1e-3);
  if (gravity_magnitude(s) == 0 && s.fluid.viscosity == 0)
    fail(c, time["max_dt"], "time.max_dt",
         "none needs gravity or viscosity: without either nothing bounds a step taken at rest; give a number of seconds");
  return std::numeric_limits<double>::infinity();
}

// A scene whose body-force or viscous limit alone holds every step below the run's floor (1e-9 of its
// length, Simulation::require_step) is refused before it is built, at the key that sets the limit.
void refuse_collapsed_step(const Context& c, Map& top, const Scene& s) {
  const double g = gravity_magnitude(s), h = s.fluid.smoothing_ratio * s.fluid.spacing;
  const double longest = longest_step(s);
  if (longest >= 1e-9 * s.time.end) return;
  const bool by_gravity = g > 0 && 0.25 * std::sqrt(h / g) <= longest * (1 + 1e-12);
  fail(c, by_gravity ? top.node()["gravity"] : top.node()["fluid"]["viscosity"], by_gravity ? "gravity" : "fluid.viscosity",
       fmt::format("its step limit, {:.3g} s ({}), is below 1e-9 of time.end = {:.6g} s: the run would take more than 10^9 "
                   "steps",
                   longest, by_gravity ? "0.25 sqrt(h / |g|)" : "0.125 h^2 / nu", s.time.end));
}

// The run's end and time-step limits (time:).
void read_time(const Context& c, Map& top, Scene& s) {
  if (!top.has("time")) top.missing("time", "a mapping with end, ...");
  Map time(c, top["time"], "time");
  s.time.end = number(time, "end", "the end time (s)", positive);
  s.time.cfl = number(time, "cfl", "the CFL number (above 1: beyond the advective limit)", {0.0, 2.0, true, false}, 0.2);
  s.time.max_dt = step_cap(c, time, s);
  time.finish();
  refuse_collapsed_step(c, top, s);
}

// The tank: its size, walls and motion, with the spacing checked against it.
void read_tank(const Context& c, Map& top, Scene& s) {
  const int dim = s.dimension;
  if (!top.has("tank")) top.missing("tank", "a mapping with size and walls");
  Map tank(c, top["tank"], "tank");
  s.tank.size = vector(tank, "size", dim, "the inner size of the tank (m)");
  for (int d = 0; d < dim; ++d)
    if (s.tank.size[d] <= 0)
      fail(c, tank.node()["size"][d], fmt::format("tank.size[{}]", d), "expected a positive length (m)");
  s.tank.origin = vector(tank, "origin", dim, "the tank's lower corner (m)", std::vector<double>(dim, 0.0));
  std::vector<std::string> default_walls(wall_names(dim).begin(), wall_names(dim).end() - 1);  // open top
  s.tank.walls = choices(tank, "walls", wall_names(dim), default_walls);
  s.tank.wall_layers = integer(tank, "wall_layers", "the number of wall particle layers", 1, 10, 0);
  read_tank_motion(c, tank, s);
  tank.finish();
  const double smallest = *std::min_element(s.tank.size.begin(), s.tank.size.end());
  if (s.fluid.spacing * 2 > smallest)
    fail(c, top.node()["fluid"]["spacing"], "fluid.spacing",
         fmt::format("the spacing {} m leaves fewer than two particles across the tank (smallest side {} m)",
                     s.fluid.spacing, smallest));
}

// The water's regions: boxes in the tank, or the water standing in a container body.
void read_water(const Context& c, Map& top, Scene& s) {
  const int dim = s.dimension;
  if (!top.has("water")) top.missing("water", "a list of boxes");
  const YAML::Node water = top["water"];
  s.where["water"] = location(c, water, "water");
  if (!water.IsSequence())
    fail(c, water, "water", "expected a list of regions, e.g. - box: {min: [...], max: [...]}, got " + show(water));
  // A tank that a table starts away from its rest pose holds the water that the boxes give in the world
  // at t = 0, clipped to the turned tank: the boxes may then reach beyond the rest tank.
  const bool turned_start = s.tank.motion.starts_off_rest;
  for (std::size_t i = 0; i < water.size(); ++i) {
    const std::string p = fmt::format("water[{}]", i);
    Map region(c, water[i], p);
    if (region.has("container")) {  // the water in a container body; the body is checked once bodies are read
      Map cm(c, region["container"], p + ".container");
      WaterBox b;
      b.container = text(cm, "body", "");
      if (b.container.empty()) cm.missing("body", "the name of the container body the water stands in");
      b.depth = number(cm, "depth", "the water's depth in the upright container (m)", positive);
      cm.finish();
      region.finish();
      s.water.push_back(b);
      continue;
    }
    if (!region.has("box")) region.missing("box", "a box with min and max, or container: {body, depth}");
    Map box(c, region["box"], p + ".box");
    WaterBox b;
    b.min = vector(box, "min", dim, "the lower corner (m)");
    b.max = vector(box, "max", dim, "the upper corner (m)");
    for (int d = 0; d < dim; ++d) {
      if (b.max[d] <= b.min[d])
        fail(c, box.node()["max"], p + ".box.max", fmt::format("component {} ({}) is not above min ({})", d, b.max[d], b.min[d]));
      const double eps = 1e-9 * s.tank.size[d];
      if (!turned_start && (b.min[d] < s.tank.origin[d] - eps || b.max[d] > s.tank.origin[d] + s.tank.size[d] + eps))
        fail(c, box.node(), p + ".box",
             fmt::format("the box [{}] .. [{}] lies outside the tank [{}] .. [{}]", fmt::join(b.min, ", "),
                         fmt::join(b.max, ", "), fmt::join(s.tank.origin, ", "),
                         fmt::join([&] {
                           std::vector<double> hi(dim);
                           for (int e = 0; e < dim; ++e) hi[e] = s.tank.origin[e] + s.tank.size[e];
                           return hi;
                         }(), ", ")));
      if (b.max[d] - b.min[d] < s.fluid.spacing)
        fail(c, box.node(), p + ".box",
             fmt::format("the box is {} m thick along axis {}, less than one particle spacing ({} m)",
                         b.max[d] - b.min[d], d, s.fluid.spacing));
    }
    box.finish();
    region.finish();
    s.water.push_back(b);
  }
}

// The coupling defaults and the bodies.
// A body's structure: a mass carried in the shape's frame beside the shape's own.
void read_structure(const Context& c, Map& m, const std::string& p, int dim, BodySpec& b) {
  if (m.has("structure")) {
    Map st(c, m["structure"], p + ".structure");
    b.structure.mass = number(st, "mass", "the structure's mass (kg)", positive);
    b.structure.centre = vector(st, "center_of_mass", dim, "the structure's centre of mass in the shape's frame (m)");
    b.structure.inertia = dim == 2 ? std::vector<double>{number(st, "inertia", "the structure's inertia about its centre of mass, about z (kg m^2)", non_negative, 0.0)}
                                   : vector(st, "inertia", 3, "the structure's principal inertia about its centre of mass along the shape's axes (kg m^2)", {0, 0, 0});
    for (double I : b.structure.inertia)
      if (I < 0) fail(c, st.node()["inertia"], p + ".structure.inertia", "an inertia is not negative");
    if (dim == 3 && std::count_if(b.structure.centre.begin(), b.structure.centre.end(), [](double x) { return x != 0; }) > 1)
      fail(c, st.node()["center_of_mass"], p + ".structure.center_of_mass",
           "in 3D the structure's centre of mass must lie on one of the shape's axes (two of its components 0), so "
           "that they stay the body's principal axes");
    st.finish();
    if (std::holds_alternative<MeshSpec>(b.shape))
      fail(c, m.node()["structure"], p + ".structure", "a mesh body carries no structure: make it part of the mesh");
  } else {
    m["structure"];
  }
}

// A body's joint to the world: a hinge (with its spring and damper) or fixed.
void read_joint(const Context& c, Map& m, const std::string& p, int dim, BodySpec& b) {
  if (m.has("joint")) {
    Map j(c, m["joint"], p + ".joint");
    b.joint.kind = choose(j, "kind", {JointKind::hinge, JointKind::fixed});
    if (b.joint.kind == JointKind::hinge) {
      b.joint.pivot = vector(j, "pivot", dim, "the point the body turns about (m)");
      b.joint.axis = rotation_axis(j, dim, "the hinge's axis", "body");
      b.joint.stiffness = number(j, "stiffness", "the torsional spring's stiffness (N m/rad)", non_negative, 0.0);
      b.joint.damping = number(j, "damping", "the viscous damper's coefficient (N m s/rad)", non_negative, 0.0);
    }
    j.finish();
  } else {
    m["joint"];
  }
}

// One body of bodies:, its coupling defaulting to the scene's.
BodySpec read_body(const Context& c, const Map& top, Map& m, const std::string& p, Scene& s) {
  const int dim = s.dimension;
  BodySpec b;
  b.name = group_name(m, "/bodies", s.bodies);
  read_shape(c, m, p, s, b);
  const bool has_density = m.has("density"), has_mass = m.has("mass");
  if (!has_density && !has_mass) m.misspelt({"density", "mass"});  // "densty": say so first
  if (has_density == has_mass)
    fail(c, has_mass ? m.node()["mass"] : m.node(), p + (has_mass ? ".mass" : ""),
         "give exactly one of density (kg/m^3) or mass (kg)");
  if (has_density) b.density = number(m, "density", "the body's density (kg/m^3)", positive);
  else b.mass = number(m, "mass", "the body's mass (kg)", positive);
  m["density"], m["mass"];
  read_structure(c, m, p, dim, b);
  b.held_until = number(m, "held_until", "the time a stop holds the body where it starts (s)", non_negative, 0.0);
  b.overlaps = read_overlaps(c, m, p);
  const bool shape_centre = holds_water(b.shape) || b.structure.mass > 0;
  b.position = vector(m, "position", dim, std::holds_alternative<MeshSpec>(b.shape) ? "the position of the mesh file's origin (m)"
                                          : shape_centre ? "the position of the shape's centre (a container's: the middle of its inner floor) (m)"
                                                         : "the position of the centre of mass (m)");
  b.velocity = vector(m, "velocity", dim, "the initial velocity (m/s)", std::vector<double>(dim, 0.0));
  b.orientation = read_orientation(c, m, p, dim);
  b.angular_velocity = dim == 2 ? std::vector<double>{0, 0, number(m, "angular_velocity", "the angular velocity about z (rad/s)", {}, 0.0)}
                                : vector(m, "angular_velocity", 3, "the angular velocity (rad/s)", {0, 0, 0});
  b.friction = number(m, "friction", "the friction coefficient", non_negative, 0.5);
  b.restitution = number(m, "restitution", "the restitution coefficient", {0.0, 1.0}, 0.0);
  read_joint(c, m, p, dim, b);
  b.coupling = choose(m, "coupling", couplings, s.coupling);
  const YAML::Node coupling_node = m.has("coupling") ? m.node()["coupling"] : top.node()["coupling"];
  const std::string coupling_key = m.has("coupling") ? p + ".coupling" : "coupling";
  if (b.joint.kind != JointKind::none && b.coupling == CouplingModel::koshizuka_oka)
    fail(c, m.node()["joint"], p + ".joint", "a joint is a Bullet constraint: the body needs coupling bullet or bullet-explicit");
  if (b.coupling == CouplingModel::koshizuka_oka && (b.structure.mass > 0 || b.held_until > 0))
    fail(c, m.node()[b.structure.mass > 0 ? "structure" : "held_until"], p + (b.structure.mass > 0 ? ".structure" : ".held_until"),
         "a koshizuka-oka body is its particles, of one density, and moves with the water: a structure or a stop "
         "needs coupling bullet or bullet-explicit");
  if (b.coupling == CouplingModel::koshizuka_oka && s.fluid.model != FluidModel::isph)
    fail(c, coupling_node, coupling_key,
         "the koshizuka-oka coupling solves the body's particles in the pressure projection: it needs "
         "fluid.model: isph (under wcsph use bullet or bullet-explicit)");
  require_shape_in_tank(c, m, p, s, b);
  m.finish();
  s.where[p] = location(c, m.node()["position"], p + ".position");
  return b;
}

void read_bodies(const Context& c, Map& top, Scene& s) {
  const int dim = s.dimension;
  s.coupling = choose(top, "coupling", couplings, CouplingModel::bullet);
  s.coupling_tolerance = number(top, "coupling_tolerance", "the strong coupling's residual, in units of |g|", {0.0, 1.0, true, false}, 1e-3);
  s.coupling_iterations = integer(top, "coupling_iterations", "the strong coupling's sub-iteration limit", 1, 1000, 30);
  s.depth = number(top, "depth", "the depth of a 2D scene (m)", positive, 1.0);
  if (dim == 3 && top.has("depth")) fail(c, top.node()["depth"], "depth", "a 3D scene has no depth key");
  if (top.has("bodies")) {
    const YAML::Node bodies = top["bodies"];
    if (!bodies.IsSequence()) fail(c, bodies, "bodies", "expected a list of bodies, got " + show(bodies));
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const std::string p = fmt::format("bodies[{}]", i);
      Map m(c, bodies[i], p);
      s.bodies.push_back(read_body(c, top, m, p, s));
    }
  } else {
    top["bodies"];
  }
}

// Fixed obstacles: walls of particles and static Bullet shapes, built from one geometry.
void read_obstacles(const Context& c, Map& top, Scene& s) {
  const int dim = s.dimension;
  if (top.has("obstacles")) {
    const YAML::Node obstacles = top["obstacles"];
    if (!obstacles.IsSequence()) fail(c, obstacles, "obstacles", "expected a list of obstacles, got " + show(obstacles));
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const std::string p = fmt::format("obstacles[{}]", i);
      Map m(c, obstacles[i], p);
      BodySpec b;
      b.name = group_name(m, "/obstacles", s.obstacles);
      for (const auto& other : s.bodies)
        if (other.name == b.name)
          fail(c, m.node()["name"], p + ".name", "the name '" + b.name + "' is a body's too: probes name either");
      read_shape(c, m, p, s, b);
      if (holds_water(b.shape))
        fail(c, m.node()["shape"], p + ".shape", "a container is a body that carries water; an obstacle is solid (a box, a cylinder, a mesh)");
      b.position = vector(m, "position", dim, std::holds_alternative<MeshSpec>(b.shape) ? "the position of the mesh file's origin (m)" : "the position of the shape's centre (m)");
      b.orientation = read_orientation(c, m, p, dim);
      b.velocity.assign(dim, 0.0);
      b.angular_velocity = {0, 0, 0};
      // a contact's coefficients are the products of both sides' (Bullet's rule): by default 1, so that
      // the bodies' own apply, as against the tank's walls
      b.friction = number(m, "friction", "the friction coefficient", non_negative, 1.0);
      b.restitution = number(m, "restitution", "the restitution coefficient", {0.0, 1.0}, 1.0);
      b.coupling = CouplingModel::obstacle;
      b.overlaps = read_overlaps(c, m, p);
      require_shape_in_tank(c, m, p, s, b);
      m.finish();
      s.where[p] = location(c, m.node()["position"], p + ".position");
      s.obstacles.push_back(b);
    }
  } else {
    top["obstacles"];
  }
}

// Something to simulate, and water standing in containers only in bodies that are containers.
void check_containers(const Context& c, Map& top, Scene& s) {
  const int dim = s.dimension;
  const YAML::Node water = top.node()["water"];
  if (s.water.empty() && s.bodies.empty())
    fail(c, water, "water", "no water and no bodies: the scene has nothing to simulate");
  // water standing in containers: the body is a container
  for (std::size_t i = 0; i < s.water.size(); ++i) {
    const WaterBox& w = s.water[i];
    if (w.container.empty()) continue;
    const YAML::Node at = water[i]["container"]["body"];
    const std::string p = fmt::format("water[{}].container.body", i);
    const auto body = std::find_if(s.bodies.begin(), s.bodies.end(), [&](const BodySpec& b) { return b.name == w.container; });
    if (body == s.bodies.end()) fail(c, at, p, fmt::format("no body is named '{}'", w.container));
    const auto* box = std::get_if<ContainerSpec>(&body->shape);
    if (!box) fail(c, at, p, fmt::format("body '{}' is a {}, not a container", w.container, shape_name(body->shape, dim)));
    if (w.depth > box->inner[dim - 1])
      fail(c, water[i]["container"]["depth"], fmt::format("water[{}].container.depth", i),
           fmt::format("{} m of water is more than container '{}' holds ({} m high)", w.depth, w.container, box->inner[dim - 1]));
    if (w.depth < s.fluid.spacing)
      fail(c, water[i]["container"]["depth"], fmt::format("water[{}].container.depth", i),
           fmt::format("{} m of water is less than one particle spacing ({} m)", w.depth, s.fluid.spacing));
  }
}

// A WCSPH scene must give its sound speed where the run cannot derive one (models/wcsph_solver.cpp,
// reference_sound_speed): without gravity and without a moving body.
void require_sound_speed(const Context& c, Map& top, const Scene& s) {
  if (s.fluid.model != FluidModel::wcsph || s.fluid.wcsph.sound_speed > 0) return;
  const auto moving = [](const BodySpec& b) { return std::any_of(b.velocity.begin(), b.velocity.end(), [](double v) { return v != 0; }); };
  const bool gravity = std::any_of(s.gravity.begin(), s.gravity.end(), [](double v) { return v != 0; });
  if (!gravity && std::none_of(s.bodies.begin(), s.bodies.end(), moving))
    fail(c, top.node(), "fluid.wcsph.sound_speed", "no gravity to set a default from: give the sound speed (m/s)");
}

// Pressure, water-level, force and contact probes.
void read_probes(const Context& c, Map& top, Scene& s) {
  const int dim = s.dimension;
  if (top.has("probes")) {
    const YAML::Node probes = top["probes"];
    if (!probes.IsSequence()) fail(c, probes, "probes", "expected a list of probes, got " + show(probes));
    for (std::size_t i = 0; i < probes.size(); ++i) {
      const std::string p = fmt::format("probes[{}]", i);
      Map m(c, probes[i], p);
      Probe probe;
      probe.name = group_name(m, "/probes", s.probes);
      probe.kind = choose(m, "kind", {ProbeKind::pressure, ProbeKind::water_level, ProbeKind::force, ProbeKind::contact});
      if (probe.reads_force()) {
        // on an obstacle: the water's force, or the bodies' contact force (all of them, or one)
        probe.obstacle = text(m, "obstacle", "");
        if (probe.obstacle.empty()) m.missing("obstacle", "the name of the obstacle the probe reads the force on");
        if (std::none_of(s.obstacles.begin(), s.obstacles.end(), [&](const BodySpec& o) { return o.name == probe.obstacle; }))
          fail(c, m.node()["obstacle"], p + ".obstacle", fmt::format("no obstacle is named '{}'", probe.obstacle));
        if (probe.kind == ProbeKind::contact) {
          probe.body = text(m, "body", "");
          if (m.has("body") && std::none_of(s.bodies.begin(), s.bodies.end(), [&](const BodySpec& o) { return o.name == probe.body; }))
            fail(c, m.node()["body"], p + ".body", fmt::format("no body is named '{}'", probe.body));
        } else {
          m["body"];
        }
        m.finish();
        s.probes.push_back(probe);
        continue;
      }
      probe.position = vector(m, "position", dim, "the probe's point (m)");
      if (m.has("to")) {
        if (probe.kind != ProbeKind::pressure)
          fail(c, m.node()["to"], p + ".to", "only a pressure probe reads over a segment (a sensor's face)");
        probe.to = vector(m, "to", dim, "the far end of the sensor's face (m)");
      } else {
        m["to"];
      }
      require_in_tank(c, m.node()["position"], p + ".position", probe.position, s);
      if (!probe.to.empty()) require_in_tank(c, m.node()["to"], p + ".to", probe.to, s);
      m.finish();
      s.probes.push_back(probe);
    }
  } else {
    top["probes"];
  }
}

// Wave-absorbing zones.
void read_damping_zones(const Context& c, Map& top, Scene& s) {
  const int dim = s.dimension;
  if (top.has("damping_zones")) {
    const YAML::Node zones = top["damping_zones"];
    if (!zones.IsSequence()) fail(c, zones, "damping_zones", "expected a list of zones, got " + show(zones));
    for (std::size_t i = 0; i < zones.size(); ++i) {
      const std::string p = fmt::format("damping_zones[{}]", i);
      Map m(c, zones[i], p);
      DampingZoneSpec z;
      z.start = vector(m, "start", dim, "the point where the damping begins (m)");
      z.end = vector(m, "end", dim, "the point where it reaches its full rate (m)");
      z.rate = number(m, "rate", "the full-strength relaxation rate (1/s)", positive);
      require_in_tank(c, m.node()["start"], p + ".start", z.start, s);
      require_in_tank(c, m.node()["end"], p + ".end", z.end, s);
      double length2 = 0;
      for (int d = 0; d < dim; ++d) length2 += (z.end[d] - z.start[d]) * (z.end[d] - z.start[d]);
      if (std::sqrt(length2) < s.fluid.spacing)
        fail(c, m.node()["end"], p + ".end",
             fmt::format("the zone is {:.3g} m long, less than one particle spacing ({} m): start and end must be "
                         "apart, the damping ramps up between them",
                         std::sqrt(length2), s.fluid.spacing));
      m.finish();
      s.damping_zones.push_back(z);
    }
  } else {
    top["damping_zones"];
  }
}

// What a moving tank cannot carry yet.
void check_tank_motion(const Context& c, Map& top, Scene& s) {
  if (s.tank.motion.kind != TankMotionKind::none) {
    const YAML::Node motion = top.node()["tank"]["motion"];
    if (!s.damping_zones.empty())
      fail(c, motion, "tank.motion", "damping zones stand still in space; a moving tank cannot have them yet");
    if (!s.obstacles.empty())
      fail(c, motion, "tank.motion", "obstacles stand still in space; a moving tank cannot have them yet");
  }
}

// The health checks' limits.
void read_health(const Context& c, Map& top, Scene& s) {
  if (top.has("health")) {
    Map h(c, top["health"], "health");
    s.health.energy_gain = number(h, "energy_gain",
                                  "the largest rise of the water's and bodies' energy, a fraction of what they held "
                                  "above the floor at the start",
                                  {0.0, 10.0, true, false}, s.health.energy_gain);
    s.health.through_walls = number(h, "through_walls",
                                    "the largest share of the water found behind the tank's walls at once",
                                    {0.0, 1.0, true, false}, s.health.through_walls);
    h.finish();
  } else {
    top["health"];
  }
}

// The output file, its interval, fields and checkpoints.
void read_output(const Context& c, Map& top, Scene& s) {
  std::vector<std::string> fields;
  for (const auto& f : names(OutputField{})) fields.emplace_back(f.name);
  std::vector<std::string> chosen = fields;
  if (top.has("output")) {
    Map out(c, top["output"], "output");
    s.output.file = text(out, "file", "");
    s.output.every = number(out, "every", "the output interval (s)", positive, s.time.end / 100);
    chosen = choices(out, "fields", fields, fields);
    if (out.has("checkpoint_every")) {
      // simulated seconds, or {wall: seconds} of the wall clock
      if (out["checkpoint_every"].IsMap()) {
        Map cm(c, out["checkpoint_every"], "output.checkpoint_every");
        if (!cm.has("wall")) cm.missing("wall", "the wall-clock seconds between checkpoints");
        s.output.checkpoint_every = number(cm, "wall", "the wall-clock seconds between checkpoints", positive);
        s.output.checkpoint_wall = true;
        cm.finish();
      } else {
        s.output.checkpoint_every = number(out, "checkpoint_every",
                                           "the simulated seconds between checkpoints, or {wall: seconds}", positive);
      }
    } else {
      out["checkpoint_every"];
    }
    out.finish();
  } else {
    top["output"];
    s.output.every = s.time.end / 100;
  }
  if (s.output.file.empty()) s.output.file = s.name + ".h5";
  if (std::find(chosen.begin(), chosen.end(), "position") == chosen.end())
    chosen.insert(chosen.begin(), "position");  // frames are unreadable without it
  for (const auto& f : chosen)
    for (const auto& n : names(OutputField{}))
      if (f == n.name) s.output.fields.push_back(n.value);
}

Scene parse(const YAML::Node& root, const Context& c) {
  Scene s;
  s.file = c.file;
  Map top(c, root, "");
  s.name = text(top, "name", std::filesystem::path(c.file).stem().string());
  s.dimension = integer(top, "dimension", "the dimension", 2, 3, 0);
  if (!top.has("dimension")) top.missing("dimension", "2 or 3");
  read_fluid(c, top, s);
  read_gravity(c, top, s);
  read_time(c, top, s);
  read_tank(c, top, s);
  read_water(c, top, s);
  read_bodies(c, top, s);
  read_obstacles(c, top, s);
  check_overlap_names(c, top.node(), s);
  check_containers(c, top, s);
  require_sound_speed(c, top, s);
  read_probes(c, top, s);
  read_damping_zones(c, top, s);
  read_validation(c, top, s);
  check_tank_motion(c, top, s);
  read_health(c, top, s);
  read_output(c, top, s);
  top.finish();
  return s;
}

// What YAML does not allow and yaml-cpp reports obscurely, or takes silently: bytes that are not text, and
// tabs in a line's indentation.
void require_plain_text(const std::string& text, const std::string& file) {
  // control characters other than tab, line feed and carriage return, or bytes that are not UTF-8
  for (std::size_t at = 0; at < text.size();) {
    const auto b = static_cast<unsigned char>(text[at]);
    const int follow = b < 0x80 ? 0 : (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xe ? 2 : (b >> 3) == 0x1e ? 3 : -1;
    bool ok = follow >= 0 && !(b < 0x20 && b != '\t' && b != '\n' && b != '\r') && b != 0x7f && at + follow < text.size();
    for (int k = 1; ok && k <= follow; ++k) ok = (static_cast<unsigned char>(text[at + k]) >> 6) == 0x2;
    if (!ok)
      throw SceneError(fmt::format("{}: this is not a text file (byte 0x{:02x} at offset {} is no UTF-8 text): a scene "
                                   "is YAML text",
                                   file, b, at));
    at += static_cast<std::size_t>(follow) + 1;
  }
  int line = 1;
  for (std::size_t at = 0; at < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::size_t content = text.find_first_not_of(" \t", at);
    const std::size_t tab = text.find('\t', at);
    if (tab < end && tab < content && content < end && text[content] != '#' && text[content] != '\r')
      throw SceneError(fmt::format("{}:{}:{}: a tab in the indentation: YAML indents with spaces only", file, line, tab - at + 1));
    at = end + 1;
  }
}

Scene load(const std::string& text, const std::string& file, const std::vector<std::string>& overrides) {
  Context c{file, {}};
  require_plain_text(text, file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw SceneError(fmt::format("{}:{}:{}: YAML syntax error: {}", file, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!root.IsDefined() || root.IsNull()) throw SceneError(file + ": the scene file is empty");
  try {
    for (const auto& o : overrides) apply_override(root, o, c);
    return parse(root, c);
  } catch (const YAML::Exception& e) {  // a conversion the checks did not foresee: still the file and line
    throw SceneError(fmt::format("{}:{}:{}: {}", file, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

}  // namespace

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  if (std::filesystem::is_directory(path)) throw SceneError(fmt::format("{}: is a directory, not a scene file", path));
  std::ifstream in(path);
  if (!in) throw SceneError(fmt::format("{}: cannot open the scene file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return load(ss.str(), path, overrides);
}

Scene load_scene_text(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  return load(text, name, overrides);
}

namespace {

// A list of numbers, on one line.
void emit_list(YAML::Emitter& e, const std::vector<double>& v) {
  e << YAML::Flow << YAML::BeginSeq;
  for (double x : v) e << x;
  e << YAML::EndSeq;
}

// A body's or an obstacle's shape, as the loader reads it.
void emit_shape(YAML::Emitter& e, const BodySpec& b, int dim) {
  e << YAML::Key << "shape" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << shape_name(b.shape, dim)
    << YAML::Value;
  if (const auto* box = std::get_if<BoxSpec>(&b.shape)) emit_list(e, box->lengths);
  if (const auto* ball = std::get_if<SphereSpec>(&b.shape)) e << ball->radius;
  if (const auto* cyl = std::get_if<CylinderSpec>(&b.shape))
    e << YAML::BeginMap << YAML::Key << "radius" << YAML::Value << cyl->radius << YAML::Key << "length" << YAML::Value
      << cyl->length << YAML::EndMap;
  if (const auto* box = std::get_if<ContainerSpec>(&b.shape)) {
    e << YAML::BeginMap << YAML::Key << "inner" << YAML::Value;
    emit_list(e, box->inner);
    e << YAML::Key << "wall" << YAML::Value << box->wall << YAML::EndMap;
  }
  if (const auto* mesh = std::get_if<MeshSpec>(&b.shape))
    e << YAML::BeginMap << YAML::Key << "file" << YAML::Value << mesh->file << YAML::Key << "scale" << YAML::Value
      << mesh->scale << YAML::EndMap;
  e << YAML::EndMap;
}

// An orientation: an angle about z in 2D, a quaternion (w, x, y, z) in 3D.
void emit_orientation(YAML::Emitter& e, const Scene& s, const BodySpec& b) {
    e << YAML::Key << "orientation" << YAML::Value;
    if (s.dimension == 2) e << 2 * std::atan2(b.orientation[3], b.orientation[0]);
    else emit_list(e, b.orientation);
  }

// The fluid model and its numerics.
void emit_fluid(YAML::Emitter& e, const Scene& s) {
  e << YAML::Key << "fluid" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "model" << YAML::Value << name(s.fluid.model);
  e << YAML::Key << "density" << YAML::Value << s.fluid.density;
  e << YAML::Key << "viscosity" << YAML::Value << s.fluid.viscosity;
  e << YAML::Key << "spacing" << YAML::Value << s.fluid.spacing;
  e << YAML::Key << "smoothing_ratio" << YAML::Value << s.fluid.smoothing_ratio;
  e << YAML::Key << "kernel" << YAML::Value << name(s.fluid.kernel);
  e << YAML::Key << "free_surface_threshold" << YAML::Value << s.fluid.free_surface_threshold;
  e << YAML::Key << "neighbour_skin" << YAML::Value << s.fluid.neighbour_skin;
  e << YAML::Key << "shifting" << YAML::Value << s.fluid.shifting;
  e << YAML::Key << "turbulence" << YAML::Value << name(s.fluid.turbulence);
  e << YAML::Key << "smagorinsky_constant" << YAML::Value << s.fluid.smagorinsky_constant;
  e << YAML::Key << "pressure_poisson" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "solver" << YAML::Value << name(s.fluid.pressure_poisson.solver);
  e << YAML::Key << "preconditioner" << YAML::Value << name(s.fluid.pressure_poisson.preconditioner);
  e << YAML::Key << "relaxation_time" << YAML::Value << s.fluid.pressure_poisson.relaxation_time;
  e << YAML::Key << "tolerance" << YAML::Value << s.fluid.pressure_poisson.tolerance;
  e << YAML::Key << "max_iterations" << YAML::Value << s.fluid.pressure_poisson.max_iterations;
  e << YAML::EndMap;
  e << YAML::Key << "wcsph" << YAML::Value << YAML::BeginMap;
  if (s.fluid.wcsph.sound_speed > 0)  // 0: the run's default (models/wcsph_solver.cpp)
    e << YAML::Key << "sound_speed" << YAML::Value << s.fluid.wcsph.sound_speed;
  e << YAML::Key << "artificial_viscosity" << YAML::Value << s.fluid.wcsph.artificial_viscosity;
  e << YAML::Key << "density_diffusion" << YAML::Value << name(s.fluid.wcsph.density_diffusion);
  e << YAML::Key << "diffusion_coefficient" << YAML::Value << s.fluid.wcsph.diffusion_coefficient;
  e << YAML::Key << "cfl" << YAML::Value << s.fluid.wcsph.cfl;
  e << YAML::EndMap << YAML::EndMap;
}

// The tank, with its motion.
void emit_tank(YAML::Emitter& e, const Scene& s) {
  e << YAML::Key << "tank" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "origin" << YAML::Value;
  emit_list(e, s.tank.origin);
  e << YAML::Key << "size" << YAML::Value;
  emit_list(e, s.tank.size);
  e << YAML::Key << "walls" << YAML::Value << YAML::Flow << s.tank.walls;
  if (s.tank.wall_layers > 0) e << YAML::Key << "wall_layers" << YAML::Value << s.tank.wall_layers;
  if (const auto& mo = s.tank.motion; mo.kind != TankMotionKind::none) {
    e << YAML::Key << "motion" << YAML::Value << YAML::BeginMap << YAML::Key << "kind" << YAML::Value << name(mo.kind);
    const bool table = mo.kind == TankMotionKind::table;
    const bool rotation = mo.kind == TankMotionKind::harmonic_rotation || (table && mo.quantity == TableQuantity::rotation);
    if (table) {
      e << YAML::Key << "quantity" << YAML::Value << name(mo.quantity);
      e << YAML::Key << "file" << YAML::Value << mo.file_path;  // where it was read: the YAML reads back anywhere
    }
    if (mo.kind == TankMotionKind::harmonic_translation) {
      e << YAML::Key << "direction" << YAML::Value;
      emit_list(e, mo.direction);
    }
    if (rotation) {
      e << YAML::Key << "pivot" << YAML::Value;
      emit_list(e, mo.pivot);
      if (s.dimension == 3) {
        e << YAML::Key << "axis" << YAML::Value;
        emit_list(e, mo.axis);
      }
    }
    if (!table) {
      e << YAML::Key << "amplitude" << YAML::Value << mo.amplitude;
      e << YAML::Key << "angular_frequency" << YAML::Value << mo.angular_frequency;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
}

// The water's regions.
void emit_water(YAML::Emitter& e, const Scene& s) {
  e << YAML::Key << "water" << YAML::Value << YAML::BeginSeq;
  for (const auto& b : s.water) {
    if (!b.container.empty()) {
      e << YAML::BeginMap << YAML::Key << "container" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "body"
        << YAML::Value << b.container << YAML::Key << "depth" << YAML::Value << b.depth << YAML::EndMap << YAML::EndMap;
      continue;
    }
    e << YAML::BeginMap << YAML::Key << "box" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "min" << YAML::Value;
    emit_list(e, b.min);
    e << YAML::Key << "max" << YAML::Value;
    emit_list(e, b.max);
    e << YAML::EndMap << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

// The coupling defaults and the bodies.
void emit_bodies(YAML::Emitter& e, const Scene& s) {
  if (!s.bodies.empty()) {
    e << YAML::Key << "coupling" << YAML::Value << name(s.coupling);
    e << YAML::Key << "coupling_tolerance" << YAML::Value << s.coupling_tolerance;
    e << YAML::Key << "coupling_iterations" << YAML::Value << s.coupling_iterations;
    if (s.dimension == 2) e << YAML::Key << "depth" << YAML::Value << s.depth;
    e << YAML::Key << "bodies" << YAML::Value << YAML::BeginSeq;
    for (const auto& b : s.bodies) {
      e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << b.name;
      emit_shape(e, b, s.dimension);
      if (b.density > 0) e << YAML::Key << "density" << YAML::Value << b.density;
      else e << YAML::Key << "mass" << YAML::Value << b.mass;
      if (b.structure.mass > 0) {
        e << YAML::Key << "structure" << YAML::Value << YAML::BeginMap << YAML::Key << "mass" << YAML::Value << b.structure.mass;
        e << YAML::Key << "center_of_mass" << YAML::Value;
        emit_list(e, b.structure.centre);
        e << YAML::Key << "inertia" << YAML::Value;
        if (s.dimension == 2) e << b.structure.inertia[0];
        else emit_list(e, b.structure.inertia);
        e << YAML::EndMap;
      }
      if (b.held_until > 0) e << YAML::Key << "held_until" << YAML::Value << b.held_until;
      if (!b.overlaps.empty()) e << YAML::Key << "overlaps" << YAML::Value << YAML::Flow << b.overlaps;
      e << YAML::Key << "position" << YAML::Value;
      emit_list(e, b.position);
      e << YAML::Key << "velocity" << YAML::Value;
      emit_list(e, b.velocity);
      emit_orientation(e, s, b);
      e << YAML::Key << "angular_velocity" << YAML::Value;
      if (s.dimension == 2) e << b.angular_velocity[2];
      else emit_list(e, b.angular_velocity);
      e << YAML::Key << "friction" << YAML::Value << b.friction;
      e << YAML::Key << "restitution" << YAML::Value << b.restitution;
      e << YAML::Key << "coupling" << YAML::Value << name(b.coupling);
      if (b.joint.kind != JointKind::none) {
        e << YAML::Key << "joint" << YAML::Value << YAML::BeginMap << YAML::Key << "kind" << YAML::Value << name(b.joint.kind);
      }
      if (b.joint.kind == JointKind::fixed) e << YAML::EndMap;
      if (b.joint.kind == JointKind::hinge) {
        e << YAML::Key << "pivot" << YAML::Value;
        emit_list(e, b.joint.pivot);
        if (s.dimension == 3) {
          e << YAML::Key << "axis" << YAML::Value;
          emit_list(e, b.joint.axis);
        }
        e << YAML::Key << "stiffness" << YAML::Value << b.joint.stiffness;
        e << YAML::Key << "damping" << YAML::Value << b.joint.damping << YAML::EndMap;
      }
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
}

// The fixed obstacles (and a 2D scene's depth where no body gave it).
void emit_obstacles(YAML::Emitter& e, const Scene& s) {
  if (!s.obstacles.empty()) {
    if (s.dimension == 2 && s.bodies.empty()) e << YAML::Key << "depth" << YAML::Value << s.depth;
    e << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
    for (const auto& b : s.obstacles) {
      e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << b.name;
      emit_shape(e, b, s.dimension);
      e << YAML::Key << "position" << YAML::Value;
      emit_list(e, b.position);
      emit_orientation(e, s, b);
      e << YAML::Key << "friction" << YAML::Value << b.friction;
      e << YAML::Key << "restitution" << YAML::Value << b.restitution;
      if (!b.overlaps.empty()) e << YAML::Key << "overlaps" << YAML::Value << YAML::Flow << b.overlaps;
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
}

// The probes.
void emit_probes(YAML::Emitter& e, const Scene& s) {
  if (!s.probes.empty()) {
    e << YAML::Key << "probes" << YAML::Value << YAML::BeginSeq;
    for (const auto& p : s.probes) {
      e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << p.name;
      e << YAML::Key << "kind" << YAML::Value << name(p.kind);
      if (p.reads_force()) {
        e << YAML::Key << "obstacle" << YAML::Value << p.obstacle;
        if (!p.body.empty()) e << YAML::Key << "body" << YAML::Value << p.body;
        e << YAML::EndMap;
        continue;
      }
      e << YAML::Key << "position" << YAML::Value;
      emit_list(e, p.position);
      if (!p.to.empty()) {
        e << YAML::Key << "to" << YAML::Value;
        emit_list(e, p.to);
      }
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
}

// The wave-absorbing zones.
void emit_damping_zones(YAML::Emitter& e, const Scene& s) {
  if (!s.damping_zones.empty()) {
    e << YAML::Key << "damping_zones" << YAML::Value << YAML::BeginSeq;
    for (const auto& z : s.damping_zones) {
      e << YAML::BeginMap << YAML::Key << "start" << YAML::Value;
      emit_list(e, z.start);
      e << YAML::Key << "end" << YAML::Value;
      emit_list(e, z.end);
      e << YAML::Key << "rate" << YAML::Value << z.rate;
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
}

// The validation entries.
void emit_validation(YAML::Emitter& e, const Scene& s) {
  if (!s.validation.empty()) {
    const char* axes[] = {"x", "y", "z"};
    e << YAML::Key << "validation" << YAML::Value << YAML::BeginSeq;
    for (const auto& v : s.validation) {
      e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << v.name;
      e << YAML::Key << "quantity" << YAML::Value << YAML::BeginMap;
      if (v.quantity == ValidationQuantity::front) {
        e << YAML::Key << "front" << YAML::Value << axes[v.axis];
      } else if (v.quantity == ValidationQuantity::probe) {
        e << YAML::Key << "probe" << YAML::Value << v.probe;
        if (v.component != ForceComponent::none) e << YAML::Key << "component" << YAML::Value << name(v.component);
      } else if (v.quantity == ValidationQuantity::body) {
        e << YAML::Key << "body" << YAML::Value << v.body << YAML::Key << "value" << YAML::Value << name(v.value);
        if (v.value == BodyValue::position || v.value == BodyValue::velocity) e << YAML::Key << "component" << YAML::Value << axes[v.axis];
        if (v.value == BodyValue::angle && s.dimension == 3) {
          e << YAML::Key << "axis" << YAML::Value;
          emit_list(e, v.angle_axis);
        }
      } else {
        e << YAML::Key << "draft" << YAML::Value << v.body;
        e << YAML::Key << "levels" << YAML::Value << YAML::Flow << v.levels;
      }
      e << YAML::EndMap << YAML::Key << "reference" << YAML::Value << YAML::BeginMap;
      if (!v.formula.empty()) {
        e << YAML::Key << "formula" << YAML::Value << v.formula;
      } else {
        e << YAML::Key << "file" << YAML::Value << v.file_path;  // where it was read: the YAML reads back anywhere
        e << YAML::Key << "time" << YAML::Value << v.time_column << YAML::Key << "value" << YAML::Value << v.value_column;
        e << YAML::Key << "time_scale" << YAML::Value << v.time_scale;
        e << YAML::Key << "value_scale" << YAML::Value << v.value_scale;
      }
      e << YAML::EndMap << YAML::Key << "window" << YAML::Value;
      emit_list(e, {v.from, v.to});
      e << YAML::Key << "error" << YAML::Value << name(v.measure) << YAML::Key << "relative" << YAML::Value << v.relative;
      e << YAML::Key << "tolerance" << YAML::Value << v.tolerance << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
}

// The health checks' limits and the output.
void emit_health_and_output(YAML::Emitter& e, const Scene& s) {
  e << YAML::Key << "health" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "energy_gain" << YAML::Value << s.health.energy_gain;
  e << YAML::Key << "through_walls" << YAML::Value << s.health.through_walls;
  e << YAML::EndMap;
  e << YAML::Key << "output" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "file" << YAML::Value << s.output.file;
  e << YAML::Key << "every" << YAML::Value << s.output.every;
  std::vector<std::string> fields;
  for (OutputField f : s.output.fields) fields.push_back(name(f));
  e << YAML::Key << "fields" << YAML::Value << YAML::Flow << fields;
  if (s.output.checkpoint_every > 0) {
    e << YAML::Key << "checkpoint_every" << YAML::Value;
    if (s.output.checkpoint_wall) e << YAML::Flow << YAML::BeginMap << YAML::Key << "wall" << YAML::Value << s.output.checkpoint_every << YAML::EndMap;
    else e << s.output.checkpoint_every;
  }
  e << YAML::EndMap;
}

}  // namespace

double gravity_magnitude(const Scene& s) {
  return std::sqrt(std::inner_product(s.gravity.begin(), s.gravity.end(), s.gravity.begin(), 0.0));
}

double longest_step(const Scene& s) {
  return isph_time_step({s.time.cfl, s.time.max_dt}, s.fluid.smoothing_ratio * s.fluid.spacing, 0, s.fluid.viscosity,
                        gravity_magnitude(s));
}

std::string to_yaml(const Scene& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(12);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "dimension" << YAML::Value << s.dimension;
  emit_fluid(e, s);
  e << YAML::Key << "gravity" << YAML::Value;
  emit_list(e, s.gravity);
  e << YAML::Key << "time" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "end" << YAML::Value << s.time.end;
  e << YAML::Key << "cfl" << YAML::Value << s.time.cfl;
  e << YAML::Key << "max_dt" << YAML::Value;
  if (std::isinf(s.time.max_dt)) e << "none";
  else e << s.time.max_dt;
  e << YAML::EndMap;
  emit_tank(e, s);
  emit_water(e, s);
  emit_bodies(e, s);
  emit_obstacles(e, s);
  emit_probes(e, s);
  emit_damping_zones(e, s);
  emit_validation(e, s);
  emit_health_and_output(e, s);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace flotsam
