#include "box.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "owned_compound.hpp"
#include "slab_distance.hpp"

namespace flotsam {

std::string BoxSpec::description(int dim) const { return fmt::format("{}: [{}]", name(dim), fmt::join(lengths, ", ")); }
double BoxSpec::thinnest() const { return *std::min_element(lengths.begin(), lengths.end()); }

template <int Dim>
BoxShape<Dim>::BoxShape(const BoxSpec& spec) {
  for (int d = 0; d < Dim; ++d) half_[d] = 0.5 * spec.lengths[d];
}

template <int Dim>
double BoxShape<Dim>::volume(double depth) const {
  return half_.prod() * (1 << Dim) * (Dim == 2 ? depth : 1.0);
}

template <int Dim>
double BoxShape<Dim>::signed_distance(const Vec<Dim>& q, Vec<Dim>* outward) const {
  return slab_distance<Dim>(q.cwiseAbs() - half_, signs<Dim>(q), outward);
}

template <int Dim>
std::unique_ptr<btCollisionShape> BoxShape<Dim>::bullet_shape(double depth, double margin, const Vec<Dim>& at) const {
  return this->placed(std::make_unique<btBoxShape>(bullet_vector<Dim>(half_, 0.5 * depth)), at, margin);
}

template class BoxShape<2>;
template class BoxShape<3>;

}  // namespace flotsam
