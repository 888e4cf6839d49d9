#include "mesh.hpp"

#include <BulletCollision/Gimpact/btGImpactShape.h>
#include <fmt/format.h>

#include <algorithm>

#include "owned_compound.hpp"
#include "triangle_mesh.hpp"

namespace flotsam {

namespace {
// Bullet's GImpact shape collides a concave triangle mesh that moves; it only references its triangles,
// so the shape owns them here (the holder is a base, constructed first).
struct OwnedTriangles {
  std::unique_ptr<btTriangleMesh> triangles;
};
class MeshCollisionShape : private OwnedTriangles, public btGImpactMeshShape {
 public:
  explicit MeshCollisionShape(std::unique_ptr<btTriangleMesh> t)
      : OwnedTriangles{std::move(t)}, btGImpactMeshShape(OwnedTriangles::triangles.get()) {}
};

Vec3 extent(const TriangleMesh& mesh) {
  Vec3 lo, hi;
  mesh.bounds(lo, hi);
  return hi - lo;
}
}  // namespace

std::optional<Vec3> MeshSpec::load() {
  TriangleMesh m = TriangleMesh::read(path, scale);
  m.check_closed(path);
  Vec3 at;
  const bool overlap = m.overlapping_shells(at);
  mesh = std::make_shared<const TriangleMesh>(std::move(m));
  if (overlap) return at;
  return std::nullopt;
}

std::string MeshSpec::description(int) const {
  const Vec3 e = extent(*mesh);
  return fmt::format("mesh: {} (scale {}; {} triangles, extent [{}, {}, {}] m)", file, scale, mesh->triangles.size(),
                     e.x(), e.y(), e.z());
}
double MeshSpec::thinnest() const { return extent(*mesh).minCoeff(); }
Vec3 MeshSpec::centroid() const { return mesh->mass_properties().centroid; }

double MeshShape::volume(double) const { return mesh_->mass_properties().volume; }

double MeshShape::signed_distance(const Vec<3>& q, Vec<3>* outward) const { return mesh_->signed_distance(q, outward); }

Vec<3> MeshShape::bounding_half() const {
  Vec3 lo, hi;
  mesh_->bounds(lo, hi);
  return lo.cwiseAbs().cwiseMax(hi.cwiseAbs());
}

std::unique_ptr<btCollisionShape> MeshShape::bullet_shape(double, double margin, const Vec<3>& at) const {
  auto t = std::make_unique<btTriangleMesh>(true, false);  // 32-bit indices, 3 components
  for (const auto& tri : mesh_->triangles) {
    const auto& a = mesh_->vertices[tri[0]];
    const auto& b = mesh_->vertices[tri[1]];
    const auto& c = mesh_->vertices[tri[2]];
    t->addTriangle(btVector3(a.x(), a.y(), a.z()), btVector3(b.x(), b.y(), b.z()), btVector3(c.x(), c.y(), c.z()));
  }
  auto s = std::make_unique<MeshCollisionShape>(std::move(t));
  s->setMargin(margin);
  s->updateBound();
  if (at.norm() == 0) return s;
  auto compound = std::make_unique<OwnedCompound>();
  compound->add(std::move(s), bullet_vector<3>(at, 0.0));
  compound->setMargin(margin);
  return compound;
}

}  // namespace flotsam
