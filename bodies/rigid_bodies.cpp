#include "rigid_bodies.hpp"
#include "parallel.hpp"

#include "triangle_mesh.hpp"

#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include "sph.hpp"

namespace flotsam {

namespace {
BodyCoupling resolved_coupling(const RigidBodyInput& in) {
  if (in.obstacle) return BodyCoupling::obstacle;
  if (in.coupling == CouplingModel::koshizuka_oka) return BodyCoupling::passive_solid;
  if (in.projected) return BodyCoupling::projected;
  return in.coupling == CouplingModel::bullet_explicit ? BodyCoupling::explicit_shell : BodyCoupling::strong_shell;
}
ParticleKind particle_kind(BodyCoupling c) {
  return c == BodyCoupling::passive_solid ? ParticleKind::solid : c == BodyCoupling::projected ? ParticleKind::rigid : ParticleKind::boundary;
}
// A hinged body's turn about its axis from orientation 0: the twist of its quaternion.
template <int Dim>
double hinge_angle(const RigidBody<Dim>& b) {
  const Quaternion& q = b.state.orientation;
  return 2 * std::atan2(q.vec().dot(b.input.hinge_axis), q.w());
}

template <int Dim>
Eigen::Matrix3d world_inertia(const RigidBody<Dim>& b) {
  const Eigen::Matrix3d R = b.state.orientation.toRotationMatrix();
  return R * b.inertia.asDiagonal() * R.transpose();
}

// The water's torque less the gyroscopic term of Euler's equations, I alpha = T - omega x I omega
// (world frame); in 2D omega is along the axis of I and the term vanishes.
template <int Dim>
Vec3 fluid_torque(const RigidBody<Dim>& b, const Vec3& torque) {
  const Vec3& w = b.state.angular_velocity;
  return torque - w.cross(world_inertia(b) * w);
}

// What a contact is expected to hold over the step: along the direction it pushed in the last step,
// whatever of the other loads presses into it, and nothing that pulls away from it (a contact does
// not hold a body down). At rest it balances the loads exactly; an impact's impulse is not carried
// into the next step. (Carrying the last step's contact, clipped to the loads' size, let a pressure
// spike that pressed a plank onto the floor accelerate it at 1400 m/s^2 into the floor in the
// prediction, and the strong coupling did not converge.)
Vec3 held(const Vec3& contact, const Vec3& other) {
  // Bullet's integration leaves a free body a contact of round-off size, whose direction means nothing
  const double c = contact.norm();
  if (c <= 1e-6 * other.norm()) return Vec3::Zero();
  const Vec3 n = contact / c;
  return n * std::max(0.0, -other.dot(n));
}

// A hinged body turns about its axis through the pivot only: its angular acceleration is the loads'
// moment about the axis (the hinge's reaction has none) over the inertia about it, and its centre
// follows on its arm. (Clipped as a contact, the hinge's reaction, the weight's size at the arm's
// length from the centre, was lost, and the strong coupling of the absorber diverged.)
template <int Dim>
Vec3 hinged_angular_acceleration(const RigidBody<Dim>& b, const Vec3& gravity, const Vec3& force, const Vec3& torque) {
  const Vec3& a = b.input.hinge_axis;
  const Vec3 r = b.state.position - b.input.hinge_pivot;
  const Eigen::Matrix3d I_pivot = world_inertia(b) + b.mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  const Vec3 moment = fluid_torque(b, torque) + r.cross(force + b.mass * gravity) + b.joint_torque;
  return a * (a.dot(moment) / a.dot(I_pivot * a));
}

// The body's acceleration under the water's wrench (force, torque), gravity and the contacts it is
// expected to keep.
template <int Dim>
Vec3 predicted_acceleration(const RigidBody<Dim>& b, const Vec3& gravity, const Vec3& force, const Vec3& torque) {
  if (b.held || b.input.fixed || b.input.obstacle) return Vec3::Zero();
  if (b.input.hinge) {
    const Vec3 r = b.state.position - b.input.hinge_pivot;
    const Vec3& w = b.state.angular_velocity;
    return hinged_angular_acceleration(b, gravity, force, torque).cross(r) + w.cross(w.cross(r));
  }
  const Vec3 loads = force + b.mass * gravity;
  return (loads + held(b.contact_force, loads)) / b.mass;
}

template <int Dim>
Vec3 predicted_angular_acceleration(const RigidBody<Dim>& b, const Vec3& gravity, const Vec3& force, const Vec3& torque) {
  if (b.held || b.input.fixed || b.input.obstacle) return Vec3::Zero();
  if (b.input.hinge) return hinged_angular_acceleration(b, gravity, force, torque);
  const Vec3 t = fluid_torque(b, torque);
  const Vec3 total = t + held(b.contact_torque, t) + b.joint_torque;  // the hinge's spring is a known load
  if (Dim == 2) return Vec3(0, 0, total.z() / b.inertia.z());
  return world_inertia(b).ldlt().solve(total);
}

// A shape's mass, centre of mass (shape frame) and principal inertia, with the structure it carries: the
// shape's pieces (shapes/shape.hpp) and the structure, by parallel axes.
struct MassProperties {
  double mass = 0;
  Vec3 centre = Vec3::Zero(), inertia = Vec3::Zero();
};

template <int Dim>
MassProperties mass_properties(const BodyShape<Dim>& shape, const RigidBodyInput& in, double depth, double margin) {
  const double density = in.mass > 0 ? in.mass / shape.volume(depth) : in.density;
  std::vector<MassPiece> pieces = shape.shape->mass_pieces(density, depth, margin);
  if (in.structure_mass > 0) pieces.push_back({in.structure_mass, in.structure_centre, in.structure_inertia});
  MassProperties out;
  for (const auto& [m, c, I] : pieces) out.mass += m, out.centre += m * c;
  out.centre /= out.mass;
  // parallel axes: about the common centre the tensor stays diagonal, as the structure's centre lies on
  // an axis of the shape's symmetry (the scene checks it in 3D)
  Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();
  for (const auto& [m, c, I] : pieces) {
    const Vec3 r = c - out.centre;
    tensor += Eigen::Matrix3d(I.asDiagonal()) + m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  out.inertia = tensor.diagonal();
  return out;
}

// Acceleration of the body's point at r from its centre: A + alpha x r + omega x (omega x r).
template <int Dim>
Vec3 point_acceleration(const RigidBody<Dim>& b, const Vec3& r) {
  const Vec3& w = b.state.angular_velocity;
  return b.acceleration + b.angular_acceleration.cross(r) + w.cross(w.cross(r));
}
}  // namespace

template <int Dim>
std::pair<Vec3, Vec3> tank_wall_slab(int d, int side, const Vec<Dim>& origin, const Vec<Dim>& size, double depth, double dx) {
  Vec3 half = Vec3::Zero(), centre = Vec3::Zero();
  const double thick = std::max(0.5 * size.maxCoeff(), 10 * dx);
  for (int e = 0; e < 3; ++e) {
    const double lo = e < Dim ? origin[e] : -0.5 * depth, len = e < Dim ? size[e] : depth;
    half[e] = 0.5 * len + thick;  // overlapping at the corners
    centre[e] = lo + 0.5 * len;
  }
  half[d] = 0.5 * thick;
  centre[d] = side == 0 ? origin[d] - 0.5 * thick : origin[d] + size[d] + 0.5 * thick;
  return {centre, half};
}
template std::pair<Vec3, Vec3> tank_wall_slab<2>(int, int, const Vec<2>&, const Vec<2>&, double, double);
template std::pair<Vec3, Vec3> tank_wall_slab<3>(int, int, const Vec<3>&, const Vec<3>&, double, double);

template <int Dim>
RigidBodies<Dim>::RigidBodies(const std::vector<RigidBodyInput>& inputs, const Vec<Dim>& gravity, double depth,
                              double dx, const Vec<Dim>& origin, const Vec<Dim>& size, const std::vector<bool>& walls,
                              bool moving_tank)
    : gravity_(to3<Dim>(gravity)), depth_(depth), dx_(dx) {
  const bool bullet = std::any_of(inputs.begin(), inputs.end(), [](const auto& in) { return in.coupling != CouplingModel::koshizuka_oka; });
  if (bullet) world_ = std::make_unique<BulletWorld>(gravity_, Dim == 2, 0.01 * dx);
  const double margin = 0.1 * dx;
  for (int d = 0; d < Dim && world_; ++d)
    for (int side = 0; side < 2; ++side) {
      if (!walls[2 * d + side]) continue;
      const auto [centre, half] = tank_wall_slab<Dim>(d, side, origin, size, depth, dx);
      // A contact's friction and restitution are the products of both sides' (Bullet's rule): the walls
      // carry 1 and 1, so that a body's own values apply against them.
      tank_walls_.emplace_back(world_->add_static_box(centre, half, 1.0, 1.0, moving_tank), centre);
    }
  for (const auto& in : inputs) {
    RigidBody<Dim> b;
    b.input = in;
    b.state = {in.position, in.velocity, in.angular_velocity, in.orientation};
    if (const auto* spec = std::get_if<MeshSpec>(&in.shape)) {
      if constexpr (Dim == 2) throw std::logic_error("a mesh is a 3D shape");
      else {
        // Volume integrals of the mesh; the body frame on its centroid and principal axes.
        const MeshMassProperties mp = spec->mesh->mass_properties();
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(mp.inertia);
        Eigen::Matrix3d axes = principal.eigenvectors();
        if (axes.determinant() < 0) axes.col(2) *= -1;  // a rotation, not a reflection
        auto mesh = std::make_shared<TriangleMesh>(*spec->mesh);
        mesh->to_frame(mp.centroid, axes);
        b.shape.shape = std::make_shared<MeshShape>(std::move(mesh));
        b.volume = mp.volume;
        b.mass = in.mass > 0 ? in.mass : in.density * b.volume;
        b.inertia = principal.eigenvalues() * (b.mass / b.volume);
        b.shape_origin = mp.centroid;
        b.shape_axes = Quaternion(axes);
        b.state.position = in.position + in.orientation * mp.centroid;
        b.state.orientation = (in.orientation * b.shape_axes).normalized();
      }
    } else {
      b.shape.shape = make_shape<Dim>(in.shape);
      b.volume = b.shape.volume(depth);
    }
    if (!std::holds_alternative<MeshSpec>(in.shape) && !in.obstacle) {  // an obstacle has no mass: it is placed by its shape's centre
      const MassProperties mp = mass_properties(b.shape, in, depth, margin);
      b.mass = mp.mass;
      b.inertia = mp.inertia;
      for (int d = 0; d < Dim; ++d) b.shape.centre_of_mass[d] = mp.centre[d];
      b.state.position = in.position + in.orientation * mp.centre;  // the scene places the shape's centre
    }
    b.coupling = resolved_coupling(in);
    b.held = in.held_until > 0;
    if (in.obstacle) {
      b.bullet = world_->add_obstacle(b.shape.bullet_shape(depth, margin), b.state, in.friction, in.restitution);
    } else if (b.coupling != BodyCoupling::passive_solid) {
      of_bullet_.push_back(bodies_.size());
      b.bullet = world_->add_body(b.shape.bullet_shape(depth, margin), b.mass, b.inertia, b.state, in.friction, in.restitution);
      if (in.hinge) {  // the pivot and axis in the body's frame
        const Quaternion qi = b.state.orientation.conjugate();
        world_->add_hinge(b.bullet, qi * (in.hinge_pivot - b.state.position), qi * in.hinge_axis);
      }
      if (in.fixed) world_->add_fixed(b.bullet);
    }  // a passive body's inertia is its particles' (add_particles)
    bodies_.push_back(std::move(b));
  }
  previous_.resize(bodies_.size());
}

template <int Dim>
void RigidBodies<Dim>::add_particles(Particles<Dim>& p, double support) {
  // The body's particles, in the body frame, then the water inside the body or closer than dx/2 to one
  // of its particles makes way: the water around a body keeps its lattice right up to the surface, so no
  // ring of missing particles (which would read as a free surface) opens around it.
  std::vector<std::vector<Vec<Dim>>> samples(bodies_.size()), normals(bodies_.size());
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    auto& b = bodies_[k];
    // a passive solid is fluid to the projection all through: filled, not a shell
    sample_body(b.shape, dx_, b.filled() ? std::numeric_limits<double>::infinity() : support, samples[k], normals[k]);
    if (!b.filled()) continue;
    if (b.coupling == BodyCoupling::projected) {
      // Bullet's: its centre and inertia are the shape's, and its particles carry the body's density, so
      // that its force, (M / N) sum of their accelerations, is the gradient's integral over the shape's
      // volume, not the particles' (which may be larger: docs/methods.md).
      b.solid_density = b.mass / b.volume;
      continue;
    }
    // Its centre is its particles' centroid (where the rigid projection's angular momentum is taken);
    // its inertia and density are its particles'.
    Vec<Dim> centroid = Vec<Dim>::Zero();
    for (const auto& q : samples[k]) centroid += q;
    centroid /= static_cast<double>(samples[k].size());
    std::vector<Vec3> q3;
    for (auto& q : samples[k]) q -= centroid, q3.push_back(to3<Dim>(q));
    b.state.position += b.state.orientation * to3<Dim>(centroid);
    b.shape.centre_of_mass += centroid;
    b.particle_inertia = particle_inertia(q3);
    const double particle_mass = b.mass / static_cast<double>(samples[k].size());
    b.inertia = b.particle_inertia.diagonal() * particle_mass;
    b.solid_density = particle_mass / (std::pow(dx_, Dim) * (Dim == 2 ? depth_ : 1.0));
  }
  p.retain([&](std::size_t i) {
    if (p.kind[i] != ParticleKind::water) return true;
    for (std::size_t k = 0; k < bodies_.size(); ++k) {
      const auto& b = bodies_[k];
      const Vec<Dim> q = from3<Dim>(b.state.orientation.conjugate() * (to3<Dim>(p.position[i]) - b.state.position));
      if (((q - b.shape.bounding_centre()).cwiseAbs() - b.shape.bounding_half()).maxCoeff() > dx_) continue;  // far outside: skip the distance
      const double sd = b.shape.signed_distance(q);
      if (sd < 0) return false;
      if (sd < dx_)
        for (const auto& s : samples[k])
          if ((s - q).squaredNorm() < 0.25 * dx_ * dx_) return false;
    }
    return true;
  });
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    for (std::size_t s = 0; s < samples[k].size(); ++s) {
      p.add(Vec<Dim>::Zero(), particle_kind(bodies_[k].coupling));
      p.material_density.back() = bodies_[k].solid_density;  // 0 for a Bullet body: the water's, set later
      p.owner.back() = static_cast<std::int32_t>(k);
      p.set_local(p.size() - 1, samples[k][s], normals[k][s]);
    }
    bodies_[k].particles = samples[k].size();
  }
  place_particles(p);
}

template <int Dim>
std::size_t RigidBodies<Dim>::fill_container(Particles<Dim>& p, std::size_t k, double depth, const Vec<Dim>& up) const {
  const RigidBody<Dim>& b = bodies_[k];
  const BodyShape<Dim>& shape = b.shape;
  const Vec<Dim>& cavity = dynamic_cast<const ContainerShape<Dim>&>(*shape.shape).inner_half();
  // The cavity's lattice, dx/2 from its inner faces, up to the rim (shape frame), and where it stands.
  constexpr int top = Dim - 1;
  Eigen::Matrix<int, Dim, 1> n;
  for (int d = 0; d < Dim; ++d) n[d] = std::max(1, static_cast<int>(std::floor(2 * cavity[d] / dx_ + 1e-9)));
  std::vector<Vec<Dim>> world;
  std::vector<double> height;
  Eigen::Matrix<int, Dim, 1> i = Eigen::Matrix<int, Dim, 1>::Zero();
  for (;;) {
    Vec<Dim> s;
    for (int d = 0; d < Dim; ++d) s[d] = (d == top ? 0.0 : -cavity[d]) + (i[d] + 0.5) * dx_;
    world.push_back(from3<Dim>(b.state.position + b.state.orientation * to3<Dim>(Vec<Dim>(s - shape.centre_of_mass))));
    height.push_back(world.back().dot(up));
    int d = 0;
    while (d < Dim && ++i[d] >= n[d]) i[d++] = 0;
    if (d == Dim) break;
  }
  // As many particles as the upright container holds at that depth: the lowest ones where it stands,
  // which is the water below a level surface.
  std::size_t count = 1;
  for (int d = 0; d < top; ++d) count *= static_cast<std::size_t>(n[d]);
  count *= static_cast<std::size_t>(std::max(0L, std::lround(depth / dx_)));
  if (count > world.size())
    throw std::runtime_error(fmt::format("container '{}' holds {} m of water at most, not {} m", b.input.name,
                                         2 * cavity[top], depth));
  std::vector<std::size_t> order(world.size());
  for (std::size_t j = 0; j < order.size(); ++j) order[j] = j;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return height[a] < height[c]; });
  for (std::size_t j = 0; j < count; ++j) p.add(world[order[j]], ParticleKind::water);
  return count;
}

template <int Dim>
void RigidBodies<Dim>::gather_wrench(const Particles<Dim>& p, const std::vector<Vec<Dim>>& reaction,
                                     const std::vector<std::int32_t>& reaction_owner) {
  const std::size_t nb = bodies_.size();
  const int threads = flotsam::threads();
  for (auto* partial : {&partial_force_, &partial_torque_, &partial_impact_force_, &partial_impact_torque_})
    partial->assign(threads * nb, Vec3::Zero());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  for_each_particle_by_thread(n, [&](std::ptrdiff_t i, int t) {
    const std::int32_t b = reaction_owner[i];
    if (b < 0) return;
    const Vec3 f = to3<Dim>(reaction[i]);
    const Vec3 tq = (to3<Dim>(p.position[i]) - bodies_[b].state.position).cross(f);
    partial_force_[t * nb + b] += f;
    partial_torque_[t * nb + b] += tq;
    if (p.kind[i] == ParticleKind::water) partial_impact_force_[t * nb + b] += f, partial_impact_torque_[t * nb + b] += tq;
  });
  // 2D forces are per metre of depth
  const double scale = Dim == 2 ? depth_ : 1.0;
  for (std::size_t b = 0; b < nb; ++b) {
    if (bodies_[b].filled()) continue;  // its wrench is its particles' change (its coupling gathers it)
    Vec3 f = Vec3::Zero(), tq = Vec3::Zero(), fi = Vec3::Zero(), ti = Vec3::Zero();
    for (int t = 0; t < threads; ++t) {
      f += partial_force_[t * nb + b], tq += partial_torque_[t * nb + b];
      fi += partial_impact_force_[t * nb + b], ti += partial_impact_torque_[t * nb + b];
    }
    bodies_[b].force = scale * f, bodies_[b].torque = scale * tq;
    bodies_[b].impact_force = scale * fi, bodies_[b].impact_torque = scale * ti;
  }
}

template <int Dim>
void RigidBodies<Dim>::step(double dt, double end_time) {
  if (!world_) return;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    auto& body = bodies_[b];
    if (body.coupling == BodyCoupling::passive_solid || body.input.obstacle) continue;
    previous_[b] = body.state;
    body.held = end_time - dt < body.input.held_until - 1e-12 * dt;  // released in the step that passes it
    body.joint_torque = Vec3::Zero();
    if (body.input.hinge) {
      // The spring and the damper of the hinge, explicit over the step: -k angle - c angular velocity, the
      // angle the body's turn about the axis from orientation 0 (the twist of its quaternion).
      const Vec3& a = body.input.hinge_axis;
      body.joint_torque = -(body.input.hinge_stiffness * hinge_angle(body) + body.input.hinge_damping * body.state.angular_velocity.dot(a)) * a;
    }
    if (!body.held) world_->apply(body.bullet, body.force, body.torque + body.joint_torque);
  }
  world_->step(dt);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    auto& body = bodies_[b];
    if (body.coupling == BodyCoupling::passive_solid) continue;
    if (body.input.obstacle) {  // what the bodies' contacts put on it
      world_->contact_forces(body.bullet, dt, scratch_contacts_);
      body.contact_by_body.assign(bodies_.size(), Vec3::Zero());
      body.contact_force = Vec3::Zero();
      for (std::size_t k = 0; k < scratch_contacts_.size(); ++k) {
        body.contact_by_body[of_bullet_[k]] = scratch_contacts_[k];
        body.contact_force += scratch_contacts_[k];
      }
      continue;
    }
    if (body.held) world_->set_state(body.bullet, previous_[b]);  // the stop holds it: back where it was
    body.state = world_->state(body.bullet);
    body.acceleration = (body.state.velocity - previous_[b].velocity) / dt;
    // What is not the water's push or gravity was Bullet's contacts.
    body.contact_force = body.mass * (body.acceleration - gravity_) - body.force;
    body.angular_acceleration = (body.state.angular_velocity - previous_[b].angular_velocity) / dt;
    body.contact_torque = world_inertia(body) * body.angular_acceleration - fluid_torque(body, body.torque) - body.joint_torque;
    contact_work_ += 0.5 * dt * (body.contact_force.dot(body.state.velocity + previous_[b].velocity) +
                                 body.contact_torque.dot(body.state.angular_velocity + previous_[b].angular_velocity));
    // The next step's pressure solve sees the body with the contacts it is expected to keep, not with
    // an impact's impulse, which already stopped the body within this step (carried on, it threw a
    // landing circle back up). A strongly coupled body's first trial leaves out the surface water's
    // impact too; an explicitly coupled one keeps it, as its next solve does (docs/methods.md).
    const bool strong = body.coupling == BodyCoupling::strong_shell;
    const Vec3 force = strong ? Vec3(body.force - body.impact_force) : body.force;
    const Vec3 torque = strong ? Vec3(body.torque - body.impact_torque) : body.torque;
    body.acceleration = predicted_acceleration(body, gravity_, force, torque);
    body.angular_acceleration = predicted_angular_acceleration(body, gravity_, force, torque);
  }
}

template <int Dim>
void RigidBodies<Dim>::place_particles(Particles<Dim>& p) const {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  for_each_particle(n, [&](std::ptrdiff_t i) {
    const std::int32_t b = p.owner[i];
    if (b < 0) return;
    const RigidState& s = bodies_[b].state;
    const Vec3 r = s.orientation * to3<Dim>(p.local_of(i));
    p.normal[i] = from3<Dim>(s.orientation * to3<Dim>(p.local_normal_of(i)));  // outward: into the water
    p.position[i] = from3<Dim>(s.position + r);
    p.velocity[i] = from3<Dim>(s.velocity + s.angular_velocity.cross(r));
    p.acceleration[i] = from3<Dim>(point_acceleration(bodies_[b], r));
  });
}

template <int Dim>
std::size_t RigidBodies<Dim>::keep_water_out(Particles<Dim>& p, const NeighbourList<Dim>& nl) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  const double dx = dx_;
  // Water at x_i - x_j = xij to look at against body particle j: nearer than a spacing and past the
  // surface j's normal gives (water at rest stands a spacing off a face's particles, dx/2 outside).
  auto near_body = [&](std::uint32_t j, const Vec<Dim>& xij, double r) {
    return p.kind[j] == ParticleKind::boundary && r < dx && p.normal[j].dot(xij) < 0.5 * dx;
  };
  // Found from the bodies' side: they have a few of the particles.
  suspect_.assign(p.size(), 0);
  for_each_neighbourhood(n, [&](std::ptrdiff_t j) {
    if (p.kind[j] != ParticleKind::boundary) return;
    for_each_neighbour(p, nl, j, [&](std::uint32_t i, const Vec<Dim>& xji, double r) {
      if (p.kind[i] == ParticleKind::water && near_body(static_cast<std::uint32_t>(j), Vec<Dim>(-xji), r))
        std::atomic_ref<std::uint8_t>(suspect_[i]).store(1, std::memory_order_relaxed);
    });
  });
  return count_over_neighbourhoods(n, [&](std::ptrdiff_t i) -> std::size_t {
    if (!suspect_[i]) return 0;
    std::int32_t near[4] = {-1, -1, -1, -1};  // the bodies to measure it against
    for_each_neighbour(p, nl, i, [&](std::uint32_t j, const Vec<Dim>& xij, double r) {
      if (!near_body(j, xij, r)) return;
      int k = 0;
      while (k < 4 && near[k] >= 0 && near[k] != p.owner[j]) ++k;
      if (k < 4) near[k] = p.owner[j];
    });
    // Past the body's first particles (dx/2 under its surface) the water sits among particles whose
    // pressure mirrors its own, and the pressure solve no longer pushes it out; nearer the surface it does.
    const double first = -0.5 * dx;
    double deepest = first;
    Vec<Dim> out = Vec<Dim>::Zero();
    std::int32_t inside = -1;
    for (std::int32_t b : near) {
      if (b < 0) break;
      const RigidBody<Dim>& body = bodies_[b];
      // a container's walls face its cavity through their whole thickness: the way out is not known
      if (body.shape.shape->holds_water()) continue;
      const RigidState& s = body.state;
      Vec<Dim> normal;
      const double d = body.shape.signed_distance(
          from3<Dim>(s.orientation.conjugate() * (to3<Dim>(p.position[i]) - s.position)), &normal);
      if (d < deepest) deepest = d, inside = b, out = from3<Dim>(s.orientation * to3<Dim>(normal));
    }
    if (inside < 0) return 0;
    // Back to the first particles' depth, and no faster into the body than its surface moves there (on the
    // surface instead it jumps into the water it had left: docs/stability.md).
    p.position[i] -= (deepest - first) * out;
    const RigidState& s = bodies_[inside].state;
    const Vec<Dim> surface = from3<Dim>(s.velocity + s.angular_velocity.cross(Vec3(to3<Dim>(p.position[i]) - s.position)));
    const double un = (p.velocity[i] - surface).dot(out);
    if (un < 0) p.velocity[i] -= un * out;
    return 1;
  });
}

template <int Dim>
void RigidBodies<Dim>::move_tank(const Vec<Dim>& c, const Vec<Dim>& d, const Eigen::Matrix<double, Dim, Dim>& R,
                                 bool teleport) {
  if (!world_) return;
  Eigen::Matrix3d R3 = Eigen::Matrix3d::Identity();
  R3.topLeftCorner<Dim, Dim>() = R;
  const Vec3 c3 = to3<Dim>(c), d3 = to3<Dim>(d);
  const Quaternion q(R3);
  for (const auto& [wall, rest] : tank_walls_) world_->set_wall_pose(wall, c3 + d3 + R3 * (rest - c3), q, teleport);
}

template <int Dim>
double RigidBodies<Dim>::energy(std::size_t b) const {
  const auto& body = bodies_[b];
  if (body.input.obstacle) return 0.0;
  const RigidState& s = body.state;
  // rotation about the centre of mass, in the body frame; a passive solid's inertia is its particles'
  const Vec3 w = s.orientation.conjugate() * s.angular_velocity;
  const double rotation =
      body.coupling == BodyCoupling::passive_solid ? w.dot(body.particle_inertia * w) * body.mass / static_cast<double>(std::max<std::size_t>(body.particles, 1))
                   : w.dot(body.inertia.cwiseProduct(w));
  double spring = 0;
  if (body.input.hinge) spring = 0.5 * body.input.hinge_stiffness * std::pow(hinge_angle(body), 2);
  return 0.5 * body.mass * s.velocity.squaredNorm() + 0.5 * rotation - body.mass * gravity_.dot(s.position) + spring;
}

namespace {
void put_state(std::vector<double>& v, const RigidState& s) {
  v.insert(v.end(), s.position.data(), s.position.data() + 3);
  v.insert(v.end(), s.velocity.data(), s.velocity.data() + 3);
  v.insert(v.end(), s.angular_velocity.data(), s.angular_velocity.data() + 3);
  v.insert(v.end(), s.orientation.coeffs().data(), s.orientation.coeffs().data() + 4);
}
RigidState get_state(const double*& x) {
  RigidState s;
  std::copy(x, x + 3, s.position.data()), std::copy(x + 3, x + 6, s.velocity.data());
  std::copy(x + 6, x + 9, s.angular_velocity.data()), std::copy(x + 9, x + 13, s.orientation.coeffs().data());
  x += 13;
  return s;
}
}  // namespace

template <int Dim>
void RigidBodies<Dim>::save(StateArchive& a) const {
  std::vector<double> v, contacts;
  std::vector<std::int64_t> flags;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const auto& body = bodies_[b];
    put_state(v, body.state);
    put_state(v, previous_[b]);
    for (const Vec3* x : {&body.force, &body.torque, &body.impact_force, &body.impact_torque, &body.contact_force,
                          &body.contact_torque, &body.joint_torque, &body.acceleration, &body.angular_acceleration})
      v.insert(v.end(), x->data(), x->data() + 3);
    flags.push_back(body.held), flags.push_back(static_cast<std::int64_t>(body.contact_by_body.size()));
    for (const Vec3& c : body.contact_by_body) contacts.insert(contacts.end(), c.data(), c.data() + 3);
  }
  a.put("bodies/state", std::move(v)), a.put("bodies/contact_by_body", std::move(contacts));
  a.put_integers("bodies/held_and_contacts", std::move(flags));
  a.put("bodies/contact_work", contact_work_);
  if (world_) world_->save(a);
}

template <int Dim>
void RigidBodies<Dim>::restore(const StateArchive& a) {
  const auto& v = a.reals("bodies/state");
  const auto& contacts = a.reals("bodies/contact_by_body");
  const auto& flags = a.integers("bodies/held_and_contacts");
  constexpr std::size_t per_body = 2 * 13 + 9 * 3;
  if (v.size() != per_body * bodies_.size() || flags.size() != 2 * bodies_.size())
    throw std::runtime_error("checkpoint: it holds " + std::to_string(v.size() / per_body) + " bodies, the scene has " +
                             std::to_string(bodies_.size()));
  const double* x = v.data();
  const double* c = contacts.data();
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    auto& body = bodies_[b];
    body.state = get_state(x);
    previous_[b] = get_state(x);
    for (Vec3* y : {&body.force, &body.torque, &body.impact_force, &body.impact_torque, &body.contact_force,
                    &body.contact_torque, &body.joint_torque, &body.acceleration, &body.angular_acceleration}) {
      std::copy(x, x + 3, y->data());
      x += 3;
    }
    body.held = flags[2 * b] != 0;
    body.contact_by_body.resize(static_cast<std::size_t>(flags[2 * b + 1]));
    for (Vec3& y : body.contact_by_body) {
      if (c + 3 > contacts.data() + contacts.size()) throw std::runtime_error("checkpoint: the bodies' contacts are cut short");
      std::copy(c, c + 3, y.data());
      c += 3;
    }
  }
  contact_work_ = a.real("bodies/contact_work");
  if (world_) world_->restore(a);
}

template <int Dim>
bool RigidBodies<Dim>::any(BodyCoupling c) const {
  return std::any_of(bodies_.begin(), bodies_.end(), [c](const auto& b) { return b.coupling == c; });
}

template <int Dim>
Vec3 RigidBodies<Dim>::implied_acceleration(std::size_t b) const {
  const auto& body = bodies_[b];
  return predicted_acceleration(body, gravity_, body.force, body.torque);
}

template <int Dim>
Vec3 RigidBodies<Dim>::implied_angular_acceleration(std::size_t b) const {
  const auto& body = bodies_[b];
  return predicted_angular_acceleration(body, gravity_, body.force, body.torque);
}

template <int Dim>
void RigidBodies<Dim>::set_acceleration(std::size_t b, const Vec3& a, const Vec3& alpha) {
  bodies_[b].acceleration = a;
  bodies_[b].angular_acceleration = alpha;
}

template <int Dim>
void RigidBodies<Dim>::set_particle_accelerations(Particles<Dim>& p) const {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  for_each_particle(n, [&](std::ptrdiff_t i) {
    const std::int32_t b = p.owner[i];
    if (b < 0) return;
    p.acceleration[i] = from3<Dim>(point_acceleration(bodies_[b], to3<Dim>(p.position[i]) - bodies_[b].state.position));
  });
}

template class RigidBodies<2>;
template class RigidBodies<3>;

}  // namespace flotsam
