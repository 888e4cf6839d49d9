#include "passive_solid_coupling.hpp"

#include "parallel.hpp"

namespace flotsam {

template <int Dim>
void PassiveSolidCoupling<Dim>::add_wrench_stages(const FluidSolver<Dim>&) {
  run_.add_stage("passive_solid",
                 "Koshizuka-Oka: the solid particles' projected velocities made rigid (seed 000 eq. (2), with the "
                 "inertia tensor in 3D), the bodies moved, their particles placed",
                 [this] { move_solids(run_.clock.dt); });
}

template <int Dim>
void PassiveSolidCoupling<Dim>::move_solids(double dt) {
  RigidBodies<Dim>& bodies = *run_.bodies;
  const Particles<Dim>& p = run_.particles;
  // One pass over the particles: per-thread sums per body, added up in thread order (reproducible).
  const std::size_t nb = bodies.bodies().size();
  const int threads = flotsam::threads();
  partial_.assign(threads * nb, SolidMoments{});
  for_each_particle_by_thread(static_cast<std::ptrdiff_t>(p.size()), [&](std::ptrdiff_t i, int t) {
    if (p.kind[i] != ParticleKind::solid) return;
    const std::int32_t b = p.owner[i];
    partial_[t * nb + b].add(to3<Dim>(p.position[i]) - bodies.bodies()[b].state.position, to3<Dim>(p.velocity[i]));
  });
  for (std::size_t b = 0; b < nb; ++b) {
    if (bodies.bodies()[b].coupling != BodyCoupling::passive_solid) continue;
    SolidMoments m;
    for (int t = 0; t < threads; ++t) m += partial_[t * nb + b];
    move(bodies.coupled_body(b), m, dt);
  }
  bodies.place_particles(run_.particles);
}

template <int Dim>
void PassiveSolidCoupling<Dim>::move(RigidBody<Dim>& body, const SolidMoments& m, double dt) const {
  const Eigen::Matrix3d R = body.state.orientation.toRotationMatrix();
  const Eigen::Matrix3d inertia = R * body.particle_inertia * R.transpose();  // world frame, per particle mass
  const RigidMotion motion = rigid_motion(m, inertia, Dim == 2);
  const double particle_mass = body.mass / static_cast<double>(body.particles);
  // What the water did to the body over the step: its change of momentum less gravity's share.
  body.acceleration = (motion.velocity - body.state.velocity) / dt;
  body.angular_acceleration = (motion.angular_velocity - body.state.angular_velocity) / dt;
  body.force = body.mass * (body.acceleration - run_.bodies->gravity());
  body.torque = particle_mass * inertia * body.angular_acceleration;
  body.contact_force = body.contact_torque = Vec3::Zero();
  // Moved as the water is, with the velocity at the end of the step. What the body keeps is its angular
  // momentum: turned, an asymmetric body's inertia changes, and so does its angular velocity (keeping
  // omega instead would drop the gyroscopic term of Euler's equations: no torque-free precession).
  // The turn is by the angular velocity at mid-step (implicit midpoint, a few fixed-point passes:
  // second order; turning by the start's gave a precessing brick 1.5 % of its spin wrong after 0.5 s).
  const Vec3 angular_momentum = inertia * motion.angular_velocity;
  const Quaternion start = body.state.orientation;
  auto omega_at = [&](const Quaternion& q) {
    const Eigen::Matrix3d Rq = q.toRotationMatrix();
    return angular_velocity(angular_momentum, Rq * body.particle_inertia * Rq.transpose(), Dim == 2);
  };
  Vec3 omega_mid = motion.angular_velocity;
  for (int pass = 0; pass < (Dim == 2 ? 0 : 3); ++pass) omega_mid = omega_at(rotated(start, omega_mid, 0.5 * dt));
  body.state.velocity = motion.velocity;
  body.state.position += dt * motion.velocity;
  body.state.orientation = rotated(start, omega_mid, dt);
  body.state.angular_velocity = omega_at(body.state.orientation);
}

template class PassiveSolidCoupling<2>;
template class PassiveSolidCoupling<3>;

}  // namespace flotsam
