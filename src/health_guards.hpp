// The run's health guards (the stage health_check, docs/stability.md): a particle with a non-finite
// state or out of the domain stops the run, naming it; water thrown over the walls' top leaves the run;
// water leaking through the walls, a CFL breach and a closed tank's energy gain stop it with the keys
// to try. What they counted is in the run's summary and its checkpoints.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fluid_solver.hpp"
#include "kernel.hpp"
#include "particles.hpp"
#include "rigid_bodies.hpp"
#include "run_context.hpp"
#include "scene.hpp"
#include "tank.hpp"
#include "tank_motion.hpp"

namespace flotsam {

// The water's kinetic and potential energy, J (2D: times the depth), and with the bodies' (RigidBodies::energy).
template <int Dim>
double water_energy(const Particles<Dim>& p, const Vec<Dim>& gravity, double depth);
template <int Dim>
double mechanical_energy(const Particles<Dim>& p, const RigidBodies<Dim>* bodies, const Vec<Dim>& gravity, double depth);

// Water found more than a spacing behind a wall's surface (below its top): the most at once, and the first.
struct ThroughWalls {
  std::size_t most = 0;
  double first_time = 0;
  std::uint64_t first_particle = 0;
  std::string first_wall;
};

template <int Dim>
class HealthGuards {
 public:
  // After the fluid model is built: the domain from the tank, the energy watch from the particles and
  // bodies as they start (none in a moving tank, whose walls do work).
  HealthGuards(const Scene& scene, Particles<Dim>& p, const Kernel<Dim>& kernel, const RigidBodies<Dim>* bodies,
               const FluidSolver<Dim>& fluid, const TankMotion<Dim>& motion, const RunClock& clock,
               const Tank<Dim>& tank, const Vec<Dim>& lattice_size);

  void check();  // the stage health_check; throws std::runtime_error saying where and why

  std::size_t spilled() const { return spilled_; }
  double first_spill() const { return first_spill_; }
  const ThroughWalls& through_walls() const { return through_walls_; }
  double energy_gain() const { return energy_gain_; }
  // Calls f(name, member) for each record a checkpoint carries.
  template <class Self, class F>
  static void each_record(Self& self, F&& f) {
    f("spilled", self.spilled_), f("first_spill", self.first_spill_);
    f("through_walls_most", self.through_walls_.most), f("through_walls_first_particle", self.through_walls_.first_particle);
    f("through_walls_first_time", self.through_walls_.first_time), f("through_walls_first_wall", self.through_walls_.first_wall);
    f("energy_gain", self.energy_gain_);
  }

 private:
  void set_domain(const Tank<Dim>& tank);
  void start_energy_watch(const Tank<Dim>& tank, const Vec<Dim>& lattice_size);
  [[noreturn]] void stop_at_bad_particle(std::ptrdiff_t bad) const;
  void watch_energy();  // a closed tank's energy has no source (docs/stability.md)

  const Scene& scene_;
  Particles<Dim>& p_;
  const Kernel<Dim>& kernel_;
  const RigidBodies<Dim>* bodies_;
  const FluidSolver<Dim>& fluid_;
  const TankMotion<Dim>& motion_;
  const RunClock& clock_;
  Vec<Dim> gravity_;
  double depth_;  // 2D: the scene's depth, 3D: 1
  Vec<Dim> domain_lo_, domain_hi_;
  // Water thrown over a wall's top leaves the tank: removed, counted here. NaN: a closed top.
  double wall_top_ = 0;
  Vec<Dim> interior_lo_ = Vec<Dim>::Zero(), interior_hi_ = Vec<Dim>::Zero();  // the tank's inner faces
  std::array<bool, 2 * Dim> walled_{};  // which sides have walls (wall_names order)
  std::size_t spilled_ = 0;
  double first_spill_ = -1;
  ThroughWalls through_walls_;
  // the energy watch: the start, the scale of a gain (energy above the floor), the largest gain
  double energy_start_ = 0, energy_scale_ = 0, energy_gain_ = 0, water_energy_start_ = 0;
  std::vector<double> body_energy_start_;
};

}  // namespace flotsam
