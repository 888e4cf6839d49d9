// A simulation assembled from a scene: particles, the fluid model, and the stages of its step.
// One clock (`time`) for the whole run.
#pragma once
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "damping_zone.hpp"
#include "coupling.hpp"
#include "fluid_solver.hpp"
#include "health_guards.hpp"
#include "isph.hpp"
#include "rigid_bodies.hpp"
#include "run_record.hpp"
#include "output.hpp"
#include "particles.hpp"
#include "scene.hpp"
#include "stage.hpp"
#include "tank.hpp"
#include "tank_motion.hpp"
#include "validation.hpp"

namespace flotsam {

struct RunProgress {
  double time, end, wall;
  std::size_t steps;
};

template <int Dim>
class Simulation {
 public:
  explicit Simulation(const Scene& scene);

  const Scene& scene() const { return scene_; }
  const Stages& stages() const { return stages_; }
  Particles<Dim>& particles() { return particles_; }
  const Particles<Dim>& particles() const { return particles_; }
  // The incompressible model (null for a WCSPH scene), for diagnostics between steps
  // (Isph::projection_energy_gain, the pressure system's pins, the coarse solve's fallbacks).
  const FluidSolver<Dim>& fluid() const { return *fluid_; }
  const Isph<Dim>* isph() const;
  Isph<Dim>* isph();
  const RigidBodies<Dim>* bodies() const { return bodies_.get(); }  // null without bodies
  double time() const { return clock_.time; }
  double dt() const { return clock_.dt; }
  std::size_t steps() const { return clock_.steps; }
  int coupling_iterations() const { return coupling_.iterations; }
  const CouplingShortfall& coupling_shortfall() const { return coupling_.shortfall; }
  // water particles that left the tank over its walls' top, and when the first did (-1: none)
  std::size_t spilled() const { return guards_->spilled(); }
  double first_spill() const { return guards_->first_spill(); }
  const ThroughWalls& through_walls() const { return guards_->through_walls(); }
  // ISPH: water pairs nearer than dx/2 parted (Isph::particle_collisions): how many pair-steps, and
  // when the first was (-1: never).
  std::size_t collisions() const { return collisions_; }
  double first_collision() const { return first_collision_; }
  // Water found past a body's first particles and put back (RigidBodies::keep_water_out): how many times
  // a particle was, and when the first was (-1: never).
  std::size_t kept_out() const { return kept_out_; }
  double first_kept_out() const { return first_kept_out_; }
  // The water's and bodies' mechanical energy: its largest rise above the start over the run, as a
  // fraction of the energy they started with above the tank's floor (NaN: not watched, the tank moves);
  // a run whose gain passes the scene's health.energy_gain stops, as one whose bodies' contacts do
  // that much work (RigidBodies::contact_work).
  double energy_gain() const { return guards_->energy_gain(); }
  // The signal that stopped the run between two steps (stop_request.hpp), 0 if none did.
  int stopped_by() const { return stopped_by_; }
  double wall_time() const { return wall_; }
  double smoothing_length() const { return kernel_.h(); }
  const std::vector<double>& probe_values() const { return record_->probe_values(); }  // as last sampled
  // The tank's size as built: the scene's, rounded to whole spacings
  const Vec<Dim>& tank_size() const { return lattice_size_; }
  const Validation<Dim>& validation() const { return validation_; }  // the scene's validation entries

  // Declares in `out` what this run will record beside the frames: probes, bodies, coupling statistics.
  void declare_output(Output& out) const;

  // Runs to scene.time.end (or until `until` if given), writing to `output` when it is set. After each
  // step `pause` (if given) may end it early: a checkpoint is due (main.cpp). A signal ends it too
  // (stopped_by); the frame of where it stopped is then write_stop_frame's.
  void run(Output* output, const std::function<void(const RunProgress&)>& progress = {},
           std::optional<double> until = {}, const std::function<bool()>& pause = {});
  void write_stop_frame(Output& output);
  // A checkpoint: the whole state the run carries from one step to the next (state_archive.hpp).
  // restore() into a Simulation built from the same scene, which then goes on as the saved one would.
  void save(StateArchive& a) const;
  void restore(const StateArchive& a);
  // Calls f(name, member) for each record of the clock and the counters that save() and restore() carry.
  template <class Self, class F>
  static void each_record(Self& self, F&& f);
  void add_wall_time(double seconds) { wall_ += seconds; }  // time spent outside the steps (checkpoints)
  void step();

  // Water volume: the sum of m / rho over the water, taking rho0 for free-surface particles whose
  // kernel support is cut by the surface.
  double water_volume() const;
  double kinetic_energy() const;
  double potential_energy() const;  // of the water in gravity, -sum m g . x
  // The water's kinetic and potential energy, J (2D: of the depth), and with the bodies' (RigidBodies::energy)
  double water_energy() const;
  double mechanical_energy() const;
  // Energy budget: each stage's change of the water's kinetic and potential energy (Stage::kinetic,
  // Stage::potential), to find where a run gains energy it should not. Costs two passes per stage.
  void measure_energy(bool on) { measure_energy_ = on; }

 private:
  // Building the run from the scene, in this order (the constructor)
  Tank<Dim> build_tank();  // the scene's tank on whole spacings
  void add_initial_water(const Tank<Dim>& tank);  // the boxes' water, in a tank turned at t = 0 too
  void add_bodies(const Tank<Dim>& tank);  // the bodies' and obstacles' particles and Bullet's world
  void place_moving_walls();
  void set_particle_mass();  // from the lattice sum, so that the resting lattice has density rho0
  void build_fluid();
  RunContext<Dim> run_context();
  void add_damping_stage();  // the scene's wave-absorbing zones, if any
  void add_tank_stage(std::string name, double position_offset, double rate_offset);  // moving walls, if any
  void add_common_stages();  // health check, probes, statistics and output
  void add_body_stages(const std::string& wrench_what);  // wrench, Bullet, placement
  void add_stage(std::string name, std::string what, std::function<void()> run);
  double require_step(double stable) const;  // stable, or throws if it is below 1e-9 of time.end

  Scene scene_;
  Kernel<Dim> kernel_;
  Particles<Dim> particles_;
  std::unique_ptr<FluidSolver<Dim>> fluid_;
  std::vector<std::unique_ptr<Coupling<Dim>>> couplings_;  // the bodies' couplings, in stage order
  std::unique_ptr<RigidBodies<Dim>> bodies_;
  std::unique_ptr<HealthGuards<Dim>> guards_;
  std::vector<DampingZone<Dim>> damping_zones_;
  TankMotion<Dim> tank_motion_;  // the tank's prescribed motion, if any
  Validation<Dim> validation_;
  std::unique_ptr<RunRecord<Dim>> record_;  // probes and body rows
  Vec<Dim> up_ = Vec<Dim>::Zero();  // against gravity
  Vec<Dim> lattice_size_ = Vec<Dim>::Zero();
  std::size_t collisions_ = 0;
  double first_collision_ = -1;
  std::size_t kept_out_ = 0;
  double first_kept_out_ = -1;
  Stages stages_;
  bool measure_energy_ = false;
  Output* output_ = nullptr;
  RunClock clock_;
  double next_frame_ = 0, wall_ = 0, run_start_ = 0;
  CouplingRecord coupling_;
  int stopped_by_ = 0;
};

// Calls f.template operator()<Dim>() with the scene's dimension.
template <class F>
decltype(auto) with_dimension(int dimension, F&& f) {
  if (dimension == 2) return f.template operator()<2>();
  return f.template operator()<3>();
}

}  // namespace flotsam
