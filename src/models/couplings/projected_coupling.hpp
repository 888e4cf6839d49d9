// bullet, a free body under ISPH: its particles are solved as fluid of the body's density in the
// projection; their change over the step beyond gravity is the water's force on it, which Bullet then
// steps with (docs/coupling.md).
#pragma once
#include <vector>

#include "coupling.hpp"

namespace flotsam {

template <int Dim>
class ProjectedCoupling final : public Coupling<Dim> {
 public:
  explicit ProjectedCoupling(const RunContext<Dim>& run) : run_(run) {}
  void add_wrench_stages(const FluidSolver<Dim>&) override;

 private:
  // Each projected body's wrench over the step: the sum of what the projection did to its particles
  // beyond gravity, m_k (u_k - u_k^n) / dt - m_k g, about the centre of mass.
  void gather_wrench(double dt);

  RunContext<Dim> run_;
  std::vector<Vec3> partial_force_, partial_torque_;  // per thread x body, added up in thread order
};

}  // namespace flotsam
