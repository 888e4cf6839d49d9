#include "bullet_world.hpp"

#include <BulletCollision/Gimpact/btGImpactCollisionAlgorithm.h>
#include <btBulletDynamicsCommon.h>

namespace flotsam {

namespace {
btVector3 bt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

BulletWorld::BulletWorld(const Vec3& gravity, bool planar, double slop)
    : config_(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher_(std::make_unique<btCollisionDispatcher>(config_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      solver_(std::make_unique<btSequentialImpulseConstraintSolver>()),
      world_(std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(), config_.get())),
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
