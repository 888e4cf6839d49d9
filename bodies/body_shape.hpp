// A rigid body's shape seen from the body frame (centred on the centre of mass, along the principal
// axes): a shape (shapes/) and where the centre of mass sits in the shape's own frame. A body may carry
// more mass than its shape's (the structure a container sits on), so that centre need not be the shape's.
#pragma once
#include <memory>
#include <vector>

#include "shapes/shape.hpp"

namespace flotsam {

template <int Dim>
struct BodyShape {
  std::shared_ptr<const Shape<Dim>> shape;
  // x_shape = x_body + centre_of_mass
  Vec<Dim> centre_of_mass = Vec<Dim>::Zero();

  double volume(double depth) const { return shape->volume(depth); }
  double signed_distance(const Vec<Dim>& q, Vec<Dim>* outward = nullptr) const {
    return shape->signed_distance(Vec<Dim>(q + centre_of_mass), outward);
  }
  Vec<Dim> bounding_centre() const { return shape->bounding_centre() - centre_of_mass; }
  Vec<Dim> bounding_half() const { return shape->bounding_half(); }
  std::unique_ptr<btCollisionShape> bullet_shape(double depth, double margin) const {
    return shape->bullet_shape(depth, margin, Vec<Dim>(-centre_of_mass));
  }
};

// Lattice points of spacing dx in the body frame, inside the shape and at most `depth_in` below its surface
// (all of them where the body is thinner than that), with the outward normal of the nearest surface.
template <int Dim>
void sample_body(const BodyShape<Dim>& shape, double dx, double depth_in, std::vector<Vec<Dim>>& points,
                 std::vector<Vec<Dim>>& normals);

}  // namespace flotsam
