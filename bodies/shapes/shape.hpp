// A body's geometry, one class per shape (box.hpp, sphere.hpp, cylinder.hpp, container.hpp, mesh.hpp):
// what the body's particles are sampled from, what Bullet collides and what gives the mass properties.
// Each works in its own frame: a primitive's centre and axes, a container's middle of its inner floor, a
// mesh's file frame. shape_spec.hpp lists the shapes a scene may name.
#pragma once
#include <memory>
#include <vector>

#include "vec.hpp"

class btCollisionShape;

namespace flotsam {

using Vec3 = Eigen::Vector3d;

// A solid part of a body: its mass (kg), its centre (shape frame) and its inertia about that centre
// along the shape's axes (kg m^2; 2D: about z, over the scene's depth).
struct MassPiece {
  double mass = 0;
  Vec3 centre = Vec3::Zero(), inertia = Vec3::Zero();
};

template <int Dim>
class Shape {
 public:
  virtual ~Shape() = default;
  // Volume (3D) or volume over the depth (2D: area x depth), m^3.
  virtual double volume(double depth) const = 0;
  // Signed distance from the surface, negative inside, and the outward unit normal of the nearest surface.
  virtual double signed_distance(const Vec<Dim>& q, Vec<Dim>* outward) const = 0;
  // The bounding box: centre and half size.
  virtual Vec<Dim> bounding_centre() const { return Vec<Dim>::Zero(); }
  virtual Vec<Dim> bounding_half() const = 0;
  // Bullet's shape, with this shape's frame at `at` in the body frame (2D: extruded over the depth along
  // z), with the given collision margin.
  virtual std::unique_ptr<btCollisionShape> bullet_shape(double depth, double margin, const Vec<Dim>& at) const = 0;
  // The parts its mass is made of at `density` (kg/m^3): one solid, unless the shape says otherwise.
  virtual std::vector<MassPiece> mass_pieces(double density, double depth, double margin) const;
  // A shape that carries water in it (a container): its walls face the cavity through their thickness.
  virtual bool holds_water() const { return false; }

 protected:
  // `primitive` with this shape's frame at `at`: a compound holding it when `at` is off the origin.
  static std::unique_ptr<btCollisionShape> placed(std::unique_ptr<btCollisionShape> primitive, const Vec<Dim>& at,
                                                  double margin);
};

}  // namespace flotsam
