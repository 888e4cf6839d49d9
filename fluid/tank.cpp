#include "tank.hpp"

#include <cmath>

namespace flotsam {

template <int Dim>
double lattice_kernel_sum(const Kernel<Dim>& k, double dx) {
  const int n = static_cast<int>(std::ceil(k.support() / dx)) + 1;
  double sum = 0;
  Eigen::Matrix<int, Dim, 1> i = Eigen::Matrix<int, Dim, 1>::Constant(-n);
  for (;;) {
    sum += k.W(dx * i.template cast<double>().norm());
    int d = 0;
    while (d < Dim && ++i[d] > n) i[d++] = -n;
    if (d == Dim) break;
  }
  return sum;
}

template <int Dim>
void add_tank_walls(Particles<Dim>& p, const Tank<Dim>& tank, double dx) {
  // Per axis: coordinates with a tag, -1 in the low wall, 0 inside, +1 in the high wall.
  std::array<std::vector<std::pair<double, int>>, Dim> axis;
  for (int d = 0; d < Dim; ++d) {
    const double L = tank.size[d];
    if (tank.wall[2 * d])
      for (int k = tank.layers - 1; k >= 0; --k) axis[d].push_back({-(k + 0.5) * dx, -1});
    for (int i = 0, n = interior_cells(L, dx); i < n; ++i) axis[d].push_back({(i + 0.5) * dx, 0});
    if (tank.wall[2 * d + 1])
      for (int k = 0; k < tank.layers; ++k) axis[d].push_back({L + (k + 0.5) * dx, +1});
  }
  Eigen::Matrix<int, Dim, 1> i = Eigen::Matrix<int, Dim, 1>::Zero();
  for (;;) {
    bool in_wall = false;
    Vec<Dim> x, normal = Vec<Dim>::Zero();
    for (int d = 0; d < Dim; ++d) {
      x[d] = tank.origin[d] + axis[d][i[d]].first;
      in_wall = in_wall || axis[d][i[d]].second != 0;
      normal[d] = -axis[d][i[d]].second;  // into the tank; corners take the diagonal
    }
    if (in_wall) p.add(x, ParticleKind::wall, Vec<Dim>::Zero(), normal.normalized());
    int d = 0;
    while (d < Dim && ++i[d] >= static_cast<int>(axis[d].size())) i[d++] = 0;
    if (d == Dim) break;
  }
}

template <int Dim>
std::size_t add_water(Particles<Dim>& p, const Tank<Dim>& tank, const std::vector<Box<Dim>>& boxes,
                      double dx) {
  Eigen::Matrix<int, Dim, 1> n;
  std::size_t cells = 1;
  for (int d = 0; d < Dim; ++d) {
    n[d] = interior_cells(tank.size[d], dx);
    cells *= static_cast<std::size_t>(std::max(n[d], 0));
  }
  if (cells == 0) return 0;
  std::vector<std::uint8_t> filled(cells, 0);  // the union, on the tank lattice
  for (const auto& b : boxes) {
    Eigen::Matrix<int, Dim, 1> lo, hi;
    for (int d = 0; d < Dim; ++d) {
      const auto [first, last] = cells_within(b.min[d] - tank.origin[d], b.max[d] - tank.origin[d], n[d], dx);
      lo[d] = static_cast<int>(first), hi[d] = static_cast<int>(last);
      if (hi[d] <= lo[d]) goto next_box;
    }
    {
      Eigen::Matrix<int, Dim, 1> i = lo;
      for (;;) {
        std::size_t c = 0;
        for (int d = Dim - 1; d >= 0; --d) c = c * n[d] + i[d];
        filled[c] = 1;
        int d = 0;
        while (d < Dim && ++i[d] >= hi[d]) i[d] = lo[d], ++d;
        if (d == Dim) break;
      }
    }
  next_box:;
  }
  std::size_t added = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    if (!filled[c]) continue;
    Vec<Dim> x;
    std::size_t r = c;
    for (int d = 0; d < Dim; ++d) {
      x[d] = tank.origin[d] + (static_cast<double>(r % n[d]) + 0.5) * dx;
      r /= n[d];
    }
    p.add(x, ParticleKind::water);
    ++added;
  }
  return added;
}

template double lattice_kernel_sum<2>(const Kernel<2>&, double);
template double lattice_kernel_sum<3>(const Kernel<3>&, double);
template void add_tank_walls<2>(Particles<2>&, const Tank<2>&, double);
template void add_tank_walls<3>(Particles<3>&, const Tank<3>&, double);
template std::size_t add_water<2>(Particles<2>&, const Tank<2>&, const std::vector<Box<2>>&, double);
template std::size_t add_water<3>(Particles<3>&, const Tank<3>&, const std::vector<Box<3>>&, double);

}  // namespace flotsam
