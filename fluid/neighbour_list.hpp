// Cell-list neighbour search with a Verlet skin. Particles are re-sorted by cell at every rebuild so
// that neighbours are close in memory; the list is rebuilt only when some particle has moved more
// than half the skin since the last build, so in between the stored pairs still contain every pair
// closer than the kernel support. A wall particle's list holds no other wall: no term of the fluid
// pairs two walls, and walls are most of the particles of a tank; it is gathered from the lists of the
// water and owners near it, which the cells give. Every list is in ascending order.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "memory.hpp"
#include "particles.hpp"

namespace flotsam {

template <int Dim>
class NeighbourList {
 public:
  using V = Vec<Dim>;

  NeighbourList(double support, double skin) : support_(support), skin_(skin) {}

  // Rebuilds (and re-sorts `p`) if the motion since the last build requires it; true if it did.
  bool update(Particles<Dim>& p);
  // A checkpoint: the positions at the last build. restore() builds the list again from them, as it
  // was: the particles are still in that build's order, which the sort by cell then keeps.
  void save(StateArchive& a, const std::string& name) const { a.put(name, position_at_build_); }
  void restore(Particles<Dim>& p, const StateArchive& a, const std::string& name);
  void rebuild(Particles<Dim>& p);

  // Candidates within support + skin of particle i (i itself excluded); callers test the distance.
  std::span<const std::uint32_t> of(std::size_t i) const {
    return {blocks_[i / block].data() + offset_[i], count_[i]};
  }
  double support() const { return support_; }
  std::size_t capacity() const { return capacity_; }  // no particle has more candidates
  double radius() const { return support_ + skin_; }
  std::size_t rebuilds() const { return rebuilds_; }
  std::size_t bytes() const {
    std::size_t s = held_bytes(cell_of_, cell_start_, order_, blocks_, offset_, count_, used_, outgrown_, position_at_build_);
    for (const auto& b : blocks_) s += held_bytes(b);
    return s;
  }

 private:
  void sort_by_cell(Particles<Dim>& p);
  void search(const Particles<Dim>& p);
  void search_by_cells(const Particles<Dim>& p);  // the water's and owners' candidates
  void count_walls(const Particles<Dim>& p);       // a wall's: the water and owners that have it
  void place_walls(const Particles<Dim>& p);
  void fill_walls(const Particles<Dim>& p);
  // f(i, j) for every wall candidate j of every particle i that is not a wall
  template <class F>
  void for_each_wall_candidate(const Particles<Dim>& p, F&& f) const;
  // Calls f(k, j) for the k-th candidate j of particle i, in the cells' order; returns their count.
  template <class Visit>
  std::uint32_t for_each_candidate(const Particles<Dim>& p, std::ptrdiff_t i, Visit&& f) const;

  // cells of half the search radius: a neighbour is at most `reach` cells away along each axis
  static constexpr std::int64_t reach = 2;
  double cell_size() const { return radius() / reach; }
  double support_, skin_;
  std::size_t rebuilds_ = 0;
  // grid
  V origin_ = V::Zero();
  Eigen::Matrix<std::int64_t, Dim, 1> cells_ = Eigen::Matrix<std::int64_t, Dim, 1>::Ones();
  std::vector<std::uint32_t> cell_of_, cell_start_, order_;
  // list: blocks of `block` consecutive particles, each with its candidates packed in one buffer; per
  // particle, where its own start in its block's buffer, and how many
  static constexpr std::size_t block = 512;
  std::size_t capacity_ = 0;
  std::vector<std::vector<std::uint32_t>> blocks_;
  std::vector<std::uint32_t> offset_, count_;
  std::vector<std::size_t> used_;        // per block: the candidates it holds
  std::vector<std::uint32_t> outgrown_;  // the blocks that lacked room
  std::vector<V> position_at_build_;
};

}  // namespace flotsam
