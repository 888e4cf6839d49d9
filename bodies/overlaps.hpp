// Which solids overlap where a run starts: bodies, obstacles and the tank's walls as Bullet sees them,
// and how deep (Bullet's narrow phase: GJK and EPA for convex shapes, GImpact for meshes). A body that
// starts inside another or through a wall is pushed out by Bullet's contacts in the first steps, with
// forces that are no physics (docs/reliability.md).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

class btCollisionShape;

namespace flotsam {

struct Solid {
  std::string name;                         // as a message names it: "body 'lid'", "the bottom wall"
  std::unique_ptr<btCollisionShape> shape;  // in the solid's frame
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  bool wall = false;  // walls are not checked against each other
};

struct Overlap {
  std::size_t a = 0, b = 0;  // indices into the solids
  double depth = 0;          // m, the deepest contact's penetration
  Eigen::Vector3d at = Eigen::Vector3d::Zero();  // where, on b's surface
};

std::unique_ptr<btCollisionShape> box_shape(const Eigen::Vector3d& half);  // a wall's slab

// Every pair of solids (walls with walls aside) that overlap by more than `tolerance` (m), deepest first.
std::vector<Overlap> find_overlaps(const std::vector<Solid>& solids, double tolerance);

}  // namespace flotsam
