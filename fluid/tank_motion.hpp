// Prescribed motion of the tank: its walls move rigidly about their rest positions X,
//   x(t) = c + d(t) + R(t) (X - c),
// with c the pivot, d(t) a translation and R(t) a turn by theta(t) about a fixed axis (2D: z). Kinds:
//   harmonic translation  d = A e sin(omega t),        theta = 0
//   harmonic rotation     theta = A sin(omega t),      d = 0
//   table                 d(t) or theta(t) from a CSV time table, a natural cubic spline through it.
// The wall particles take the motion's velocity and acceleration,
//   v = d' + theta' a x r,   acc = d'' + theta'' a x r + theta'^2 a x (a x r),   r = R (X - c),
// because the pressure's wall condition needs both (the wall rows' (g - a_w) term, the water's divergence
// and the no-slip viscous term). The scene's geometry is the tank at rest, d = 0 and theta = 0; the
// harmonic kinds start there, a table may start elsewhere (the water is then placed in the turned tank:
// src/simulation.cpp).
#pragma once
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "cubic_spline.hpp"
#include "parallel.hpp"
#include "particles.hpp"

namespace flotsam {

template <int Dim>
class TankMotion {
 public:
  enum class Kind { none, harmonic_translation, harmonic_rotation, table_translation, table_rotation };

  struct Pose {
    Vec<Dim> d = Vec<Dim>::Zero(), d1 = Vec<Dim>::Zero(), d2 = Vec<Dim>::Zero();  // translation and its rates
    double theta = 0, theta1 = 0, theta2 = 0;                                     // angle and its rates
  };

  TankMotion() = default;
  static TankMotion harmonic_translation(const Vec<Dim>& direction, double amplitude, double omega) {
    TankMotion m;
    m.kind_ = Kind::harmonic_translation;
    m.direction_ = direction.normalized();
    m.amplitude_ = amplitude, m.omega_ = omega;
    return m;
  }
  static TankMotion harmonic_rotation(const Vec<Dim>& pivot, const Eigen::Vector3d& axis, double amplitude,
                                      double omega) {
    TankMotion m;
    m.kind_ = Kind::harmonic_rotation;
    m.pivot_ = pivot, m.axis_ = axis.normalized();
    m.amplitude_ = amplitude, m.omega_ = omega;
    return m;
  }
  // translation: one spline per axis; rotation: one spline of the angle (rad) about axis through pivot
  static TankMotion table(std::vector<CubicSpline> splines, bool rotation, const Vec<Dim>& pivot,
                          const Eigen::Vector3d& axis) {
    TankMotion m;
    m.kind_ = rotation ? Kind::table_rotation : Kind::table_translation;
    m.splines_ = std::move(splines);
    m.pivot_ = pivot, m.axis_ = axis.normalized();
    return m;
  }

  bool moves() const { return kind_ != Kind::none; }

  Pose pose(double t) const {
    Pose p;
    switch (kind_) {
      case Kind::none:
        break;
      case Kind::harmonic_translation: {
        const double s = std::sin(omega_ * t), c = std::cos(omega_ * t);
        p.d = amplitude_ * s * direction_;
        p.d1 = amplitude_ * omega_ * c * direction_;
        p.d2 = -amplitude_ * omega_ * omega_ * s * direction_;
        break;
      }
      case Kind::harmonic_rotation: {
        const double s = std::sin(omega_ * t), c = std::cos(omega_ * t);
        p.theta = amplitude_ * s, p.theta1 = amplitude_ * omega_ * c, p.theta2 = -amplitude_ * omega_ * omega_ * s;
        break;
      }
      case Kind::table_translation:
        for (int k = 0; k < Dim; ++k) splines_[k].evaluate(t, p.d[k], p.d1[k], p.d2[k]);
        break;
      case Kind::table_rotation:
        splines_[0].evaluate(t, p.theta, p.theta1, p.theta2);
        break;
    }
    return p;
  }

  // Where the tank stands at one time: x = c + d + R (X - c) and back.
  struct Frame {
    Vec<Dim> c, d;
    Eigen::Matrix<double, Dim, Dim> R;
    Vec<Dim> to_world(const Vec<Dim>& X) const { return c + d + R * (X - c); }
    Vec<Dim> to_rest(const Vec<Dim>& x) const { return c + R.transpose() * (x - c - d); }
  };
  Frame frame(double t) const {
    const Pose p = pose(t);
    return {pivot_, p.d, Eigen::AngleAxisd(p.theta, axis_).toRotationMatrix().template topLeftCorner<Dim, Dim>()};
  }

  // Walls at their position at time t_position, with the velocity and acceleration of time t_rate (an
  // ISPH step solves for the end of the step: the walls' velocity then, where they still stand).
  void place_walls(Particles<Dim>& p, double t_position, double t_rate) const {
    const Frame at = frame(t_position);
    const Pose rate = pose(t_rate);
    const Eigen::Matrix3d Rr = Eigen::AngleAxisd(rate.theta, axis_).toRotationMatrix();
    const Eigen::Vector3d w = axis_ * rate.theta1, wdot = axis_ * rate.theta2;
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
    for_each_particle(n, [&](std::ptrdiff_t i) {
      if (p.kind[i] != ParticleKind::wall) return;
      p.position[i] = at.to_world(p.local_of(i));
      p.normal[i] = at.R * p.local_normal_of(i);
      const Eigen::Vector3d r = Rr * to3(p.local_of(i) - pivot_);
      p.velocity[i] = rate.d1 + w.cross(r).template head<Dim>();
      p.acceleration[i] = rate.d2 + (wdot.cross(r) + w.cross(w.cross(r))).template head<Dim>();
    });
  }

 private:
  static Eigen::Vector3d to3(const Vec<Dim>& v) {
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    out.template head<Dim>() = v;
    return out;
  }
  Kind kind_ = Kind::none;
  Vec<Dim> direction_ = Vec<Dim>::Zero(), pivot_ = Vec<Dim>::Zero();
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
  double amplitude_ = 0, omega_ = 0;
  std::vector<CubicSpline> splines_;
};

}  // namespace flotsam
