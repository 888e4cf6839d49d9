#include "simulation.hpp"
#include "parallel.hpp"

#include "body_inputs.hpp"
#include "coupling.hpp"
#include "isph_solver.hpp"

#include "stop_request.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "probes.hpp"
#include "sph.hpp"

namespace flotsam {

namespace {
template <int Dim>
Vec<Dim> to_vec(const std::vector<double>& v) {
  Vec<Dim> x;
  for (int d = 0; d < Dim; ++d) x[d] = v[d];
  return x;
}

template <int Dim>
TankMotion<Dim> make_tank_motion(const Scene::TankMotion& mo) {
  const Vec<Dim> pivot = mo.pivot.empty() ? Vec<Dim>::Zero() : to_vec<Dim>(mo.pivot);
  const Eigen::Vector3d axis(mo.axis[0], mo.axis[1], mo.axis[2]);
  if (mo.kind == TankMotionKind::harmonic_translation)
    return TankMotion<Dim>::harmonic_translation(to_vec<Dim>(mo.direction), mo.amplitude, mo.angular_frequency);
  if (mo.kind == TankMotionKind::harmonic_rotation) return TankMotion<Dim>::harmonic_rotation(pivot, axis, mo.amplitude, mo.angular_frequency);
  std::vector<double> t;
  for (const auto& r : mo.rows) t.push_back(r[0]);
  std::vector<CubicSpline> splines;
  for (std::size_t k = 1; k < mo.rows.front().size(); ++k) {
    std::vector<double> y;
    for (const auto& r : mo.rows) y.push_back(r[k]);
    splines.emplace_back(t, y);
  }
  return TankMotion<Dim>::table(std::move(splines), mo.quantity == TableQuantity::rotation, pivot, axis);
}

KernelType kernel_type(KernelFunction k) {
  return k == KernelFunction::wendland_c2 ? KernelType::wendland_c2 : KernelType::cubic_spline;
}
}  // namespace

template <int Dim>
Simulation<Dim>::Simulation(const Scene& scene)
    : scene_(scene),
      kernel_(kernel_type(scene.fluid.kernel), scene.fluid.smoothing_ratio * scene.fluid.spacing),
      validation_(scene_) {
  const Vec<Dim> g = to_vec<Dim>(scene.gravity);
  up_ = g.norm() > 0 ? Vec<Dim>(-g / g.norm()) : Vec<Dim>(Vec<Dim>::Unit(Dim - 1));
  const Tank<Dim> tank = build_tank();
  add_initial_water(tank);
  add_tank_walls(particles_, tank, scene.fluid.spacing);
  add_bodies(tank);
  if (!scene.water.empty() && particles_.count(ParticleKind::water) == 0)
    throw SceneError(fmt::format("{}: water: its regions hold no water particle at spacing {} m (each lies inside a body "
                                 "or off the tank's lattice); give water: [] for a scene that is meant to have none",
                                 scene.at("water"), scene.fluid.spacing));
  if (tank_motion_.moves()) place_moving_walls();
  set_particle_mass();
  set_domain(tank);
  build_fluid();
  start_energy_watch(tank);
  index_probes();
}

template <int Dim>
Tank<Dim> Simulation<Dim>::build_tank() {
  const double dx = scene_.fluid.spacing;
  const Scene& scene = scene_;
  Tank<Dim> tank;
  tank.origin = to_vec<Dim>(scene.tank.origin);
  // The tank holds a whole number of spacings along each axis (the nearest to the scene's size): the
  // walls' lattice then continues the water's, with no wider seam along a wall's edge for water to slip
  // into (the 3D flood's 1 m at 0.014 m leaked along the floor's edge: docs/stability.md).
  for (int d = 0; d < Dim; ++d)
    tank.size[d] = lattice_length(scene.tank.size[d], dx);
  lattice_size_ = tank.size;
  const auto& names = wall_names(Dim);
  for (int w = 0; w < 2 * Dim; ++w)
    tank.wall[w] = scene.tank.walled(names[w]);
  tank.layers = scene.tank.wall_layers > 0 ? scene.tank.wall_layers : wall_layers_for(kernel_.support(), dx);
  return tank;
}

template <int Dim>
void Simulation<Dim>::add_initial_water(const Tank<Dim>& tank) {
  const double dx = scene_.fluid.spacing;
  const Scene& scene = scene_;
  std::vector<Box<Dim>> boxes;
  for (const auto& b : scene.water)
    if (b.container.empty()) boxes.push_back({to_vec<Dim>(b.min), to_vec<Dim>(b.max)});
  if (scene.tank.motion.kind != TankMotionKind::none) tank_motion_ = make_tank_motion<Dim>(scene.tank.motion);
  if (!scene.tank.motion.starts_off_rest) {
    add_water(particles_, tank, boxes, dx);
  } else {
    // A tank that starts away from its rest pose (a table's first row) holds still water: the tank's
    // lattice filled, carried to where the tank stands at t = 0, and kept where the water boxes (world
    // frame) are, so that the surface is level in the turned tank and the lattice follows its walls.
    add_water(particles_, tank, {{tank.origin, Vec<Dim>(tank.origin + tank.size)}}, dx);
    const auto start = tank_motion_.frame(0.0);
    for (auto& x : particles_.position) x = start.to_world(x);
    particles_.retain([&](std::size_t i) {
      return std::any_of(boxes.begin(), boxes.end(), [&](const Box<Dim>& b) {
        const Vec<Dim>& x = particles_.position[i];
        return (x.array() >= b.min.array()).all() && (x.array() < b.max.array()).all();
      });
    });
  }
}

template <int Dim>
void Simulation<Dim>::add_bodies(const Tank<Dim>& tank) {
  const Scene& scene = scene_;
  if (scene.bodies.empty() && scene.obstacles.empty()) return;
  const double dx = scene.fluid.spacing;
  const Vec<Dim> g = to_vec<Dim>(scene.gravity);
  const std::vector<RigidBodyInput> inputs = rigid_body_inputs<Dim>(scene);
  std::vector<bool> walls(2 * Dim);
  for (int w = 0; w < 2 * Dim; ++w) walls[w] = tank.wall[w];
  bodies_ = std::make_unique<RigidBodies<Dim>>(inputs, g, scene.depth, dx, tank.origin,
                                               tank.size, walls, scene.tank.motion.kind != TankMotionKind::none);
  bodies_->add_particles(particles_, kernel_.support());
  // water standing in containers, added after the bodies' particles took their room
  for (const auto& w : scene.water)
    if (!w.container.empty()) {
      const auto at = std::find_if(scene.bodies.begin(), scene.bodies.end(), [&](const auto& b) { return b.name == w.container; });
      bodies_->fill_container(particles_, static_cast<std::size_t>(at - scene.bodies.begin()), w.depth, up_);
    }
}

// The walls' rest positions and normals, which the motion moves.
template <int Dim>
void Simulation<Dim>::place_moving_walls() {
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (particles_.kind[i] == ParticleKind::wall) {
      particles_.local[i] = particles_.position[i];
      particles_.local_normal[i] = particles_.normal[i];
    }
  tank_motion_.place_walls(particles_, 0.0, 0.0);
  if (bodies_) {  // Bullet's slabs where the tank stands at t = 0, with no velocity from getting there
    const auto f = tank_motion_.frame(0.0);
    bodies_->move_tank(f.c, f.d, f.R, true);
  }
}

template <int Dim>
void Simulation<Dim>::set_particle_mass() {
  const double rho0 = scene_.fluid.density;
  // Mass from the lattice sum, so that the resting lattice has summation density rho0 exactly.
  particles_.mass = rho0 / lattice_kernel_sum(kernel_, scene_.fluid.spacing);
  particles_.volume = particles_.mass / rho0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_.kind[i] != ParticleKind::water) particles_.density[i] = rho0;  // walls are not summed
    if (!is_solid(particles_.kind[i])) particles_.material_density[i] = rho0;
  }

}

template <int Dim>
void Simulation<Dim>::set_domain(const Tank<Dim>& tank) {
  const double dx = scene_.fluid.spacing;
  // The domain a particle may not leave: the tank with its walls, and three times the tank's size
  // beyond an open side (splash leaves an open top and falls back).
  for (int d = 0; d < Dim; ++d) {
    const double pad = (tank.layers + 1) * dx, open = 3 * tank.size[d];
    domain_lo_[d] = tank.origin[d] - (tank.wall[2 * d] ? pad : open);
    domain_hi_[d] = tank.origin[d] + tank.size[d] + (tank.wall[2 * d + 1] ? pad : open);
  }
  wall_top_ = tank.wall[2 * Dim - 1] ? std::numeric_limits<double>::quiet_NaN() : tank.origin[Dim - 1] + tank.size[Dim - 1];
  for (int d = 0; d < Dim; ++d) {
    interior_lo_[d] = tank.origin[d], interior_hi_[d] = tank.origin[d] + tank.size[d];
    walled_[2 * d] = tank.wall[2 * d], walled_[2 * d + 1] = tank.wall[2 * d + 1];
  }
}

template <int Dim>
const Isph<Dim>* Simulation<Dim>::isph() const {
  const auto* solver = dynamic_cast<const IsphSolver<Dim>*>(fluid_.get());
  return solver ? &solver->model() : nullptr;
}

template <int Dim>
Isph<Dim>* Simulation<Dim>::isph() {
  auto* solver = dynamic_cast<IsphSolver<Dim>*>(fluid_.get());
  return solver ? &solver->model() : nullptr;
}

// The model fluid.model names, its stages assembled, and its state of frame 0.
template <int Dim>
void Simulation<Dim>::build_fluid() {
  couplings_ = make_couplings<Dim>(run_context());
  fluid_ = make_fluid_solver<Dim>(run_context());
  stages_.clear();
  fluid_->assemble();
  fluid_->prepare();
}

// What the models see of the run: its scene, particles, bodies and clock, and its own stages.
template <int Dim>
RunContext<Dim> Simulation<Dim>::run_context() {
  return {scene_,
          particles_,
          kernel_,
          bodies_.get(),
          clock_,
          coupling_,
          &couplings_,
          [this](std::string name, std::string what, std::function<void()> run) {
            add_stage(std::move(name), std::move(what), std::move(run));
          },
          [this](std::string name, double position_offset, double rate_offset) {
            add_tank_stage(std::move(name), position_offset, rate_offset);
          },
          [this] { add_damping_stage(); },
          [this] { add_common_stages(); },
          [this](const std::string& wrench_what) { add_body_stages(wrench_what); },
          [this](double stable) { return require_step(stable); },
          [this](std::size_t parted) {
            if (collisions_ == 0) first_collision_ = clock_.time;
            collisions_ += parted;
          }};
}

template <int Dim>
void Simulation<Dim>::start_energy_watch(const Tank<Dim>& tank) {
  const Scene& scene = scene_;
  const Vec<Dim> g = to_vec<Dim>(scene.gravity);
  // The energy watch: what the water and bodies hold at the start, and above the tank's floor (its
  // corner lowest in gravity), the scale of a gain. A moving tank's walls do work: not watched.
  if (tank_motion_.moves()) {
    energy_gain_ = std::numeric_limits<double>::quiet_NaN();
  } else {
    water_energy_start_ = water_energy();
    energy_start_ = mechanical_energy();
    double mass = particles_.mass * (Dim == 2 ? scene.depth : 1.0) *
                  static_cast<double>(std::count(particles_.kind.begin(), particles_.kind.end(), ParticleKind::water));
    if (bodies_)
      for (std::size_t b = 0; b < bodies_->bodies().size(); ++b) {
        body_energy_start_.push_back(bodies_->energy(b));
        if (!bodies_->bodies()[b].input.obstacle) mass += bodies_->bodies()[b].mass;
      }
    double floor = std::numeric_limits<double>::infinity();
    for (int corner = 0; corner < (1 << Dim); ++corner) {
      Vec<Dim> c = tank.origin;
      for (int d = 0; d < Dim; ++d)
        if (corner & (1 << d)) c[d] += lattice_size_[d];
      floor = std::min(floor, -g.dot(c));
    }
    energy_scale_ = energy_start_ - mass * floor;
  }
}

// Where each probe reads: its point, or the obstacle (and body) whose force it reads.
template <int Dim>
void Simulation<Dim>::index_probes() {
  const Scene& scene = scene_;
  std::size_t columns = 0;
  for (const auto& probe : scene.probes) {
    const bool force = probe.reads_force();
    probe_points_.push_back(force ? Vec<Dim>::Zero() : to_vec<Dim>(probe.position));
    const auto index = [](const std::vector<BodySpec>& list, const std::string& name) {
      for (std::size_t k = 0; k < list.size(); ++k)
        if (list[k].name == name) return static_cast<int>(k);
      return -1;
    };
    probe_obstacle_.push_back(force ? static_cast<int>(scene.bodies.size()) + index(scene.obstacles, probe.obstacle) : -1);
    probe_body_.push_back(probe.body.empty() ? -1 : index(scene.bodies, probe.body));
    columns += force ? 3 : 1;
  }
  probe_values_.resize(columns);
}

template <int Dim>
void Simulation<Dim>::add_stage(std::string name, std::string what, std::function<void()> run) {
  stages_.push_back({std::move(name), std::move(what), std::move(run)});
}

// The couplings' stages after the fluid's step, then the Bullet world's: the boundary particles' wrench,
// Bullet's step, and water kept out of the bodies.
template <int Dim>
void Simulation<Dim>::add_body_stages(const std::string& wrench_what) {
  for (const auto& c : couplings_) c->add_wrench_stages(*fluid_);
  if (!bodies_->has_bullet()) return;
  add_stage("body_wrench", wrench_what,
            [this] { bodies_->gather_wrench(particles_, fluid_->reaction(), fluid_->reaction_owner()); });
  add_stage("bullet_step",
            tank_motion_.moves() ? "Bullet: wrench, gravity and contacts over dt, the tank's walls moved with it (kinematic); "
                                   "body particles placed from the bodies"
                                 : "Bullet: wrench, gravity and contacts over dt; body particles placed from the bodies",
            [this] {
              if (tank_motion_.moves()) {  // the clock has advanced: the tank's pose at the end of the step
                const auto f = tank_motion_.frame(clock_.time);
                bodies_->move_tank(f.c, f.d, f.R);
              }
              bodies_->step(clock_.dt, clock_.time);
              bodies_->place_particles(particles_);
            });
  add_stage("water_out_of_bodies", "water found past a body's first particles put back to their depth, its velocity into the body taken off",
            [this] {
              if (const std::size_t n = bodies_->keep_water_out(particles_, fluid_->neighbours()); n > 0) {
                if (kept_out_ == 0) first_kept_out_ = clock_.time;
                kept_out_ += n;
              }
            });
}

template <int Dim>
void Simulation<Dim>::add_tank_stage(std::string name, double position_offset, double rate_offset) {
  if (!tank_motion_.moves()) return;
  const auto& mo = scene_.tank.motion;
  const std::string motion = mo.kind == TankMotionKind::table ? fmt::format("{} from {}", flotsam::name(mo.quantity), mo.file)
                                                : fmt::format("{}, amplitude {}, {} rad/s", flotsam::name(mo.kind), mo.amplitude,
                                                              mo.angular_frequency);
  const auto when = [](double offset) { return offset == 0 ? std::string("t") : offset == 1 ? std::string("t + dt") : fmt::format("t + {} dt", offset); };
  add_stage(std::move(name),
            fmt::format("tank walls ({}): position at {}, velocity and acceleration at {}", motion, when(position_offset),
                        when(rate_offset)),
            [this, position_offset, rate_offset] {
              tank_motion_.place_walls(particles_, clock_.time + position_offset * clock_.dt, clock_.time + rate_offset * clock_.dt);
            });
}

template <int Dim>
void Simulation<Dim>::add_damping_stage() {
  damping_zones_.clear();
  if (scene_.damping_zones.empty()) return;
  for (const auto& z : scene_.damping_zones)
    damping_zones_.emplace_back(to_vec<Dim>(z.start), to_vec<Dim>(z.end), z.rate);
  add_stage("damping_zones",
            fmt::format("wave absorption: u <- u exp(-rate s^2 dt) in {} zone{}", damping_zones_.size(),
                        damping_zones_.size() > 1 ? "s" : ""),
            [this] { damp_waves(particles_, damping_zones_, clock_.dt); });
}

template <int Dim>
void Simulation<Dim>::add_common_stages() {
  add_stage("health_check", "stop on a non-finite value or a particle leaving the domain; water thrown over the walls' top leaves the run", [this] { check_health(); });
  if (!scene_.probes.empty())
    add_stage("probes", fmt::format("sample {} probe{} every step", scene_.probes.size(), scene_.probes.size() > 1 ? "s" : ""),
              [this] { sample_probes(); });
  if (!validation_.empty())
    add_stage("validation", validation_.size() > 1
                                ? fmt::format("sample the quantities of {} validation entries over their windows",
                                              validation_.size())
                                : std::string("sample the quantity of the validation entry over its window"),
              [this] { validation_.sample(clock_.time, particles_, bodies_.get(), probe_values_); });
  add_stage("statistics_output", "per-step statistics; frames every output.every", [this] {
    if (!output_) return;
    const SolveReport solve = fluid_->last_solve();
    output_->record({clock_.time, clock_.dt, omp_get_wtime() - run_start_, kinetic_energy(), max_water_speed(particles_),
                     water_volume(), solve.iterations, solve.relative_residual, coupling_.iterations, coupling_.residual,
                     coupling_.ppe_iterations});
    if (bodies_) record_bodies();
    const double every = scene_.output.every;
    if (clock_.time >= next_frame_ - 1e-9 * every || clock_.time >= scene_.time.end - 1e-12) {
      output_->write_frame(clock_.time, particles_);
      while (next_frame_ <= clock_.time + 1e-9 * every) next_frame_ += every;
    }
  });
}

template <int Dim>
void Simulation<Dim>::declare_output(Output& out) const {
  std::vector<Output::ProbeAttributes> probes;
  for (const auto& probe : scene_.probes)
    probes.push_back({probe.name, name(probe.kind), probe.reads_force() ? "N" : probe.kind == ProbeKind::pressure ? "Pa" : "m",
                      probe.reads_force() ? 3u : 1u});
  out.declare_probes(probes);
  out.declare_validation(validation_.declared());
  if (fluid_->solves_pressure() && bodies_ && bodies_->any(BodyCoupling::strong_shell)) out.declare_coupling();
  if (!bodies_) return;
  const auto describe = [](const BodySpec& spec) { return flotsam::describe(spec.shape, Dim); };
  std::vector<std::pair<std::string, std::string>> obstacles;
  for (const auto& o : scene_.obstacles) obstacles.emplace_back(o.name, describe(o));
  out.declare_obstacles(obstacles, static_cast<int>(scene_.bodies.size()));
  std::vector<Output::BodyAttributes> attributes;
  for (std::size_t k = 0; k < scene_.bodies.size(); ++k) {  // the obstacles after them
    const auto& b = bodies_->bodies()[k];
    const auto& spec = scene_.bodies[k];
    const std::string shape = describe(spec);
    // a passive solid's inertia is its particles' (per unit particle mass times the particle's mass)
    const Eigen::Matrix3d inertia = b.coupling == BodyCoupling::passive_solid ? Eigen::Matrix3d(b.particle_inertia * (b.mass / b.particles))
                                                                                 : Eigen::Matrix3d(b.inertia.asDiagonal());
    attributes.push_back({b.input.name, shape, name(b.input.coupling), b.mass, b.volume,
                          {inertia(0, 0), inertia(0, 1), inertia(0, 2), inertia(1, 0), inertia(1, 1), inertia(1, 2),
                           inertia(2, 0), inertia(2, 1), inertia(2, 2)},
                          {b.shape_origin.x(), b.shape_origin.y(), b.shape_origin.z()},
                          {b.shape_axes.w(), b.shape_axes.x(), b.shape_axes.y(), b.shape_axes.z()}});
  }
  out.declare_bodies(attributes);
}

template <int Dim>
void Simulation<Dim>::record_bodies() {
  body_rows_.resize(scene_.bodies.size());
  for (std::size_t b = 0; b < body_rows_.size(); ++b) {
    const auto& body = bodies_->bodies()[b];
    auto& row = body_rows_[b];
    const auto copy = [](const Vec3& v, std::array<double, 3>& out) { out = {v.x(), v.y(), v.z()}; };
    copy(body.state.position, row.position);
    copy(body.state.velocity, row.velocity);
    copy(body.state.angular_velocity, row.angular_velocity);
    copy(body.force, row.force);
    copy(body.torque, row.torque);
    copy(body.contact_force, row.contact_force);
    const auto& q = body.state.orientation;
    row.orientation = {q.w(), q.x(), q.y(), q.z()};
  }
  output_->record_bodies(clock_.time, body_rows_);
}

template <int Dim>
void Simulation<Dim>::sample_probes() {
  // Probes are the tank's instruments: in a moving tank they move and turn with it.
  const auto frame = tank_motion_.frame(clock_.time);
  const Vec<Dim> up = frame.R * up_;
  double* value = probe_values_.data();
  for (std::size_t q = 0; q < probe_points_.size(); ++q) {
    const Probe& probe = scene_.probes[q];
    if (probe_obstacle_[q] >= 0) {  // an obstacle's force, as the last step's coupling summed it (N)
      const auto& obstacle = bodies_->bodies()[probe_obstacle_[q]];
      const Vec3 f = probe.kind == ProbeKind::force ? obstacle.force
                     : probe_body_[q] < 0 ? obstacle.contact_force
                     : obstacle.contact_by_body.empty() ? Vec3::Zero()
                                                        : obstacle.contact_by_body[probe_body_[q]];
      for (int k = 0; k < 3; ++k) *value++ = f[k];
      continue;
    }
    const Vec<Dim> x = frame.to_world(probe_points_[q]);
    *value++ = probe.kind == ProbeKind::water_level ? probe_water_level(particles_, kernel_, x, up, probe_scratch_)
               : probe.to.empty()          ? probe_pressure(particles_, kernel_, x)
                                           : probe_pressure_over(particles_, kernel_, x, frame.to_world(to_vec<Dim>(probe.to)),
                                                                 scene_.fluid.spacing);
  }
  if (output_) output_->record_probes(clock_.time, probe_values_);
}

// A step so short that the run would take more than a billion of them stops it, saying why: its
// speeds or accelerations are out of bounds, and it would show no progress for hours.
template <int Dim>
double Simulation<Dim>::require_step(double stable) const {
  const double floor = 1e-9 * scene_.time.end;
  if (stable >= floor) return stable;
  double fastest = 0;
  for (const auto& v : particles_.velocity) fastest = std::max(fastest, v.norm());
  throw std::runtime_error(fmt::format(
      "at t = {:.6g} s (step {}) the stable time step fell to {:.3g} s, below 1e-9 of the run's length (time.end = "
      "{:.6g} s): the run would take more than 10^9 steps. The fastest particle moves at {:.3g} m/s and gravity is "
      "{:.3g} m/s^2: look at the scene's gravity and its bodies' velocities",
      clock_.time, clock_.steps, stable, scene_.time.end, fastest, to_vec<Dim>(scene_.gravity).norm()));
}

template <int Dim>
void Simulation<Dim>::check_health() {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(particles_.size());
  // the domain is the tank's: in a moving tank, where the particle is in the tank's rest frame
  const bool moving = tank_motion_.moves();
  const auto frame = tank_motion_.frame(clock_.time);
  const auto outside = [&](const Vec<Dim>& x) {
    return !(x.array() >= domain_lo_.array()).all() || !(x.array() <= domain_hi_.array()).all();
  };
  // Water above the walls' top (an open tank) and beyond a side wall's surface by more than a spacing,
  // or out of the domain, went over a wall: it has left the tank, as a flood's spray does over a side
  // wall, and is removed before it falls back down outside the wall (the 3D flood's did, at 0.7 s).
  // Below the top it went through a wall.
  const double dx = scene_.fluid.spacing;
  const auto beyond_side = [&](const Vec<Dim>& x) {
    for (int d = 0; d < Dim - 1; ++d)
      if ((walled_[2 * d] && x[d] < interior_lo_[d] - dx) || (walled_[2 * d + 1] && x[d] > interior_hi_[d] + dx)) return true;
    return false;
  };
  const auto spilled = [&](std::ptrdiff_t i, const Vec<Dim>& x) {
    return particles_.kind[i] == ParticleKind::water && x[Dim - 1] > wall_top_ && (outside(x) || beyond_side(x));
  };
  // Water more than a spacing behind a wall's surface (below its top) went through it.
  const auto behind_wall = [&](const Vec<Dim>& x, int& side) {
    if (!(x[Dim - 1] <= wall_top_) && !std::isnan(wall_top_)) return false;  // above an open tank's walls
    for (int d = 0; d < Dim; ++d) {
      side = walled_[2 * d] && x[d] < interior_lo_[d] - dx ? 2 * d : walled_[2 * d + 1] && x[d] > interior_hi_[d] + dx ? 2 * d + 1 : -1;
      if (side >= 0) return true;
    }
    return false;
  };
  // One pass: the first bad particle (n: none), the spilled, the first behind a wall and how many, the
  // water and its fastest speed squared (exact to combine in any order).
  struct Census {
    std::ptrdiff_t bad, spills, behind, first_behind, water;
    double fastest2;
  };
  const auto [bad, spills, behind, first_behind, water, fastest2] = reduce_over_particles(
      n, Census{n, 0, 0, n, 0, 0.0},
      [&](std::ptrdiff_t i, Census& c) {
        const Vec<Dim> x = moving ? frame.to_rest(particles_.position[i]) : particles_.position[i];
        const bool finite = x.allFinite() && particles_.velocity[i].allFinite() && std::isfinite(particles_.pressure[i]);
        int side = 0;
        if (finite && spilled(i, x)) ++c.spills;
        else if (!finite || outside(x)) c.bad = std::min(c.bad, i);
        else if (particles_.kind[i] == ParticleKind::water && behind_wall(x, side))
          ++c.behind, c.first_behind = std::min(c.first_behind, i);
        if (particles_.kind[i] == ParticleKind::water) {
          ++c.water;
          c.fastest2 = std::max(c.fastest2, particles_.velocity[i].squaredNorm());
        }
      },
      [](Census& all, const Census& c) {
        all.bad = std::min(all.bad, c.bad), all.first_behind = std::min(all.first_behind, c.first_behind);
        all.spills += c.spills, all.behind += c.behind, all.water += c.water;
        all.fastest2 = std::max(all.fastest2, c.fastest2);
      });
  // Water behind a wall: counted, the first named in the run's summary; a leak, many at once, stops the
  // run (a particle squeezed into a corner between a body and a wall is not one: docs/stability.md).
  if (behind > 0 && bad == n) {
    int side = 0;
    const Vec<Dim> x = moving ? frame.to_rest(particles_.position[first_behind]) : particles_.position[first_behind];
    behind_wall(x, side);
    if (through_walls_.most == 0) {
      through_walls_.first_time = clock_.time;
      through_walls_.first_particle = particles_.id[first_behind];
      through_walls_.first_wall = wall_names(Dim)[side];
    }
    through_walls_.most = std::max(through_walls_.most, static_cast<std::size_t>(behind));
    const double allowed = std::max(10.0, scene_.health.through_walls * static_cast<double>(water));
    if (static_cast<double>(behind) > allowed)
      throw std::runtime_error(fmt::format(
          "unstable at step {}, t = {:.6g} s: {} water particles are more than a spacing behind the tank's walls, "
          "leaking through them (particle {} behind the {} wall, x = [{:.4g}] m); try {}, more "
          "tank.wall_layers (health.through_walls is the limit, {} of the water)",
          clock_.steps, clock_.time, behind, particles_.id[first_behind], wall_names(Dim)[side],
          fmt::join(particles_.position[first_behind].data(), particles_.position[first_behind].data() + Dim, ", "),
          fluid_->step_keys(), scene_.health.through_walls));
  }
  // The step was planned for time.cfl h of motion at its fastest: water that moved more than h in it,
  // and more than twice the plan, accelerated several-fold within one step, which a stable flow does not.
  const double planned = fluid_->planned_motion();
  if (bad == n && std::sqrt(fastest2) * clock_.dt > std::max(1.0, 2 * planned) * kernel_.h()) {
    std::ptrdiff_t fastest = 0;
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (particles_.kind[i] == ParticleKind::water && particles_.velocity[i].squaredNorm() == fastest2) fastest = i;
    throw std::runtime_error(fmt::format(
        "unstable at step {}, t = {:.6g} s: water particle {} moved {:.3g} h in one step (|u| = {:.4g} m/s, dt = {:.4g} s, "
        "x = [{:.4g}] m), a CFL breach: the step was planned for {} h; try {}",
        clock_.steps, clock_.time, particles_.id[fastest], std::sqrt(fastest2) * clock_.dt / kernel_.h(), std::sqrt(fastest2), clock_.dt,
        fmt::join(particles_.position[fastest].data(), particles_.position[fastest].data() + Dim, ", "),
        fluid_->planned_motion_text(), fluid_->step_keys()));
  }
  if (spills > 0 && bad == n) {
    if (spilled_ == 0) first_spill_ = clock_.time;
    spilled_ += static_cast<std::size_t>(spills);
    particles_.remove([&](std::size_t i) {
      const Vec<Dim> x = moving ? frame.to_rest(particles_.position[i]) : particles_.position[i];
      return spilled(static_cast<std::ptrdiff_t>(i), x);
    });
    watch_energy();
    return;  // the neighbour list and every per-particle array follow the new count at their next use
  }
  if (bad == n) return watch_energy();
  stop_at_bad_particle(bad);
}

// A particle that left the domain or holds a non-finite value stops the run, naming it and its body.
template <int Dim>
void Simulation<Dim>::stop_at_bad_particle(std::ptrdiff_t bad) const {
  const auto& x = particles_.position[bad];
  const auto& u = particles_.velocity[bad];
  std::string xs, us;
  for (int d = 0; d < Dim; ++d) {
    xs += fmt::format("{}{:.4g}", d ? ", " : "", x[d]);
    us += fmt::format("{}{:.4g}", d ? ", " : "", u[d]);
  }
  const bool finite = x.allFinite() && u.allFinite() && std::isfinite(particles_.pressure[bad]);
  // a body's or solid's particle names its body: a body thrown out of the tank says which one
  const ParticleKind kind = particles_.kind[bad];
  const std::string cause = finite ? "left the domain" : "has a non-finite state";
  const std::string what =
      kind == ParticleKind::water ? "water particle"
      : kind == ParticleKind::wall ? "wall particle"
      : fmt::format("particle of body '{}'", bodies_ ? bodies_->bodies()[particles_.owner[bad]].input.name : "?");
  throw std::runtime_error(fmt::format(
      "unstable at step {}, t = {:.6g} s: {} {} {} (x = [{}] m, u = [{}] m/s, P = {:.4g} Pa); "
      "try {}",
      clock_.steps, clock_.time, what, particles_.id[bad], cause, xs, us,
      particles_.pressure[bad], fluid_->step_keys()));
}

template <int Dim>
void Simulation<Dim>::watch_energy() {
  if (std::isnan(energy_gain_) || !(energy_scale_ > 0)) return;
  const double gain = (mechanical_energy() - energy_start_) / energy_scale_;
  energy_gain_ = std::max(energy_gain_, gain);
  // Viscosity, the projection, absorbers and contacts only take energy; the shifting's and the
  // projection's density corrections move it by a fraction of a percent (docs/stability.md).
  const double limit = scene_.health.energy_gain;
  if (bodies_ && bodies_->contact_work() > limit * energy_scale_)
    throw std::runtime_error(fmt::format(
        "unstable at step {}, t = {:.6g} s: the bodies' contacts did {:.4g} J of work on them, {:.3g} % of the {:.4g} J "
        "the water and bodies started with above the floor; contacts with fixed walls and between bodies only take "
        "energy (Bullet's contact solver pushed bodies apart); try a smaller time.max_dt (health.energy_gain is the limit)",
        clock_.steps, clock_.time, bodies_->contact_work(), 100 * bodies_->contact_work() / energy_scale_, energy_scale_));
  if (!(gain > limit)) return;
  const double water = water_energy() - water_energy_start_;
  std::string culprit = fmt::format("the water gained {:.4g} J", water);
  // the other couplings for the body that gained the most (ISPH; WCSPH's hand-off is always explicit)
  std::string advice;
  if (bodies_ && !body_energy_start_.empty()) {
    std::size_t worst = 0;
    double most = -std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < body_energy_start_.size(); ++b)
      if (const double e = bodies_->energy(b) - body_energy_start_[b]; e > most) most = e, worst = b;
    const auto& body = bodies_->bodies()[worst];
    culprit += fmt::format(", body '{}' the most of the bodies, {:.4g} J", body.input.name, most);
    if (fluid_->solves_pressure())
      advice = body.coupling == BodyCoupling::projected      ? "coupling: bullet-shell for it, "
               : body.coupling == BodyCoupling::strong_shell ? "coupling: koshizuka-oka or a finer fluid.spacing for it, "
                                                             : "coupling: bullet for it, ";
  }
  throw std::runtime_error(fmt::format(
      "unstable at step {}, t = {:.6g} s: the water's and bodies' energy grew by {:.3g} % of the {:.4g} J they "
      "started with above the floor, in a tank with no source of energy ({}); try {}{} (health.energy_gain is the limit)",
      clock_.steps, clock_.time, 100 * gain, energy_scale_, culprit, advice, fluid_->step_keys()));
}

namespace {
// sum over the water particles of e(i), in one parallel pass (the energies below)
template <int Dim, class E>
double sum_over_water(const Particles<Dim>& p, E&& e) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  return sum_over_particles(n, [&](std::ptrdiff_t i) { return p.kind[i] == ParticleKind::water ? e(i) : 0.0; });
}
}  // namespace

template <int Dim>
double Simulation<Dim>::water_energy() const {
  // one pass: kinetic and potential together, the whole depth in 2D
  const auto& p = particles_;
  const Vec<Dim> g = to_vec<Dim>(scene_.gravity);
  return sum_over_water(p, [&](std::ptrdiff_t i) {
           return p.mass * (0.5 * p.velocity[i].squaredNorm() - g.dot(p.position[i]));
         }) *
         (Dim == 2 ? scene_.depth : 1.0);
}

template <int Dim>
double Simulation<Dim>::mechanical_energy() const {
  double e = water_energy();
  if (bodies_)
    for (std::size_t b = 0; b < bodies_->bodies().size(); ++b) e += bodies_->energy(b);
  return e;
}

template <int Dim>
void Simulation<Dim>::step() {
  double ke = measure_energy_ ? kinetic_energy() : 0.0, pe = measure_energy_ ? potential_energy() : 0.0;
  for (auto& s : stages_) {
    const double t0 = omp_get_wtime();
    s.run();
    s.seconds += omp_get_wtime() - t0;
    if (measure_energy_) {
      const double ke1 = kinetic_energy(), pe1 = potential_energy();
      s.kinetic += ke1 - ke;
      s.potential += pe1 - pe;
      ke = ke1, pe = pe1;
    }
  }
}

template <int Dim>
void Simulation<Dim>::run(Output* output, const std::function<void(const RunProgress&)>& progress,
                          std::optional<double> until, const std::function<bool()>& pause) {
  output_ = output;
  run_start_ = omp_get_wtime() - wall_;
  const bool start = clock_.steps == 0;
  if (output_ && output_->frames() == 0) {
    if (!probe_points_.empty()) sample_probes();
    if (bodies_) record_bodies();
    output_->write_frame(clock_.time, particles_);
    next_frame_ = scene_.output.every;
  } else if (start && !probe_points_.empty() && !validation_.empty()) {
    sample_probes();
  }
  if (start && !validation_.empty()) validation_.sample(clock_.time, particles_, bodies_.get(), probe_values_);
  const double end = until ? std::min(*until, scene_.time.end) : scene_.time.end;
  double last_report = -1, last_flush = wall_;
  try {
    while (clock_.time < end - 1e-12) {
      if (const int signal = stop_signal(); signal != 0) {  // SIGINT or SIGTERM: between steps
        stopped_by_ = signal;
        break;
      }
      step();
      wall_ = omp_get_wtime() - run_start_;
      if (output_ && wall_ - last_flush > 5) {  // a slow run's statistics reach the file every few seconds
        output_->flush();
        last_flush = wall_;
      }
      if (progress && wall_ - last_report > 0.5) {
        progress({clock_.time, scene_.time.end, wall_, clock_.steps});
        last_report = wall_;
      }
      if (pause && pause()) break;
    }
  } catch (...) {
    wall_ = omp_get_wtime() - run_start_;
    try {
      if (output_) output_->flush();  // keep what was written readable
    } catch (const std::exception&) {
      // the run's own error is the one to report
    }
    output_ = nullptr;
    throw;
  }
  if (output_) output_->flush();
  output_ = nullptr;
}

template <int Dim>
void Simulation<Dim>::write_stop_frame(Output& output) {
  // a run asked to stop ends with a frame of where it stopped
  if (output.frames() > 0 && output.last_frame_time() < clock_.time) output.write_frame(clock_.time, particles_);
  output.flush();
}

namespace {
void put_record(StateArchive& a, const std::string& key, double v) { a.put(key, v); }
void put_record(StateArchive& a, const std::string& key, std::size_t v) { a.put_integer(key, static_cast<std::int64_t>(v)); }
void put_record(StateArchive& a, const std::string& key, int v) { a.put_integer(key, v); }
void put_record(StateArchive& a, const std::string& key, const std::string& v) { a.put_text(key, v); }
void get_record(const StateArchive& a, const std::string& key, double& v) { v = a.real(key); }
void get_record(const StateArchive& a, const std::string& key, std::size_t& v) { v = static_cast<std::size_t>(a.integer(key)); }
void get_record(const StateArchive& a, const std::string& key, int& v) { v = static_cast<int>(a.integer(key)); }
void get_record(const StateArchive& a, const std::string& key, std::string& v) { v = a.text(key); }
}  // namespace

// The clock, the counters and the health guards' first events a checkpoint carries, each by its name.
template <int Dim>
template <class Self, class F>
void Simulation<Dim>::each_record(Self& self, F&& f) {
  f("time", self.clock_.time), f("dt", self.clock_.dt), f("next_frame", self.next_frame_), f("wall", self.wall_);
  f("steps", self.clock_.steps), f("spilled", self.spilled_), f("collisions", self.collisions_), f("kept_out", self.kept_out_);
  f("first_spill", self.first_spill_), f("first_collision", self.first_collision_), f("first_kept_out", self.first_kept_out_);
  f("through_walls_most", self.through_walls_.most), f("through_walls_first_particle", self.through_walls_.first_particle);
  f("through_walls_first_time", self.through_walls_.first_time), f("through_walls_first_wall", self.through_walls_.first_wall);
  f("shortfall_steps", self.coupling_.shortfall.steps), f("shortfall_worst", self.coupling_.shortfall.worst);
  f("shortfall_at", self.coupling_.shortfall.at), f("shortfall_body", self.coupling_.shortfall.body);
  f("energy_gain", self.energy_gain_);
  f("coupling_iterations", self.coupling_.iterations), f("coupling_ppe_iterations", self.coupling_.ppe_iterations);
  f("coupling_residual", self.coupling_.residual);
}

template <int Dim>
void Simulation<Dim>::save(StateArchive& a) const {
  a.put_text("simulation/model", name(scene_.fluid.model));
  a.put_integer("simulation/dimension", Dim);
  each_record(*this, [&](const char* key, const auto& value) { put_record(a, std::string("simulation/") + key, value); });
  a.put("simulation/probe_values", probe_values_);
  for (const auto& s : stages_) a.put("stages/" + s.name, std::vector<double>{s.seconds, s.kinetic, s.potential});
  particles_.save(a);
  fluid_->save(a);
  if (bodies_) bodies_->save(a);
  for (const auto& c : couplings_) c->save(a);
  validation_.save(a);
}

template <int Dim>
void Simulation<Dim>::restore(const StateArchive& a) {
  if (a.text("simulation/model") != name(scene_.fluid.model) || a.integer("simulation/dimension") != Dim)
    throw std::runtime_error(fmt::format("checkpoint: it holds a {}D {} run, the scene is a {}D {} one",
                                         a.integer("simulation/dimension"), a.text("simulation/model"), Dim,
                                         name(scene_.fluid.model)));
  each_record(*this, [&](const char* key, auto& value) { get_record(a, std::string("simulation/") + key, value); });
  probe_values_ = a.reals("simulation/probe_values");
  for (auto& s : stages_)
    if (a.has("stages/" + s.name)) {
      const auto& t = a.reals("stages/" + s.name);
      s.seconds = t.at(0), s.kinetic = t.at(1), s.potential = t.at(2);
    }
  particles_.restore(a);
  fluid_->restore(a);
  if (bodies_) bodies_->restore(a);
  for (const auto& c : couplings_) c->restore(a);
  validation_.restore(a);
}

template <int Dim>
double Simulation<Dim>::water_volume() const {
  const auto& p = particles_;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  const double rho0 = scene_.fluid.density;
  return sum_over_particles(n, [&](std::ptrdiff_t i) {
    return p.kind[i] == ParticleKind::water ? p.mass / (p.free_surface[i] ? rho0 : p.density[i]) : 0.0;
  });
}

template <int Dim>
double Simulation<Dim>::kinetic_energy() const {
  const auto& p = particles_;
  return sum_over_water(p, [&](std::ptrdiff_t i) { return 0.5 * p.mass * p.velocity[i].squaredNorm(); });
}

template <int Dim>
double Simulation<Dim>::potential_energy() const {
  const auto& p = particles_;
  const Vec<Dim> g = to_vec<Dim>(scene_.gravity);
  return sum_over_water(p, [&](std::ptrdiff_t i) { return -p.mass * g.dot(p.position[i]); });
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace flotsam
