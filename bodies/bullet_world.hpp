// The Bullet engine's world: static tank walls and the rigid bodies, stepped with the SPH time step.
// Bullet integrates the 6-DOF motion under gravity, the fluid wrench applied before each step, and its
// contacts (body-body, body-wall). No sleeping, no damping; collision margins scaled to the spacing.
#pragma once
#include <array>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "state_archive.hpp"

class btDefaultCollisionConfiguration;
class btCollisionDispatcher;
class btBroadphaseInterface;
class btSequentialImpulseConstraintSolver;
class btDiscreteDynamicsWorld;
class btCollisionShape;
class btRigidBody;
class btDefaultMotionState;
class btTypedConstraint;
class btTransform;

namespace flotsam {

using Vec3 = Eigen::Vector3d;
using Quaternion = Eigen::Quaterniond;

struct RigidState {
  Vec3 position, velocity, angular_velocity;
  Quaternion orientation;
};

class BulletWorld {
 public:
  // slop: overlaps deeper than this (m) are undone by the split impulse, without velocity
  BulletWorld(const Vec3& gravity, bool planar, double slop);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  // A tank wall. kinematic: it moves with the tank (set_wall_pose before each step; Bullet takes its
  // velocity from the change of pose over the step). Returns the wall's index.
  int add_static_box(const Vec3& centre, const Vec3& half, double friction, double restitution, bool kinematic = false);
  void set_wall_pose(int wall, const Vec3& centre, const Quaternion& orientation, bool teleport = false);
  // A fixed obstacle of any shape, standing at `pose` (velocities ignored). Returns its index among the
  // static objects (as add_static_box's). The shape is owned by the world from here on.
  int add_obstacle(std::unique_ptr<btCollisionShape> shape, const RigidState& pose, double friction, double restitution);
  // The force the bodies' contacts put on static object `obstacle` over the last step of dt, per body
  // (by_body[k]: body k's, resized to the bodies' count): the solver's normal and friction impulses
  // over dt.
  void contact_forces(int obstacle, double dt, std::vector<Vec3>& by_body) const;
  // Returns the body's index. The shape is owned by the world from here on.
  int add_body(std::unique_ptr<btCollisionShape> shape, double mass, const Vec3& inertia, const RigidState& start,
               double friction, double restitution);
  // A hinge of the body to the world through `pivot` about `axis` (both in the body's frame, about its
  // centre of mass).
  void add_hinge(int body, const Vec3& pivot, const Vec3& axis);
  // The body welded to the world where it stands now.
  void add_fixed(int body);
  // The body put at this state at once (a body held by a stop: after each step, back where it is held).
  void set_state(int body, const RigidState& s);
  // Principal inertia (diagonal, body frame) of a shape of this mass, from Bullet's formulas.
  static Vec3 local_inertia(const btCollisionShape& shape, double mass);

  void apply(int body, const Vec3& force, const Vec3& torque);  // cleared by the next step
  // A checkpoint, between two steps: every object's pose (the whole rotation matrix, not a quaternion),
  // velocities and interpolation state, and the contact manifolds' points, whose impulses warm-start
  // the next solve. restore() into a world built alike (the same bodies and walls, added in the same
  // order): the manifolds are made by a collision pass at the restored poses, then given the saved
  // points.
  void save(StateArchive& a) const;
  void restore(const StateArchive& a);
  void step(double dt);
  RigidState state(int body) const;

 private:
  int add_static(std::unique_ptr<btCollisionShape> shape, const btTransform& pose, double friction, double restitution);

  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btDefaultMotionState>> motions_;
  std::vector<std::unique_ptr<btRigidBody>> statics_, bodies_;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints_;
  bool planar_;
};

}  // namespace flotsam
