// A box (3D) or a rectangle (2D), centred on its own frame along its axes.
#pragma once
#include <string>
#include <vector>

#include "shape.hpp"

namespace flotsam {

struct BoxSpec {
  std::vector<double> lengths;  // the full lengths along the body's axes (m)
  const char* name(int dim) const { return dim == 2 ? "rectangle" : "box"; }
  std::string description(int dim) const;
  double thinnest() const;
};

template <int Dim>
class BoxShape final : public Shape<Dim> {
 public:
  explicit BoxShape(const BoxSpec& spec);
  double volume(double depth) const override;
  double signed_distance(const Vec<Dim>& q, Vec<Dim>* outward) const override;
  Vec<Dim> bounding_half() const override { return half_; }
  std::unique_ptr<btCollisionShape> bullet_shape(double depth, double margin, const Vec<Dim>& at) const override;

 private:
  Vec<Dim> half_;
};

}  // namespace flotsam
