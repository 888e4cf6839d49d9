#include "neighbour_list.hpp"
#include "parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace flotsam {

template <int Dim>
bool NeighbourList<Dim>::update(Particles<Dim>& p) {
  if (position_at_build_.size() != p.size()) {
    rebuild(p);
    return true;
  }
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  const double max_d2 =
      max_over_particles(n, 0.0, [&](std::ptrdiff_t i) { return (p.position[i] - position_at_build_[i]).squaredNorm(); });
  if (4.0 * max_d2 < skin_ * skin_) return false;
  rebuild(p);
  return true;
}

template <int Dim>
void NeighbourList<Dim>::rebuild(Particles<Dim>& p) {
  sort_by_cell(p);
  search(p);
  position_at_build_ = p.position;  // same size every time: no allocation after the first build
  ++rebuilds_;
}

template <int Dim>
void NeighbourList<Dim>::restore(Particles<Dim>& p, const StateArchive& a, const std::string& name) {
  std::vector<V> built;
  a.get(name, built);
  if (built.size() != p.size()) {  // water left the run since the last build: the next update builds it
    position_at_build_.clear();
    return;
  }
  p.position.swap(built);
  sort_by_cell(p);
  search(p);
  p.position.swap(built);
  position_at_build_ = std::move(built);
  // the sort kept the order: the positions the particles have now belong to the same ones
  for (std::size_t i = 0; i < p.size(); ++i)
    if (order_[i] != i) throw std::runtime_error("checkpoint: the particles are not in their neighbour list's order");
}

template <int Dim>
void NeighbourList<Dim>::sort_by_cell(Particles<Dim>& p) {
  const std::size_t n = p.size();
  const double cell = cell_size();
  const V far = V::Constant(std::numeric_limits<double>::max());
  using Bounds = std::pair<V, V>;  // lowest and highest coordinates
  const auto [lo, hi] = reduce_over_particles(
      static_cast<std::ptrdiff_t>(n), Bounds(far, -far),
      [&](std::ptrdiff_t i, Bounds& b) { b.first = b.first.cwiseMin(p.position[i]), b.second = b.second.cwiseMax(p.position[i]); },
      [](Bounds& all, const Bounds& b) { all.first = all.first.cwiseMin(b.first), all.second = all.second.cwiseMax(b.second); });
  if (!lo.allFinite() || !hi.allFinite())
    throw std::runtime_error("neighbour search: a particle position is not finite");
  origin_ = lo;
  std::int64_t total = 1;
  for (int d = 0; d < Dim; ++d) {
    cells_[d] = static_cast<std::int64_t>((hi[d] - lo[d]) / cell) + 1;
    total *= cells_[d];
  }
  // A runaway particle would make the grid huge; the run loop's domain check normally stops it first.
  if (total > std::int64_t(64) * std::int64_t(n) + 1000000)
    throw std::runtime_error("neighbour search: particles spread over " + std::to_string(total) +
                             " cells; a particle has left the domain");

  // Sort key 2 c + (wall): within each cell the non-wall particles come first, so that a wall particle,
  // which pairs with water only, visits only the water part of each cell.
  cell_of_.resize(n);
  cell_start_.assign(2 * static_cast<std::size_t>(total) + 1, 0);
  for_each_particle(static_cast<std::ptrdiff_t>(n), [&](std::ptrdiff_t i) {
    std::int64_t c = 0;
    for (int d = Dim - 1; d >= 0; --d)
      c = c * cells_[d] + static_cast<std::int64_t>((p.position[i][d] - origin_[d]) / cell);
    cell_of_[i] = static_cast<std::uint32_t>(2 * c + (p.kind[i] == ParticleKind::wall));
  });
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::int64_t k = 0; k < 2 * total; ++k) cell_start_[k + 1] += cell_start_[k];
  // Counting sort, stable: particles of one cell keep their relative order.
  order_.resize(n);
  {
    std::vector<std::uint32_t>& next = count_;  // reuse as the scatter cursor
    next.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[next[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
  p.reorder(order_);
}

template <int Dim>
template <class Visit>
std::uint32_t NeighbourList<Dim>::for_each_candidate(const Particles<Dim>& p, std::ptrdiff_t i, Visit&& f) const {
  using Cell = Eigen::Matrix<std::int64_t, Dim, 1>;
  const double cell = cell_size(), r2max = radius() * radius();
  const V& xi = p.position[i];
  const bool wall_i = p.kind[i] == ParticleKind::wall;
  Cell ci;
  for (int d = 0; d < Dim; ++d) ci[d] = static_cast<std::int64_t>((xi[d] - origin_[d]) / cell);
  std::uint32_t k = 0;
  auto visit = [&](std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t j = begin; j < end; ++j) {
      if (static_cast<std::ptrdiff_t>(j) == i) continue;
      if ((p.position[j] - xi).squaredNorm() < r2max) f(k++, j);
    }
  };
  // Cells of half the radius: the rows of 5 cells along x (consecutive in memory) at the 5^(Dim-1)
  // offsets across it; 58 % of the volume the 27 cells of a full radius hold in 3D.
  const std::int64_t x0 = std::max<std::int64_t>(ci[0] - reach, 0), x1 = std::min<std::int64_t>(ci[0] + reach, cells_[0] - 1);
  Cell o = Cell::Constant(-reach);
  for (;;) {
    bool inside = true;
    std::int64_t row = 0;  // the cell index of (0, ci[1] + o[1], ...)
    for (int d = Dim - 1; d >= 1; --d) {
      const std::int64_t cd = ci[d] + o[d];
      inside = inside && cd >= 0 && cd < cells_[d];
      row = row * cells_[d] + cd;
    }
    if (inside) {
      row *= cells_[0];
      if (!wall_i) {  // water and owned particles pair with everything: the row's cells in one range
        visit(cell_start_[2 * (row + x0)], cell_start_[2 * (row + x1) + 2]);
      } else {  // [2c, 2c+1): a cell's non-wall particles; [2c+1, 2c+2): its walls, which no wall pairs with
        for (std::int64_t c = row + x0; c <= row + x1; ++c) visit(cell_start_[2 * c], cell_start_[2 * c + 1]);
      }
    }
    int d = 1;
    while (d < Dim && ++o[d] > reach) o[d++] = -reach;
    if (d == Dim) return k;
  }
}

template <int Dim>
void NeighbourList<Dim>::search(const Particles<Dim>& p) {
  // A block of particles at a time, each block's candidates packed in its own buffer: room for the most
  // crowded particle at every particle filled memory with the dry walls' (docs/performance.md). The
  // water's and owners' candidates come from the cells; a wall's, water and owners only, from theirs (the
  // distance test is symmetric): a wall would search 5^Dim cells for the few water near it.
  const std::size_t n = p.size(), blocks = (n + block - 1) / block;
  count_.resize(n);
  offset_.resize(n);
  blocks_.resize(blocks);
  used_.resize(blocks);
  search_by_cells(p);
  count_walls(p);
  place_walls(p);
  fill_walls(p);
}

template <int Dim>
void NeighbourList<Dim>::search_by_cells(const Particles<Dim>& p) {
  // A buffer has the room one build needed and an eighth more; a block that outgrows it is given room and
  // searched again (place_walls gives it the walls' room, and less if it needs less than two thirds).
  const std::size_t n = p.size(), blocks = blocks_.size();
  auto fill = [&](std::ptrdiff_t b) -> std::size_t {
    std::vector<std::uint32_t>& list = blocks_[b];
    std::size_t used = 0, most = 0;
    for (std::size_t i = b * block, e = std::min(n, i + block); i < e; ++i) {
      count_[i] = 0;
      if (p.kind[i] == ParticleKind::wall) continue;
      offset_[i] = static_cast<std::uint32_t>(used);
      count_[i] = for_each_candidate(p, static_cast<std::ptrdiff_t>(i), [&](std::uint32_t k, std::uint32_t j) {
        if (used + k < list.size()) list[used + k] = j;
      });
      used += count_[i];
      most = std::max<std::size_t>(most, count_[i]);
    }
    used_[b] = used;
    return most;
  };
  capacity_ = max_over_blocks(static_cast<std::ptrdiff_t>(blocks), fill);
  outgrown_.clear();
  for (std::size_t b = 0; b < blocks; ++b)
    if (used_[b] > blocks_[b].size()) {
      outgrown_.push_back(static_cast<std::uint32_t>(b));
      blocks_[b] = std::vector<std::uint32_t>();
      blocks_[b].resize(used_[b] + used_[b] / 8);
    }
  max_over_blocks(static_cast<std::ptrdiff_t>(outgrown_.size()), [&](std::ptrdiff_t k) { return fill(outgrown_[k]); });
}

template <int Dim>
template <class F>
void NeighbourList<Dim>::for_each_wall_candidate(const Particles<Dim>& p, F&& f) const {
  for_each_neighbourhood(static_cast<std::ptrdiff_t>(p.size()), [&](std::ptrdiff_t i) {
    if (p.kind[i] == ParticleKind::wall) return;
    for (const std::uint32_t j : of(i))
      if (p.kind[j] == ParticleKind::wall) f(static_cast<std::uint32_t>(i), j);
  });
}

template <int Dim>
void NeighbourList<Dim>::count_walls(const Particles<Dim>& p) {
  for_each_wall_candidate(p, [&](std::uint32_t, std::uint32_t j) {
    std::atomic_ref<std::uint32_t>(count_[j]).fetch_add(1, std::memory_order_relaxed);
  });
}

template <int Dim>
void NeighbourList<Dim>::place_walls(const Particles<Dim>& p) {
  // Each block's walls after its water and owners; the block's buffer keeps their candidates.
  const std::size_t n = p.size();
  const std::size_t most = max_over_blocks(static_cast<std::ptrdiff_t>(blocks_.size()), [&](std::ptrdiff_t b) {
    std::size_t used = used_[b], most = 0;
    for (std::size_t i = b * block, e = std::min(n, i + block); i < e; ++i)
      if (p.kind[i] == ParticleKind::wall) {
        offset_[i] = static_cast<std::uint32_t>(used);
        used += count_[i];
        most = std::max<std::size_t>(most, count_[i]);
      }
    std::vector<std::uint32_t>& list = blocks_[b];
    if (used > list.size() || 3 * used < 2 * list.size()) {
      std::vector<std::uint32_t> resized(used + used / 8);
      std::copy_n(list.begin(), used_[b], resized.begin());
      list.swap(resized);
    }
    used_[b] = used;
    return most;
  });
  capacity_ = std::max(capacity_, most);
}

template <int Dim>
void NeighbourList<Dim>::fill_walls(const Particles<Dim>& p) {
  // Each wall's offset serves as its cursor, then goes back to its start; the candidates are sorted into
  // the cells' order (ascending, as a search from the wall gives them), so that sums over them are the same.
  for_each_wall_candidate(p, [&](std::uint32_t i, std::uint32_t j) {
    const std::uint32_t k = std::atomic_ref<std::uint32_t>(offset_[j]).fetch_add(1, std::memory_order_relaxed);
    blocks_[j / block][k] = i;
  });
  for_each_neighbourhood(static_cast<std::ptrdiff_t>(p.size()), [&](std::ptrdiff_t j) {
    if (p.kind[j] != ParticleKind::wall) return;
    offset_[j] -= count_[j];
    std::uint32_t* first = blocks_[j / block].data() + offset_[j];
    std::sort(first, first + count_[j]);
  });
}

template class NeighbourList<2>;
template class NeighbourList<3>;

}  // namespace flotsam
