// The particle fields a run's frames may hold (output.fields; docs/output.md).
#pragma once
#include <array>

#include "named.hpp"

namespace flotsam {

enum class OutputField { position, velocity, pressure, density, kind };

inline constexpr std::array<Named<OutputField>, 5> names(OutputField) {
  return {{{OutputField::position, "position"}, {OutputField::velocity, "velocity"}, {OutputField::pressure, "pressure"},
           {OutputField::density, "density"}, {OutputField::kind, "kind"}}};
}

}  // namespace flotsam
