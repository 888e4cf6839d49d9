// Structure-of-arrays particle storage: one array per field, all indexed alike.
// Holds no global state, so several stores (later: one per MPI rank with halo copies) can coexist.
#pragma once
#include <cstdint>
#include <vector>

#include "memory.hpp"
#include "state_archive.hpp"
#include "parallel.hpp"
#include "vec.hpp"

namespace flotsam {

// Written as the HDF5 `kind` dataset: keep the values stable. The fluid sees owners, not what owns them:
// an owner is a group of particles that something outside the water moves as one (bodies/ does).
//   wall:     the tank's walls, fixed or moved with the tank;
//   boundary: a wall with an owner, whose velocity and acceleration the owner sets each step (a moving
//             wall to the water; a fixed one for an owner that never moves);
//   solid:    solved as fluid of its own material density, then moved as one with its owner's other
//             particles (velocity averaging, bodies/passive_solid.hpp);
//   rigid:    the same, but coupled by the pressure to the water and its own owner only; what it meets
//             besides is its owner's to resolve (pressure_coupled).
enum class ParticleKind : std::uint8_t { water = 0, wall = 1, boundary = 2, solid = 3, rigid = 4 };

// Takes part in the flow equations (predictor, pressure solve, pressure gradient) as fluid.
inline bool is_fluid(ParticleKind k) { return k == ParticleKind::water || k == ParticleKind::solid || k == ParticleKind::rigid; }
// A particle solved as fluid of its own material density (solid or rigid).
inline bool is_solid(ParticleKind k) { return k == ParticleKind::solid || k == ParticleKind::rigid; }

template <int Dim>
struct Particles {
  using V = Vec<Dim>;

  std::vector<V> position;
  std::vector<V> velocity;      // water: the flow velocity; wall: the wall's prescribed velocity
  std::vector<V> acceleration;  // water: of the last sub-step; wall: the prescribed acceleration
  std::vector<V> normal;        // wall: unit normal into the water; water: zero
  std::vector<double> pressure;
  std::vector<double> density;  // kernel summation density
  std::vector<double> material_density;  // rho0 of the water; a solid or rigid particle's: its own
  std::vector<std::uint8_t> free_surface;
  std::vector<ParticleKind> kind;
  std::vector<std::uint32_t> id;  // stable identity: particles are re-sorted for locality
  std::vector<std::int32_t> owner;  // boundary, solid and rigid particles: their owner's index; -1 for water and walls
  // Particles placed in a frame of their own (an owner's, about its centre of mass; a moving tank's):
  // their place in local and local_normal, -1 for the others. Per place, not per particle: most
  // particles (water, a fixed tank's walls) have none.
  std::vector<std::int32_t> frame_place;
  std::vector<V> local;         // position in the frame
  std::vector<V> local_normal;  // outward normal of the nearest surface, in the frame

  const V& local_of(std::size_t i) const { return local[frame_place[i]]; }
  const V& local_normal_of(std::size_t i) const { return local_normal[frame_place[i]]; }
  // Places particle i at x in its frame, with normal n there (set-up: may allocate).
  void set_local(std::size_t i, const V& x, const V& n) {
    if (frame_place[i] < 0) {
      frame_place[i] = static_cast<std::int32_t>(local.size());
      local.push_back(x), local_normal.push_back(n);
      return;
    }
    local[frame_place[i]] = x, local_normal[frame_place[i]] = n;
  }

  // Whether the projection couples i and j (the pressure system's pair, the pressure gradient, the
  // viscous term): always, except a rigid particle with a wall or another owner's particle: its owner's
  // contacts hold those (through the pressure, a rigid group resting on the floor put no weight on its
  // contacts and so had no friction, and slid).
  bool pressure_coupled(std::size_t i, std::size_t j) const {
    const ParticleKind a = kind[i], b = kind[j];
    if (a != ParticleKind::rigid && b != ParticleKind::rigid) return true;
    if (a == ParticleKind::water || b == ParticleKind::water) return true;
    return a == b && owner[i] == owner[j];
  }

  double mass = 0;    // of a water particle, rho0 V (a solid particle's is material_density V)
  double volume = 0;  // dx^Dim

  std::size_t size() const { return position.size(); }

  void add(const V& x, ParticleKind k, const V& v = V::Zero(), const V& n = V::Zero()) {
    id.push_back(static_cast<std::uint32_t>(position.size()));
    position.push_back(x);
    velocity.push_back(v);
    acceleration.push_back(V::Zero());
    normal.push_back(n);
    pressure.push_back(0.0);
    density.push_back(0.0);
    material_density.push_back(0.0);
    free_surface.push_back(0);
    kind.push_back(k);
    owner.push_back(-1);
    frame_place.push_back(-1);
  }

  // Every field, in the particles' present order (the neighbour list's cells depend on it).
  void save(StateArchive& a) const {
    a.put("particles/position", position), a.put("particles/velocity", velocity);
    a.put("particles/acceleration", acceleration), a.put("particles/normal", normal);
    a.put("particles/pressure", pressure), a.put("particles/density", density);
    a.put("particles/material_density", material_density);
    a.put_integers("particles/free_surface", free_surface), a.put_integers("particles/kind", kind);
    a.put_integers("particles/id", id), a.put_integers("particles/owner", owner);
    a.put_integers("particles/frame_place", frame_place);
    a.put("particles/local", local), a.put("particles/local_normal", local_normal);
    a.put("particles/mass", mass), a.put("particles/volume", volume);
  }
  void restore(const StateArchive& a) {
    a.get("particles/position", position), a.get("particles/velocity", velocity);
    a.get("particles/acceleration", acceleration), a.get("particles/normal", normal);
    pressure = a.reals("particles/pressure"), density = a.reals("particles/density");
    material_density = a.reals("particles/material_density");
    a.get_integers("particles/free_surface", free_surface), a.get_integers("particles/kind", kind);
    a.get_integers("particles/id", id), a.get_integers("particles/owner", owner);
    a.get_integers("particles/frame_place", frame_place);
    a.get("particles/local", local), a.get("particles/local_normal", local_normal);
    mass = a.real("particles/mass"), volume = a.real("particles/volume");
    const std::size_t n = position.size();
    for (std::size_t m : {velocity.size(), acceleration.size(), normal.size(), pressure.size(), density.size(),
                          material_density.size(), free_surface.size(), kind.size(), id.size(), owner.size(),
                          frame_place.size()})
      if (m != n) throw std::runtime_error("checkpoint: the particles' fields are of different lengths");
    const std::int64_t places = static_cast<std::int64_t>(local.size());
    if (local_normal.size() != local.size())
      throw std::runtime_error("checkpoint: the frames' positions and normals are of different lengths");
    for (std::int32_t k : frame_place)
      if (k < -1 || k >= places)
        throw std::runtime_error("checkpoint: a particle's place in its frame is not among the places held");
  }

  // The fields and the reordering's scratch, in bytes.
  std::size_t bytes() const {
    return held_bytes(position, velocity, acceleration, normal, pressure, density, material_density, free_surface, kind,
                      id, owner, frame_place, local, local_normal) +
           held_bytes(scratch_vec_, scratch_double_, scratch_u8_, scratch_kind_, scratch_u32_, scratch_i32_);
  }

  std::size_t count(ParticleKind k) const {
    std::size_t n = 0;
    for (auto c : kind) n += c == k;
    return n;
  }

  // Reorders every field: new index i holds old particle order[i]. The scratch buffers keep
  // their capacity, so calling this inside the time step does not allocate after the first time.
  void reorder(const std::vector<std::uint32_t>& order) {
    permute(position, order, scratch_vec_);
    permute(velocity, order, scratch_vec_);
    permute(acceleration, order, scratch_vec_);
    permute(normal, order, scratch_vec_);
    permute(pressure, order, scratch_double_);
    permute(density, order, scratch_double_);
    permute(material_density, order, scratch_double_);
    permute(free_surface, order, scratch_u8_);
    permute(kind, order, scratch_kind_);
    permute(id, order, scratch_u32_);
    permute(owner, order, scratch_i32_);
    permute(frame_place, order, scratch_i32_);
  }

  // Removes the particles for which drop(i) is true, keeping the others in their order; the ids of those
  // left are renumbered 0..n-1 in the order of their old ids, so that the frames, written in id order,
  // keep every remaining particle's place relative to the others (water that spills out of the tank).
  template <class Drop>
  void remove(Drop&& drop) {
    std::vector<char> keep(size());
    std::vector<std::uint32_t> rank(size() + 1, 0);
    for (std::size_t i = 0; i < size(); ++i)
      if ((keep[i] = !drop(i))) rank[id[i] + 1] = 1;
    for (std::size_t k = 0; k < size(); ++k) rank[k + 1] += rank[k];  // rank[old id] = new id
    std::vector<std::uint32_t> ids;
    for (std::size_t i = 0; i < size(); ++i)
      if (keep[i]) ids.push_back(rank[id[i]]);
    retain([&](std::size_t i) { return keep[i] != 0; });
    id.swap(ids);
  }

  // Keeps the particles for which keep(i) is true, in order, and renumbers their ids 0..n-1
  // (set-up only: water that an owner's particles displace is removed before the run starts).
  template <class Keep>
  void retain(Keep&& keep) {
    std::vector<std::uint32_t> order;
    for (std::size_t i = 0; i < size(); ++i)
      if (keep(i)) order.push_back(static_cast<std::uint32_t>(i));
    const auto take = [&](auto& field) {
      std::remove_reference_t<decltype(field)> out;
      out.reserve(order.size());
      for (auto i : order) out.push_back(field[i]);
      field.swap(out);
    };
    take(position), take(velocity), take(acceleration), take(normal), take(pressure), take(density), take(material_density);
    take(free_surface), take(kind), take(owner), take(frame_place);  // the places of those dropped stay unused
    id.resize(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) id[i] = static_cast<std::uint32_t>(i);
  }

 private:
  template <class T>
  static void permute(std::vector<T>& field, const std::vector<std::uint32_t>& order,
                      std::vector<T>& scratch) {
    scratch.resize(field.size());
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(field.size());
    for_each_particle(n, [&](std::ptrdiff_t i) { scratch[i] = field[order[i]]; });
    field.swap(scratch);
  }

  std::vector<V> scratch_vec_;
  std::vector<double> scratch_double_;
  std::vector<std::uint8_t> scratch_u8_;
  std::vector<ParticleKind> scratch_kind_;
  std::vector<std::uint32_t> scratch_u32_;
  std::vector<std::int32_t> scratch_i32_;
};

}  // namespace flotsam
