// The passively moving solid of Koshizuka & Oka (seed 000 eq. (2)): the body's particles are solved as
// fluid of the body's density in the predictor and the pressure projection, and their velocities are then
// replaced by the rigid motion nearest to them,
//   T = (1/N) sum_k u_k,   I omega = sum_k q_k x u_k,   I = sum_k (|q_k|^2 1 - q_k q_k^T),
// with q_k the particle's position about the body's centre (the particles' centroid) and all particles of
// a body of equal mass (which then cancels). This keeps the body's linear and angular momentum, and
// returns a rigid velocity field unchanged. In 2D omega is along z and I omega = sum q x u reduces to
// eq. (2), omega = sum (q x u) / sum |q|^2.
#pragma once
#include <vector>

#include <Eigen/Geometry>

namespace flotsam {

using Vec3 = Eigen::Vector3d;

// Sums over one body's particles, gathered per thread and added up in a fixed order.
struct SolidMoments {
  double count = 0;
  Vec3 velocity_sum = Vec3::Zero();  // sum_k u_k
  Vec3 angular_sum = Vec3::Zero();   // sum_k q_k x u_k
  void add(const Vec3& q, const Vec3& u) {
    count += 1;
    velocity_sum += u;
    angular_sum += q.cross(u);
  }
  SolidMoments& operator+=(const SolidMoments& o) {
    count += o.count, velocity_sum += o.velocity_sum, angular_sum += o.angular_sum;
    return *this;
  }
};

struct RigidMotion {
  Vec3 velocity, angular_velocity;
};

// sum_k (|q_k|^2 1 - q_k q_k^T): the inertia tensor of the particles per unit particle mass.
Eigen::Matrix3d particle_inertia(const std::vector<Vec3>& q);

// The angular velocity of an angular momentum (both per unit particle mass), I omega = L; planar: about z.
Vec3 angular_velocity(const Vec3& angular_momentum, const Eigen::Matrix3d& inertia, bool planar);

// The rigid motion of the moments, with the inertia per unit particle mass in the same (world) frame as
// the q_k. planar: the 2D case, rotation about z only.
RigidMotion rigid_motion(const SolidMoments& m, const Eigen::Matrix3d& inertia, bool planar);

// The orientation after turning at a constant angular velocity (world frame) for dt: exact for that
// rotation, and of unit norm.
Eigen::Quaterniond rotated(const Eigen::Quaterniond& q, const Vec3& angular_velocity, double dt);

}  // namespace flotsam
