#include "health_guards.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "parallel.hpp"
#include "scene_vec.hpp"

namespace flotsam {

template <int Dim>
double water_energy(const Particles<Dim>& p, const Vec<Dim>& gravity, double depth) {
  // one pass: kinetic and potential together, the whole depth in 2D
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  return sum_over_particles(n, [&](std::ptrdiff_t i) {
           return p.kind[i] == ParticleKind::water ? p.mass * (0.5 * p.velocity[i].squaredNorm() - gravity.dot(p.position[i])) : 0.0;
         }) *
         depth;
}

template <int Dim>
double mechanical_energy(const Particles<Dim>& p, const RigidBodies<Dim>* bodies, const Vec<Dim>& gravity, double depth) {
  double e = water_energy(p, gravity, depth);
  if (bodies)
    for (std::size_t b = 0; b < bodies->bodies().size(); ++b) e += bodies->energy(b);
  return e;
}

template <int Dim>
HealthGuards<Dim>::HealthGuards(const Scene& scene, Particles<Dim>& p, const Kernel<Dim>& kernel,
                                const RigidBodies<Dim>* bodies, const FluidSolver<Dim>& fluid,
                                const TankMotion<Dim>& motion, const RunClock& clock, const Tank<Dim>& tank,
                                const Vec<Dim>& lattice_size)
    : scene_(scene), p_(p), kernel_(kernel), bodies_(bodies), fluid_(fluid), motion_(motion), clock_(clock),
      gravity_(to_vec<Dim>(scene.gravity)), depth_(Dim == 2 ? scene.depth : 1.0) {
  set_domain(tank);
  start_energy_watch(tank, lattice_size);
}

template <int Dim>
void HealthGuards<Dim>::set_domain(const Tank<Dim>& tank) {
  const double dx = scene_.fluid.spacing;
  // The domain a particle may not leave: the tank with its walls, and three times the tank's size
  // beyond an open side (splash leaves an open top and falls back).
  for (int d = 0; d < Dim; ++d) {
    const double pad = (tank.layers + 1) * dx, open = 3 * tank.size[d];
    domain_lo_[d] = tank.origin[d] - (tank.wall[2 * d] ? pad : open);
    domain_hi_[d] = tank.origin[d] + tank.size[d] + (tank.wall[2 * d + 1] ? pad : open);
  }
  wall_top_ = tank.wall[2 * Dim - 1] ? std::numeric_limits<double>::quiet_NaN() : tank.origin[Dim - 1] + tank.size[Dim - 1];
  for (int d = 0; d < Dim; ++d) {
    interior_lo_[d] = tank.origin[d], interior_hi_[d] = tank.origin[d] + tank.size[d];
    walled_[2 * d] = tank.wall[2 * d], walled_[2 * d + 1] = tank.wall[2 * d + 1];
  }
}

template <int Dim>
void HealthGuards<Dim>::start_energy_watch(const Tank<Dim>& tank, const Vec<Dim>& lattice_size) {
  const Vec<Dim>& g = gravity_;
  // The energy watch: what the water and bodies hold at the start, and above the tank's floor (its
  // corner lowest in gravity), the scale of a gain. A moving tank's walls do work: not watched.
  if (motion_.moves()) {
    energy_gain_ = std::numeric_limits<double>::quiet_NaN();
  } else {
    water_energy_start_ = water_energy(p_, gravity_, depth_);
    energy_start_ = mechanical_energy(p_, bodies_, gravity_, depth_);
    double mass = p_.mass * depth_ *
                  static_cast<double>(std::count(p_.kind.begin(), p_.kind.end(), ParticleKind::water));
    if (bodies_)
      for (std::size_t b = 0; b < bodies_->bodies().size(); ++b) {
        body_energy_start_.push_back(bodies_->energy(b));
        if (!bodies_->bodies()[b].input.obstacle) mass += bodies_->bodies()[b].mass;
      }
    double floor = std::numeric_limits<double>::infinity();
    for (int corner = 0; corner < (1 << Dim); ++corner) {
      Vec<Dim> c = tank.origin;
      for (int d = 0; d < Dim; ++d)
        if (corner & (1 << d)) c[d] += lattice_size[d];
      floor = std::min(floor, -g.dot(c));
    }
    energy_scale_ = energy_start_ - mass * floor;
  }
}

template <int Dim>
void HealthGuards<Dim>::check() {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p_.size());
  // the domain is the tank's: in a moving tank, where the particle is in the tank's rest frame
  const bool moving = motion_.moves();
  const auto frame = motion_.frame(clock_.time);
  const auto outside = [&](const Vec<Dim>& x) {
    return !(x.array() >= domain_lo_.array()).all() || !(x.array() <= domain_hi_.array()).all();
  };
  // Water above the walls' top (an open tank) and beyond a side wall's surface by more than a spacing,
  // or out of the domain, went over a wall: it has left the tank, as a flood's spray does over a side
  // wall, and is removed before it falls back down outside the wall (the 3D flood's did, at 0.7 s).
  // Below the top it went through a wall.
  const double dx = scene_.fluid.spacing;
  const auto beyond_side = [&](const Vec<Dim>& x) {
    for (int d = 0; d < Dim - 1; ++d)
      if ((walled_[2 * d] && x[d] < interior_lo_[d] - dx) || (walled_[2 * d + 1] && x[d] > interior_hi_[d] + dx)) return true;
    return false;
  };
  const auto spilled = [&](std::ptrdiff_t i, const Vec<Dim>& x) {
    return p_.kind[i] == ParticleKind::water && x[Dim - 1] > wall_top_ && (outside(x) || beyond_side(x));
  };
  // Water more than a spacing behind a wall's surface (below its top) went through it.
  const auto behind_wall = [&](const Vec<Dim>& x, int& side) {
    if (!(x[Dim - 1] <= wall_top_) && !std::isnan(wall_top_)) return false;  // above an open tank's walls
    for (int d = 0; d < Dim; ++d) {
      side = walled_[2 * d] && x[d] < interior_lo_[d] - dx ? 2 * d : walled_[2 * d + 1] && x[d] > interior_hi_[d] + dx ? 2 * d + 1 : -1;
      if (side >= 0) return true;
    }
    return false;
  };
  // One pass: the first bad particle (n: none), the spilled, the first behind a wall and how many, the
  // water and its fastest speed squared (exact to combine in any order).
  struct Census {
    std::ptrdiff_t bad, spills, behind, first_behind, water;
    double fastest2;
  };
  const auto [bad, spills, behind, first_behind, water, fastest2] = reduce_over_particles(
      n, Census{n, 0, 0, n, 0, 0.0},
      [&](std::ptrdiff_t i, Census& c) {
        const Vec<Dim> x = moving ? frame.to_rest(p_.position[i]) : p_.position[i];
        const bool finite = x.allFinite() && p_.velocity[i].allFinite() && std::isfinite(p_.pressure[i]);
        int side = 0;
        if (finite && spilled(i, x)) ++c.spills;
        else if (!finite || outside(x)) c.bad = std::min(c.bad, i);
        else if (p_.kind[i] == ParticleKind::water && behind_wall(x, side))
          ++c.behind, c.first_behind = std::min(c.first_behind, i);
        if (p_.kind[i] == ParticleKind::water) {
          ++c.water;
          c.fastest2 = std::max(c.fastest2, p_.velocity[i].squaredNorm());
        }
      },
      [](Census& all, const Census& c) {
        all.bad = std::min(all.bad, c.bad), all.first_behind = std::min(all.first_behind, c.first_behind);
        all.spills += c.spills, all.behind += c.behind, all.water += c.water;
        all.fastest2 = std::max(all.fastest2, c.fastest2);
      });
  // Water behind a wall: counted, the first named in the run's summary; a leak, many at once, stops the
  // run (a particle squeezed into a corner between a body and a wall is not one: docs/stability.md).
  if (behind > 0 && bad == n) {
    int side = 0;
    const Vec<Dim> x = moving ? frame.to_rest(p_.position[first_behind]) : p_.position[first_behind];
    behind_wall(x, side);
    if (through_walls_.most == 0) {
      through_walls_.first_time = clock_.time;
      through_walls_.first_particle = p_.id[first_behind];
      through_walls_.first_wall = wall_names(Dim)[side];
    }
    through_walls_.most = std::max(through_walls_.most, static_cast<std::size_t>(behind));
    const double allowed = std::max(10.0, scene_.health.through_walls * static_cast<double>(water));
    if (static_cast<double>(behind) > allowed)
      throw std::runtime_error(fmt::format(
          "unstable at step {}, t = {:.6g} s: {} water particles are more than a spacing behind the tank's walls, "
          "leaking through them (particle {} behind the {} wall, x = [{:.4g}] m); try {}, more "
          "tank.wall_layers (health.through_walls is the limit, {} of the water)",
          clock_.steps, clock_.time, behind, p_.id[first_behind], wall_names(Dim)[side],
          fmt::join(p_.position[first_behind].data(), p_.position[first_behind].data() + Dim, ", "),
          fluid_.step_keys(), scene_.health.through_walls));
  }
  // The step was planned for time.cfl h of motion at its fastest: water that moved more than h in it,
  // and more than twice the plan, accelerated several-fold within one step, which a stable flow does not.
  const double planned = fluid_.planned_motion();
  if (bad == n && std::sqrt(fastest2) * clock_.dt > std::max(1.0, 2 * planned) * kernel_.h()) {
    std::ptrdiff_t fastest = 0;
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (p_.kind[i] == ParticleKind::water && p_.velocity[i].squaredNorm() == fastest2) fastest = i;
    throw std::runtime_error(fmt::format(
        "unstable at step {}, t = {:.6g} s: water particle {} moved {:.3g} h in one step (|u| = {:.4g} m/s, dt = {:.4g} s, "
        "x = [{:.4g}] m), a CFL breach: the step was planned for {} h; try {}",
        clock_.steps, clock_.time, p_.id[fastest], std::sqrt(fastest2) * clock_.dt / kernel_.h(), std::sqrt(fastest2), clock_.dt,
        fmt::join(p_.position[fastest].data(), p_.position[fastest].data() + Dim, ", "),
        fluid_.planned_motion_text(), fluid_.step_keys()));
  }
  if (spills > 0 && bad == n) {
    if (spilled_ == 0) first_spill_ = clock_.time;
    spilled_ += static_cast<std::size_t>(spills);
    p_.remove([&](std::size_t i) {
      const Vec<Dim> x = moving ? frame.to_rest(p_.position[i]) : p_.position[i];
      return spilled(static_cast<std::ptrdiff_t>(i), x);
    });
    watch_energy();
    return;  // the neighbour list and every per-particle array follow the new count at their next use
  }
  if (bad == n) return watch_energy();
  stop_at_bad_particle(bad);
}

// A particle that left the domain or holds a non-finite value stops the run, naming it and its body.
template <int Dim>
void HealthGuards<Dim>::stop_at_bad_particle(std::ptrdiff_t bad) const {
  const auto& x = p_.position[bad];
  const auto& u = p_.velocity[bad];
  std::string xs, us;
  for (int d = 0; d < Dim; ++d) {
    xs += fmt::format("{}{:.4g}", d ? ", " : "", x[d]);
    us += fmt::format("{}{:.4g}", d ? ", " : "", u[d]);
  }
  const bool finite = x.allFinite() && u.allFinite() && std::isfinite(p_.pressure[bad]);
  // a body's or solid's particle names its body: a body thrown out of the tank says which one
  const ParticleKind kind = p_.kind[bad];
  const std::string cause = finite ? "left the domain" : "has a non-finite state";
  const std::string what =
      kind == ParticleKind::water ? "water particle"
      : kind == ParticleKind::wall ? "wall particle"
      : fmt::format("particle of body '{}'", bodies_ ? bodies_->bodies()[p_.owner[bad]].input.name : "?");
  throw std::runtime_error(fmt::format(
      "unstable at step {}, t = {:.6g} s: {} {} {} (x = [{}] m, u = [{}] m/s, P = {:.4g} Pa); "
      "try {}",
      clock_.steps, clock_.time, what, p_.id[bad], cause, xs, us,
      p_.pressure[bad], fluid_.step_keys()));
}

template <int Dim>
void HealthGuards<Dim>::watch_energy() {
  if (std::isnan(energy_gain_) || !(energy_scale_ > 0)) return;
  const double gain = (mechanical_energy(p_, bodies_, gravity_, depth_) - energy_start_) / energy_scale_;
  energy_gain_ = std::max(energy_gain_, gain);
  // Viscosity, the projection, absorbers and contacts only take energy; the shifting's and the
  // projection's density corrections move it by a fraction of a percent (docs/stability.md).
  const double limit = scene_.health.energy_gain;
  if (bodies_ && bodies_->contact_work() > limit * energy_scale_)
    throw std::runtime_error(fmt::format(
        "unstable at step {}, t = {:.6g} s: the bodies' contacts did {:.4g} J of work on them, {:.3g} % of the {:.4g} J "
        "the water and bodies started with above the floor; contacts with fixed walls and between bodies only take "
        "energy (Bullet's contact solver pushed bodies apart); try a smaller time.max_dt (health.energy_gain is the limit)",
        clock_.steps, clock_.time, bodies_->contact_work(), 100 * bodies_->contact_work() / energy_scale_, energy_scale_));
  if (!(gain > limit)) return;
  const double water = water_energy(p_, gravity_, depth_) - water_energy_start_;
  std::string culprit = fmt::format("the water gained {:.4g} J", water);
  // the other couplings for the body that gained the most (ISPH; WCSPH's hand-off is always explicit)
  std::string advice;
  if (bodies_ && !body_energy_start_.empty()) {
    std::size_t worst = 0;
    double most = -std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < body_energy_start_.size(); ++b)
      if (const double e = bodies_->energy(b) - body_energy_start_[b]; e > most) most = e, worst = b;
    const auto& body = bodies_->bodies()[worst];
    culprit += fmt::format(", body '{}' the most of the bodies, {:.4g} J", body.input.name, most);
    if (fluid_.solves_pressure())
      advice = body.coupling == BodyCoupling::projected      ? "coupling: bullet-shell for it, "
               : body.coupling == BodyCoupling::strong_shell ? "coupling: koshizuka-oka or a finer fluid.spacing for it, "
                                                             : "coupling: bullet for it, ";
  }
  throw std::runtime_error(fmt::format(
      "unstable at step {}, t = {:.6g} s: the water's and bodies' energy grew by {:.3g} % of the {:.4g} J they "
      "started with above the floor, in a tank with no source of energy ({}); try {}{} (health.energy_gain is the limit)",
      clock_.steps, clock_.time, 100 * gain, energy_scale_, culprit, advice, fluid_.step_keys()));
}

template class HealthGuards<2>;
template class HealthGuards<3>;
template double water_energy(const Particles<2>&, const Vec<2>&, double);
template double water_energy(const Particles<3>&, const Vec<3>&, double);
template double mechanical_energy(const Particles<2>&, const RigidBodies<2>*, const Vec<2>&, double);
template double mechanical_energy(const Particles<3>&, const RigidBodies<3>*, const Vec<3>&, double);

}  // namespace flotsam
