#include "bullet_world.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <BulletCollision/Gimpact/btGImpactCollisionAlgorithm.h>
#include <btBulletDynamicsCommon.h>

namespace flotsam {

namespace {
btVector3 bt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

// A manifold's place in the solve: its two objects (their user indices), then the shapes' parts of
// its first point (a compound's children each have a manifold of their own).
std::array<int, 6> manifold_key(const btPersistentManifold& m) {
  const int a = m.getBody0()->getUserIndex(), b = m.getBody1()->getUserIndex();
  if (m.getNumContacts() == 0) return {a, b, -2, -2, -2, -2};
  const btManifoldPoint& p = m.getContactPoint(0);
  return {a, b, p.m_index0, p.m_index1, p.m_partId0, p.m_partId1};
}

// Bullet's world with one change: the contacts are solved in an order of their own (by the objects'
// indices), in one solve over all bodies, rather than in the order the broadphase found the pairs,
// island by island. That order depends on the broadphase's history, which a resumed run does not
// share with the uninterrupted one; this one depends on the bodies' state alone, so that a run
// resumed from a checkpoint takes the same path (docs/reliability.md).
class OrderedDynamicsWorld final : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;

 protected:
  void solveConstraints(btContactSolverInfo& info) override {
    btDispatcher* dispatcher = getDispatcher();
    const int n = dispatcher->getNumManifolds();
    btPersistentManifold** manifolds = n > 0 ? dispatcher->getInternalManifoldPointer() : nullptr;
    if (n > 0) {
      std::sort(manifolds, manifolds + n, [](const btPersistentManifold* x, const btPersistentManifold* y) {  // no buffer
        return manifold_key(*x) < manifold_key(*y);
      });
      for (int k = 0; k < n; ++k) manifolds[k]->m_index1a = k;  // the dispatcher releases by this index
    }
    btCollisionObjectArray& objects = getCollisionObjectArray();
    m_constraintSolver->prepareSolve(objects.size(), n);
    m_constraintSolver->solveGroup(objects.size() > 0 ? &objects[0] : nullptr, objects.size(), manifolds, n,
                                   m_constraints.size() > 0 ? &m_constraints[0] : nullptr, m_constraints.size(), info,
                                   m_debugDrawer, dispatcher);
    m_constraintSolver->allSolved(info, m_debugDrawer);
  }
};

// An object's state in a checkpoint: three transforms (world, interpolation, motion state), four
// velocities and the hit fraction
constexpr std::size_t object_values = 3 * 12 + 4 * 3 + 1;
void put_transform(std::vector<double>& out, const btTransform& t) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.push_back(t.getBasis()[r][c]);
  for (int k = 0; k < 3; ++k) out.push_back(t.getOrigin()[k]);
}
btTransform get_transform(const double*& v) {
  btMatrix3x3 m(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]);
  btTransform t(m, btVector3(v[9], v[10], v[11]));
  v += 12;
  return t;
}
btVector3 get_vector(const double*& v) {
  btVector3 x(v[0], v[1], v[2]);
  v += 3;
  return x;
}
}  // namespace

BulletWorld::BulletWorld(const Vec3& gravity, bool planar, double slop)
    : config_(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher_(std::make_unique<btCollisionDispatcher>(config_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      solver_(std::make_unique<btSequentialImpulseConstraintSolver>()),
      world_(std::make_unique<OrderedDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(), config_.get())),
      planar_(planar) {
  world_->setGravity(bt(gravity));
  // Overlaps past `slop` are undone by the split impulse, which moves the bodies apart without giving
  // them velocity. Bullet's default does so only past 0.04 m, a threshold for bodies of metres: below it
  // the overlap is pushed apart with velocity (Baumgarte, 0.2 of it per step), 0.4 m/s from 1 mm in a
  // step of 0.5 ms. In the 2D flood a block jammed among the debris took 1393 N from its contacts in one
  // step, and the run stopped with 28 % energy (docs/stability.md). A resting contact overlaps by less
  // than the slop and keeps Bullet's velocity correction (the obstacle's contact test holds its load
  // within 1e-4 of the weight).
  world_->getSolverInfo().m_splitImpulse = true;
  world_->getSolverInfo().m_splitImpulsePenetrationThreshold = -slop;
  btGImpactCollisionAlgorithm::registerAlgorithm(dispatcher_.get());  // mesh bodies (GImpact shapes)
}

BulletWorld::~BulletWorld() {
  for (auto& c : constraints_) world_->removeConstraint(c.get());
  for (auto& b : bodies_) world_->removeRigidBody(b.get());
  for (auto& b : statics_) world_->removeRigidBody(b.get());
}

int BulletWorld::add_static_box(const Vec3& centre, const Vec3& half, double friction, double restitution,
                                bool kinematic) {
  const int wall = add_static(std::make_unique<btBoxShape>(bt(half)), btTransform(btQuaternion::getIdentity(), bt(centre)),
                              friction, restitution);
  if (kinematic) {
    btRigidBody& body = *statics_[wall];
    body.setCollisionFlags(body.getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body.setActivationState(DISABLE_DEACTIVATION);
  }
  return wall;
}

int BulletWorld::add_obstacle(std::unique_ptr<btCollisionShape> shape, const RigidState& s, double friction,
                              double restitution) {
  const btQuaternion q(s.orientation.x(), s.orientation.y(), s.orientation.z(), s.orientation.w());
  return add_static(std::move(shape), btTransform(q, bt(s.position)), friction, restitution);
}

int BulletWorld::add_static(std::unique_ptr<btCollisionShape> shape, const btTransform& pose, double friction,
                            double restitution) {
  auto motion = std::make_unique<btDefaultMotionState>(pose);
  btRigidBody::btRigidBodyConstructionInfo info(0.0, motion.get(), shape.get(), btVector3(0, 0, 0));
  info.m_friction = friction;
  info.m_restitution = restitution;
  auto body = std::make_unique<btRigidBody>(info);
  body->setUserIndex(-1 - static_cast<int>(statics_.size()));  // statics: -1 - index; bodies: their index
  world_->addRigidBody(body.get());
  shapes_.push_back(std::move(shape));
  motions_.push_back(std::move(motion));
  statics_.push_back(std::move(body));
  return static_cast<int>(statics_.size()) - 1;
}

void BulletWorld::contact_forces(int obstacle, double dt, std::vector<Vec3>& by_body) const {
  by_body.assign(bodies_.size(), Vec3::Zero());
  const int tag = -1 - obstacle;
  const int n = dispatcher_->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* pm = dispatcher_->getManifoldByIndexInternal(m);
    const int a = pm->getBody0()->getUserIndex(), b = pm->getBody1()->getUserIndex();
    if (a != tag && b != tag) continue;
    const int other = a == tag ? b : a;
    if (other < 0) continue;  // another static object
    // The solver pushes body 0 along the normal on body 1 with the normal impulse and along the lateral
    // directions with the friction impulses; body 1 takes the opposite.
    btVector3 impulse(0, 0, 0);
    for (int c = 0; c < pm->getNumContacts(); ++c) {
      const btManifoldPoint& pt = pm->getContactPoint(c);
      impulse += pt.m_normalWorldOnB * pt.m_appliedImpulse + pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                 pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
    }
    by_body[other] += (a == tag ? 1.0 : -1.0) * eig(impulse) / dt;
  }
}

void BulletWorld::set_wall_pose(int wall, const Vec3& centre, const Quaternion& q, bool teleport) {
  // a kinematic body is moved through its motion state, which Bullet reads at the step; teleported, its
  // last pose is the new one too, so that Bullet sees no velocity
  const btTransform t(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(centre));
  statics_[wall]->getMotionState()->setWorldTransform(t);
  if (teleport) {
    statics_[wall]->setWorldTransform(t);
    statics_[wall]->setInterpolationWorldTransform(t);
  }
}

Vec3 BulletWorld::local_inertia(const btCollisionShape& shape, double mass) {
  btVector3 I(0, 0, 0);
  shape.calculateLocalInertia(mass, I);
  return eig(I);
}

int BulletWorld::add_body(std::unique_ptr<btCollisionShape> shape, double mass, const Vec3& inertia,
                          const RigidState& s, double friction, double restitution) {
  const btQuaternion q(s.orientation.x(), s.orientation.y(), s.orientation.z(), s.orientation.w());
  auto motion = std::make_unique<btDefaultMotionState>(btTransform(q, bt(s.position)));
  btRigidBody::btRigidBodyConstructionInfo info(mass, motion.get(), shape.get(), bt(inertia));
  info.m_friction = friction;
  info.m_restitution = restitution;
  info.m_linearDamping = 0;
  info.m_angularDamping = 0;
  auto body = std::make_unique<btRigidBody>(info);
  body->setActivationState(DISABLE_DEACTIVATION);
  body->setUserIndex(static_cast<int>(bodies_.size()));
  body->setLinearVelocity(bt(s.velocity));
  body->setAngularVelocity(bt(s.angular_velocity));
  if (planar_) {  // 2D: in the x-y plane, turning about z only
    body->setLinearFactor(btVector3(1, 1, 0));
    body->setAngularFactor(btVector3(0, 0, 1));
  }
  world_->addRigidBody(body.get());
  shapes_.push_back(std::move(shape));
  motions_.push_back(std::move(motion));
  bodies_.push_back(std::move(body));
  return static_cast<int>(bodies_.size()) - 1;
}

void BulletWorld::add_hinge(int body, const Vec3& pivot, const Vec3& axis) {
  auto hinge = std::make_unique<btHingeConstraint>(*bodies_[body], bt(pivot), bt(axis));
  world_->addConstraint(hinge.get(), true);
  constraints_.push_back(std::move(hinge));
}

void BulletWorld::add_fixed(int body) {
  btRigidBody& b = *bodies_[body];
  auto weld = std::make_unique<btFixedConstraint>(b, btTypedConstraint::getFixedBody(), btTransform::getIdentity(),
                                                 b.getCenterOfMassTransform());
  world_->addConstraint(weld.get(), true);
  constraints_.push_back(std::move(weld));
}

void BulletWorld::set_state(int body, const RigidState& s) {
  btRigidBody& b = *bodies_[body];
  const btTransform t(btQuaternion(s.orientation.x(), s.orientation.y(), s.orientation.z(), s.orientation.w()),
                      bt(s.position));
  b.setCenterOfMassTransform(t);
  b.getMotionState()->setWorldTransform(t);
  b.setInterpolationWorldTransform(t);
  b.setLinearVelocity(bt(s.velocity));
  b.setAngularVelocity(bt(s.angular_velocity));
  b.setInterpolationLinearVelocity(bt(s.velocity));
  b.setInterpolationAngularVelocity(bt(s.angular_velocity));
}

void BulletWorld::apply(int body, const Vec3& force, const Vec3& torque) {
  bodies_[body]->applyCentralForce(bt(force));
  bodies_[body]->applyTorque(bt(torque));
}

void BulletWorld::step(double dt) {
  world_->stepSimulation(dt, 0);  // one step of exactly dt: the body shares the fluid's clock
}

void BulletWorld::save(StateArchive& a) const {
  const btCollisionObjectArray& objects = world_->getCollisionObjectArray();
  std::vector<double> v;
  v.reserve(objects.size() * object_values);
  for (int k = 0; k < objects.size(); ++k) {
    const btRigidBody& b = *btRigidBody::upcast(objects[k]);
    btTransform motion = b.getWorldTransform();
    if (b.getMotionState()) b.getMotionState()->getWorldTransform(motion);
    put_transform(v, b.getWorldTransform());
    put_transform(v, b.getInterpolationWorldTransform());
    put_transform(v, motion);
    for (const btVector3& x : {b.getLinearVelocity(), b.getAngularVelocity(), b.getInterpolationLinearVelocity(),
                               b.getInterpolationAngularVelocity()})
      for (int c = 0; c < 3; ++c) v.push_back(x[c]);
    v.push_back(b.getHitFraction());
  }
  a.put("bullet/objects", std::move(v));
  // the manifolds that hold points: their objects and how many points, then the points' records
  std::vector<std::int64_t> manifolds;
  std::vector<btManifoldPoint> points;
  for (int m = 0; m < dispatcher_->getNumManifolds(); ++m) {
    const btPersistentManifold& pm = *dispatcher_->getManifoldByIndexInternal(m);
    if (pm.getNumContacts() == 0) continue;
    manifolds.insert(manifolds.end(), {pm.getBody0()->getUserIndex(), pm.getBody1()->getUserIndex(), pm.getNumContacts()});
    for (int c = 0; c < pm.getNumContacts(); ++c) {
      points.push_back(pm.getContactPoint(c));
      points.back().m_userPersistentData = nullptr;
    }
  }
  a.put_integers("bullet/manifolds", std::move(manifolds));
  a.put_bytes("bullet/contact_points", points.data(), points.size() * sizeof(btManifoldPoint));
}

void BulletWorld::restore(const StateArchive& a) {
  btCollisionObjectArray& objects = world_->getCollisionObjectArray();
  const auto& v = a.reals("bullet/objects");
  if (v.size() != static_cast<std::size_t>(objects.size()) * object_values)
    throw std::runtime_error("checkpoint: it holds " + std::to_string(v.size() / object_values) +
                             " Bullet objects, this scene's world has " + std::to_string(objects.size()));
  const double* x = v.data();
  for (int k = 0; k < objects.size(); ++k) {
    btRigidBody& b = *btRigidBody::upcast(objects[k]);
    b.setWorldTransform(get_transform(x));
    b.setInterpolationWorldTransform(get_transform(x));
    const btTransform motion = get_transform(x);
    if (b.getMotionState()) b.getMotionState()->setWorldTransform(motion);
    b.setLinearVelocity(get_vector(x));
    b.setAngularVelocity(get_vector(x));
    b.setInterpolationLinearVelocity(get_vector(x));
    b.setInterpolationAngularVelocity(get_vector(x));
    b.setHitFraction(*x++);
    b.updateInertiaTensor();  // the world-frame inverse inertia, which Bullet derives from the pose
  }
  const auto& saved = a.integers("bullet/manifolds");
  std::size_t count = 0;
  for (std::size_t k = 2; k < saved.size(); k += 3) count += static_cast<std::size_t>(saved[k]);
  std::vector<btManifoldPoint> points(count);
  a.get_bytes("bullet/contact_points", points.data(), count * sizeof(btManifoldPoint));
  // The manifolds, made by a collision pass at the restored poses; a pair the broadphase no longer
  // lists (its boxes parted in the last step) put back into its cache, as the uninterrupted run still
  // holds it.
  const auto object_of = [&](std::int64_t index) -> btCollisionObject* {  // bodies k, statics -1 - k
    return index >= 0 ? bodies_.at(static_cast<std::size_t>(index)).get()
                      : statics_.at(static_cast<std::size_t>(-1 - index)).get();
  };
  const std::size_t n_saved = saved.size() / 3;
  std::vector<const btPersistentManifold*> match(n_saved, nullptr);
  std::vector<std::size_t> first(n_saved);
  for (std::size_t m = 0, at = 0; m < n_saved; at += static_cast<std::size_t>(saved[3 * m + 2]), ++m) first[m] = at;
  const auto find_matches = [&] {
    std::vector<char> taken(static_cast<std::size_t>(dispatcher_->getNumManifolds()), 0);
    std::fill(match.begin(), match.end(), nullptr);
    for (int exact = 1; exact >= 0; --exact)  // the same parts first, then any manifold of the two
      for (std::size_t m = 0; m < n_saved; ++m) {
        if (match[m]) continue;
        const btManifoldPoint& p = points[first[m]];
        for (int k = 0; k < dispatcher_->getNumManifolds(); ++k) {
          const btPersistentManifold* pm = dispatcher_->getManifoldByIndexInternal(k);
          const auto key = manifold_key(*pm);
          if (taken[k] || key[0] != saved[3 * m] || key[1] != saved[3 * m + 1]) continue;
          if (exact && (key[2] != p.m_index0 || key[3] != p.m_index1 || key[4] != p.m_partId0 || key[5] != p.m_partId1)) continue;
          match[m] = pm, taken[k] = 1;
          break;
        }
      }
  };
  world_->performDiscreteCollisionDetection();
  find_matches();
  bool added = false;
  for (std::size_t m = 0; m < n_saved; ++m)
    if (!match[m]) {
      btBroadphaseProxy* p0 = object_of(saved[3 * m])->getBroadphaseHandle();
      btBroadphaseProxy* p1 = object_of(saved[3 * m + 1])->getBroadphaseHandle();
      if (!broadphase_->getOverlappingPairCache()->findPair(p0, p1)) {
        broadphase_->getOverlappingPairCache()->addOverlappingPair(p0, p1);
        added = true;
      }
    }
  if (added) {
    world_->performDiscreteCollisionDetection();
    find_matches();
  }
  // Every manifold as it was: the saved points, and none where the saved run had none.
  for (int k = 0; k < dispatcher_->getNumManifolds(); ++k) dispatcher_->getManifoldByIndexInternal(k)->clearManifold();
  for (std::size_t m = 0; m < n_saved; ++m) {
    if (!match[m]) continue;  // a pair Bullet no longer collides (a compound's child that parted)
    auto* pm = const_cast<btPersistentManifold*>(match[m]);
    for (std::int64_t c = 0; c < saved[3 * m + 2]; ++c) pm->addManifoldPoint(points[first[m] + static_cast<std::size_t>(c)]);
  }
}

RigidState BulletWorld::state(int body) const {
  const btRigidBody& b = *bodies_[body];
  const btTransform& t = b.getCenterOfMassTransform();
  const btQuaternion q = t.getRotation();
  RigidState s;
  s.position = eig(t.getOrigin());
  s.orientation = Quaternion(q.w(), q.x(), q.y(), q.z());
  s.velocity = eig(b.getLinearVelocity());
  s.angular_velocity = eig(b.getAngularVelocity());
  return s;
}

}  // namespace flotsam
