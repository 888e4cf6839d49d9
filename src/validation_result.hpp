// What a validation entry reports at the end of a run (src/validation.hpp computes it; the output
// writes it under /validation/<name>; main prints it).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace flotsam {

struct ValidationResult {
  std::string name, what, unit;  // what: the quantity in words
  double rms = 0, max = 0;       // errors: relative, or in `unit`
  double error = 0;              // the measure the tolerance bounds (rms or max)
  double tolerance = 0;
  std::string measure;           // rms | max
  bool relative = true, passed = false;
  double scale = 0;              // the reference's largest magnitude over the compared points
  std::size_t points = 0;        // compared points
  std::string note;              // why the entry fails without its errors being the cause (empty: none)
  std::vector<double> time, value;                      // the run's samples over the window
  std::vector<double> reference_time, reference_value;  // the compared points, the run there
  std::vector<double> run_value;
};

}  // namespace flotsam
