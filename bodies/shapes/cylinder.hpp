// A cylinder (3D) along its frame's z axis, centred on its frame.
#pragma once
#include <string>

#include "shape.hpp"

namespace flotsam {

struct CylinderSpec {
  double radius = 0, length = 0;  // m; the length along the body's z axis
  const char* name(int) const { return "cylinder"; }
  std::string description(int dim) const;
  double thinnest() const;
};

class CylinderShape final : public Shape<3> {
 public:
  explicit CylinderShape(const CylinderSpec& spec) : radius_(spec.radius), half_length_(0.5 * spec.length) {}
  double volume(double depth) const override;
  double signed_distance(const Vec<3>& q, Vec<3>* outward) const override;
  Vec<3> bounding_half() const override { return {radius_, radius_, half_length_}; }
  std::unique_ptr<btCollisionShape> bullet_shape(double depth, double margin, const Vec<3>& at) const override;

 private:
  double radius_, half_length_;
};

}  // namespace flotsam
