// SPH smoothing kernels with support radius 2h, normalised per dimension.
#pragma once
#include <numbers>

namespace flotsam {

enum class KernelType { cubic_spline, wendland_c2 };

template <int Dim>
class Kernel {
 public:
  Kernel(KernelType type, double h) : type_(type), h_(h) {
    static_assert(Dim == 2 || Dim == 3);
    constexpr double pi = std::numbers::pi;
    const double hd = Dim == 2 ? h * h : h * h * h;
    // Monaghan's cubic spline (the seeds' kernel) and Wendland C2, both written on q = r/h in [0, 2).
    if (type == KernelType::cubic_spline)
      sigma_ = (Dim == 2 ? 10.0 / (7.0 * pi) : 1.0 / pi) / hd;
    else
      sigma_ = (Dim == 2 ? 7.0 / (4.0 * pi) : 21.0 / (16.0 * pi)) / hd;
    inv_h_ = 1.0 / h;
    sigma_h_ = sigma_ * inv_h_;
    sigma_h2_ = sigma_h_ * inv_h_;
  }

  double h() const { return h_; }
  double support() const { return 2.0 * h_; }
  KernelType type() const { return type_; }

  // Evaluated for every pair in every loop over the neighbours: multiplications by constants of h
  // instead of divisions by h.
  double W(double r) const {
    if (r >= 2.0 * h_) return 0.0;  // exactly at the support's edge, where r * (1/h) may round below 2
    const double q = r * inv_h_;
    if (type_ == KernelType::cubic_spline) {
      if (q < 1.0) return sigma_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
      const double t = 2.0 - q;
      return sigma_ * 0.25 * t * t * t;
    }
    const double t = 1.0 - 0.5 * q;
    return sigma_ * t * t * t * t * (2.0 * q + 1.0);
  }

  // dW/dr (negative inside the support).
  double dW(double r) const {
    if (r >= 2.0 * h_) return 0.0;  // exactly at the support's edge, where r * (1/h) may round below 2
    const double q = r * inv_h_;
    if (type_ == KernelType::cubic_spline) {
      if (q < 1.0) return sigma_h_ * (-3.0 * q + 2.25 * q * q);
      const double t = 2.0 - q;
      return -sigma_h_ * 0.75 * t * t;
    }
    const double t = 1.0 - 0.5 * q;
    return -sigma_h_ * 5.0 * q * t * t * t;
  }

  // W(r) and F(r) together, the same values as W and F: one branch on q for both (the pair loops that
  // need both take the branch once; it is mispredicted for the pairs nearer than h).
  void W_and_F(double r, double& w, double& f) const {
    if (r >= 2.0 * h_) {
      w = f = 0.0;
      return;
    }
    const double q = r * inv_h_;
    if (type_ == KernelType::cubic_spline) {
      if (q < 1.0) {
        w = sigma_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
        f = sigma_h2_ * (-3.0 + 2.25 * q);
        return;
      }
      const double t = 2.0 - q;
      w = sigma_ * 0.25 * t * t * t;
      f = -sigma_h2_ * 0.75 * t * t / q;
      return;
    }
    const double t = 1.0 - 0.5 * q;
    w = sigma_ * t * t * t * t * (2.0 * q + 1.0);
    f = -sigma_h2_ * 5.0 * t * t * t;
  }

  // dW/dr / r, finite at r -> 0; the gradient is grad_i W_ij = F(r) * (x_i - x_j).
  double F(double r) const {
    if (r >= 2.0 * h_) return 0.0;  // exactly at the support's edge, where r * (1/h) may round below 2
    const double q = r * inv_h_;
    if (type_ == KernelType::cubic_spline) {
      if (q < 1.0) return sigma_h2_ * (-3.0 + 2.25 * q);
      const double t = 2.0 - q;
      return -sigma_h2_ * 0.75 * t * t / q;  // q >= 1 here
    }
    const double t = 1.0 - 0.5 * q;
    return -sigma_h2_ * 5.0 * t * t * t;
  }

 private:
  KernelType type_;
  double h_;
  double sigma_ = 0, inv_h_ = 0, sigma_h_ = 0, sigma_h2_ = 0;  // sigma / h, sigma / h^2
};

}  // namespace flotsam
