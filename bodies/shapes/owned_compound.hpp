// Bullet's compound shape owning its children, and a shape-frame vector as Bullet's (2D: z given).
#pragma once
#include <btBulletDynamicsCommon.h>

#include <memory>
#include <vector>

#include "vec.hpp"

namespace flotsam {

class OwnedCompound : public btCompoundShape {
 public:
  void add(std::unique_ptr<btCollisionShape> child, const btVector3& at) {
    addChildShape(btTransform(btQuaternion::getIdentity(), at), child.get());
    children_.push_back(std::move(child));
  }

 private:
  std::vector<std::unique_ptr<btCollisionShape>> children_;
};

template <int Dim>
btVector3 bullet_vector(const Vec<Dim>& v, double z2d) {
  return btVector3(v[0], v[1], Dim == 2 ? z2d : v[Dim - 1]);
}

}  // namespace flotsam
