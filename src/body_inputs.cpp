#include "body_inputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <BulletCollision/CollisionShapes/btCollisionShape.h>

#include "overlaps.hpp"
#include "tank.hpp"

namespace flotsam {

template <int Dim>
RigidBodyInput rigid_body_input(const BodySpec& b) {
  RigidBodyInput in;
  in.name = b.name, in.shape = b.shape, in.coupling = b.coupling;
  in.density = b.density, in.mass = b.mass, in.friction = b.friction, in.restitution = b.restitution;
  in.position = in.velocity = Vec3::Zero();
  for (int d = 0; d < Dim; ++d) in.position[d] = b.position[d], in.velocity[d] = b.velocity[d];
  in.angular_velocity = Vec3(b.angular_velocity[0], b.angular_velocity[1], b.angular_velocity[2]);
  in.orientation = Quaternion(b.orientation[0], b.orientation[1], b.orientation[2], b.orientation[3]);
  if (b.joint.kind == JointKind::hinge) {
    in.hinge = true;
    for (int d = 0; d < Dim; ++d) in.hinge_pivot[d] = b.joint.pivot[d];
    in.hinge_axis = Vec3(b.joint.axis[0], b.joint.axis[1], b.joint.axis[2]);
    in.hinge_stiffness = b.joint.stiffness, in.hinge_damping = b.joint.damping;
  }
  in.fixed = b.joint.kind == JointKind::fixed;
  if (b.structure.mass > 0) {
    in.structure_mass = b.structure.mass;
    for (int d = 0; d < Dim; ++d) in.structure_centre[d] = b.structure.centre[d];
    if (Dim == 2) in.structure_inertia = Vec3(0, 0, b.structure.inertia[0]);
    else in.structure_inertia = Vec3(b.structure.inertia[0], b.structure.inertia[1], b.structure.inertia[2]);
  }
  in.held_until = b.held_until;
  in.obstacle = b.coupling == CouplingModel::obstacle;
  return in;
}

// A free Bullet body under ISPH is solved in the projection: one pressure solve a step, and its force is
// the volume integral of the gradient the water takes (docs/coupling.md). A container (hollow), a jointed
// body and one carrying a structure keep the strongly coupled shell, as `bullet-shell` asks for any body.
bool solved_in_projection(const Scene& s, const BodySpec& b) {
  if (b.coupling == CouplingModel::koshizuka_oka) return true;
  return b.coupling == CouplingModel::bullet && s.fluid.model == FluidModel::isph && !holds_water(b.shape) && b.joint.kind == JointKind::none &&
         b.structure.mass == 0;
}

template <int Dim>
std::vector<RigidBodyInput> rigid_body_inputs(const Scene& s) {
  std::vector<RigidBodyInput> inputs;
  for (const auto& b : s.bodies) {
    inputs.push_back(rigid_body_input<Dim>(b));
    inputs.back().projected = solved_in_projection(s, b);
  }
  for (const auto& b : s.obstacles) inputs.push_back(rigid_body_input<Dim>(b));
  return inputs;
}

template <int Dim>
void require_no_overlaps(const Scene& s) {
  if (s.bodies.empty() && s.obstacles.empty()) return;
  const double dx = s.fluid.spacing;
  Vec<Dim> origin, size, g;
  for (int d = 0; d < Dim; ++d) {
    origin[d] = s.tank.origin[d], g[d] = s.gravity[d];
    size[d] = lattice_length(s.tank.size[d], dx);
  }
  const auto& names = wall_names(Dim);
  std::vector<bool> walls(2 * Dim);
  for (int w = 0; w < 2 * Dim; ++w)
    walls[w] = s.tank.walled(names[w]);
  // the bodies as the run places them (their centres of mass, a mesh's principal axes)
  const RigidBodies<Dim> bodies(rigid_body_inputs<Dim>(s), g, s.depth, dx, origin, size, walls, false);
  const double margin = 0.01 * dx;
  std::vector<Solid> solids;
  std::vector<const BodySpec*> specs;  // per solid; none for a wall
  std::vector<std::string> keys;       // per solid: the scene's key (bodies[0]), a wall's name
  std::vector<std::string> listed;     // per solid: its name in an overlaps list
  for (std::size_t k = 0; k < bodies.bodies().size(); ++k) {
    const auto& b = bodies.bodies()[k];
    const bool obstacle = k >= s.bodies.size();
    const BodySpec& spec = obstacle ? s.obstacles[k - s.bodies.size()] : s.bodies[k];
    solids.push_back({fmt::format("{} '{}'", obstacle ? "obstacle" : "body", spec.name), b.shape.bullet_shape(s.depth, margin),
                      b.state.position, b.state.orientation, false});
    specs.push_back(&spec);
    keys.push_back(obstacle ? fmt::format("obstacles[{}]", k - s.bodies.size()) : fmt::format("bodies[{}]", k));
    listed.push_back(spec.name);
  }
  if (!s.tank.motion.starts_off_rest)
    for (int d = 0; d < Dim; ++d)
      for (int side = 0; side < 2; ++side) {
        if (!walls[2 * d + side]) continue;
        const auto [centre, half] = tank_wall_slab<Dim>(d, side, origin, size, s.depth, dx);
        solids.push_back({fmt::format("the {} wall", names[2 * d + side]), box_shape(half),
                          centre, Quaternion::Identity(), true});
        specs.push_back(nullptr);
        keys.push_back(names[2 * d + side]);
        listed.push_back(names[2 * d + side]);
      }
  const double tolerance = 0.25 * dx;
  const auto meant = [&](std::size_t a, std::size_t b) {
    const auto lists = [&](std::size_t x, std::size_t y) {
      return specs[x] && std::find(specs[x]->overlaps.begin(), specs[x]->overlaps.end(), listed[y]) != specs[x]->overlaps.end();
    };
    return lists(a, b) || lists(b, a);
  };
  std::vector<std::string> lines;
  std::string first_at;
  for (const Overlap& o : find_overlaps(solids, tolerance)) {
    if (meant(o.a, o.b)) continue;
    // the one to move: a body rather than an obstacle or a wall (walls come last: o.a is never one)
    const std::size_t moved = specs[o.b] && specs[o.b]->coupling != CouplingModel::obstacle ? o.b : o.a;
    const std::size_t other = moved == o.a ? o.b : o.a;
    if (first_at.empty()) first_at = s.at(keys[moved]);
    lines.push_back(fmt::format("{} and {} overlap by {:.3g} mm (near [{:.4g}]): move it ({}.position) or make it "
                                "smaller ({}.shape), or if the contact is meant give it overlaps: [{}]",
                                solids[moved].name, solids[other].name, 1e3 * o.depth,
                                fmt::join(o.at.data(), o.at.data() + Dim, ", "), keys[moved], keys[moved], listed[other]));
  }
  if (!lines.empty())
    throw SceneError(fmt::format("{}: solids overlap where the run starts, by more than a quarter of the spacing "
                                 "({:.3g} mm); Bullet would push them apart with forces that are not physics:\n  {}",
                                 first_at, 1e3 * tolerance, fmt::join(lines, "\n  ")));
}

template RigidBodyInput rigid_body_input<2>(const BodySpec&);
template RigidBodyInput rigid_body_input<3>(const BodySpec&);
template std::vector<RigidBodyInput> rigid_body_inputs<2>(const Scene&);
template std::vector<RigidBodyInput> rigid_body_inputs<3>(const Scene&);
template void require_no_overlaps<2>(const Scene&);
template void require_no_overlaps<3>(const Scene&);

}  // namespace flotsam
