#include "shape.hpp"

#include <btBulletDynamicsCommon.h>

#include "bullet_world.hpp"
#include "owned_compound.hpp"
#include "shape_spec.hpp"

namespace flotsam {

template <int Dim>
std::vector<MassPiece> Shape<Dim>::mass_pieces(double density, double depth, double margin) const {
  const double m = density * volume(depth);
  return {MassPiece{m, Vec3::Zero(), BulletWorld::local_inertia(*bullet_shape(depth, margin, Vec<Dim>::Zero()), m)}};
}

template <int Dim>
std::unique_ptr<btCollisionShape> Shape<Dim>::placed(std::unique_ptr<btCollisionShape> primitive, const Vec<Dim>& at,
                                                     double margin) {
  primitive->setMargin(margin);
  if (at.norm() == 0) return primitive;
  auto compound = std::make_unique<OwnedCompound>();
  compound->add(std::move(primitive), bullet_vector<Dim>(at, 0.0));
  compound->setMargin(margin);
  return compound;
}

namespace {
template <int Dim>
struct Maker {
  std::shared_ptr<const Shape<Dim>> operator()(const BoxSpec& s) const { return std::make_shared<BoxShape<Dim>>(s); }
  std::shared_ptr<const Shape<Dim>> operator()(const SphereSpec& s) const { return std::make_shared<SphereShape<Dim>>(s); }
  std::shared_ptr<const Shape<Dim>> operator()(const ContainerSpec& s) const {
    return std::make_shared<ContainerShape<Dim>>(s);
  }
  std::shared_ptr<const Shape<Dim>> operator()(const CylinderSpec& s) const {
    if constexpr (Dim == 3) return std::make_shared<CylinderShape>(s);
    else throw std::logic_error("a cylinder is a 3D shape (2D: a circle)");
  }
  std::shared_ptr<const Shape<Dim>> operator()(const MeshSpec& s) const {
    if constexpr (Dim == 3) return std::make_shared<MeshShape>(s.mesh);
    else throw std::logic_error("a mesh is a 3D shape");
  }
};
}  // namespace

template <int Dim>
std::shared_ptr<const Shape<Dim>> make_shape(const ShapeSpec& s) {
  return std::visit(Maker<Dim>{}, s);
}

template class Shape<2>;
template class Shape<3>;
template std::shared_ptr<const Shape<2>> make_shape<2>(const ShapeSpec&);
template std::shared_ptr<const Shape<3>> make_shape<3>(const ShapeSpec&);

}  // namespace flotsam
