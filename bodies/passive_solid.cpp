#include "passive_solid.hpp"

namespace flotsam {

Eigen::Matrix3d particle_inertia(const std::vector<Vec3>& q) {
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (const auto& r : q) I += r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
  return I;
}

Vec3 angular_velocity(const Vec3& angular_momentum, const Eigen::Matrix3d& inertia, bool planar) {
  if (planar) return Vec3(0, 0, inertia(2, 2) > 0 ? angular_momentum.z() / inertia(2, 2) : 0.0);
  // a body of one particle, or of particles on a line, has a singular inertia: the pseudo-inverse's
  // least-squares angular velocity, none about the line
  return inertia.completeOrthogonalDecomposition().solve(angular_momentum);
}

RigidMotion rigid_motion(const SolidMoments& m, const Eigen::Matrix3d& inertia, bool planar) {
  return {m.velocity_sum / m.count, angular_velocity(m.angular_sum, inertia, planar)};
}

Eigen::Quaterniond rotated(const Eigen::Quaterniond& q, const Vec3& angular_velocity, double dt) {
  const double angle = angular_velocity.norm() * dt;
  if (angle == 0) return q;
  return (Eigen::Quaterniond(Eigen::AngleAxisd(angle, angular_velocity.normalized())) * q).normalized();
}

}  // namespace flotsam
