#include "particle_collisions.hpp"
#include "parallel.hpp"

#include <cmath>

#include "sph.hpp"

namespace flotsam {

template <int Dim>
std::size_t ParticleCollisions<Dim>::apply(Particles<Dim>& p, const NeighbourList<Dim>& nl,
                                           const std::vector<std::uint16_t>& fluid_count, int trapped,
                                           double distance) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  found_.resize(threads());
  for (auto& found : found_) found.clear();
  auto meets = [&](std::size_t i) {
    return p.kind[i] == ParticleKind::water && (!p.free_surface[i] || fluid_count[i] < trapped);
  };
  // Each particle gathers its own increments from its pairs (every pair in both lists, so both sides
  // agree), in the lists' order: the same on any number of threads. They are applied once all are known.
  const std::size_t pairs = count_over_neighbourhoods_by_thread(n, [&](std::ptrdiff_t i, int t) {
    std::size_t met = 0;
    if (!meets(i)) return met;
    Vec<Dim> move = Vec<Dim>::Zero(), kick = Vec<Dim>::Zero();
    for_each_neighbour(p, nl, i, [&](std::uint32_t j, const Vec<Dim>& xij, double r) {
      if (j == static_cast<std::uint32_t>(i) || r >= distance || !meets(j)) return;
      ++met;
      // particles at one point part along the first axis, the lower index towards +x
      const Vec<Dim> e = r > 1e-9 * distance ? Vec<Dim>(xij / r)
                                              : Vec<Dim>((static_cast<std::uint32_t>(i) < j ? 1.0 : -1.0) * Vec<Dim>::Unit(0));
      move += 0.25 * (distance - r) * e;
      const double approach = (p.velocity[i] - p.velocity[j]).dot(e);
      if (approach < 0) kick -= 0.5 * approach * e;
    });
    if (met > 0) found_[t].push_back({static_cast<std::uint32_t>(i), move, kick});
    return met;
  });
  for (const auto& found : found_)
    for (const Increment& m : found) p.position[m.i] += m.move, p.velocity[m.i] += m.kick;
  return pairs / 2;
}

template class ParticleCollisions<2>;
template class ParticleCollisions<3>;

}  // namespace flotsam
