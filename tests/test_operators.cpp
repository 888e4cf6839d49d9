// Kernels and SPH operators on a regular lattice, in 2D and 3D, against exact values.
#include <catch2/catch.hpp>

#include "lattice.hpp"
#include "particle_collisions.hpp"
#include "sph.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

using namespace flotsam;
using flotsam::test::Lattice;

namespace {

template <int Dim>
double kernel_integral(const Kernel<Dim>& k) {
  // Radial quadrature of W over the support: 2 pi r (2D), 4 pi r^2 (3D).
  const int n = 20000;
  const double R = k.support(), dr = R / n;
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * dr;
    s += k.W(r) * (Dim == 2 ? 2 * M_PI * r : 4 * M_PI * r * r) * dr;
  }
  return s;
}

template <int Dim>
void check_kernel(KernelType type) {
  const Kernel<Dim> k(type, 0.013);
  CHECK(kernel_integral(k) == Approx(1.0).epsilon(1e-6));
  // dW/dr against a central difference of W.
  for (double q : {0.3, 0.9, 1.1, 1.7}) {
    const double r = q * k.h(), e = 1e-7 * k.h();
    CHECK(k.dW(r) == Approx((k.W(r + e) - k.W(r - e)) / (2 * e)).epsilon(1e-5));
    CHECK(k.F(r) == Approx(k.dW(r) / r).epsilon(1e-12));
  }
  CHECK(k.W(k.support()) == 0.0);
  // On the lattice, sum V W = 1 by the mass normalisation and sum V grad W = 0 by symmetry; the raw
  // lattice sum itself is within 2 % of one at h = 1.3 dx for both kernels.
  const double dx = k.h() / 1.3;
  const double vol = Dim == 2 ? dx * dx : dx * dx * dx;
  CHECK(lattice_kernel_sum(k, dx) * vol == Approx(1.0).epsilon(0.02));
}

}  // namespace

TEST_CASE("kernels are normalised with a consistent derivative", "[kernel]") {
  check_kernel<2>(KernelType::cubic_spline);
  check_kernel<2>(KernelType::wendland_c2);
  check_kernel<3>(KernelType::cubic_spline);
  check_kernel<3>(KernelType::wendland_c2);
}

template <int Dim>
void check_operators(KernelType type) {
  Lattice<Dim> L(type, Dim == 2 ? 16 : 10, 0.01);
  auto& p = L.particles;
  summation_density(p, L.pairs, L.kernel);
  const std::size_t c = L.centre();
  // the pairs hold W in single precision: each term within 2^-24 of its value, so is their sum
  CHECK(p.density[c] == Approx(1000.0).epsilon(6e-8));

  // Gradient moment M = -sum V F x x^T is the identity for a full support.
  using Mat = Eigen::Matrix<double, Dim, Dim>;
  Mat M = Mat::Zero();
  Vec<Dim> zeroth = Vec<Dim>::Zero();
  for_each_neighbour(p, L.neighbours, c, [&](std::uint32_t, const Vec<Dim>& xij, double r) {
    M -= p.volume * L.kernel.F(r) * xij * xij.transpose();
    zeroth += p.volume * L.kernel.F(r) * xij;
  });
  CHECK((M - Mat::Identity()).norm() < 0.06);
  CHECK(zeroth.norm() < 1e-9 / L.dx);

  // Divergence of a linear field u = A x is trace(A); Laplacian of phi = x.x / 2 is Dim.
  Mat A;
  A.setZero();
  A(0, 0) = 0.7;
  A(0, Dim - 1) = -0.4;
  A(Dim - 1, Dim - 1) = 1.9;
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = A * p.position[i];
  CHECK(velocity_divergence(p, L.pairs, c, ParticleKind::water) == Approx(A.trace()).epsilon(0.05));
  double lap = 0;
  const Vec<Dim> xc = p.position[c];
  for_each_neighbour(p, L.neighbours, c, [&](std::uint32_t j, const Vec<Dim>&, double r) {
    lap += laplacian_weight(L.kernel, p.volume, r * r, L.kernel.F(r)) * 0.5 * (p.position[j].squaredNorm() - xc.squaredNorm());
  });
  CHECK(lap == Approx(double(Dim)).epsilon(0.05));
}

// The kernel pairs hold what the pair loops computed for themselves: the same neighbours inside the
// support, in the list's order, with the same r, and F(r) rounded to single precision from its double
// value; W and the Laplacian weight recomputed from them are the double values to a float's round-off.
template <int Dim>
void check_kernel_pairs() {
  Lattice<Dim> L(KernelType::cubic_spline, Dim == 2 ? 12 : 7, 0.01);
  auto& p = L.particles;
  for (std::size_t i = 0; i < p.size(); ++i)  // off the lattice: distances of every kind
    for (int d = 0; d < Dim; ++d) p.position[i][d] += 0.003 * std::sin(1.7 * i + 2.3 * d);
  L.neighbours.rebuild(p);
  KernelPairs<Dim> pairs;
  pairs.build(p, L.neighbours, L.kernel);
  std::size_t total = 0, mismatched = 0;
  double worst = 0;  // the largest relative difference of W and the Laplacian weight
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<std::array<double, 4>> expected, got;
    for_each_neighbour(p, L.neighbours, i, [&](std::uint32_t j, const Vec<Dim>&, double r) {
      expected.push_back({double(j), double(static_cast<float>(L.kernel.F(r))), L.kernel.W(r),
                          laplacian_weight(L.kernel, p.volume, r * r, L.kernel.F(r))});
    });
    for_each_pair(p, pairs, i, [&](std::uint32_t j, const Vec<Dim>& xij, double F) {
      got.push_back({double(j), F, pairs.W(xij), pairs.laplacian(xij, F)});
    });
    total += got.size();
    mismatched += expected.size() != got.size();
    for (std::size_t c = 0; c < std::min(expected.size(), got.size()); ++c) {
      mismatched += expected[c][0] != got[c][0] || expected[c][1] != got[c][1];
      for (int v : {2, 3}) worst = std::max(worst, std::abs(got[c][v] / expected[c][v] - 1));
    }
  }
  CHECK(total > p.size() * (Dim == 2 ? 15 : 40));  // most of the full support's 20 (2D) or 72 (3D)
  CHECK(mismatched == 0);
  CHECK(worst < 1e-7);  // a float's half unit in the last place is 6e-8; W is computed in double
  // W_and_F, which the pairs and shifting take, is W and F to the last bit, for both kernels
  for (const KernelType type : {KernelType::cubic_spline, KernelType::wendland_c2}) {
    const Kernel<Dim> k(type, 0.013);
    std::size_t differ = 0;
    for (int s = 0; s <= 2100; ++s) {
      const double r = 0.013 * 2.1 * s / 2100.0;
      double W, F;
      k.W_and_F(r, W, F);
      differ += W != k.W(r) || F != k.F(r);
    }
    CHECK(differ == 0);
  }
}

TEST_CASE("the kernel pairs are the pair loops' own neighbours and values", "[operators]") {
  check_kernel_pairs<2>();
  check_kernel_pairs<3>();
}

TEST_CASE("SPH divergence, Laplacian and gradient moments on a lattice", "[operators]") {
  check_operators<2>(KernelType::cubic_spline);
  check_operators<2>(KernelType::wendland_c2);
  check_operators<3>(KernelType::cubic_spline);
  check_operators<3>(KernelType::wendland_c2);
}

// Water particles nearer than half a spacing are parted and their approach stopped (MPS collisions,
// fluid/particle_collisions.hpp). Six pairs, each far from the others (dx = 0.01 m, collision distance
// 5 mm): interior water 2 mm apart and approaching, two at one point, surface water 2 mm apart (left
// alone), trapped water 2 mm apart (parted), interior water 6 mm apart (left alone) and interior water
// 3 mm apart moving apart (parted, velocities kept).
TEST_CASE("water pairs nearer than half a spacing are parted, their approach stopped", "[operators]") {
  const double dx = 0.01, distance = 0.5 * dx;
  struct Pair {
    Vec<2> a, b, ua, ub;
    bool surface, trapped;
  };
  const Vec<2> e = Vec<2>(3, 4) / 5;  // the line between a and b
  const Vec<2> t(-e.y(), e.x());
  const std::vector<Pair> pairs{
      {Vec<2>(0.1, 0.1), Vec<2>(0.1, 0.1) - 0.002 * e, -0.3 * e + 0.2 * t, 0.1 * e, false, false},
      {Vec<2>(0.3, 0.1), Vec<2>(0.3, 0.1), Vec<2>(0.1, 0), Vec<2>(-0.1, 0), false, false},
      {Vec<2>(0.5, 0.1), Vec<2>(0.5, 0.1) - 0.002 * e, -0.3 * e, 0.1 * e, true, false},
      {Vec<2>(0.7, 0.1), Vec<2>(0.7, 0.1) - 0.002 * e, -0.3 * e, 0.1 * e, true, true},
      {Vec<2>(0.1, 0.3), Vec<2>(0.1, 0.3) - 0.006 * e, -0.3 * e, 0.1 * e, false, false},
      {Vec<2>(0.3, 0.3), Vec<2>(0.3, 0.3) - 0.003 * e, 0.3 * e, -0.1 * e, false, false}};
  Particles<2> p;
  p.mass = 0.1, p.volume = 1e-4;
  for (const auto& q : pairs) p.add(q.a, ParticleKind::water, q.ua), p.add(q.b, ParticleKind::water, q.ub);
  NeighbourList<2> nl(2.6 * dx, 0.13 * dx);
  nl.rebuild(p);  // re-sorts the particles: found again by their ids
  const int trapped = 5;
  std::vector<std::uint16_t> fluid_count(p.size(), 65535);
  std::vector<std::size_t> at(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    at[p.id[i]] = i;
    const Pair& q = pairs[p.id[i] / 2];
    p.free_surface[i] = q.surface;
    if (q.trapped) fluid_count[i] = 2;
  }
  ParticleCollisions<2> collisions;
  CHECK(collisions.apply(p, nl, fluid_count, trapped, distance) == 4);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Pair& q = pairs[k];
    INFO("pair " << k);
    const std::size_t a = at[2 * k], b = at[2 * k + 1];
    const Vec<2> gap = p.position[a] - p.position[b], du = p.velocity[a] - p.velocity[b];
    const double r0 = (q.a - q.b).norm();
    const bool parted = r0 < distance && (!q.surface || q.trapped);
    // the pair's centre and momentum are kept whatever happens
    CHECK((p.position[a] + p.position[b] - q.a - q.b).norm() < 1e-15);
    CHECK((p.velocity[a] + p.velocity[b] - q.ua - q.ub).norm() < 1e-15);
    if (!parted) {
      CHECK((p.position[a] - q.a).norm() < 1e-15);
      CHECK((p.velocity[a] - q.ua).norm() < 1e-15);
      continue;
    }
    CHECK(gap.norm() == Approx(r0 + 0.5 * (distance - r0)).epsilon(1e-12));  // half the shortfall
    if (r0 == 0) {
      CHECK(std::abs(gap.y()) < 1e-15);  // one point: parted along x
      continue;
    }
    CHECK((gap / gap.norm() - e).norm() < 1e-12);  // along the line between them
    const double approach0 = (q.ua - q.ub).dot(e);
    CHECK(du.dot(e) == Approx(approach0 < 0 ? 0.0 : approach0).margin(1e-12));  // approach stopped, parting kept
    CHECK(du.dot(t) == Approx((q.ua - q.ub).dot(t)).margin(1e-12));              // sliding kept
  }
}
