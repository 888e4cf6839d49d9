// The shape of a rigid body, the one geometry that the body's particles are sampled from, that Bullet
// collides, and that gives the mass properties. Body frame: centred on the centre of mass, along the
// principal axes (for these primitives, the shape's own axes).
//   3D: box (full lengths), sphere (radius), cylinder (radius, length along z)
//   3D: mesh, a closed triangle mesh moved into the body frame (Bullet collides the same triangles, GImpact)
//   2D: rectangle (full lengths), circle (radius); Bullet sees them extruded over the scene's depth along z.
//   2D, 3D: container, an open box (floor and side walls of one thickness) open along the last axis, which
//   holds water: the walls of a sloshing absorber's tank that moves with its structure.
// A body may carry more mass than its shape's (the structure a container sits on): its centre of mass is
// then not the shape's centre, and `centre_of_mass` says where it is in the shape's own frame.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "triangle_mesh.hpp"
#include "vec.hpp"

class btCollisionShape;

namespace flotsam {

enum class ShapeKind { box, sphere, cylinder, mesh, container };  // rectangle is a 2D box, circle a 2D cylinder along z

template <int Dim>
struct BodyShape {
  ShapeKind kind = ShapeKind::box;
  Vec<Dim> half = Vec<Dim>::Zero();  // box: half lengths; container: half the inner lengths (the last: half the height)
  double wall = 0;                   // container: the thickness of its floor and walls
  double radius = 0, half_length = 0;  // sphere, cylinder (3D: along z)
  std::shared_ptr<const TriangleMesh> mesh;  // mesh (3D): in the body frame, centroid at the origin

  // The shape's frame (its centre; a container's: the middle of its inner floor) seen from the body frame:
  // x_shape = x_body + centre_of_mass.
  Vec<Dim> centre_of_mass = Vec<Dim>::Zero();

  // size: as BodySpec::size (container: the inner lengths, then the wall thickness)
  static BodyShape from_scene(const std::string& name, const std::vector<double>& size);

  // The boxes a container is made of (floor first), as centre and half lengths in the shape frame.
  std::vector<std::pair<Vec<Dim>, Vec<Dim>>> container_boxes() const;

  // Volume (3D) or volume over the depth (2D: area x depth), m^3.
  double volume(double depth) const;
  // Signed distance from the surface, negative inside, and the outward unit normal of the nearest surface
  // (a container's: into its cavity, for every point of its walls).
  double signed_distance(const Vec<Dim>& q, Vec<Dim>* outward = nullptr) const;
  // The bounding box, centre (body frame) and half size.
  Vec<Dim> bounding_centre() const;
  Vec<Dim> bounding_half() const;
  // The matching Bullet shape (2D: extruded over the depth), with the given collision margin, placed in
  // the body frame (a compound when the centre of mass is off the shape's centre, or for a container).
  std::unique_ptr<btCollisionShape> bullet_shape(double depth, double margin) const;
};

// Lattice points of spacing dx in the body frame, inside the shape and at most `depth_in` below its surface
// (all of them where the body is thinner than that), with the outward normal of the nearest surface.
template <int Dim>
void sample_body(const BodyShape<Dim>& shape, double dx, double depth_in, std::vector<Vec<Dim>>& points,
                 std::vector<Vec<Dim>>& normals);

}  // namespace flotsam
