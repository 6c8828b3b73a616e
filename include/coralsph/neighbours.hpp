#pragma once
// Cell-linked list with cells of at least the kernel support (2h). Particles are
// reordered by cell so that the particles of one cell are contiguous in memory;
// loops then gather over the 3x3 block of cells around each particle.
#include <array>
#include <cstdint>
#include <vector>

#include "coralsph/vec.hpp"

namespace coralsph {

struct Domain {
  Vec min = Vec::Zero();  // m
  Vec max = Vec::Zero();  // m
  std::array<bool, kDimension> periodic{};
  Vec length() const { return max - min; }
};

struct CellGrid {
  Vec origin = Vec::Zero();
  Vec cell_size = Vec::Ones();
  std::array<int, kDimension> cells{};
  std::array<bool, kDimension> periodic{};
  Vec period = Vec::Zero();               // domain length along each periodic axis
  std::vector<std::uint32_t> cell_start;  // particles of cell c: [cell_start[c], cell_start[c+1])
  std::vector<std::uint32_t> cell_of;     // scratch: cell index per particle (before reordering)
  std::vector<std::uint32_t> order;       // scratch: the reordering permutation

  int cell_index(int cx, int cy) const { return cy * cells[0] + cx; }
};

// Sets up the grid geometry for a domain and a support radius. Periodic axes need
// at least three cells so that the 3x3 block never visits one cell twice.
CellGrid make_cell_grid(const Domain& domain, double support_radius);

// Counting sort of the particles by cell (stable, so deterministic). Fills
// grid.order (new index -> old index) and grid.cell_start for the reordered set.
void sort_by_cell(const std::vector<Vec>& position, CellGrid& grid);

// Calls f(j, r_ij, r2) for every particle j != i with |r_ij| < support, where
// r_ij = r_i - r_j taken across periodic boundaries. Positions must be in the
// order that sort_by_cell produced.
template <class F>
inline void for_each_neighbour(const CellGrid& grid, const std::vector<Vec>& position, std::size_t i,
                               double support2, F&& f) {
  const Vec ri = position[i];
  const Vec rel = (ri - grid.origin).cwiseQuotient(grid.cell_size);
  int cx = static_cast<int>(rel[0]);
  int cy = static_cast<int>(rel[1]);
  cx = cx < 0 ? 0 : (cx >= grid.cells[0] ? grid.cells[0] - 1 : cx);
  cy = cy < 0 ? 0 : (cy >= grid.cells[1] ? grid.cells[1] - 1 : cy);
  for (int oy = -1; oy <= 1; ++oy) {
    int ny = cy + oy;
    double shift_y = 0.0;
    if (ny < 0 || ny >= grid.cells[1]) {
      if (!grid.periodic[1]) continue;
      shift_y = ny < 0 ? -grid.period[1] : grid.period[1];
      ny = ny < 0 ? ny + grid.cells[1] : ny - grid.cells[1];
    }
    for (int ox = -1; ox <= 1; ++ox) {
      int nx = cx + ox;
      double shift_x = 0.0;
      if (nx < 0 || nx >= grid.cells[0]) {
        if (!grid.periodic[0]) continue;
        shift_x = nx < 0 ? -grid.period[0] : grid.period[0];
        nx = nx < 0 ? nx + grid.cells[0] : nx - grid.cells[0];
      }
      const int c = grid.cell_index(nx, ny);
      const std::uint32_t end = grid.cell_start[c + 1];
      // The image of j sits at r_j + shift, so r_ij = r_i - shift - r_j.
      const double bx = ri[0] - shift_x;
      const double by = ri[1] - shift_y;
      for (std::uint32_t j = grid.cell_start[c]; j < end; ++j) {
        const double dx = bx - position[j][0];
        const double dy = by - position[j][1];
        const double r2 = dx * dx + dy * dy;
        if (r2 < support2 && j != i) f(j, Vec(dx, dy), r2);
      }
    }
  }
}

// Reference O(N^2) search for tests: all j != i within the support, across periodic axes.
std::vector<std::vector<std::uint32_t>> brute_force_neighbours(const std::vector<Vec>& position,
                                                               const Domain& domain, double support_radius);

// Wraps positions on periodic axes back into [min, max).
void wrap_periodic(std::vector<Vec>& position, const Domain& domain);

}  // namespace coralsph
