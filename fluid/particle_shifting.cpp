#include "particle_shifting.hpp"
#include "parallel.hpp"

#include <atomic>
#include <cmath>

#include "sph.hpp"

namespace flotsam {

template <int Dim>
void ParticleShifting<Dim>::apply(Particles<Dim>& p, const NeighbourList<Dim>& nl, const Kernel<Dim>& k,
                                  double dt, double dx) {
  if (dt <= 0) return;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  shift_.resize(n);
  near_surface_.resize(n);
  // The surface zone: free-surface particles and their water neighbours, marked from the surface's side
  // (a tenth of the water): the pairs of fluid particles are in both lists.
  for_each_particle(n, [&](std::ptrdiff_t i) { near_surface_[i] = p.free_surface[i]; });
  for_each_particle(n, [&](std::ptrdiff_t i) {
    if (!p.free_surface[i]) return;
    for_each_neighbour(p, nl, i, [&](std::uint32_t j, const Vec<Dim>&, double) {
      if (p.kind[j] == ParticleKind::water) std::atomic_ref<std::uint8_t>(near_surface_[j]).store(1, std::memory_order_relaxed);
    });
  });
  const double h = k.h(), w_dx = k.W(dx), cap = par_.max_shift * dx;
  // One pass over the neighbours: the concentration gradient that sets the shift, and the velocity
  // gradient (of the unshifted state) that carries the velocity to the shifted position, u += (grad u) dr.
  for_each_neighbourhood(n, [&](std::ptrdiff_t i) {
    shift_[i].setZero();
    if (p.kind[i] != ParticleKind::water) return;
    const double speed = p.velocity[i].norm();
    // The surface zone keeps only the shift's part along the surface, whose normal -grad C / |grad C| is
    // the shift's own direction: nothing is left, so it is not shifted (docs/methods.md, why this normal).
    if (speed == 0 || near_surface_[i]) return;
    Vec<Dim> gradC = Vec<Dim>::Zero();
    Eigen::Matrix<double, Dim, Dim> grad_u = Eigen::Matrix<double, Dim, Dim>::Zero();
    const Vec<Dim>& ui = p.velocity[i];
    for_each_neighbour(p, nl, i, [&](std::uint32_t j, const Vec<Dim>& xij, double r) {
      // the (1 + 0.2 (W / W(dx))^4) factor of Lind et al. keeps pairs from closing up (tensile correction)
      double W, F;
      k.W_and_F(r, W, F);
      const double w = W / w_dx;
      const Vec<Dim> g = F * xij;
      gradC += p.volume * (1.0 + 0.2 * w * w * w * w) * g;
      if (p.kind[j] == ParticleKind::water) add_outer_product(grad_u, p.volume, Vec<Dim>(p.velocity[j] - ui), g);
    });
    Vec<Dim> dr = -par_.A * h * speed * dt * gradC;
    const double len = dr.norm();
    if (len > cap) dr *= cap / len;
    shift_[i] = dr.template cast<float>();
    p.acceleration[i] = grad_u * dr;  // scratch: the velocity increment
  });
  for_each_particle(n, [&](std::ptrdiff_t i) {
    if (p.kind[i] != ParticleKind::water || shift_[i].squaredNorm() == 0) return;
    p.velocity[i] += p.acceleration[i];
    p.position[i] += shift_[i].template cast<double>();
  });
}

template class ParticleShifting<2>;
template class ParticleShifting<3>;

}  // namespace flotsam
