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
  move_.resize(n);
  kick_.resize(n);
  auto meets = [&](std::size_t i) {
    return p.kind[i] == ParticleKind::water && (!p.free_surface[i] || fluid_count[i] < trapped);
  };
  // Each particle gathers its own increments from its pairs (every pair in both lists, so both sides
  // agree), in the lists' order: the same on any number of threads.
  const std::size_t pairs = count_over_neighbourhoods(n, [&](std::ptrdiff_t i) {
    std::size_t met = 0;
    move_[i].setZero();
    kick_[i].setZero();
    if (!meets(i)) return met;
    for_each_neighbour(p, nl, i, [&](std::uint32_t j, const Vec<Dim>& xij, double r) {
      if (j == static_cast<std::uint32_t>(i) || r >= distance || !meets(j)) return;
      ++met;
      // particles at one point part along the first axis, the lower index towards +x
      const Vec<Dim> e = r > 1e-9 * distance ? Vec<Dim>(xij / r)
                                              : Vec<Dim>((static_cast<std::uint32_t>(i) < j ? 1.0 : -1.0) * Vec<Dim>::Unit(0));
      move_[i] += 0.25 * (distance - r) * e;
      const double approach = (p.velocity[i] - p.velocity[j]).dot(e);
      if (approach < 0) kick_[i] -= 0.5 * approach * e;
    });
    return met;
  });
  for_each_particle(n, [&](std::ptrdiff_t i) {
    if (!meets(i)) return;
    p.position[i] += move_[i];
    p.velocity[i] += kick_[i];
  });
  return pairs / 2;
}

template class ParticleCollisions<2>;
template class ParticleCollisions<3>;

}  // namespace flotsam
