#include "pressure_poisson.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "sph.hpp"

namespace flotsam {

// The system's coefficient of the pair, rounded to the matrix's single precision: the diagonal and the
// right side take the value the matrix holds, so that a row still sums to what its Dirichlet and wall
// terms make it. Exact for two water particles, whose Laplacian weight is already single.
template <int Dim>
static double coefficient(const Particles<Dim>& p, std::uint32_t i, std::uint32_t j, double lap, double rho0) {
  return static_cast<float>(lap * density_weight(p, i, j, rho0));
}

template <int Dim>
void PressurePoisson<Dim>::assemble(const Particles<Dim>& p, const KernelPairs<Dim>& pairs, double dt, double rho0, double alpha,
                                    const Vec<Dim>& gravity) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  // Which particles are unknowns of the system: interior water, and the walls within the support of
  // some water particle (found from the water's side: most wall particles of a tank are dry).
  row_of_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    row_of_[i] = is_fluid(p.kind[i]) && !p.free_surface[i] ? 0 : -1;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (!is_fluid(p.kind[i])) continue;
    for_each_pair(p, pairs, i, [&](std::uint32_t j, const Vec<Dim>&, double) {
      if (!is_fluid(p.kind[j]) && p.pressure_coupled(i, j)) std::atomic_ref<std::int32_t>(row_of_[j]).store(0, std::memory_order_relaxed);
    });
  }
  particle_of_.clear();
  for (std::ptrdiff_t i = 0; i < n; ++i)
    if (row_of_[i] == 0) {
      row_of_[i] = static_cast<std::int32_t>(particle_of_.size());
      particle_of_.push_back(static_cast<std::uint32_t>(i));
    }
  const std::size_t rows = particle_of_.size();
  A_.resize(rows, [&](std::size_t row) { return pairs.end(particle_of_[row]) - pairs.begin(particle_of_[row]); });
  ++A_.version;
  b_.resize(rows);
  x_.resize(rows);
  touches_dirichlet_.resize(rows);
  impact_.resize(rows);

  const double inv_dt = 1.0 / dt, inv_dt2 = inv_dt * inv_dt;
  const double first_column = 1.5 * std::pow(p.volume, 1.0 / Dim);  // the water a spacing off a wall particle
  const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(rows);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t row = 0; row < m; ++row) {
    const std::uint32_t i = particle_of_[row];
    const bool water = is_fluid(p.kind[i]);  // a water row (or a passive solid's, alike)
    double diag = 0, b = 0, div = 0;  // div: of u* over the water (water rows)
    double known = 0;                  // sum of a_ij P_j over the Dirichlet (free-surface) neighbours
    double approach_sum = 0, depth_sum = 0;  // wall rows: weighted approach velocity and depth of the water
    double first_sum = 0, first_weight = 0;  // the same approach over the first column of water only
    bool by_boundary = false;                // a boundary particle in the wall row's support
    std::uint32_t c = 0;
    bool dirichlet = false;
    const std::size_t o = A_.start[row];
    const Vec<Dim> wall_g = water ? Vec<Dim>::Zero() : Vec<Dim>(gravity - p.acceleration[i]);
    const Vec<Dim> n_w = p.normal[i];
    for_each_pair(p, pairs, i, [&](std::uint32_t j, const Vec<Dim>& xij, double F) {
      if (!p.pressure_coupled(i, j)) return;  // a rigid particle meets walls and other owners through its owner's contacts
      const bool water_j = is_fluid(p.kind[j]);
      by_boundary = by_boundary || p.kind[j] == ParticleKind::boundary;
      if (!water && !water_j) return;  // a wall row averages over water only
      const double a = coefficient(p, i, j, pairs.laplacian(xij, F), rho0);
      diag += a;
      if (water) {
        // a boundary moves the water with it: its particles' velocities take part in the divergence
        if (p.kind[j] != ParticleKind::wall) div += divergence_term(p, i, j, xij, F);
        // A walled owner's rows carry the step's (g - a_w) dt in their hydrostatic condition; against u* the
        // divergence counted it again, a pressure on the owner that grew with the step (docs/methods.md).
        if (is_walled_row(p, j)) div += p.volume * F * dt * (gravity - p.acceleration[j]).dot(xij);
      } else {
        b += p.material_density[j] * a * wall_g.dot(xij);
        const Vec<Dim> u_rel = p.velocity[j] - dt * p.acceleration[j] - p.velocity[i];  // u^n_f - u_w
        approach_sum -= a * u_rel.dot(n_w);
        depth_sum -= a * n_w.dot(xij);
        if (-n_w.dot(xij) < first_column) first_sum -= a * u_rel.dot(n_w), first_weight += a;
      }
      const std::int32_t col = row_of_[j];
      if (col >= 0) {
        A_.column[o + c] = static_cast<std::uint32_t>(col);
        A_.value[o + c] = static_cast<float>(-a);
        ++c;
      } else {
        dirichlet = true;  // free-surface neighbour: its pressure is known
        known += a * p.pressure[j];
      }
    });
    // Impact: water arriving at the wall loses its mean normal velocity within the step, and water
    // leaving it is held back alike, linear in the mean approach speed (rectified, still water gained
    // energy). Not for boundaries, whose velocity is in the water rows' divergence; walled owners
    // (containers, obstacles) take it as walls. At the tank's walls the mean is over the first column of water only (over the
    // whole support, still water sloshed from about 11 s), but where boundary particles are in the
    // support over the whole of it (docs/methods.md, "One ISPH step", the walls' condition).
    const bool walled = p.kind[i] != ParticleKind::boundary || is_walled_row(p, i);
    const bool first_only = p.kind[i] == ParticleKind::wall && !by_boundary;
    const double approach = first_only ? (first_weight > 0 ? first_sum / first_weight : 0.0) : approach_sum / diag;
    impact_[row] = !water && diag > 0 && walled ? rho0 * inv_dt * approach * depth_sum : 0.0;
    b += impact_[row];
    A_.diagonal[row] = diag > 0 ? diag : 1.0;  // an isolated row decouples with P = 0
    A_.count[row] = c;
    if (water) {
      // A = -lap is positive definite, hence the minus sign on the source of eq. (1). The divergence
      // runs over water: the wall's hydrostatic Neumann condition is already in its extrapolated pressure.
      b = -(rho0 * inv_dt * div + alpha * (rho0 - p.density[i]) * inv_dt2);
    }
    b_[row] = b + known;
    x_[row] = p.pressure[i];
    touches_dirichlet_[row] = dirichlet;
  }
  pin_floating_components(p);
}

template <int Dim>
void PressurePoisson<Dim>::update_moving_rows(const Particles<Dim>& p, const KernelPairs<Dim>& pairs, double rho0,
                                              const Vec<Dim>& gravity) {
  const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(particle_of_.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t row = 0; row < m; ++row) {
    const std::uint32_t i = particle_of_[row];
    if (p.kind[i] != ParticleKind::boundary) continue;
    if (pin_[row]) {
      b_[row] = 0.0;
      continue;
    }
    // as in assemble(): the hydrostatic term with the boundary's acceleration, and the free-surface neighbours
    const Vec<Dim> wall_g = gravity - p.acceleration[i];
    double b = 0;
    for_each_pair(p, pairs, i, [&](std::uint32_t j, const Vec<Dim>& xij, double F) {
      if (!is_fluid(p.kind[j]) || !p.pressure_coupled(i, j)) return;
      const double a = coefficient(p, i, j, pairs.laplacian(xij, F), rho0);
      b += p.material_density[j] * a * wall_g.dot(xij);
      if (row_of_[j] < 0) b += a * p.pressure[j];
    });
    b_[row] = b + impact_[row];
  }
}

template <int Dim>
void PressurePoisson<Dim>::pin_floating_components(const Particles<Dim>& p) {
  // Connected components of the matrix graph (union-find); a component that touches no free-surface
  // particle is singular (pressure defined up to a constant): pin its highest particle to P = 0.
  constexpr int up = vertical_axis<Dim>;
  const std::size_t m = A_.rows;
  const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(m);
  parent_.resize(m);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t r = 0; r < rows; ++r) parent_[r] = static_cast<std::uint32_t>(r);
  // Lock-free: a root is linked under a smaller index by compare-and-swap, and paths are halved on the
  // way up, so a parent never has a larger index than its child and no cycle can form; the components,
  // and so the pinned rows, do not depend on the order the threads take the couplings in.
  using Ref = std::atomic_ref<std::uint32_t>;
  auto find = [&](std::uint32_t r) {
    for (;;) {
      std::uint32_t q = Ref(parent_[r]).load(std::memory_order_relaxed);
      if (q == r) return r;
      const std::uint32_t g = Ref(parent_[q]).load(std::memory_order_relaxed);
      if (g != q) Ref(parent_[r]).compare_exchange_weak(q, g, std::memory_order_relaxed);
      r = g;
    }
  };
  // The pattern is symmetric: each coupling once, from its lower row.
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::ptrdiff_t r = 0; r < rows; ++r) {
    const std::size_t o = A_.start[r];
    for (std::uint32_t c = 0; c < A_.count[r]; ++c) {
      if (A_.column[o + c] < static_cast<std::uint32_t>(r)) continue;
      std::uint32_t a = static_cast<std::uint32_t>(r), b = A_.column[o + c];
      for (;;) {
        a = find(a), b = find(b);
        if (a == b) break;
        if (a > b) std::swap(a, b);
        std::uint32_t root = b;
        if (Ref(parent_[b]).compare_exchange_strong(root, a, std::memory_order_relaxed)) break;
      }
    }
  }
  // Which components touch a Dirichlet row (most rows are in one that does); the others' highest rows.
  component_state_.assign(m, -1);  // per root: -2 anchored; otherwise the highest row so far
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t r = 0; r < rows; ++r)
    if (touches_dirichlet_[r]) std::atomic_ref<std::int64_t>(component_state_[find(static_cast<std::uint32_t>(r))]).store(-2, std::memory_order_relaxed);
  std::size_t floating = 0;
#pragma omp parallel for schedule(static) reduction(+ : floating)
  for (std::ptrdiff_t r = 0; r < rows; ++r) floating += component_state_[find(static_cast<std::uint32_t>(r))] != -2;
  if (floating > 0)
    for (std::size_t r = 0; r < m; ++r) {
      std::int64_t& s = component_state_[find(static_cast<std::uint32_t>(r))];
      if (s == -2) continue;
      if (s < 0 || p.position[particle_of_[r]][up] > p.position[particle_of_[s]][up]) s = static_cast<std::int64_t>(r);
    }
  pin_.assign(m, 0);
  pinned_ = 0;
  for (std::size_t r = 0; r < m; ++r)
    if (component_state_[r] >= 0) {
      pin_[component_state_[r]] = 1;
      ++pinned_;
    }
  if (pinned_ == 0) return;
  // Replace the pinned rows and columns by the identity with P = 0: still symmetric positive definite.
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t r = 0; r < rows; ++r) {
    if (pin_[r]) {
      A_.count[r] = 0;
      A_.diagonal[r] = 1.0;
      b_[r] = 0.0;
      continue;
    }
    const std::size_t o = A_.start[r];
    for (std::uint32_t c = 0; c < A_.count[r]; ++c)
      if (pin_[A_.column[o + c]]) A_.value[o + c] = 0.0f;
  }
}

template <int Dim>
void PressurePoisson<Dim>::set_free_surface_pressure(Particles<Dim>& p, const KernelPairs<Dim>& pairs,
                                                     const Kernel<Dim>& k,
                                                     const std::vector<GradientCorrection<Dim>>& correction,
                                                     double dx) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  surface_pressure_.resize(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (is_fluid(p.kind[i]) && p.free_surface[i])  // the corrector's gradient
      surface_pressure_[i] = 0.5 * dx * pressure_gradient(p, pairs, k, correction[i].matrix(), i, false).norm();  // no fit
  }
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    if (is_fluid(p.kind[i]) && p.free_surface[i]) p.pressure[i] = surface_pressure_[i];
}

template <int Dim>
SolveReport PressurePoisson<Dim>::solve(PressureSolver& solver, Particles<Dim>& p, bool clip_tension) {
  const SolveReport rep = solver.solve(A_, b_, x_);
  // Tension is clipped in the water: free-surface water does not hold it. The wall rows are then
  // re-evaluated from the clipped water pressures, so a wall never pulls water into itself; above the
  // waterline a wall keeps its negative extrapolated value, the continuation of the hydrostatic profile
  // that supports the top particles next to it.
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    if (is_fluid(p.kind[i]) && row_of_[i] >= 0) p.pressure[i] = clip_tension ? std::max(x_[row_of_[i]], 0.0) : x_[row_of_[i]];
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (is_fluid(p.kind[i])) continue;
    const std::int32_t row = row_of_[i];
    if (row < 0 || pin_[row]) {
      p.pressure[i] = 0.0;
      continue;
    }
    const std::size_t o = A_.start[row];
    double s = b_[row];
    for (std::uint32_t c = 0; c < A_.count[row]; ++c) s -= A_.value[o + c] * p.pressure[particle_of_[A_.column[o + c]]];
    p.pressure[i] = s / A_.diagonal[row];
  }
  return rep;
}

template class PressurePoisson<2>;
template class PressurePoisson<3>;

}  // namespace flotsam
