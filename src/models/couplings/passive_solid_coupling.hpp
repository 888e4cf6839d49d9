// koshizuka-oka: the passively moving solid (bodies/passive_solid.hpp). Its particles were solved as
// fluid of the body's density; after the fluid's step their velocities are made rigid and the body moved.
#pragma once
#include <vector>

#include "coupling.hpp"
#include "passive_solid.hpp"

namespace flotsam {

template <int Dim>
class PassiveSolidCoupling final : public Coupling<Dim> {
 public:
  explicit PassiveSolidCoupling(const RunContext<Dim>& run) : run_(run) {}
  void add_wrench_stages(const FluidSolver<Dim>&) override;

 private:
  // The rigid motion of the velocities the projection gave each passive solid's particles, the body
  // moved over dt with it, and its particles placed; its force and torque are the rates of change of
  // its momentum and angular momentum less gravity.
  void move_solids(double dt);
  void move(RigidBody<Dim>& body, const SolidMoments& m, double dt) const;

  RunContext<Dim> run_;
  std::vector<SolidMoments> partial_;  // per thread x body, added up in thread order
};

}  // namespace flotsam
