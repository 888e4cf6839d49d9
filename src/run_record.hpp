// What a run records beside its frames (docs/output.md): its probes, sampled each step, and its bodies'
// rows; and the declaration of both, with the validation entries and the coupling's statistics, in the
// output before the first row is written.
#pragma once
#include <cstdint>
#include <vector>

#include "kernel.hpp"
#include "output.hpp"
#include "particles.hpp"
#include "rigid_bodies.hpp"
#include "scene.hpp"
#include "tank_motion.hpp"

namespace flotsam {

template <int Dim>
class RunRecord {
 public:
  // up: against gravity, for the water-level probes
  RunRecord(const Scene& scene, const Particles<Dim>& p, const Kernel<Dim>& kernel, const RigidBodies<Dim>* bodies,
            const TankMotion<Dim>& motion, const Vec<Dim>& up);

  // The probes' and bodies' groups and attributes, the validation entries', and the coupling's
  // statistics where the run has a strong coupling.
  void declare(Output& out, const std::vector<ValidationResult>& validation, bool coupling) const;
  bool has_probes() const { return !points_.empty(); }
  // Reads every probe at the particles' state of time t, and records the row if out is given.
  void sample_probes(double t, Output* out);
  void record_bodies(double t, Output& out);  // each body's row at time t
  // every probe's columns as last sampled, in order: 1 for a scalar, 3 for a force
  const std::vector<double>& probe_values() const { return values_; }
  std::vector<double>& probe_values() { return values_; }  // a checkpoint's, restored

 private:
  const Scene& scene_;
  const Particles<Dim>& p_;
  const Kernel<Dim>& kernel_;
  const RigidBodies<Dim>* bodies_;
  const TankMotion<Dim>& motion_;
  Vec<Dim> up_;
  std::vector<Vec<Dim>> points_;
  // force and contact probes: the obstacle's index among the bodies, and the body's (-1: all bodies)
  std::vector<int> obstacle_, body_;
  std::vector<double> values_;
  std::vector<std::uint32_t> scratch_;
  std::vector<Output::BodyRow> rows_;
};

}  // namespace flotsam
