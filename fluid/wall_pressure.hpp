// Pressure of the wall particles for the explicit model, extrapolated from the water (Adami, Hu &
// Adams 2012): P_w = [sum_f P_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf] / sum_f W_wf, x_wf = x_w - x_f.
// The second term carries the hydrostatic (and, for a moving wall, the inertial) pressure difference
// across the distance to the water, so that the wall holds the water up without a gap. The wall's
// density follows from the equation of state, so that it enters the momentum equation like water.
#pragma once
#include "equation_of_state.hpp"
#include "parallel.hpp"
#include "kernel.hpp"
#include "neighbour_list.hpp"
#include "particles.hpp"
#include "sph.hpp"

namespace flotsam {

template <int Dim>
void extrapolate_wall_pressure(Particles<Dim>& p, const NeighbourList<Dim>& nl, const Kernel<Dim>& k,
                               const Vec<Dim>& g, const TaitEquationOfState& eos) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  for_each_particle(n, [&](std::ptrdiff_t w) {
    if (p.kind[w] == ParticleKind::water) return;
    double sum_w = 0, sum_p = 0;
    Vec<Dim> sum_rx = Vec<Dim>::Zero();
    for_each_neighbour(p, nl, w, [&](std::uint32_t f, const Vec<Dim>& xwf, double r) {
      if (p.kind[f] != ParticleKind::water) return;
      const double W = k.W(r);
      sum_w += W, sum_p += p.pressure[f] * W, sum_rx += p.density[f] * W * xwf;
    });
    const double P = sum_w > 0 ? (sum_p + (g - p.acceleration[w]).dot(sum_rx)) / sum_w : 0.0;
    p.pressure[w] = P;
    p.density[w] = eos.density(P);
  });
}

}  // namespace flotsam
