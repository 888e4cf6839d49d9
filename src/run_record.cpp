#include "run_record.hpp"

#include "probes.hpp"
#include "scene_vec.hpp"

namespace flotsam {

// Where each probe reads: its point, or the obstacle (and body) whose force it reads.
template <int Dim>
RunRecord<Dim>::RunRecord(const Scene& scene, const Particles<Dim>& p, const Kernel<Dim>& kernel,
                          const RigidBodies<Dim>* bodies, const TankMotion<Dim>& motion, const Vec<Dim>& up)
    : scene_(scene), p_(p), kernel_(kernel), bodies_(bodies), motion_(motion), up_(up) {
  std::size_t columns = 0;
  for (const auto& probe : scene.probes) {
    const bool force = probe.reads_force();
    points_.push_back(force ? Vec<Dim>::Zero() : to_vec<Dim>(probe.position));
    const auto index = [](const std::vector<BodySpec>& list, const std::string& name) {
      for (std::size_t k = 0; k < list.size(); ++k)
        if (list[k].name == name) return static_cast<int>(k);
      return -1;
    };
    obstacle_.push_back(force ? static_cast<int>(scene.bodies.size()) + index(scene.obstacles, probe.obstacle) : -1);
    body_.push_back(probe.body.empty() ? -1 : index(scene.bodies, probe.body));
    columns += force ? 3 : 1;
  }
  values_.resize(columns);
}

template <int Dim>
void RunRecord<Dim>::declare(Output& out, const std::vector<ValidationResult>& validation, bool coupling) const {
  std::vector<Output::ProbeAttributes> probes;
  for (const auto& probe : scene_.probes)
    probes.push_back({probe.name, name(probe.kind), probe.reads_force() ? "N" : probe.kind == ProbeKind::pressure ? "Pa" : "m",
                      probe.reads_force() ? 3u : 1u});
  out.declare_probes(probes);
  out.declare_validation(validation);
  if (coupling) out.declare_coupling();
  if (!bodies_) return;
  const auto describe = [](const BodySpec& spec) { return flotsam::describe(spec.shape, Dim); };
  std::vector<std::pair<std::string, std::string>> obstacles;
  for (const auto& o : scene_.obstacles) obstacles.emplace_back(o.name, describe(o));
  out.declare_obstacles(obstacles, static_cast<int>(scene_.bodies.size()));
  std::vector<Output::BodyAttributes> attributes;
  for (std::size_t k = 0; k < scene_.bodies.size(); ++k) {  // the obstacles after them
    const auto& b = bodies_->bodies()[k];
    const auto& spec = scene_.bodies[k];
    const std::string shape = describe(spec);
    // a passive solid's inertia is its particles' (per unit particle mass times the particle's mass)
    const Eigen::Matrix3d inertia = b.coupling == BodyCoupling::passive_solid ? Eigen::Matrix3d(b.particle_inertia * (b.mass / b.particles))
                                                                                 : Eigen::Matrix3d(b.inertia.asDiagonal());
    attributes.push_back({b.input.name, shape, name(b.input.coupling), b.mass, b.volume,
                          {inertia(0, 0), inertia(0, 1), inertia(0, 2), inertia(1, 0), inertia(1, 1), inertia(1, 2),
                           inertia(2, 0), inertia(2, 1), inertia(2, 2)},
                          {b.shape_origin.x(), b.shape_origin.y(), b.shape_origin.z()},
                          {b.shape_axes.w(), b.shape_axes.x(), b.shape_axes.y(), b.shape_axes.z()}});
  }
  out.declare_bodies(attributes);
}

template <int Dim>
void RunRecord<Dim>::record_bodies(double t, Output& out) {
  rows_.resize(scene_.bodies.size());
  for (std::size_t b = 0; b < rows_.size(); ++b) {
    const auto& body = bodies_->bodies()[b];
    auto& row = rows_[b];
    const auto copy = [](const Vec3& v, std::array<double, 3>& out) { out = {v.x(), v.y(), v.z()}; };
    copy(body.state.position, row.position);
    copy(body.state.velocity, row.velocity);
    copy(body.state.angular_velocity, row.angular_velocity);
    copy(body.force, row.force);
    copy(body.torque, row.torque);
    copy(body.contact_force, row.contact_force);
    const auto& q = body.state.orientation;
    row.orientation = {q.w(), q.x(), q.y(), q.z()};
  }
  out.record_bodies(t, rows_);
}

template <int Dim>
void RunRecord<Dim>::sample_probes(double t, Output* out) {
  // Probes are the tank's instruments: in a moving tank they move and turn with it.
  const auto frame = motion_.frame(t);
  const Vec<Dim> up = frame.R * up_;
  double* value = values_.data();
  for (std::size_t q = 0; q < points_.size(); ++q) {
    const Probe& probe = scene_.probes[q];
    if (obstacle_[q] >= 0) {  // an obstacle's force, as the last step's coupling summed it (N)
      const auto& obstacle = bodies_->bodies()[obstacle_[q]];
      const Vec3 f = probe.kind == ProbeKind::force ? obstacle.force
                     : body_[q] < 0 ? obstacle.contact_force
                     : obstacle.contact_by_body.empty() ? Vec3::Zero()
                                                        : obstacle.contact_by_body[body_[q]];
      for (int k = 0; k < 3; ++k) *value++ = f[k];
      continue;
    }
    const Vec<Dim> x = frame.to_world(points_[q]);
    *value++ = probe.kind == ProbeKind::water_level ? probe_water_level(p_, kernel_, x, up, scratch_)
               : probe.to.empty()          ? probe_pressure(p_, kernel_, x)
                                           : probe_pressure_over(p_, kernel_, x, frame.to_world(to_vec<Dim>(probe.to)),
                                                                 scene_.fluid.spacing);
  }
  if (out) out->record_probes(t, values_);
}

template class RunRecord<2>;
template class RunRecord<3>;

}  // namespace flotsam
