// The rigid bodies of a run, each with one of two couplings to the water:
//   Bullet (coupling bullet, strongly coupled, or bullet-explicit): the water's force on each body
//   particle is summed per body into a force and a torque about the centre of mass; Bullet integrates the
//   body over the step with that wrench, gravity and its contacts; the body particles are then placed
//   from the body's transform, with its rigid velocity and acceleration, for the next pressure solve.
//   Koshizuka-Oka (coupling koshizuka-oka, ISPH only): the body is filled with particles that the
//   projection solves as fluid of the body's density; their velocities are then made rigid
//   (passive_solid.hpp) and the body moved. Such a body meets walls and other bodies only through the
//   pressure of the particles between them; a run whose bodies are all of this kind has no Bullet world.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "bullet_world.hpp"
#include "coupling_model.hpp"
#include "neighbour_list.hpp"
#include "passive_solid.hpp"
#include "particles.hpp"
#include "body_shape.hpp"
#include "shape_spec.hpp"

namespace flotsam {

// A particle's vector in the bodies' three components (2D: z = 0), and back.
template <int Dim>
Vec3 to3(const Vec<Dim>& v) {
  Vec3 out = Vec3::Zero();
  for (int d = 0; d < Dim; ++d) out[d] = v[d];
  return out;
}
template <int Dim>
Vec<Dim> from3(const Vec3& v) {
  Vec<Dim> out;
  for (int d = 0; d < Dim; ++d) out[d] = v[d];
  return out;
}

struct RigidBodyInput {
  std::string name;
  ShapeSpec shape;  // a mesh's: loaded (closed, in the file's frame, scaled)
  CouplingModel coupling = CouplingModel::bullet;
  double density = 0, mass = 0;  // one of them > 0
  Vec3 position, velocity, angular_velocity;
  Quaternion orientation;
  double friction = 0.5, restitution = 0;
  // a hinge to the world with a torsional spring and a viscous damper (scene.hpp BodySpec::Joint)
  bool hinge = false;
  Vec3 hinge_pivot = Vec3::Zero(), hinge_axis = Vec3::UnitZ();
  double hinge_stiffness = 0, hinge_damping = 0;
  bool fixed = false;  // welded to the world where it starts
  // The structure the shape sits on, which the water does not touch (the pendulum of a sloshing
  // absorber): its mass (kg), its centre of mass in the shape's frame, and its inertia about that centre
  // along the shape's axes (2D: z only).
  double structure_mass = 0;
  Vec3 structure_centre = Vec3::Zero(), structure_inertia = Vec3::Zero();
  double held_until = 0;  // s: held where it starts until then (a stop block), its water settling
  // A fixed obstacle: a static Bullet shape and a wall of particles from one geometry; its wrench is
  // the water's force on it, its contact forces the bodies' (no mass, no motion).
  bool obstacle = false;
  // A Bullet body solved as fluid of its density in the ISPH projection (ParticleKind::rigid): the
  // projection's change of its particles' velocities is the water's force on it (body_inputs.cpp says
  // which bodies: free ones under ISPH).
  bool projected = false;
};

// A tank wall as Bullet's static slab outside the water's face: low (side 0) or high end of axis d, from
// the same geometry as the wall particles. Centre and half lengths (2D: over the depth along z).
template <int Dim>
std::pair<Vec3, Vec3> tank_wall_slab(int d, int side, const Vec<Dim>& origin, const Vec<Dim>& size, double depth, double dx);

template <int Dim>
struct RigidBody {
  RigidBodyInput input;
  BodyShape<Dim> shape;
  double mass = 0, volume = 0;
  Vec3 inertia = Vec3::Zero();  // principal moments about the centre of mass, body frame
  // Where the body frame sits in the shape's own frame (a mesh's file frame; identity for primitives):
  // x_file = shape_origin + shape_axes * x_body.
  Vec3 shape_origin = Vec3::Zero();
  Quaternion shape_axes = Quaternion::Identity();
  RigidState state;
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();  // the water's wrench of the last step (2D: times depth)
  // Of that wrench, the impulse of surface water running into the body (Isph::advance), which the next
  // step's pressure solve does not repeat: left out of a strongly coupled body's next first trial.
  Vec3 impact_force = Vec3::Zero(), impact_torque = Vec3::Zero();
  Vec3 contact_force = Vec3::Zero();                 // what Bullet's contacts exerted over the last step
  Vec3 contact_torque = Vec3::Zero();                // the same, torque about the centre of mass
  Vec3 joint_torque = Vec3::Zero();                  // the hinge's spring and damper over the last step
  std::vector<Vec3> contact_by_body;                 // an obstacle: each body's contact force on it, last step
  // The acceleration the pressure solve sees the body with (strong coupling: the converged one).
  Vec3 acceleration = Vec3::Zero(), angular_acceleration = Vec3::Zero();
  BodyCoupling coupling = BodyCoupling::strong_shell;
  bool filled() const { return flotsam::filled(coupling); }
  bool held = false;     // held where it started (input.held_until not yet reached)
  int bullet = -1;       // the body's index in the Bullet world (-1: passive); an obstacle's among its statics
  // Passive: the inertia of its particles per unit particle mass, body frame (passive_solid.hpp), and the
  // density they carry (the body's mass over its particles' volume).
  Eigen::Matrix3d particle_inertia = Eigen::Matrix3d::Zero();
  double solid_density = 0;
  std::size_t particles = 0;
};

template <int Dim>
class RigidBodies {
 public:
  // tank: inner lower corner and size (Dim components); walls[2 d], walls[2 d + 1] the low/high wall of axis d.
  // moving_tank: the tank's walls are kinematic in Bullet, moved by move_tank.
  RigidBodies(const std::vector<RigidBodyInput>& inputs, const Vec<Dim>& gravity, double depth, double dx,
              const Vec<Dim>& tank_origin, const Vec<Dim>& tank_size, const std::vector<bool>& walls,
              bool moving_tank = false);

  // Adds the body particles (support-deep below each surface) and removes the water they displace.
  void add_particles(Particles<Dim>& p, double support);
  // Water standing in container k, `depth` deep were the container upright: its lattice (on the inner
  // walls' spacing) where it stands, below the level that holds that much water. Returns the count.
  std::size_t fill_container(Particles<Dim>& p, std::size_t k, double depth, const Vec<Dim>& up) const;
  // Sums the water's force (`reaction`, per particle, given to body `reaction_owner`) into each body's
  // wrench about its centre of mass: per-thread partial sums, then a reduction in thread order. A water
  // particle's reaction is an impact's impulse, summed into the impact wrench as well.
  void gather_wrench(const Particles<Dim>& p, const std::vector<Vec<Dim>>& reaction,
                     const std::vector<std::int32_t>& reaction_owner);
  void step(double dt, double end_time);  // Bullet: wrench, gravity, contacts over dt, to end_time
  void place_particles(Particles<Dim>& p) const;  // pose, rigid velocity and acceleration
  // Water found more than dx/2 inside a body's shape, past its first particles (driven in faster than the
  // pressure could turn it), put back to that depth, its velocity into the body taken off; returns how
  // many particles. A container's walls are not looked at.
  std::size_t keep_water_out(Particles<Dim>& p, const NeighbourList<Dim>& nl);

  // A checkpoint: each body's state and last wrench, accelerations and contacts, and the Bullet world
  // (BulletWorld::save). restore() into bodies built from the same scene, after the particles.
  void save(StateArchive& a) const;
  void restore(const StateArchive& a);

  bool has_bullet() const { return world_ != nullptr; }  // some body is coupled through Bullet
  // A moving tank's pose at the end of the coming Bullet step: x = c + d + R (X - c); teleport: put there
  // at once (the start), not moved there over the step.
  void move_tank(const Vec<Dim>& c, const Vec<Dim>& d, const Eigen::Matrix<double, Dim, Dim>& R, bool teleport = false);
  bool any(BodyCoupling c) const;  // some body takes that coupling
  // The accelerations that the last wrench (with the contacts the body is expected to keep, its joint,
  // or its hold) implies for body b.
  Vec3 implied_acceleration(std::size_t b) const;
  Vec3 implied_angular_acceleration(std::size_t b) const;
  // The accelerations the pressure solve sees body b with (a strong coupling's trial), then given to
  // the body particles by set_particle_accelerations.
  void set_acceleration(std::size_t b, const Vec3& a, const Vec3& alpha);
  void set_particle_accelerations(Particles<Dim>& p) const;

  const std::vector<RigidBody<Dim>>& bodies() const { return bodies_; }
  // For the coupling that moves body b or gives it the water's wrench (src/models/couplings/).
  RigidBody<Dim>& coupled_body(std::size_t b) { return bodies_[b]; }
  const Vec3& gravity() const { return gravity_; }
  // Mechanical energy of body b (J; 2D: of its depth): kinetic, of translation and rotation, gravity's
  // potential -m g . x, and its hinge spring's; 0 for an obstacle.
  double energy(std::size_t b) const;
  // The work the contacts did on all the Bullet bodies since the start (J; 2D: of the depth), from each
  // step's contact force and torque at the step's mean velocities. Contacts between bodies and with fixed
  // walls only take energy: a positive total is the contact solver's (a moving tank's walls do work).
  double contact_work() const { return contact_work_; }

 private:
  std::vector<RigidBody<Dim>> bodies_;
  std::vector<RigidState> previous_;
  std::unique_ptr<BulletWorld> world_;
  Vec3 gravity_;
  double depth_, dx_;
  // per thread x body, reduced in thread order: the wrench, and the impacts' part of it
  std::vector<Vec3> partial_force_, partial_torque_, partial_impact_force_, partial_impact_torque_;
  std::vector<std::pair<int, Vec3>> tank_walls_;     // Bullet's index and rest centre of each tank wall
  std::vector<std::size_t> of_bullet_;               // Bullet's body index -> the body's index here
  std::vector<Vec3> scratch_contacts_;               // per Bullet body
  std::vector<std::uint8_t> suspect_;                // per particle: water keep_water_out measures
  double contact_work_ = 0;
};

}  // namespace flotsam
