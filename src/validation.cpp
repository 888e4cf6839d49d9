#include "validation.hpp"
#include "parallel.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace flotsam {

namespace {

constexpr const char* axis_name[] = {"x", "y", "z"};

// The run's series at time t, linear between samples (t within the samples' span).
double interpolate(const std::vector<double>& t, const std::vector<double>& v, double at) {
  const auto k = std::upper_bound(t.begin(), t.end(), at) - t.begin();
  if (k == 0) return v.front();
  if (k == static_cast<std::ptrdiff_t>(t.size())) return v.back();
  const double w = (at - t[k - 1]) / (t[k] - t[k - 1]);
  return (1 - w) * v[k - 1] + w * v[k];
}

}  // namespace

template <int Dim>
Validation<Dim>::Validation(const Scene& scene) : origin_(scene.tank.origin), half_spacing_(0.5 * scene.fluid.spacing) {
  Vec<Dim> g;
  for (int d = 0; d < Dim; ++d) g[d] = scene.gravity[d];
  g_ = g.norm();
  up_ = g_ > 0 ? Vec<Dim>(-g / g_) : Vec<Dim>(Vec<Dim>::Unit(Dim - 1));
  // each probe's first column, as Simulation lays them out (a force: three)
  std::vector<std::size_t> column;
  std::size_t c = 0;
  for (const auto& probe : scene.probes) column.push_back(c), c += probe.reads_force() ? 3 : 1;
  auto probe_index = [&](const std::string& name) {
    return static_cast<std::size_t>(
        std::find_if(scene.probes.begin(), scene.probes.end(), [&](const Probe& p) { return p.name == name; }) -
        scene.probes.begin());
  };
  auto body_index = [&](const std::string& name) {
    return static_cast<int>(
        std::find_if(scene.bodies.begin(), scene.bodies.end(), [&](const BodySpec& b) { return b.name == name; }) -
        scene.bodies.begin());
  };
  for (const auto& v : scene.validation) {
    Entry e;
    e.spec = &v;
    if (v.quantity == ValidationQuantity::front) {
      e.what = fmt::format("the water's front along {}", axis_name[v.axis]);
      e.unit = "m";
    } else if (v.quantity == ValidationQuantity::probe) {
      const Probe& probe = scene.probes[probe_index(v.probe)];
      e.column = column[probe_index(v.probe)];
      e.unit = probe.reads_force() ? "N" : probe.kind == ProbeKind::pressure ? "Pa" : "m";
      e.what = v.component == ForceComponent::none
                   ? fmt::format("probe {} ({})", v.probe, name(probe.kind))
                   : fmt::format("probe {} ({}), {}", v.probe, name(probe.kind), name(v.component));
    } else if (v.quantity == ValidationQuantity::body) {
      e.body = body_index(v.body);
      e.unit = v.value == BodyValue::position ? "m" : v.value == BodyValue::angle ? "rad" : "m/s";
      e.what = v.value == BodyValue::position || v.value == BodyValue::velocity
                   ? fmt::format("body {}, {} {}", v.body, name(v.value), axis_name[v.axis])
               : v.value == BodyValue::angle && Dim == 3
                   ? fmt::format("body {}, angle about [{:.3g}]", v.body, fmt::join(v.angle_axis, ", "))
                   : fmt::format("body {}, {}", v.body, name(v.value));
    } else {
      e.body = body_index(v.body);
      for (const auto& name : v.levels) e.levels.push_back(column[probe_index(name)]);
      e.unit = "m";
      e.what = fmt::format("draft of {} (waterline from {})", v.body, fmt::join(v.levels, ", "));
    }
    if (!v.formula.empty()) e.formula = Expression(v.formula, {"t", "g"});
    entries_.push_back(std::move(e));
  }
}

template <int Dim>
double Validation<Dim>::quantity(Entry& e, const Particles<Dim>& p, const RigidBodies<Dim>* bodies,
                                 const std::vector<double>& probe_values) const {
  const ValidationSpec& v = *e.spec;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  if (v.quantity == ValidationQuantity::front) {
    const int a = v.axis;
    const double none = -std::numeric_limits<double>::infinity();
    const double front = max_over_particles(
        n, none, [&](std::ptrdiff_t i) { return p.kind[i] == ParticleKind::water ? p.position[i][a] : none; });
    return front - origin_[a];
  }
  if (v.quantity == ValidationQuantity::probe) {
    if (v.component == ForceComponent::none) return probe_values[e.column];
    if (v.component == ForceComponent::magnitude)
      return std::sqrt(probe_values[e.column] * probe_values[e.column] +
                       probe_values[e.column + 1] * probe_values[e.column + 1] +
                       probe_values[e.column + 2] * probe_values[e.column + 2]);
    return probe_values[e.column + (static_cast<int>(v.component) - static_cast<int>(ForceComponent::x))];
  }
  const auto& body = bodies->bodies()[e.body];
  if (v.quantity == ValidationQuantity::body) {
    if (v.value == BodyValue::position) return body.state.position[v.axis];
    if (v.value == BodyValue::velocity) return body.state.velocity[v.axis];
    if (v.value == BodyValue::speed) return body.state.velocity.norm();
    // angle: the twist of the orientation about the axis, continued across half turns
    const Quaternion& q = body.state.orientation;
    const Vec3 axis(v.angle_axis[0], v.angle_axis[1], v.angle_axis[2]);
    double angle = 2 * std::atan2(q.vec().dot(axis), q.w());
    if (!e.time.empty()) angle += 2 * std::numbers::pi * std::round((e.last_angle - angle) / (2 * std::numbers::pi));
    e.last_angle = angle;
    return angle;
  }
  // draft: the waterline (the level probes' mean) less the body's lowest point, its lowest particle
  // half a spacing further out (the particles fill the shape from half a spacing inside its surface)
  double level = 0;
  for (std::size_t c : e.levels) level += probe_values[c];
  level /= static_cast<double>(e.levels.size());
  const double none = std::numeric_limits<double>::infinity();
  const Vec<Dim> up = up_;
  const int index = e.body;
  const double lowest =
      min_over_particles(n, none, [&](std::ptrdiff_t i) { return p.owner[i] == index ? p.position[i].dot(up) : none; });
  return level - (lowest - half_spacing_);
}

template <int Dim>
void Validation<Dim>::sample(double time, const Particles<Dim>& p, const RigidBodies<Dim>* bodies,
                             const std::vector<double>& probe_values) {
  for (auto& e : entries_) {
    const ValidationSpec& v = *e.spec;
    // from the last step before the window to the first after it: the interpolation needs both ends
    if (!e.time.empty() && e.time.back() >= v.to) continue;
    const double q = quantity(e, p, bodies, probe_values);
    if (!e.time.empty() && e.time.back() < v.from && time <= v.from) {
      e.time.back() = time, e.value.back() = q;  // not yet in the window: keep only the latest
      continue;
    }
    e.time.push_back(time);
    e.value.push_back(q);
  }
}

template <int Dim>
ValidationResult Validation<Dim>::declaration(const Entry& e) const {
  ValidationResult r;
  r.name = e.spec->name, r.what = e.what, r.unit = e.unit, r.tolerance = e.spec->tolerance;
  r.relative = e.spec->relative, r.measure = name(e.spec->measure);
  return r;
}

template <int Dim>
std::vector<ValidationResult> Validation<Dim>::declared() const {
  std::vector<ValidationResult> out;
  for (const auto& e : entries_) out.push_back(declaration(e));
  return out;
}

template <int Dim>
std::vector<ValidationResult> Validation<Dim>::results() const {
  std::vector<ValidationResult> out;
  for (const auto& e : entries_) {
    const ValidationSpec& v = *e.spec;
    ValidationResult r = declaration(e);
    r.time = e.time, r.value = e.value;
    const double last = e.time.empty() ? -1 : e.time.back();
    if (!v.table.empty()) {
      for (const auto& row : v.table)
        if (row[0] >= v.from && row[0] <= v.to && !e.time.empty() && row[0] >= e.time.front() && row[0] <= last) {
          r.reference_time.push_back(row[0]);
          r.reference_value.push_back(row[1]);
          r.run_value.push_back(interpolate(e.time, e.value, row[0]));
        }
    } else {
      for (std::size_t k = 0; k < e.time.size(); ++k)
        if (e.time[k] >= v.from - 1e-12 && e.time[k] <= v.to + 1e-12) {
          r.reference_time.push_back(e.time[k]);
          r.reference_value.push_back(e.formula.evaluate({e.time[k], g_}));
          r.run_value.push_back(e.value[k]);
        }
    }
    r.points = r.reference_time.size();
    double sum2 = 0;
    for (std::size_t k = 0; k < r.points; ++k) {
      const double d = r.run_value[k] - r.reference_value[k];
      sum2 += d * d;
      r.max = std::max(r.max, std::abs(d));
      r.scale = std::max(r.scale, std::abs(r.reference_value[k]));
    }
    if (r.points > 0) r.rms = std::sqrt(sum2 / static_cast<double>(r.points));
    if (v.relative && r.scale > 0) r.rms /= r.scale, r.max /= r.scale;
    r.error = v.measure == ErrorMeasure::max ? r.max : r.rms;
    if (last < v.to - 1e-9)
      r.note = fmt::format("the run ended at t = {:.6g} s, before the window's end ({:.6g} s)", std::max(last, 0.0), v.to);
    else if (r.points == 0)
      r.note = "no point of the reference to compare with in the window";
    else if (v.relative && r.scale == 0)
      r.note = "the reference is zero over the window: no relative error (set relative: false)";
    else if (!std::isfinite(r.error))
      r.note = "the run's quantity is not finite in the window";
    r.passed = r.note.empty() && r.error <= v.tolerance;
    out.push_back(std::move(r));
  }
  return out;
}

template <int Dim>
void Validation<Dim>::save(StateArchive& a) const {
  for (const auto& e : entries_) {
    const std::string name = "validation/" + e.spec->name;
    a.put(name + "/time", e.time), a.put(name + "/value", e.value), a.put(name + "/last_angle", e.last_angle);
  }
}

template <int Dim>
void Validation<Dim>::restore(const StateArchive& a) {
  for (auto& e : entries_) {
    const std::string name = "validation/" + e.spec->name;
    e.time = a.reals(name + "/time"), e.value = a.reals(name + "/value"), e.last_angle = a.real(name + "/last_angle");
  }
}

template class Validation<2>;
template class Validation<3>;

}  // namespace flotsam
