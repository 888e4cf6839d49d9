#include "projected_coupling.hpp"

#include "parallel.hpp"

namespace flotsam {

template <int Dim>
void ProjectedCoupling<Dim>::add_wrench_stages(const FluidSolver<Dim>&) {
  run_.add_stage("projected_wrench", "the projection's change of the rigid particles' velocities beyond gravity, summed per body",
                 [this] { gather_wrench(run_.clock.dt); });
}

template <int Dim>
void ProjectedCoupling<Dim>::gather_wrench(double dt) {
  RigidBodies<Dim>& bodies = *run_.bodies;
  const Particles<Dim>& p = run_.particles;
  const std::size_t nb = bodies.bodies().size();
  const int threads = flotsam::threads();
  for (auto* partial : {&partial_force_, &partial_torque_}) partial->assign(threads * nb, Vec3::Zero());
  const double inv_dt = 1.0 / dt;
  const Vec3 g = bodies.gravity();
  for_each_particle_by_thread(static_cast<std::ptrdiff_t>(p.size()), [&](std::ptrdiff_t i, int t) {
    if (p.kind[i] != ParticleKind::rigid) return;
    const std::int32_t b = p.owner[i];
    const RigidState& s = bodies.bodies()[b].state;  // at the start of the step: Bullet has not stepped yet
    const Vec3 r = s.orientation * to3<Dim>(p.local_of(i));
    const Vec3 a = (to3<Dim>(p.velocity[i]) - s.velocity - s.angular_velocity.cross(r)) * inv_dt - g;
    partial_force_[t * nb + b] += a;
    partial_torque_[t * nb + b] += r.cross(a);
  });
  for (std::size_t b = 0; b < nb; ++b) {
    if (bodies.bodies()[b].coupling != BodyCoupling::projected) continue;
    RigidBody<Dim>& body = bodies.coupled_body(b);
    Vec3 f = Vec3::Zero(), tq = Vec3::Zero();
    for (int t = 0; t < threads; ++t) f += partial_force_[t * nb + b], tq += partial_torque_[t * nb + b];
    const double m = body.mass / static_cast<double>(body.particles);
    body.force = m * f, body.torque = m * tq;
    body.impact_force = body.impact_torque = Vec3::Zero();
  }
}

template class ProjectedCoupling<2>;
template class ProjectedCoupling<3>;

}  // namespace flotsam
