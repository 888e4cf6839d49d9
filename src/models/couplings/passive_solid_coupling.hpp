// koshizuka-oka: the passively moving solid (bodies/passive_solid.hpp). Its particles were solved as
// fluid of the body's density; after the fluid's step their velocities are made rigid and the body moved.
#pragma once
#include "coupling.hpp"

namespace flotsam {

template <int Dim>
class PassiveSolidCoupling final : public Coupling<Dim> {
 public:
  explicit PassiveSolidCoupling(const RunContext<Dim>& run) : run_(run) {}
  void add_wrench_stages(const FluidSolver<Dim>&) override {
    run_.add_stage("passive_solid",
                   "Koshizuka-Oka: the solid particles' projected velocities made rigid (seed 000 eq. (2), with the "
                   "inertia tensor in 3D), the bodies moved, their particles placed",
                   [this] { run_.bodies->move_passive_solids(run_.particles, run_.clock.dt); });
  }

 private:
  RunContext<Dim> run_;
};

}  // namespace flotsam
