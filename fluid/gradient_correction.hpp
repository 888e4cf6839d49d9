// The kernel-gradient correction of a particle as the step's passes keep it (Bonet & Lok 1999;
// computed by correction_of in sph.hpp).
#pragma once
#include <array>

#include <Eigen/Core>

namespace flotsam {

// Symmetric (the inverse of a symmetric moment): its upper triangle in single precision, 24 bytes in 3D
// against a full double matrix's 72.
template <int Dim>
class GradientCorrection {
 public:
  GradientCorrection() = default;
  explicit GradientCorrection(const Eigen::Matrix<double, Dim, Dim>& m) {
    int k = 0;
    for (int a = 0; a < Dim; ++a)
      for (int b = a; b < Dim; ++b) upper_[k++] = static_cast<float>(m(a, b));
  }
  Eigen::Matrix<double, Dim, Dim> matrix() const {
    Eigen::Matrix<double, Dim, Dim> m;
    int k = 0;
    for (int a = 0; a < Dim; ++a)
      for (int b = a; b < Dim; ++b) m(a, b) = m(b, a) = upper_[k++];
    return m;
  }

 private:
  std::array<float, Dim*(Dim + 1) / 2> upper_{};
};

}  // namespace flotsam
