// The cell list with Verlet skin finds exactly the pairs a brute-force search finds (but wall-wall
// pairs, which no term uses), in 2D and 3D, after particles move and are re-sorted, each list in ascending order.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <set>

#include "neighbour_list.hpp"
#include "sph.hpp"

using namespace flotsam;

template <int Dim>
void check_against_brute_force() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles<Dim> p;
  for (int i = 0; i < 1500; ++i) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = u(rng) * (d == 0 ? 1.0 : 0.5);
    p.add(x, i % 5 ? ParticleKind::water : ParticleKind::wall);
  }
  const double support = 0.06, skin = 0.01;
  NeighbourList<Dim> nl(support, skin);
  for (int round = 0; round < 3; ++round) {
    nl.update(p);
    std::set<std::pair<std::uint32_t, std::uint32_t>> found, expected;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for_each_neighbour(p, nl, i, [&](std::uint32_t j, const Vec<Dim>&, double) { found.insert({p.id[i], p.id[j]}); });
      for (std::size_t j = 0; j < p.size(); ++j)
        if (i != j && (p.position[i] - p.position[j]).norm() < support &&
            !(p.kind[i] == ParticleKind::wall && p.kind[j] == ParticleKind::wall))  // walls never pair
          expected.insert({p.id[i], p.id[j]});
    }
    CHECK(found == expected);
    CHECK(!expected.empty());
    // every list in ascending order, walls' too (theirs are gathered from the water's by threads in any
    // order): the sums over a neighbourhood do not depend on the thread count
    bool ascending = true;
    for (std::size_t i = 0; i < p.size(); ++i) ascending = ascending && std::is_sorted(nl.of(i).begin(), nl.of(i).end());
    CHECK(ascending);
    // move everything a little: some moves stay within the skin, the last one forces a rebuild
    for (auto& x : p.position) x += Vec<Dim>::Constant(round == 1 ? 0.004 : 0.0015);
  }
  CHECK(nl.rebuilds() >= 2);
}

TEST_CASE("neighbour search matches brute force", "[neighbours]") {
  check_against_brute_force<2>();
  check_against_brute_force<3>();
}
