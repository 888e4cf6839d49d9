#include "cylinder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "owned_compound.hpp"

namespace flotsam {

std::string CylinderSpec::description(int dim) const {
  return fmt::format("{}: [{}, {}] (radius, length)", name(dim), radius, length);
}
double CylinderSpec::thinnest() const { return std::min(2 * radius, length); }

double CylinderShape::volume(double) const { return std::numbers::pi * radius_ * radius_ * (2 * half_length_); }

// The nearer of the side and the caps.
double CylinderShape::signed_distance(const Vec<3>& q, Vec<3>* outward) const {
  Vec<3> radial = q;
  radial[2] = 0;
  const double r = radial.norm(), side = r - radius_, cap = std::abs(q[2]) - half_length_;
  const Vec<3> n_side = r > 0 ? Vec<3>(radial / r) : Vec<3>(Vec<3>::Unit(0));
  const Vec<3> n_cap = Vec<3>::Unit(2) * (q[2] < 0 ? -1.0 : 1.0);
  if (side > 0 && cap > 0) {
    if (outward) *outward = (side * n_side + cap * n_cap).normalized();
    return std::hypot(side, cap);
  }
  if (outward) *outward = side > cap ? n_side : n_cap;
  return std::max(side, cap);
}

std::unique_ptr<btCollisionShape> CylinderShape::bullet_shape(double, double margin, const Vec<3>& at) const {
  return placed(std::make_unique<btCylinderShapeZ>(btVector3(radius_, radius_, half_length_)), at, margin);
}

}  // namespace flotsam
