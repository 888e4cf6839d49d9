// SPH operators shared by the fluid models, as free functions over the particle store.
// Conventions: x_ij = x_i - x_j, grad_i W_ij = F(r) x_ij with F = (dW/dr)/r <= 0, particle volume
// V = m / rho0 (uniform), so every pair weight below is symmetric in i and j.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

#include "gradient_correction.hpp"
#include "kernel.hpp"
#include "parallel.hpp"
#include "kernel_pairs.hpp"
#include "neighbour_list.hpp"
#include "particles.hpp"

namespace flotsam {

// Calls f(j, x_ij, r) for every neighbour j of i strictly inside the kernel support.
template <int Dim, class F>
inline void for_each_neighbour(const Particles<Dim>& p, const NeighbourList<Dim>& nl, std::size_t i,
                               F&& f) {
  const double s2 = nl.support() * nl.support();
  const Vec<Dim>& xi = p.position[i];
  for (std::uint32_t j : nl.of(i)) {
    const Vec<Dim> xij = xi - p.position[j];
    const double r2 = xij.squaredNorm();
    if (r2 < s2) f(j, xij, std::sqrt(r2));
  }
}

// The pair weight of the variable-density pressure Laplacian rho0 div(grad P / rho): 2 rho0 / (rho_i + rho_j)
// with the material densities; 1 between water, walls and shells, so only pairs with a solid's particle
// (kind solid or rigid) differ. Symmetric: the pressure system stays symmetric positive definite.
template <int Dim>
inline double density_weight(const Particles<Dim>& p, std::size_t i, std::size_t j, double rho0) {
  if (!is_solid(p.kind[i]) && !is_solid(p.kind[j])) return 1.0;
  return 2.0 * rho0 / (p.material_density[i] + p.material_density[j]);
}

// Whether the symmetric m's smallest eigenvalue exceeds lambda: m - lambda I has a Cholesky factor
// (Sylvester). A few flops, where the closed-form eigenvalues of a 3x3 take trigonometric functions; run
// for every particle in every step.
template <int Dim>
bool smallest_eigenvalue_above(const Eigen::Matrix<double, Dim, Dim>& m, double lambda) {
  using M = Eigen::Matrix<double, Dim, Dim>;
  return Eigen::LLT<M>(M(m - lambda * M::Identity())).info() == Eigen::Success;
}

// Kernel-gradient correction (Bonet & Lok 1999): L_i = M_i^{-1}, M_i = -sum_j V F x_ij x_ij^T, so that
// L_i sum_j V (phi_j - phi_i) grad_i W_ij is exact for linear phi even where the support is cut (at the
// free surface the uncorrected gradient is about half the true one and the surface sinks). Where M is
// nearly singular (spray with few neighbours) the identity is kept.
template <int Dim>
Eigen::Matrix<double, Dim, Dim> correction_of(const Eigen::Matrix<double, Dim, Dim>& m) {
  using M = Eigen::Matrix<double, Dim, Dim>;
  // Full support gives M = I (half of it at a flat surface); below a quarter in any direction, do not amplify.
  return smallest_eigenvalue_above<Dim>(m, 0.25) ? M(m.inverse()) : M(M::Identity());
}

// Kernel summation density of the water (and of solids' particles, kinds solid and rigid, which the
// projection treats as fluid) over all its neighbours (water, walls, owned particles), in units of the water's
// particle mass: a number density. Walls keep the reference density they were given: nothing reads theirs, and they are
// most of the particles of a tank.
// With fluid_count, also how many fluid particles (itself included) each one has within the support
// when it lies between two solids (particles of two owners, or of an owner and the tank's walls); the
// largest count otherwise. With correction, also the kernel-gradient correction of every particle
// (correction_of above; the identity for solids) from the same pass over the neighbours. With
// water_only, whether all its neighbours are water (pressure_gradient's fit is for those alone).
template <int Dim>
class DensitySums {
 public:
  using M = Eigen::Matrix<double, Dim, Dim>;
  DensitySums(Particles<Dim>& p, const Kernel<Dim>& k, std::vector<std::uint16_t>* fluid_count,
              std::vector<GradientCorrection<Dim>>* correction, std::vector<std::uint8_t>* water_only)
      : p_(p), k_(k), self_(k.W(0.0)), fluid_count_(fluid_count), correction_(correction), water_only_(water_only) {
    if (fluid_count) fluid_count->resize(p.size());
    if (correction) correction->resize(p.size());
    if (water_only) water_only->resize(p.size());
  }

  // One particle's sums: add() each of its pairs, then finish().
  class Of {
   public:
    Of(const DensitySums& s, std::size_t i) : s_(s), i_(i), fluid_i_(is_fluid(s.p_.kind[i])), sum_(s.self_), coupled_(s.self_) {}
    void add(std::uint32_t j, const Vec<Dim>& xij, double r, double F);
    void finish();

   private:
    static constexpr std::int64_t none = -2;  // solids: an owner's index, or -1 for the tank's walls
    const DensitySums& s_;
    std::size_t i_;
    bool fluid_i_;
    M m_ = M::Zero();
    double sum_, coupled_;  // coupled: over what a rigid particle meets in the projection
    unsigned fluid_ = 1;
    std::int64_t solid_ = none, owner_ = none;  // owner: the same, over owners solved as fluid too
    bool between_ = false, in_gap_ = false, by_fluid_solid_ = false, water_ = true;
  };
  Of operator()(std::size_t i) const { return Of(*this, i); }

 private:
  Particles<Dim>& p_;
  const Kernel<Dim>& k_;
  double self_;
  std::vector<std::uint16_t>* fluid_count_;
  std::vector<GradientCorrection<Dim>>* correction_;
  std::vector<std::uint8_t>* water_only_;
};

template <int Dim>
void DensitySums<Dim>::Of::add(std::uint32_t j, const Vec<Dim>& xij, double r, double F) {
  if (!fluid_i_) return;
  const Particles<Dim>& p = s_.p_;
  const double W = s_.k_.W(r);
  sum_ += W;
  // a rigid particle's gradient is over what it meets in the projection (pressure_gradient): so is its correction
  const bool meets = p.kind[i_] != ParticleKind::rigid || p.pressure_coupled(i_, j);
  if (meets) coupled_ += W;
  if (s_.correction_ && meets) add_symmetric_outer_product(m_, -p.volume * F, xij);
  water_ = water_ && p.kind[j] == ParticleKind::water;
  if (p.kind[j] != ParticleKind::water) {
    by_fluid_solid_ = by_fluid_solid_ || is_solid(p.kind[j]);
    const std::int64_t id = p.kind[j] == ParticleKind::wall ? -1 : p.owner[j];
    if (owner_ == none) owner_ = id;
    else in_gap_ = in_gap_ || id != owner_;
  }
  if (is_fluid(p.kind[j])) {
    ++fluid_;
    return;
  }
  const std::int64_t id = p.kind[j] == ParticleKind::wall ? -1 : p.owner[j];
  if (solid_ == none) solid_ = id;
  else between_ = between_ || id != solid_;
}

template <int Dim>
void DensitySums<Dim>::Of::finish() {
  Particles<Dim>& p = s_.p_;
  const std::size_t i = i_;
  if (!fluid_i_) {
    if (s_.correction_) (*s_.correction_)[i] = GradientCorrection<Dim>(M::Identity());
    if (s_.water_only_) (*s_.water_only_)[i] = 0;
    return;
  }
  // A rigid particle's overlap with walls and other owners' particles is its owner's contact, not a
  // compression: its density counts them only up to the reference density, beyond what the water and
  // its own owner's particles give.
  if (p.kind[i] == ParticleKind::rigid) sum_ = std::min(sum_, std::max(1.0 / p.volume, coupled_));
  // Water with two solids in its support, one of them solved as fluid, is in the gap between
  // them: what its sum gains as they close in is their contact's, not a compression of the water, so
  // its density is at most the reference (its divergence still drives it out of the gap). Else the
  // density term stores the squeeze as a spring that throws a landing solid back. (Between walls and
  // shells, water with no room is the surface's: mark_free_surface.)
  if (in_gap_ && by_fluid_solid_ && p.kind[i] == ParticleKind::water) sum_ = std::min(sum_, 1.0 / p.volume);
  p.density[i] = p.mass * sum_;
  if (s_.correction_) {
    mirror_lower(m_);
    (*s_.correction_)[i] = GradientCorrection<Dim>(correction_of<Dim>(m_));
  }
  if (s_.water_only_) (*s_.water_only_)[i] = water_;
  if (s_.fluid_count_) (*s_.fluid_count_)[i] = between_ ? static_cast<std::uint16_t>(std::min(fluid_, 65535u)) : 65535;
}

// The summation density over pairs already built (KernelPairs::build can take DensitySums instead,
// and sum while it finds the pairs).
template <int Dim>
void summation_density(Particles<Dim>& p, const KernelPairs<Dim>& pairs, const Kernel<Dim>& k,
                       std::vector<std::uint16_t>* fluid_count = nullptr,
                       std::vector<GradientCorrection<Dim>>* correction = nullptr,
                       std::vector<std::uint8_t>* water_only = nullptr) {
  const DensitySums<Dim> sums(p, k, fluid_count, correction, water_only);
  for_each_neighbourhood(static_cast<std::ptrdiff_t>(p.size()), [&](std::ptrdiff_t i) {
    auto s = sums(static_cast<std::size_t>(i));
    for_each_pair(p, pairs, i, [&](std::uint32_t j, const Vec<Dim>& xij, double F) { s.add(j, xij, std::sqrt(xij.squaredNorm()), F); });
    s.finish();
  });
}

// How many sites of the lattice a particle in a corner of the tank (dx/2 from every wall) has within
// the support, itself included: the least water that fills its walls' corners gives a particle
// (2D 8, 3D 20 at h = 1.3 dx).
template <int Dim>
int corner_water_count(const Kernel<Dim>& k, double dx) {
  const int n = static_cast<int>(std::ceil(k.support() / dx));
  int count = 0;
  Eigen::Matrix<int, Dim, 1> i = Eigen::Matrix<int, Dim, 1>::Zero();
  for (;;) {
    if (dx * i.template cast<double>().norm() < k.support()) ++count;
    int d = 0;
    while (d < Dim && ++i[d] > n) i[d++] = 0;
    if (d == Dim) break;
  }
  return count;
}

// Water between two solids with fewer fluid particles about it than this is trapped (mark_free_surface):
// fewer than half a corner's, or than the sites of one lattice line across the support, a film one
// particle thick (2D: 1 to 4 particles at h = 1.3 dx; 3D: 1 to 9).
template <int Dim>
int trapped_water_count(const Kernel<Dim>& k, double dx) {
  const int line = 2 * static_cast<int>(std::ceil(k.support() / dx - 1e-9)) - 1;
  return std::max(corner_water_count(k, dx) / 2, line);
}

// Free surface: a water particle whose summation density falls below beta * rho0 is missing part of
// its kernel support, so it lies on the surface (or is spray); its pressure is set to 0 there.
// With fluid_count: so is water trapped between two solids that leave it no room, with fewer fluid
// particles about it than `trapped` (a particle or two squeezed into a gap between a solid and a wall
// or another solid; water by one wall or in a corner of the tank has more). Walled in, it has the bulk's density, and the pressure that would keep it incompressible as
// the gap closed reached 6e8 Pa in the 2D flood and pushed two boxes apart with 1e6 N.
template <int Dim>
void mark_free_surface(Particles<Dim>& p, double rho0, double beta,
                       const std::vector<std::uint16_t>* fluid_count = nullptr, int trapped = 0) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  for_each_particle(n, [&](std::ptrdiff_t i) {
    p.free_surface[i] = is_fluid(p.kind[i]) && (p.density[i] < beta * rho0 ||
                                                (fluid_count && p.kind[i] == ParticleKind::water && (*fluid_count)[i] < trapped));
  });
}

// Predictor acceleration of the water: nu lap(u) + g. Walls enter with their own velocity (no slip).
// With an eddy viscosity nu_t (eddy_viscosity.hpp) a water pair diffuses with nu + (nu_t,i + nu_t,j) / 2,
// symmetric so that the pair's momentum is kept, and a pair of water and anything else with the water's
// nu + nu_t (only water carries an eddy viscosity).
template <int Dim>
inline double pair_viscosity(const Particles<Dim>& p, double nu, const std::vector<double>* nu_t, std::size_t i,
                             std::size_t j) {
  if (!nu_t) return nu;
  const bool wi = p.kind[i] == ParticleKind::water, wj = p.kind[j] == ParticleKind::water;
  return nu + (wi && wj ? 0.5 * ((*nu_t)[i] + (*nu_t)[j]) : wi ? (*nu_t)[i] : wj ? (*nu_t)[j] : 0.0);
}

// A solid's particle (fluid of its own density rho_s) takes the same viscous force from its
// neighbours as water would, so its acceleration is rho0 / rho_s of the water's: the pair's forces are
// then exactly opposite, whatever the two densities.
template <int Dim>
void viscous_and_gravity(Particles<Dim>& p, const KernelPairs<Dim>& pairs, double nu, const Vec<Dim>& g,
                         const std::vector<double>* nu_t = nullptr) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  for_each_neighbourhood(n, [&](std::ptrdiff_t i) {
    if (!is_fluid(p.kind[i])) return;
    Vec<Dim> lap = Vec<Dim>::Zero();
    const Vec<Dim>& ui = p.velocity[i];
    const bool rigid = p.kind[i] == ParticleKind::rigid;
    for_each_pair(p, pairs, i, [&](std::uint32_t j, const Vec<Dim>& xij, double F) {
      if (rigid && !p.pressure_coupled(i, j)) return;
      const double a = pairs.laplacian(xij, F);
      lap += pair_viscosity(p, nu, nu_t, i, j) * a * (p.velocity[j] - ui);
    });
    if (is_solid(p.kind[i])) lap *= p.mass / (p.volume * p.material_density[i]);  // rho0 / rho_s
    p.acceleration[i] = lap + g;
  });
}

// The pair term of div(u)_i = sum_j V (u_j - u_i) . grad_i W_ij, with F = F(r_ij).
template <int Dim>
inline double divergence_term(const Particles<Dim>& p, std::size_t i, std::size_t j, const Vec<Dim>& xij, double F) {
  return p.volume * F * (p.velocity[j] - p.velocity[i]).dot(xij);
}

// div(u)_i over the neighbours of the given kind.
template <int Dim>
inline double velocity_divergence(const Particles<Dim>& p, const KernelPairs<Dim>& pairs, std::size_t i,
                                  ParticleKind over) {
  double div = 0;
  for_each_pair(p, pairs, i, [&](std::uint32_t j, const Vec<Dim>& xij, double F) {
    if (p.kind[j] == over) div += divergence_term(p, i, j, xij, F);
  });
  return div;
}

// The corrected difference form of the pressure gradient at particle i,
// L_i sum_j V (P_j - P~_i) grad_i W_ij over all its neighbours: exact for a linear pressure even where
// the free surface cuts the support. P~_i is the value at x_i of the local least-squares fit
// P_j ~ a + b . (x_j - x_i) (weights W, the particle included) for interior particles whose neighbours
// are all water with a fair spread, else P_i: the fit removes the self-term's odd-even feedback that made
// still water unstable (the histories: docs/methods.md, "One ISPH step", the gradient). One pass gathers
// sum_j P_j grad W_ij, sum_j grad W_ij and the fit's moments. `water_only`: all of i's neighbours are
// water (summation_density's pass tells).
template <int Dim>
inline Vec<Dim> pressure_gradient(const Particles<Dim>& p, const KernelPairs<Dim>& pairs, const Kernel<Dim>& k,
                                  const Eigen::Matrix<double, Dim, Dim>& L, std::size_t i, bool water_only) {
  using M = Eigen::Matrix<double, Dim + 1, Dim + 1>;
  using V1 = Eigen::Matrix<double, Dim + 1, 1>;
  const double Pi = p.pressure[i], w0 = k.W(0.0);
  Vec<Dim> pressure_sum = Vec<Dim>::Zero(), kernel_sum = Vec<Dim>::Zero();
  M m = M::Zero();
  m(0, 0) = w0;
  V1 rhs = V1::Zero();
  rhs[0] = w0 * Pi;
  // a free-surface particle keeps its Dirichlet value, one by a wall or an owned particle its P_i: no fit to gather
  const bool fit = water_only && !p.free_surface[i];
  const bool rigid = p.kind[i] == ParticleKind::rigid;  // what it does not meet counts as at its own pressure
  for_each_pair(p, pairs, i, [&](std::uint32_t j, const Vec<Dim>& xij, double F) {
    if (rigid && !p.pressure_coupled(i, j)) return;
    const Vec<Dim> g = F * xij;
    pressure_sum += p.pressure[j] * g;
    kernel_sum += g;
    if (!fit) return;
    const double w = pairs.W(xij);
    V1 v;
    v[0] = 1;
    v.template tail<Dim>() = -xij;
    add_symmetric_outer_product(m, w, v);
    rhs += w * p.pressure[j] * v;
  });
  double fitted = Pi;
  if (fit) {
    mirror_lower(m);
    // the neighbours' weighted spread: about 0.31 h^2 with a full support, 0.14 h^2 across a flat surface
    const Vec<Dim> mean = m.template block<Dim, 1>(1, 0) / m(0, 0);
    const Eigen::Matrix<double, Dim, Dim> spread =
        m.template block<Dim, Dim>(1, 1) / m(0, 0) - mean * mean.transpose();
    if (smallest_eigenvalue_above<Dim>(spread, 0.02 * k.h() * k.h())) {
      const double a = m.ldlt().solve(rhs)[0];
      if (std::isfinite(a)) fitted = a;
    }
  }
  return p.volume * (L * (pressure_sum - fitted * kernel_sum));
}

// Largest speed of the water, for the CFL condition and the statistics.
template <int Dim>
double max_water_speed(const Particles<Dim>& p) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  return std::sqrt(max_over_particles(
      n, 0.0, [&](std::ptrdiff_t i) { return p.kind[i] == ParticleKind::water ? p.velocity[i].squaredNorm() : 0.0; }));
}

// Largest speed of any particle: the water's, a body's, or a moving tank's walls'. The CFL condition
// takes it: a body or a wall that moves further in a step than the step was planned for runs into water
// that did not see it coming (a body entering at 10 m/s, a tank's jolt).
template <int Dim>
double max_particle_speed(const Particles<Dim>& p) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  return std::sqrt(max_over_particles(n, 0.0, [&](std::ptrdiff_t i) { return p.velocity[i].squaredNorm(); }));
}

}  // namespace flotsam
