// A scene's list of numbers (a position, the gravity) as a vector of the run's dimension: its first Dim
// components (the loader checked that it has them).
#pragma once
#include <vector>

#include "vec.hpp"

namespace flotsam {

template <int Dim>
Vec<Dim> to_vec(const std::vector<double>& v) {
  Vec<Dim> x;
  for (int d = 0; d < Dim; ++d) x[d] = v[d];
  return x;
}

}  // namespace flotsam
