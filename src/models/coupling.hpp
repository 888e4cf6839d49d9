// How the bodies meet the water in a run's step: one class per coupling (couplings/), each adding its
// stages at the step's places. The Bullet world's own stages (the wrench of the boundary particles,
// Bullet's step, water kept out of bodies) follow them (Simulation::add_body_stages). Registered in
// coupling.cpp by the bodies that take each; docs/adding-a-model.md.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "fluid_solver.hpp"
#include "isph.hpp"
#include "run_context.hpp"

namespace flotsam {

template <int Dim>
class Coupling {
 public:
  virtual ~Coupling() = default;
  // At ISPH's pressure solve: a coupling that solves the water's pressure together with its bodies
  // adds that stage and returns true; the model then adds no pressure stage of its own.
  virtual bool add_pressure_solve(Isph<Dim>&, const std::string& /*solver: what it is, for the stage list*/) { return false; }
  // After the fluid's step, before Bullet's: what moves its bodies or gives them the water's force.
  virtual void add_wrench_stages(const FluidSolver<Dim>&) {}
  // What it carries from one step to the next, by name, for a checkpoint.
  virtual void save(StateArchive&) const {}
  virtual void restore(const StateArchive&) {}
};

// The couplings the run's bodies take, in the order their stages go into the step.
template <int Dim>
std::vector<std::unique_ptr<Coupling<Dim>>> make_couplings(const RunContext<Dim>& run);

}  // namespace flotsam
