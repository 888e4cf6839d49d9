// Water particles closer than half a spacing are pushed apart and their approach stopped: the collision
// model of the MPS method (Koshizuka, Nobe & Oka 1998), for the pairs the pressure cannot part (the
// kernel's gradient vanishes as two particles meet, and the corrected pressure gradient exerts nothing
// between particles of one pressure; what clumps did without it: docs/stability.md, "A clump of water").
// Surface water (spray, a jet's tip) is left alone: it has room, and its meetings are the splash's own.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "neighbour_list.hpp"
#include "particles.hpp"

namespace flotsam {

template <int Dim>
class ParticleCollisions {
 public:
  // Pairs of water particles nearer than `distance`, neither of them surface water (free surface, and
  // not trapped: fluid_count[i] >= trapped), each moved away from the other by a quarter of the shortfall
  // (the pair by half: a particle can be in several pairs at once) and given half of their relative
  // velocity of approach along the line between them (an inelastic meeting: momentum kept, kinetic
  // energy only lost). Returns the number of pairs.
  std::size_t apply(Particles<Dim>& p, const NeighbourList<Dim>& nl, const std::vector<std::uint16_t>& fluid_count,
                    int trapped, double distance);
  std::size_t bytes() const {
    std::size_t s = 0;
    for (const auto& found : found_) s += held_bytes(found);
    return s;
  }

 private:
  struct Increment {
    std::uint32_t i;
    Vec<Dim> move, kick;  // of position and velocity
  };
  // per thread: the particles it found in pairs (few: the rest have no increment), kept between steps
  std::vector<std::vector<Increment>> found_;
};

}  // namespace flotsam
