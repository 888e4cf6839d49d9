// What a run gives the models that build its step (fluid_solver.hpp): the scene, the particles and
// bodies, the clock the stages advance, the records they keep, and the run's own stages to put in place.
#pragma once
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>
#include <string>

#include "kernel.hpp"
#include "particles.hpp"
#include "rigid_bodies.hpp"
#include "scene.hpp"

namespace flotsam {

struct RunClock {
  double time = 0, dt = 0;  // s
  std::size_t steps = 0;
};

// The steps whose strong coupling reached coupling_iterations above its tolerance (they went on with
// the last iterate), and the worst of them.
struct CouplingShortfall {
  std::size_t steps = 0;
  double worst = 0, at = 0;  // the largest residual (m/s^2) and its time (s)
  std::string body;          // whose it was
  void add(double time, double residual, const std::string& name) {
    ++steps;
    if (residual > worst) worst = residual, at = time, body = name;
  }
};

// The strong coupling of the last step (its sub-iterations, their pressure solves' CG iterations, its
// last residual in m/s^2), and its shortfalls over the run.
struct CouplingRecord {
  int iterations = 0, ppe_iterations = 0;
  double residual = 0;
  CouplingShortfall shortfall;
};

template <int Dim>
class Coupling;

template <int Dim>
struct RunContext {
  using Stage = std::function<void()>;
  const Scene& scene;
  Particles<Dim>& particles;
  const Kernel<Dim>& kernel;
  RigidBodies<Dim>* bodies;  // null without bodies
  RunClock& clock;
  CouplingRecord& coupling;
  const std::vector<std::unique_ptr<Coupling<Dim>>>* couplings;  // the bodies' (coupling.hpp), in stage order
  std::function<void(std::string name, std::string what, Stage run)> add_stage;
  // The run's own stages, at the places a model puts them in its step (simulation.cpp says what each does)
  std::function<void(std::string name, double position_offset, double rate_offset)> add_tank_stage;
  std::function<void()> add_damping_stage, add_common_stages;
  std::function<void(const std::string& wrench_what)> add_body_stages;
  // The model's stable step, or a stop if it is below 1e-9 of time.end.
  std::function<double(double stable)> require_step;
  std::function<void(std::size_t parted)> count_collisions;  // water pairs parted by particle_collisions
};

}  // namespace flotsam
