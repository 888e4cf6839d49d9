// The shapes a scene may give a body or an obstacle, each typed by its own spec. A new shape is its file
// (spec and class) and one entry in ShapeSpec; docs/adding-a-model.md says what else it needs.
#pragma once
#include <memory>
#include <string>
#include <variant>

#include "box.hpp"
#include "container.hpp"
#include "cylinder.hpp"
#include "mesh.hpp"
#include "sphere.hpp"

namespace flotsam {

using ShapeSpec = std::variant<BoxSpec, SphereSpec, CylinderSpec, ContainerSpec, MeshSpec>;

// Its name in scene files (2D calls a box a rectangle, a sphere a circle).
inline const char* shape_name(const ShapeSpec& s, int dim) {
  return std::visit([dim](const auto& spec) { return spec.name(dim); }, s);
}
// "box: [0.1, 0.2, 0.05]", as the output's body attributes show it.
inline std::string describe(const ShapeSpec& s, int dim) {
  return std::visit([dim](const auto& spec) { return spec.description(dim); }, s);
}
// Its thinnest extent (m): a body's particles need two spacings of it.
inline double thinnest(const ShapeSpec& s) {
  return std::visit([](const auto& spec) { return spec.thinnest(); }, s);
}
inline bool holds_water(const ShapeSpec& s) { return std::holds_alternative<ContainerSpec>(s); }

// The shape a spec gives, in its own frame (a mesh: the file's). Throws std::logic_error for a shape the
// dimension has not (the loader refuses it first).
template <int Dim>
std::shared_ptr<const Shape<Dim>> make_shape(const ShapeSpec& s);

}  // namespace flotsam
