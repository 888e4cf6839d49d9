// Smagorinsky's eddy viscosity (fluid/eddy_viscosity.hpp): exact for a linear velocity field, in the bulk
// and where the free surface cuts the support, and a viscous term that keeps the water's momentum.
#include <catch2/catch.hpp>

#include <cmath>

#include "eddy_viscosity.hpp"
#include "lattice.hpp"
#include "sph.hpp"

using namespace flotsam;
using flotsam::test::Lattice;

namespace {
template <int Dim>
void check_linear_field(KernelType type) {
  Lattice<Dim> L(type, Dim == 2 ? 16 : 10, 0.01);
  auto& p = L.particles;
  // u = A x with shear and stretch: S = (A + A^T) / 2, |S| = sqrt(2 S:S)
  using Mat = Eigen::Matrix<double, Dim, Dim>;
  Mat A = Mat::Zero();
  A(0, 0) = 0.7;
  A(0, Dim - 1) = -2.4;
  A(Dim - 1, 0) = 0.5;
  A(Dim - 1, Dim - 1) = -0.7;
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = A * p.position[i];
  std::vector<GradientCorrection<Dim>> correction;
  summation_density(p, L.pairs, L.kernel, nullptr, &correction);  // and the gradient correction
  std::vector<double> nu_t;
  const double cs = 0.12;
  const double largest = smagorinsky_viscosity(p, L.pairs, correction, cs, L.dx, nu_t);
  const Mat S = 0.5 * (A + A.transpose());
  const double expected = (cs * L.dx) * (cs * L.dx) * std::sqrt(2.0 * S.squaredNorm());
  // the bulk and the faces, where the surface cuts the support (the corrected gradient is exact there);
  // at edges and corners the correction falls back to the identity (sph.hpp)
  const double size = (Dim == 2 ? 16 : 10) * L.dx, reach = L.kernel.support();
  int checked = 0, on_faces = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    int cut = 0;
    for (int d = 0; d < Dim; ++d) cut += p.position[i][d] < reach || p.position[i][d] > size - reach;
    if (cut > 1) continue;
    // the correction is held in single precision (GradientCorrection): a float's rounding, 6e-8, a few times
    REQUIRE(nu_t[i] == Approx(expected).epsilon(1e-6));
    ++checked, on_faces += cut;
  }
  CHECK(on_faces > 0);
  CHECK(checked > 0);
  CHECK(largest >= expected * (1 - 1e-6));
}
}  // namespace

TEST_CASE("the Smagorinsky eddy viscosity of a linear velocity field is exact", "[eddy_viscosity]") {
  check_linear_field<2>(KernelType::cubic_spline);
  check_linear_field<2>(KernelType::wendland_c2);
  check_linear_field<3>(KernelType::cubic_spline);
}

TEST_CASE("the viscous term with an eddy viscosity keeps the water's momentum", "[eddy_viscosity]") {
  Lattice<2> L(KernelType::cubic_spline, 16, 0.01);
  auto& p = L.particles;
  // a disordered velocity field: the eddy viscosity differs from particle to particle
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec<2>& x = p.position[i];
    p.velocity[i] = Vec<2>(std::sin(900 * x[0] + 300 * x[1]), std::cos(700 * x[1] - 200 * x[0]));
  }
  std::vector<GradientCorrection<2>> correction;
  summation_density(p, L.pairs, L.kernel, nullptr, &correction);  // and the gradient correction
  std::vector<double> nu_t;
  const double largest = smagorinsky_viscosity(p, L.pairs, correction, 0.12, L.dx, nu_t);
  REQUIRE(largest > 1e-5);
  viscous_and_gravity(p, L.pairs, 1e-6, Vec<2>::Zero().eval(), &nu_t);
  Vec<2> total = Vec<2>::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) total += p.acceleration[i], scale += p.acceleration[i].norm();
  INFO("sum of the viscous accelerations " << total.transpose() << " against the sum of their sizes " << scale);
  CHECK(total.norm() < 1e-12 * scale);
}
