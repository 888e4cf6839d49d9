#include "body_shape.hpp"

#include <cmath>

namespace flotsam {

template <int Dim>
void sample_body(const BodyShape<Dim>& shape, double dx, double depth_in, std::vector<Vec<Dim>>& points,
                 std::vector<Vec<Dim>>& normals) {
  // A lattice centred on the body: along an axis of length L the points sit at (k + 1/2) dx - L/2 when
  // L is a whole number of spacings, so a box's outer row lies dx/2 inside its faces, as a tank's water does.
  const Vec<Dim> b = shape.bounding_half(), centre = shape.bounding_centre();
  Eigen::Matrix<int, Dim, 1> n;
  Vec<Dim> start;
  for (int d = 0; d < Dim; ++d) {
    n[d] = std::max(1, static_cast<int>(std::round(2 * b[d] / dx)));
    start[d] = centre[d] - 0.5 * (n[d] - 1) * dx;
  }
  Eigen::Matrix<int, Dim, 1> i = Eigen::Matrix<int, Dim, 1>::Zero();
  for (;;) {
    const Vec<Dim> q = start + dx * i.template cast<double>();
    Vec<Dim> normal;
    const double sd = shape.signed_distance(q, &normal);
    if (sd < 0 && sd >= -depth_in) {
      points.push_back(q);
      normals.push_back(normal);
    }
    int d = 0;
    while (d < Dim && ++i[d] >= n[d]) i[d++] = 0;
    if (d == Dim) break;
  }
}

template void sample_body(const BodyShape<2>&, double, double, std::vector<Vec<2>>&, std::vector<Vec<2>>&);
template void sample_body(const BodyShape<3>&, double, double, std::vector<Vec<3>>&, std::vector<Vec<3>>&);

}  // namespace flotsam
