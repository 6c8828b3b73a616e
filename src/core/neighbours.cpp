#include "coralsph/core/neighbours.hpp"

#include <algorithm>
#include <cmath>

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

CellGrid cell_grid_shape(const Domain& domain, double support_radius, int reach) {
  CellGrid g;
  g.reach = reach;
  g.origin = domain.min;
  g.periodic = domain.periodic;
  const Vec len = domain.length();
  for (int d = 0; d < kDimension; ++d) {
    // Saturated (not an int overflow) for an absurd domain, which the memory
    // estimate then refuses by its cell count.
    const double cells = std::floor(len[d] * reach / support_radius);
    int n = cells < 1e9 ? static_cast<int>(cells) : 1000000000;
    n = std::max(n, 1);
    // A periodic axis too short for the block falls back to cells of the support.
    if (domain.periodic[d] && n < 2 * reach + 1 && reach > 1) return cell_grid_shape(domain, support_radius, 1);
    g.cells[d] = n;
    g.cell_size[d] = len[d] / n;  // >= support radius / reach
    g.period[d] = domain.periodic[d] ? len[d] : 0.0;
  }
  return g;
}

namespace {
// A grid shape with its per-cell storage.
CellGrid with_cells(CellGrid g) {
  g.cell_start.assign(g.cell_count() + 1, 0);
  return g;
}
}  // namespace

CellGrid make_cell_grid(const Domain& domain, double support_radius, int reach) {
  return with_cells(cell_grid_shape(domain, support_radius, reach));
}

CellGrid neighbour_grid_shape(const Domain& domain, double support_radius, double skin) {
  if (!(skin > 0.0)) return cell_grid_shape(domain, support_radius, 2);
  CellGrid g = cell_grid_shape(domain, support_radius + skin, 3);
  g.slack = 0.5 * skin;
  return g;
}

CellGrid make_neighbour_grid(const Domain& domain, double support_radius, double skin) {
  return with_cells(neighbour_grid_shape(domain, support_radius, skin));
}

void sort_by_cell(const std::vector<Vec>& position, const std::vector<std::uint64_t>& id, CellGrid& g,
                  const std::vector<std::int8_t>* image) {
  const std::size_t n = position.size();
  const std::size_t ncell = g.cell_count();
  g.cell_of.resize(n);
  g.order.resize(n);
  g.cursor.resize(ncell);
  const int slab = g.slab_axis(), layers = g.cells[slab];
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Cell c = cell_of_point(g, position[i]);
    if (image) c[slab] += (*image)[i] * layers;
    g.cell_of[i] = static_cast<std::uint32_t>(g.cell_index(c));
  }
  // Counting sort, stable: the order within a cell is the previous order.
  std::fill(g.cell_start.begin(), g.cell_start.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) ++g.cell_start[g.cell_of[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) g.cell_start[c + 1] += g.cell_start[c];
  std::copy(g.cell_start.begin(), g.cell_start.end() - 1, g.cursor.begin());
  for (std::size_t i = 0; i < n; ++i) g.order[g.cursor[g.cell_of[i]]++] = static_cast<std::uint32_t>(i);
  // Within a cell, order by id: the order is then a function of the positions
  // alone (not of the history), so a restarted run sums in the same order.
  // Insertion sort: cells are small and nearly sorted from the previous step.
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < ncell; ++c) {
    std::uint32_t* o = g.order.data();
    for (std::uint32_t k = g.cell_start[c] + 1; k < g.cell_start[c + 1]; ++k) {
      const std::uint32_t v = o[k];
      std::uint32_t m = k;
      while (m > g.cell_start[c] && id[o[m - 1]] > id[v]) {
        o[m] = o[m - 1];
        --m;
      }
      o[m] = v;
    }
  }
}

std::vector<std::uint32_t> sort_members_by_cell(const std::vector<Vec>& position,
                                                const std::vector<std::uint64_t>& id,
                                                const std::vector<std::uint32_t>& members, CellGrid& g) {
  const std::size_t n = members.size();
  const std::size_t ncell = g.cell_count();
  g.cell_of.resize(n);
  g.cursor.resize(ncell);
  g.cell_start.assign(ncell + 1, 0u);
  for (std::size_t k = 0; k < n; ++k) {
    g.cell_of[k] = static_cast<std::uint32_t>(g.cell_index(cell_of_point(g, position[members[k]])));
    ++g.cell_start[g.cell_of[k] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) g.cell_start[c + 1] += g.cell_start[c];
  std::copy(g.cell_start.begin(), g.cell_start.end() - 1, g.cursor.begin());
  std::vector<std::uint32_t> sorted(n);
  for (std::size_t k = 0; k < n; ++k) sorted[g.cursor[g.cell_of[k]]++] = members[k];
  for (std::size_t c = 0; c < ncell; ++c)
    std::sort(sorted.begin() + g.cell_start[c], sorted.begin() + g.cell_start[c + 1],
              [&](std::uint32_t a, std::uint32_t b) { return id[a] < id[b]; });
  return sorted;
}

std::vector<std::vector<std::uint32_t>> brute_force_neighbours(const std::vector<Vec>& position,
                                                               const Domain& domain, double support) {
  const std::size_t n = position.size();
  const Vec len = domain.length();
  std::vector<std::vector<std::uint32_t>> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      Vec d = position[i] - position[j];
      for (int a = 0; a < kDimension; ++a)
        if (domain.periodic[a]) d[a] -= len[a] * std::round(d[a] / len[a]);
      if (d.squaredNorm() < support * support) out[i].push_back(static_cast<std::uint32_t>(j));
    }
  }
  return out;
}

void wrap_periodic(std::vector<Vec>& position, const Domain& domain) {
  const Vec len = domain.length();
  const std::size_t n = position.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < kDimension; ++a) {
      if (!domain.periodic[a]) continue;
      double& x = position[i][a];
      if (x < domain.min[a]) x += len[a];
      else if (x >= domain.max[a]) x -= len[a];
    }
  }
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
