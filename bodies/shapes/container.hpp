// A container: an open box (a floor and side walls of one thickness), open along the last axis, that
// holds water (the walls of a sloshing absorber's tank that moves with its structure). Its frame is the
// middle of its inner floor.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "shape.hpp"

namespace flotsam {

struct ContainerSpec {
  std::vector<double> inner;  // the inner lengths along the body's axes, the last the walls' height (m)
  double wall = 0;            // the thickness of the floor and the walls (m)
  const char* name(int) const { return "container"; }
  std::string description(int dim) const;
  double thinnest() const;
};

template <int Dim>
class ContainerShape final : public Shape<Dim> {
 public:
  explicit ContainerShape(const ContainerSpec& spec);
  double volume(double depth) const override;
  double signed_distance(const Vec<Dim>& q, Vec<Dim>* outward) const override;
  Vec<Dim> bounding_centre() const override;
  Vec<Dim> bounding_half() const override;
  std::unique_ptr<btCollisionShape> bullet_shape(double depth, double margin, const Vec<Dim>& at) const override;
  std::vector<MassPiece> mass_pieces(double density, double depth, double margin) const override;
  bool holds_water() const override { return true; }
  // Half the inner lengths (the last: half the walls' height).
  const Vec<Dim>& inner_half() const { return half_; }

 private:
  // The boxes it is made of (floor first), as centre and half lengths in its frame.
  std::vector<std::pair<Vec<Dim>, Vec<Dim>>> boxes() const;
  Vec<Dim> half_;
  double wall_;
};

}  // namespace flotsam
