#include "container.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "owned_compound.hpp"
#include "slab_distance.hpp"

namespace flotsam {

std::string ContainerSpec::description(int dim) const {
  return fmt::format("{}: [{}, {}]", name(dim), fmt::join(inner, ", "), wall);
}
double ContainerSpec::thinnest() const { return std::min(*std::min_element(inner.begin(), inner.end()), wall); }

template <int Dim>
ContainerShape<Dim>::ContainerShape(const ContainerSpec& spec) : wall_(spec.wall) {
  for (int d = 0; d < Dim; ++d) half_[d] = 0.5 * spec.inner[d];
}

// The floor under the whole container, then the walls of each horizontal axis standing on it; the walls
// of the first axis span the others' walls too (in 3D), so the boxes do not overlap.
template <int Dim>
std::vector<std::pair<Vec<Dim>, Vec<Dim>>> ContainerShape<Dim>::boxes() const {
  constexpr int up = Dim - 1;
  std::vector<std::pair<Vec<Dim>, Vec<Dim>>> out;
  Vec<Dim> c = Vec<Dim>::Zero(), h = half_ + Vec<Dim>::Constant(wall_);
  c[up] = -0.5 * wall_, h[up] = 0.5 * wall_;
  out.emplace_back(c, h);
  for (int d = 0; d < up; ++d)
    for (int side : {-1, 1}) {
      Vec<Dim> cw = Vec<Dim>::Zero(), hw = half_;
      for (int e = d + 1; e < up; ++e) hw[e] = half_[e] + wall_;
      cw[d] = side * (half_[d] + 0.5 * wall_), hw[d] = 0.5 * wall_;
      cw[up] = half_[up];
      out.emplace_back(cw, hw);
    }
  return out;
}

template <int Dim>
double ContainerShape<Dim>::volume(double depth) const {
  double v = 0;
  for (const auto& [c, h] : boxes()) v += h.prod() * (1 << Dim) * (Dim == 2 ? depth : 1.0);
  return v;
}

template <int Dim>
Vec<Dim> ContainerShape<Dim>::bounding_centre() const {
  Vec<Dim> c = Vec<Dim>::Zero();
  c[Dim - 1] = half_[Dim - 1] - 0.5 * wall_;
  return c;
}

template <int Dim>
Vec<Dim> ContainerShape<Dim>::bounding_half() const {
  Vec<Dim> b = half_ + Vec<Dim>::Constant(wall_);
  b[Dim - 1] = half_[Dim - 1] + 0.5 * wall_;
  return b;
}

// The outer box less the cavity (the inner box, open upwards): max(outer, -cavity), exact inside the
// walls. The normal is the cavity's, into it, through the whole wall: the side the water is on
// (docs/methods.md, "Containers").
template <int Dim>
double ContainerShape<Dim>::signed_distance(const Vec<Dim>& q, Vec<Dim>* outward) const {
  constexpr int up = Dim - 1;
  const Vec<Dim> rel = q - bounding_centre();
  const double outer = slab_distance<Dim>(rel.cwiseAbs() - bounding_half(), signs<Dim>(rel), nullptr);
  Vec<Dim> d = q.cwiseAbs() - half_, sign = signs<Dim>(q), n_cavity;
  d[up] = -q[up], sign[up] = -1;  // the cavity's only face across the last axis is the floor's top
  const double cavity = slab_distance<Dim>(d, sign, &n_cavity);
  if (outward) *outward = -n_cavity;
  return std::max(outer, -cavity);
}

template <int Dim>
std::unique_ptr<btCollisionShape> ContainerShape<Dim>::bullet_shape(double depth, double margin, const Vec<Dim>& at) const {
  auto compound = std::make_unique<OwnedCompound>();
  for (const auto& [c, h] : boxes()) {
    auto box = std::make_unique<btBoxShape>(bullet_vector<Dim>(h, 0.5 * depth));
    box->setMargin(margin);
    compound->add(std::move(box), bullet_vector<Dim>(Vec<Dim>(c + at), 0.0));
  }
  compound->setMargin(margin);
  return compound;
}

// Its boxes, each with a box's inertia.
template <int Dim>
std::vector<MassPiece> ContainerShape<Dim>::mass_pieces(double density, double depth, double) const {
  std::vector<MassPiece> pieces;
  for (const auto& [c, h] : boxes()) {
    Vec3 len = Vec3::Constant(depth);
    for (int d = 0; d < Dim; ++d) len[d] = 2 * h[d];
    const double m = density * len.prod();
    const Vec3 L2 = len.cwiseProduct(len);
    Vec3 centre = Vec3::Zero();
    for (int d = 0; d < Dim; ++d) centre[d] = c[d];
    pieces.push_back({m, centre, Vec3(L2.y() + L2.z(), L2.x() + L2.z(), L2.x() + L2.y()) * (m / 12)});
  }
  return pieces;
}

template class ContainerShape<2>;
template class ContainerShape<3>;

}  // namespace flotsam
