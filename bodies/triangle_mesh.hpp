// A closed triangle mesh: the geometry of debris that is not a primitive (a car, a log, a container).
// Read from STL (binary or ASCII) or OBJ; checked to be closed and consistently oriented (every edge
// shared by exactly two triangles, traversed once each way), turned outward if the file had it inside out.
// Mass properties are the exact volume integrals of the polyhedron (a signed tetrahedron per triangle),
// never a count of particles.
#pragma once
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace flotsam {

// What is wrong with a mesh file, with the file and, for text formats, the line.
struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MeshMassProperties {
  double volume = 0;                                   // m^3
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // centre of mass at uniform density
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   // about the centroid, per unit density (m^5)
};

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside

  // By extension (.stl, .obj; case-insensitive), coordinates times `scale`. Throws MeshError.
  static TriangleMesh read(const std::string& path, double scale = 1.0);
  static TriangleMesh read_stl(const std::string& path, double scale = 1.0);
  static TriangleMesh read_obj(const std::string& path, double scale = 1.0);

  MeshMassProperties mass_properties() const;
  // x -> rotation^T (x - origin): into a frame with that origin and those axes (columns).
  void to_frame(const Eigen::Vector3d& origin, const Eigen::Matrix3d& rotation);
  void bounds(Eigen::Vector3d& lo, Eigen::Vector3d& hi) const;
  // Distance to the surface, negative inside (generalised winding number > 1/2), and the outward unit
  // normal of the nearest surface point. O(triangles) per call: meant for set-up, not the time step.
  double signed_distance(const Eigen::Vector3d& q, Eigen::Vector3d* outward = nullptr) const;

  // The generalised winding number at q: 1 inside a closed shell, 0 outside, 2 where two shells overlap.
  double winding_number(const Eigen::Vector3d& q) const;
  // True if a point just inside one of up to `samples` faces lies inside another shell of the mesh as
  // well (its volume then counts that part twice); `where` is then that point.
  bool overlapping_shells(Eigen::Vector3d& where, std::size_t samples = 2000) const;

  // Checks closedness and orientation and turns an inside-out mesh outward; `what` names it in errors.
  void check_closed(const std::string& what);
};

}  // namespace flotsam
