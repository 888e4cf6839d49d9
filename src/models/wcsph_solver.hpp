// WCSPH (fluid.model: wcsph): the weakly compressible model of fluid/wcsph.hpp, stepped by a symplectic
// scheme in two half steps; the bodies take the water's force at n+1/2 once (explicit by nature).
#pragma once
#include "fluid_solver.hpp"
#include "wcsph.hpp"

namespace flotsam {

// The reference speed of sound c0 (m/s): the scene's, or ten times the largest speed expected, that of a
// fall through the water's height, sqrt(2 |g| H) (seed 001; the density then varies by about 1 %), or a
// body's at the start; 0 where neither gives one (the loader then asks WCSPH scenes for it).
double reference_sound_speed(const Scene& s);

template <int Dim>
class WcsphSolver final : public FluidSolver<Dim> {
 public:
  explicit WcsphSolver(const RunContext<Dim>& run);
  void assemble() override;
  void prepare() override;
  const std::vector<Vec<Dim>>& reaction() const override { return f_.reaction(); }
  const std::vector<std::int32_t>& reaction_owner() const override { return f_.reaction_owner(); }
  const NeighbourList<Dim>& neighbours() const override { return f_.neighbours(); }
  bool solves_pressure() const override { return false; }
  double planned_motion() const override { return 0.5 * run_.scene.fluid.wcsph.cfl; }
  std::string planned_motion_text() const override { return "at most"; }
  std::string step_keys() const override { return "a smaller fluid.wcsph.cfl or time.max_dt"; }
  std::string plan() const override;
  MemoryReport memory() const override { return f_.memory(); }
  void save(StateArchive& a) const override { f_.save(a); }
  void restore(const StateArchive& a) override { f_.restore(a); }

 private:
  RunContext<Dim> run_;
  Wcsph<Dim> f_;
};

}  // namespace flotsam
