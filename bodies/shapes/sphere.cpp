#include "sphere.hpp"

#include <fmt/format.h>

#include <numbers>

#include "owned_compound.hpp"

namespace flotsam {

std::string SphereSpec::description(int dim) const { return fmt::format("{}: [{}] (radius)", name(dim), radius); }

template <int Dim>
double SphereShape<Dim>::volume(double depth) const {
  constexpr double pi = std::numbers::pi;
  if constexpr (Dim == 2) return pi * radius_ * radius_ * depth;
  return 4.0 / 3.0 * pi * radius_ * radius_ * radius_;
}

template <int Dim>
double SphereShape<Dim>::signed_distance(const Vec<Dim>& q, Vec<Dim>* outward) const {
  const double r = q.norm();
  if (outward) *outward = r > 0 ? Vec<Dim>(q / r) : Vec<Dim>(Vec<Dim>::Unit(0));
  return r - radius_;
}

template <int Dim>
std::unique_ptr<btCollisionShape> SphereShape<Dim>::bullet_shape(double depth, double margin, const Vec<Dim>& at) const {
  if constexpr (Dim == 2)  // a disc: a cylinder along z over the depth
    return this->placed(std::make_unique<btCylinderShapeZ>(btVector3(radius_, radius_, 0.5 * depth)), at, margin);
  return this->placed(std::make_unique<btSphereShape>(radius_), at, margin);
}

template class SphereShape<2>;
template class SphereShape<3>;

}  // namespace flotsam
