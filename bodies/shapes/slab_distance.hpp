// The signed distance from a region bounded by slabs (boxes and containers).
#pragma once
#include "vec.hpp"

namespace flotsam {

// d[k]: the signed distance from the region's face(s) across axis k (outside positive), sign[k]: which
// way that face looks. Outside: to the nearest point; inside: to the nearest face.
template <int Dim>
double slab_distance(const Vec<Dim>& d, const Vec<Dim>& sign, Vec<Dim>* outward) {
  if ((d.array() > 0).any()) {
    const Vec<Dim> out = d.cwiseMax(0.0);
    if (outward) *outward = out.cwiseProduct(sign).normalized();
    return out.norm();
  }
  int face = 0;
  d.maxCoeff(&face);
  if (outward) *outward = Vec<Dim>::Unit(face) * sign[face];
  return d[face];
}

template <int Dim>
Vec<Dim> signs(const Vec<Dim>& q) {
  return q.unaryExpr([](double v) { return v < 0 ? -1.0 : 1.0; });
}

}  // namespace flotsam
