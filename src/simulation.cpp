#include "simulation.hpp"
#include "parallel.hpp"

#include "body_inputs.hpp"
#include "coupling.hpp"
#include "health_guards.hpp"
#include "isph_solver.hpp"
#include "run_record.hpp"
#include "scene_vec.hpp"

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
  build_fluid();
  guards_ = std::make_unique<HealthGuards<Dim>>(scene_, particles_, kernel_, bodies_.get(), *fluid_, tank_motion_, clock_,
                                                tank, lattice_size_);
  record_ = std::make_unique<RunRecord<Dim>>(scene_, particles_, kernel_, bodies_.get(), tank_motion_, up_);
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
    if (particles_.kind[i] == ParticleKind::wall) particles_.set_local(i, particles_.position[i], particles_.normal[i]);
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
  add_stage("health_check", "stop on a non-finite value or a particle leaving the domain; water thrown over the walls' top leaves the run", [this] { guards_->check(); });
  if (!scene_.probes.empty())
    add_stage("probes", fmt::format("sample {} probe{} every step", scene_.probes.size(), scene_.probes.size() > 1 ? "s" : ""),
              [this] { record_->sample_probes(clock_.time, output_); });
  if (!validation_.empty())
    add_stage("validation", validation_.size() > 1
                                ? fmt::format("sample the quantities of {} validation entries over their windows",
                                              validation_.size())
                                : std::string("sample the quantity of the validation entry over its window"),
              [this] { validation_.sample(clock_.time, particles_, bodies_.get(), record_->probe_values()); });
  add_stage("statistics_output", "per-step statistics; frames every output.every", [this] {
    if (!output_) return;
    const SolveReport solve = fluid_->last_solve();
    output_->record({clock_.time, clock_.dt, omp_get_wtime() - run_start_, kinetic_energy(), max_water_speed(particles_),
                     water_volume(), solve.iterations, solve.relative_residual, coupling_.iterations, coupling_.residual,
                     coupling_.ppe_iterations});
    if (bodies_) record_->record_bodies(clock_.time, *output_);
    const double every = scene_.output.every;
    if (clock_.time >= next_frame_ - 1e-9 * every || clock_.time >= scene_.time.end - 1e-12) {
      output_->write_frame(clock_.time, particles_);
      while (next_frame_ <= clock_.time + 1e-9 * every) next_frame_ += every;
    }
  });
}

template <int Dim>
void Simulation<Dim>::declare_output(Output& out) const {
  record_->declare(out, validation_.declared(), fluid_->solves_pressure() && bodies_ && bodies_->any(BodyCoupling::strong_shell));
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
      "{:.6g} s): the run would take more than 10^9 steps. The fastest particle moves at {:.3g} m/s: look at the "
      "scene's bodies' velocities and the tank's motion",
      clock_.time, clock_.steps, stable, scene_.time.end, fastest));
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
  return flotsam::water_energy(particles_, to_vec<Dim>(scene_.gravity), Dim == 2 ? scene_.depth : 1.0);
}

template <int Dim>
double Simulation<Dim>::mechanical_energy() const {
  return flotsam::mechanical_energy(particles_, bodies_.get(), to_vec<Dim>(scene_.gravity), Dim == 2 ? scene_.depth : 1.0);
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
    if (record_->has_probes()) record_->sample_probes(clock_.time, output_);
    if (bodies_) record_->record_bodies(clock_.time, *output_);
    output_->write_frame(clock_.time, particles_);
    next_frame_ = scene_.output.every;
  } else if (start && record_->has_probes() && !validation_.empty()) {
    record_->sample_probes(clock_.time, output_);
  }
  if (start && !validation_.empty()) validation_.sample(clock_.time, particles_, bodies_.get(), record_->probe_values());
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
  f("steps", self.clock_.steps), f("collisions", self.collisions_), f("kept_out", self.kept_out_);
  f("first_collision", self.first_collision_), f("first_kept_out", self.first_kept_out_);
  HealthGuards<Dim>::each_record(*self.guards_, f);
  f("shortfall_steps", self.coupling_.shortfall.steps), f("shortfall_worst", self.coupling_.shortfall.worst);
  f("shortfall_at", self.coupling_.shortfall.at), f("shortfall_body", self.coupling_.shortfall.body);
  f("coupling_iterations", self.coupling_.iterations), f("coupling_ppe_iterations", self.coupling_.ppe_iterations);
  f("coupling_residual", self.coupling_.residual);
}

template <int Dim>
void Simulation<Dim>::save(StateArchive& a) const {
  a.put_text("simulation/model", name(scene_.fluid.model));
  a.put_integer("simulation/dimension", Dim);
  each_record(*this, [&](const char* key, const auto& value) { put_record(a, std::string("simulation/") + key, value); });
  a.put("simulation/probe_values", record_->probe_values());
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
  record_->probe_values() = a.reals("simulation/probe_values");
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
