// A scene's validation entries at run time: each samples its quantity every step over its window, and at
// the end is compared with its reference. A table's reference is met at its own times (the run's series
// interpolated there: experiments are sparse, the run is not); a formula's at every sample. The error at
// a point is run minus reference; the entry reports their RMS and largest magnitude, over the
// reference's largest magnitude in the window when `relative`, and passes when the chosen one is within
// its tolerance.
#pragma once
#include <string>
#include <vector>

#include "expression.hpp"
#include "particles.hpp"
#include "rigid_bodies.hpp"
#include "scene.hpp"
#include "validation_result.hpp"

namespace flotsam {

template <int Dim>
class Validation {
 public:
  explicit Validation(const Scene& scene);
  // Every entry whose window is open at `time` takes a sample; `probe_values` as Simulation samples them.
  void sample(double time, const Particles<Dim>& p, const RigidBodies<Dim>* bodies,
              const std::vector<double>& probe_values);
  std::vector<ValidationResult> results() const;
  // Each entry's name, quantity, unit, measure, relative and tolerance: what the output declares before the run.
  std::vector<ValidationResult> declared() const;
  // A checkpoint: each entry's samples so far
  void save(StateArchive& a) const;
  void restore(const StateArchive& a);
  bool empty() const { return entries_.empty(); }
  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    const ValidationSpec* spec;
    std::string what, unit;
    std::size_t column = 0;            // probe: its first column among the probes'
    std::vector<std::size_t> levels;   // draft: the level probes' columns
    int body = -1;                     // body, draft: its index among the bodies
    Expression formula;
    std::vector<double> time, value;
    double last_angle = 0;  // body angle: unwrapped across a half turn
  };
  ValidationResult declaration(const Entry& e) const;  // name, quantity, unit, measure, relative, tolerance
  double quantity(Entry& e, const Particles<Dim>& p, const RigidBodies<Dim>* bodies,
                  const std::vector<double>& probe_values) const;
  std::vector<Entry> entries_;
  std::vector<double> origin_;  // the tank's
  Vec<Dim> up_ = Vec<Dim>::Zero();
  double g_ = 0, half_spacing_ = 0;
};

}  // namespace flotsam
