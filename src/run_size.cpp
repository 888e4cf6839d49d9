#include "run_size.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "body_inputs.hpp"
#include "shape_spec.hpp"
#include "triangle_mesh.hpp"
#include "tank.hpp"

namespace flotsam {

namespace {
// Peak resident bytes of the particles (docs/reliability.md), fitted to peak RSS on the dam breaks and the
// 3D flood and rounded up. ISPH's water and bodies hold the kernel pairs and the pressure system's rows, a
// wall only its share of them (a tank's walls are most of its particles, its water most of its bytes).
double particle_bytes(const Scene& s, const RunSize& r) {
  if (s.fluid.model == FluidModel::wcsph) return 700.0 * r.particles();
  if (s.dimension == 2) return 1500.0 * (r.water + r.body) + 500.0 * r.wall;
  return 3300.0 * (r.water + r.body) + 300.0 * r.wall;
}
constexpr double program_bytes = 40e6;  // the program and its libraries, no particles

// A body's particles: a shell one kernel support deep inside its bounding box (filled for a body solved
// in the projection), an upper bound of what sample_body takes.
template <int Dim>
double body_particles(const Scene& s, const BodySpec& b, double dx, double support) {
  Eigen::Matrix<double, Dim, 1> half;
  if (const auto* mesh = std::get_if<MeshSpec>(&b.shape)) {
    Eigen::Vector3d lo, hi;
    mesh->mesh->bounds(lo, hi);
    for (int d = 0; d < Dim; ++d) half[d] = 0.5 * (hi[d] - lo[d]);
  } else {
    half = make_shape<Dim>(b.shape)->bounding_half();
  }
  double outer = 1, inner = 1;
  for (int d = 0; d < Dim; ++d) {
    outer *= 2 * half[d] / dx + 1;
    inner *= std::max(0.0, (2 * half[d] - 2 * support) / dx);
  }
  return solved_in_projection(s, b) ? outer : outer - inner;
}

// The fewest steps a run can take, each of the longest the scene allows.
double least_steps(const Scene& s) { return std::floor(s.time.end / longest_step(s)); }
}  // namespace

double least_frames(const Scene& s) {
  return std::floor(std::min(s.time.end / s.output.every, least_steps(s))) + 1;
}

double least_output_bytes(const Scene& s, double particles, std::size_t bodies) {
  const int dim = s.dimension;
  double per_particle = 0;
  for (OutputField f : s.output.fields)
    per_particle += f == OutputField::position || f == OutputField::velocity ? 8.0 * dim : f == OutputField::kind ? 1.0 : 8.0;
  if (bodies > 0 || !s.obstacles.empty()) per_particle += 4;  // the body index
  const double steps = least_steps(s);
  // a statistics row: the six doubles every model writes; a body: time and its 22 columns; a probe: time
  // and a scalar
  const double per_step = 8.0 * 6 + static_cast<double>(bodies) * 8.0 * 23 + 8.0 * 2 * static_cast<double>(s.probes.size());
  // a checkpoint per particle: 7 dim + 3 doubles and 4 integers of 8 bytes (Particles::save, the neighbour list's)
  const double checkpoint = 2 * 8.0 * (7 * dim + 7) * particles;
  return least_frames(s) * per_particle * particles + steps * per_step + checkpoint;
}

RunSize estimate_run_size(const Scene& s) {
  RunSize r;
  const int dim = s.dimension;
  const double dx = s.fluid.spacing, support = 2 * s.fluid.smoothing_ratio * dx;
  std::vector<double> length(dim);
  for (int d = 0; d < dim; ++d) length[d] = lattice_length(s.tank.size[d], dx);
  const auto& names = wall_names(dim);
  const int layers = s.tank.wall_layers > 0 ? s.tank.wall_layers : wall_layers_for(support, dx);
  double all = 1, inside = 1;
  for (int d = 0; d < dim; ++d) {
    const double n = lattice_cells(length[d], dx);
    const int walls = s.tank.walled(names[2 * d]) + s.tank.walled(names[2 * d + 1]);
    all *= n + walls * layers;
    inside *= n;
  }
  r.wall = all - inside;
  for (const auto& w : s.water) {
    if (!w.container.empty()) {  // the cavity up to its depth
      const auto b = std::find_if(s.bodies.begin(), s.bodies.end(), [&](const BodySpec& x) { return x.name == w.container; });
      const auto* box = b == s.bodies.end() ? nullptr : std::get_if<ContainerSpec>(&b->shape);
      if (!box) continue;
      double n = w.depth / dx;
      for (int d = 0; d + 1 < dim; ++d) n *= box->inner[d] / dx;
      r.water += std::floor(n);
      continue;
    }
    double n = 1, tank = 1, box = 1;
    for (int d = 0; d < dim; ++d) {
      const auto [first, last] = cells_within(w.min[d] - s.tank.origin[d], w.max[d] - s.tank.origin[d], lattice_cells(length[d], dx), dx);
      n *= std::max(0.0, last - first);  // the run's add_water: the sites whose centre lies in the box
      tank *= lattice_cells(length[d], dx), box *= std::floor((w.max[d] - w.min[d]) / dx);
    }
    // a tank that starts turned holds the box's water in the world, where the turned tank's lattice is
    r.water += s.tank.motion.starts_off_rest ? std::min(tank, box) : n;
  }
  for (const auto* list : {&s.bodies, &s.obstacles})
    for (const auto& b : *list)
      r.body += dim == 2 ? body_particles<2>(s, b, dx, support) : body_particles<3>(s, b, dx, support);
  r.memory = program_bytes + particle_bytes(s, r);
  r.output = least_output_bytes(s, r.particles(), s.bodies.size());
  return r;
}

double available_memory() {
  double available = std::numeric_limits<double>::infinity();
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    double kb = 0;
    meminfo >> kb;
    if (key == "MemAvailable:") available = kb * 1024;
    meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  // cgroup v2: the limit of this process's group, less what the group holds
  std::ifstream max_file("/sys/fs/cgroup/memory.max"), current_file("/sys/fs/cgroup/memory.current");
  std::string max_text;
  double current = 0;
  if (max_file >> max_text && max_text != "max" && current_file >> current)
    available = std::min(available, std::stod(max_text) - current);
  return available;
}

void require_memory(const Scene& s, const RunSize& size, double available) {
  if (!(size.memory > available)) return;
  // the spacing whose estimate takes 90 % of what is available, by bisection (walls go as spacing^(1-dim),
  // water as spacing^-dim)
  double fits = 0;
  if (0.9 * available > program_bytes) {
    Scene t = s;
    double lo = s.fluid.spacing, hi = s.fluid.spacing;
    do {
      t.fluid.spacing = hi *= 2;
    } while (estimate_run_size(t).memory > 0.9 * available && hi < 1e6 * s.fluid.spacing);
    for (int k = 0; k < 60; ++k) {
      t.fluid.spacing = 0.5 * (lo + hi);
      (estimate_run_size(t).memory > 0.9 * available ? lo : hi) = t.fluid.spacing;
    }
    const double unit = std::pow(10.0, std::floor(std::log10(hi)) - 2);  // up to three digits, so that it fits
    fits = std::ceil(hi / unit) * unit;
  }
  const auto gb = [](double b) { return fmt::format("{:.3g} GB", b / 1e9); };
  throw SceneError(fmt::format(
      "{}: fluid.spacing: at {} m the run needs about {} of memory ({:.3g} million particles at about {:.0f} bytes "
      "each) and this machine has {} available; {}",
      s.at("fluid.spacing"), s.fluid.spacing, gb(size.memory), size.particles() / 1e6,
      (size.memory - program_bytes) / size.particles(), gb(available),
      fits > 0 ? fmt::format("a spacing of {:.3g} m or more would fit", fits) : "free memory first"));
}

}  // namespace flotsam
