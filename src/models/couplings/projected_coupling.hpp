// bullet, a free body under ISPH: its particles are solved as fluid of the body's density in the
// projection; their change over the step beyond gravity is the water's force on it, which Bullet then
// steps with (docs/coupling.md).
#pragma once
#include "coupling.hpp"

namespace flotsam {

template <int Dim>
class ProjectedCoupling final : public Coupling<Dim> {
 public:
  explicit ProjectedCoupling(const RunContext<Dim>& run) : run_(run) {}
  void add_wrench_stages(const FluidSolver<Dim>&) override {
    run_.add_stage("projected_wrench", "the projection's change of the rigid particles' velocities beyond gravity, summed per body",
                   [this] { run_.bodies->gather_projected_wrench(run_.particles, run_.clock.dt); });
  }

 private:
  RunContext<Dim> run_;
};

}  // namespace flotsam
