// A closed triangle mesh (3D), its frame the file's, scaled; Bullet collides the same triangles (GImpact).
#pragma once
#include <memory>
#include <optional>
#include <string>

#include "shape.hpp"

namespace flotsam {

struct TriangleMesh;

struct MeshSpec {
  std::string file;   // as the scene gave it
  std::string path;   // where it was found
  double scale = 1;   // from the file's units to metres
  std::shared_ptr<const TriangleMesh> mesh;  // read by load(): closed, file frame, scaled

  // Reads and checks the file (closed, oriented outward); throws std::runtime_error naming what is wrong.
  // Returns a point where two of its closed shells overlap (the volume counts it twice), if any.
  std::optional<Vec3> load();
  const char* name(int) const { return "mesh"; }
  std::string description(int dim) const;
  double thinnest() const;   // the least extent of its bounding box
  Vec3 centroid() const;     // at uniform density, file frame
};

class MeshShape final : public Shape<3> {
 public:
  explicit MeshShape(std::shared_ptr<const TriangleMesh> mesh) : mesh_(std::move(mesh)) {}
  double volume(double depth) const override;
  double signed_distance(const Vec<3>& q, Vec<3>* outward) const override;
  Vec<3> bounding_half() const override;
  std::unique_ptr<btCollisionShape> bullet_shape(double depth, double margin, const Vec<3>& at) const override;

 private:
  std::shared_ptr<const TriangleMesh> mesh_;
};

}  // namespace flotsam
