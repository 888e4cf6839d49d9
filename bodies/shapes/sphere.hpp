// A sphere (3D) or a circle (2D: a disc in the plane, its axis the scene's z), centred on its own frame.
#pragma once
#include <string>

#include "shape.hpp"

namespace flotsam {

struct SphereSpec {
  double radius = 0;  // m
  const char* name(int dim) const { return dim == 2 ? "circle" : "sphere"; }
  std::string description(int dim) const;
  double thinnest() const { return 2 * radius; }
};

template <int Dim>
class SphereShape final : public Shape<Dim> {
 public:
  explicit SphereShape(const SphereSpec& spec) : radius_(spec.radius) {}
  double volume(double depth) const override;
  double signed_distance(const Vec<Dim>& q, Vec<Dim>* outward) const override;
  Vec<Dim> bounding_half() const override { return Vec<Dim>::Constant(radius_); }
  std::unique_ptr<btCollisionShape> bullet_shape(double depth, double margin, const Vec<Dim>& at) const override;

 private:
  double radius_;
};

}  // namespace flotsam
