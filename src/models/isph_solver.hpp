// ISPH (fluid.model: isph): the projection with the relaxed pressure Poisson equation (fluid/isph.hpp)
// and its step's stages; a coupling may solve the pressure with its bodies (coupling.hpp).
#pragma once
#include "fluid_solver.hpp"
#include "isph.hpp"

namespace flotsam {

template <int Dim>
class IsphSolver final : public FluidSolver<Dim> {
 public:
  explicit IsphSolver(const RunContext<Dim>& run);
  void assemble() override;
  void prepare() override;
  const std::vector<Vec<Dim>>& reaction() const override { return f_.reaction(); }
  const std::vector<std::int32_t>& reaction_owner() const override { return f_.reaction_owner(); }
  const NeighbourList<Dim>& neighbours() const override { return f_.neighbours(); }
  bool solves_pressure() const override { return true; }
  SolveReport last_solve() const override { return f_.last_solve(); }
  double planned_motion() const override { return run_.scene.time.cfl; }
  std::string planned_motion_text() const override;
  std::string step_keys() const override { return "a smaller time.cfl or time.max_dt"; }
  MemoryReport memory() const override { return f_.memory(); }
  void save(StateArchive& a) const override { f_.save(a); }
  void restore(const StateArchive& a) override { f_.restore(a); }
  Isph<Dim>& model() { return f_; }
  const Isph<Dim>& model() const { return f_; }

 private:
  void add_time_step_stage();
  std::string solve_what() const;
  void add_pressure_stages();
  RunContext<Dim> run_;
  Isph<Dim> f_;
};

}  // namespace flotsam
