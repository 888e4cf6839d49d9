#include "shape.hpp"

#include <BulletCollision/Gimpact/btGImpactShape.h>
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <numbers>

namespace flotsam {

template <int Dim>
BodyShape<Dim> BodyShape<Dim>::from_scene(const std::string& name, const std::vector<double>& size) {
  BodyShape s;
  if (name == "box" || name == "rectangle") {
    s.kind = ShapeKind::box;
    for (int d = 0; d < Dim; ++d) s.half[d] = 0.5 * size[d];
  } else if (name == "container") {
    s.kind = ShapeKind::container;
    for (int d = 0; d < Dim; ++d) s.half[d] = 0.5 * size[d];
    s.wall = size[Dim];
  } else if (name == "sphere") {
    s.kind = ShapeKind::sphere;
    s.radius = size[0];
  } else if (name == "circle") {
    s.kind = ShapeKind::cylinder;  // a disc in the plane; its axis is the 2D scene's z
    s.radius = size[0];
  } else {
    s.kind = ShapeKind::cylinder;
    s.radius = size[0];
    s.half_length = 0.5 * size[1];
  }
  return s;
}

template <int Dim>
double BodyShape<Dim>::volume(double depth) const {
  constexpr double pi = std::numbers::pi;
  const double extrude = Dim == 2 ? depth : 1.0;
  switch (kind) {
    case ShapeKind::box: return half.prod() * (1 << Dim) * extrude;
    case ShapeKind::sphere: return 4.0 / 3.0 * pi * radius * radius * radius;
    case ShapeKind::cylinder: return pi * radius * radius * (Dim == 2 ? depth : 2 * half_length);
    case ShapeKind::mesh: return mesh->mass_properties().volume;
    case ShapeKind::container: {
      double v = 0;
      for (const auto& [c, h] : container_boxes()) v += h.prod() * (1 << Dim) * extrude;
      return v;
    }
  }
  return 0;
}

template <int Dim>
std::vector<std::pair<Vec<Dim>, Vec<Dim>>> BodyShape<Dim>::container_boxes() const {
  // The floor under the whole container, then the walls of each horizontal axis standing on it; the
  // walls of the first axis span the others' walls too (in 3D), so the boxes do not overlap.
  constexpr int up = Dim - 1;
  std::vector<std::pair<Vec<Dim>, Vec<Dim>>> boxes;
  Vec<Dim> c = Vec<Dim>::Zero(), h = half + Vec<Dim>::Constant(wall);
  c[up] = -0.5 * wall, h[up] = 0.5 * wall;
  boxes.emplace_back(c, h);
  for (int d = 0; d < up; ++d)
    for (int side : {-1, 1}) {
      Vec<Dim> cw = Vec<Dim>::Zero(), hw = half;
      for (int e = d + 1; e < up; ++e) hw[e] = half[e] + wall;
      cw[d] = side * (half[d] + 0.5 * wall), hw[d] = 0.5 * wall;
      cw[up] = half[up];
      boxes.emplace_back(cw, hw);
    }
  return boxes;
}

template <int Dim>
Vec<Dim> BodyShape<Dim>::bounding_centre() const {
  Vec<Dim> c = -centre_of_mass;
  if (kind == ShapeKind::container) c[Dim - 1] += half[Dim - 1] - 0.5 * wall;
  return c;
}

template <int Dim>
Vec<Dim> BodyShape<Dim>::bounding_half() const {
  if (kind == ShapeKind::box) return half;
  if (kind == ShapeKind::container) {
    Vec<Dim> b = half + Vec<Dim>::Constant(wall);
    b[Dim - 1] = half[Dim - 1] + 0.5 * wall;
    return b;
  }
  if constexpr (Dim == 3)
    if (kind == ShapeKind::mesh) {
      Eigen::Vector3d lo, hi;
      mesh->bounds(lo, hi);
      return lo.cwiseAbs().cwiseMax(hi.cwiseAbs());
    }
  Vec<Dim> b = Vec<Dim>::Constant(radius);
  if (kind == ShapeKind::cylinder && Dim == 3) b[Dim - 1] = half_length;
  return b;
}

namespace {
// The distance from the faces of a region bounded by slabs: d[k] the signed distance from its face(s)
// across axis k (outside positive), sign[k] which way that face looks. Outside: to the nearest point;
// inside: to the nearest face.
template <int Dim>
double slab_distance(const Vec<Dim>& d, const Vec<Dim>& sign, Vec<Dim>* outward) {
  if ((d.array() > 0).any()) {
    const Vec<Dim> out = d.cwiseMax(0.0);
    if (outward) *outward = out.cwiseProduct(sign).normalized();
    return out.norm();
  }
  int face = 0;
  d.maxCoeff(&face);
  if (outward) *outward = Vec<Dim>::Unit(face) * sign[face];
  return d[face];
}

template <int Dim>
Vec<Dim> signs(const Vec<Dim>& q) {
  return q.unaryExpr([](double v) { return v < 0 ? -1.0 : 1.0; });
}
}  // namespace

template <int Dim>
double BodyShape<Dim>::signed_distance(const Vec<Dim>& q_body, Vec<Dim>* outward) const {
  const Vec<Dim> q = q_body + centre_of_mass;  // in the shape's frame
  if constexpr (Dim == 3)
    if (kind == ShapeKind::mesh) return mesh->signed_distance(q, outward);
  if (kind == ShapeKind::box) return slab_distance<Dim>(q.cwiseAbs() - half, signs<Dim>(q), outward);
  if (kind == ShapeKind::container) {
    // The outer box less the cavity (the inner box, open upwards): max(outer, -cavity), exact inside the
    // walls. The normal is the cavity's, into it, through the whole wall: the side the water is on (the
    // outer layer of a wall three particles thick is nearer the outer face, and facing out it turned the
    // walls' impact condition around and let water through).
    constexpr int up = Dim - 1;
    const Vec<Dim> c = bounding_centre() + centre_of_mass, rel = q - c;
    const double outer = slab_distance<Dim>(rel.cwiseAbs() - bounding_half(), signs<Dim>(rel), nullptr);
    Vec<Dim> d = q.cwiseAbs() - half, sign = signs<Dim>(q), n_cavity;
    d[up] = -q[up], sign[up] = -1;  // the cavity's only face across the last axis is the floor's top
    const double cavity = slab_distance<Dim>(d, sign, &n_cavity);
    if (outward) *outward = -n_cavity;
    return std::max(outer, -cavity);
  }
  const bool disc = kind == ShapeKind::sphere || Dim == 2;
  if (disc) {
    const double r = q.norm();
    if (outward) *outward = r > 0 ? Vec<Dim>(q / r) : Vec<Dim>(Vec<Dim>::Unit(0));
    return r - radius;
  }
  // 3D cylinder along z: the nearer of the side and the caps
  Vec<Dim> radial = q;
  radial[Dim - 1] = 0;
  const double r = radial.norm(), side = r - radius, cap = std::abs(q[Dim - 1]) - half_length;
  const Vec<Dim> n_side = r > 0 ? Vec<Dim>(radial / r) : Vec<Dim>(Vec<Dim>::Unit(0));
  const Vec<Dim> n_cap = Vec<Dim>::Unit(Dim - 1) * (q[Dim - 1] < 0 ? -1.0 : 1.0);
  if (side > 0 && cap > 0) {
    if (outward) *outward = (side * n_side + cap * n_cap).normalized();
    return std::hypot(side, cap);
  }
  if (outward) *outward = side > cap ? n_side : n_cap;
  return std::max(side, cap);
}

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

// A compound shape that owns its children.
class OwnedCompound : public btCompoundShape {
 public:
  void add(std::unique_ptr<btCollisionShape> child, const btVector3& at) {
    addChildShape(btTransform(btQuaternion::getIdentity(), at), child.get());
    children_.push_back(std::move(child));
  }

 private:
  std::vector<std::unique_ptr<btCollisionShape>> children_;
};

std::unique_ptr<btCollisionShape> gimpact_shape(const TriangleMesh& mesh, double margin) {
  auto t = std::make_unique<btTriangleMesh>(true, false);  // 32-bit indices, 3 components
  for (const auto& tri : mesh.triangles) {
    const auto& a = mesh.vertices[tri[0]];
    const auto& b = mesh.vertices[tri[1]];
    const auto& c = mesh.vertices[tri[2]];
    t->addTriangle(btVector3(a.x(), a.y(), a.z()), btVector3(b.x(), b.y(), b.z()), btVector3(c.x(), c.y(), c.z()));
  }
  auto s = std::make_unique<MeshCollisionShape>(std::move(t));
  s->setMargin(margin);
  s->updateBound();
  return s;
}
}  // namespace

template <int Dim>
std::unique_ptr<btCollisionShape> BodyShape<Dim>::bullet_shape(double depth, double margin) const {
  std::unique_ptr<btCollisionShape> s;
  const double hz = Dim == 2 ? 0.5 * depth : 0;
  const auto bt3 = [&](const Vec<Dim>& v, double z) { return btVector3(v[0], v[1], Dim == 2 ? z : v[Dim - 1]); };
  if (kind == ShapeKind::container || (kind != ShapeKind::mesh && centre_of_mass.norm() > 0)) {
    // Children placed in the body frame (the shape's frame less the centre of mass); the compound owns them.
    auto compound = std::make_unique<OwnedCompound>();
    if (kind == ShapeKind::container) {
      for (const auto& [c, h] : container_boxes()) {
        auto box = std::make_unique<btBoxShape>(bt3(h, hz));
        box->setMargin(margin);
        compound->add(std::move(box), bt3(Vec<Dim>(c - centre_of_mass), 0.0));
      }
    } else {
      BodyShape centred = *this;
      centred.centre_of_mass = Vec<Dim>::Zero();
      compound->add(centred.bullet_shape(depth, margin), bt3(Vec<Dim>(-centre_of_mass), 0.0));
    }
    compound->setMargin(margin);
    return compound;
  }
  switch (kind) {
    case ShapeKind::container: break;  // above
    case ShapeKind::box:
      s = std::make_unique<btBoxShape>(btVector3(half[0], half[1], Dim == 2 ? hz : half[Dim - 1]));
      break;
    case ShapeKind::sphere: s = std::make_unique<btSphereShape>(radius); break;
    case ShapeKind::cylinder:
      s = std::make_unique<btCylinderShapeZ>(btVector3(radius, radius, Dim == 2 ? hz : half_length));
      break;
    case ShapeKind::mesh: return gimpact_shape(*mesh, margin);
  }
  s->setMargin(margin);
  return s;
}

template <int Dim>
void sample_body(const BodyShape<Dim>& shape, double dx, double depth_in, std::vector<Vec<Dim>>& points,
                 std::vector<Vec<Dim>>& normals) {
  // A lattice centred on the body: along an axis of length L the points sit at (k + 1/2) dx - L/2 when
  // L is a whole number of spacings, so a box's outer row lies dx/2 inside its faces, as a tank's water does.
  const Vec<Dim> b = shape.bounding_half(), centre = shape.bounding_centre();
  Eigen::Matrix<int, Dim, 1> n;
  Vec<Dim> start;
  for (int d = 0; d < Dim; ++d) {
    n[d] = std::max(1, static_cast<int>(std::round(2 * b[d] / dx)));
    start[d] = centre[d] - 0.5 * (n[d] - 1) * dx;
  }
  Eigen::Matrix<int, Dim, 1> i = Eigen::Matrix<int, Dim, 1>::Zero();
  for (;;) {
    const Vec<Dim> q = start + dx * i.template cast<double>();
    Vec<Dim> normal;
    const double sd = shape.signed_distance(q, &normal);
    if (sd < 0 && sd >= -depth_in) {
      points.push_back(q);
      normals.push_back(normal);
    }
    int d = 0;
    while (d < Dim && ++i[d] >= n[d]) i[d++] = 0;
    if (d == Dim) break;
  }
}

template struct BodyShape<2>;
template struct BodyShape<3>;
template void sample_body(const BodyShape<2>&, double, double, std::vector<Vec<2>>&, std::vector<Vec<2>>&);
template void sample_body(const BodyShape<3>&, double, double, std::vector<Vec<3>>&, std::vector<Vec<3>>&);

}  // namespace flotsam
