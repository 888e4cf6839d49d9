#include "overlaps.hpp"

#include <BulletCollision/Gimpact/btGImpactCollisionAlgorithm.h>
#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <map>

namespace flotsam {

std::unique_ptr<btCollisionShape> box_shape(const Eigen::Vector3d& half) {
  return std::make_unique<btBoxShape>(btVector3(half.x(), half.y(), half.z()));
}

std::vector<Overlap> find_overlaps(const std::vector<Solid>& solids, double tolerance) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btGImpactCollisionAlgorithm::registerAlgorithm(&dispatcher);
  btDbvtBroadphase broadphase;
  btCollisionWorld world(&dispatcher, &broadphase, &config);
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  for (std::size_t k = 0; k < solids.size(); ++k) {
    const Solid& s = solids[k];
    auto o = std::make_unique<btCollisionObject>();
    o->setCollisionShape(s.shape.get());
    const Eigen::Quaterniond& q = s.orientation;
    o->setWorldTransform(btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()),
                                     btVector3(s.position.x(), s.position.y(), s.position.z())));
    o->setUserIndex(static_cast<int>(k));
    world.addCollisionObject(o.get());
    objects.push_back(std::move(o));
  }
  world.performDiscreteCollisionDetection();
  std::map<std::pair<std::size_t, std::size_t>, Overlap> deepest;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* pm = dispatcher.getManifoldByIndexInternal(m);
    std::size_t a = static_cast<std::size_t>(pm->getBody0()->getUserIndex());
    std::size_t b = static_cast<std::size_t>(pm->getBody1()->getUserIndex());
    if (solids[a].wall && solids[b].wall) continue;
    const bool swap = a > b;
    if (swap) std::swap(a, b);
    for (int c = 0; c < pm->getNumContacts(); ++c) {
      const btManifoldPoint& p = pm->getContactPoint(c);
      const double depth = -p.getDistance();
      if (depth <= tolerance) continue;
      Overlap& o = deepest[{a, b}];
      if (depth > o.depth) {
        const btVector3 at = swap ? p.getPositionWorldOnA() : p.getPositionWorldOnB();
        o = {a, b, depth, Eigen::Vector3d(at.x(), at.y(), at.z())};
      }
    }
  }
  for (auto& o : objects) world.removeCollisionObject(o.get());
  std::vector<Overlap> out;
  for (const auto& [pair, o] : deepest) out.push_back(o);
  std::sort(out.begin(), out.end(), [](const Overlap& x, const Overlap& y) { return x.depth > y.depth; });
  return out;
}

}  // namespace flotsam
