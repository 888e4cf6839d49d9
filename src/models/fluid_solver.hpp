// The fluid model of a run, chosen by fluid.model: its stages of the step, the water's force on the
// boundary particles that the bodies take, its rows of the statistics, the limits of its step that the
// health guards name, and its state in a checkpoint. One file per model (isph_solver.cpp,
// wcsph_solver.cpp), registered in fluid_solver.cpp; docs/adding-a-model.md.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "neighbour_list.hpp"
#include "system_matrix.hpp"
#include "run_context.hpp"
#include "state_archive.hpp"

namespace flotsam {

template <int Dim>
class FluidSolver {
 public:
  virtual ~FluidSolver() = default;
  // Adds its stages, and the run's own ones at their places, through the run's context.
  virtual void assemble() = 0;
  // The state of frame 0 (neighbours, density, the free surface, a hydrostatic start).
  virtual void prepare() = 0;
  // The water's force (per unit depth in 2D) on each boundary particle over the last step, and on a
  // water particle the body its impermeability took it from (-1: none): what the bodies sum.
  virtual const std::vector<Vec<Dim>>& reaction() const = 0;
  virtual const std::vector<std::int32_t>& reaction_owner() const = 0;
  virtual const NeighbourList<Dim>& neighbours() const = 0;
  // A pressure solve a step (the statistics' CG columns; the strong coupling's rows): its last report.
  virtual bool solves_pressure() const = 0;
  virtual SolveReport last_solve() const { return {}; }
  // The motion (in h) its step allows the fastest water, the text of that plan, and the keys that shorten the step.
  virtual double planned_motion() const = 0;
  virtual std::string planned_motion_text() const = 0;
  virtual std::string step_keys() const = 0;
  // What the run's plan says of it beyond the scene (a derived default), or nothing.
  virtual std::string plan() const { return {}; }
  // The bytes each of its parts holds (docs/performance.md, "Where the bytes go").
  virtual MemoryReport memory() const = 0;
  virtual void save(StateArchive& a) const = 0;
  virtual void restore(const StateArchive& a) = 0;
};

// The model the scene's fluid.model names, built on the run's particles.
template <int Dim>
std::unique_ptr<FluidSolver<Dim>> make_fluid_solver(const RunContext<Dim>& run);

}  // namespace flotsam
