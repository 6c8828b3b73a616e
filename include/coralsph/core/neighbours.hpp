#pragma once
// Cell-linked list with cells of at least the kernel support (2h). Particles are
// reordered by cell so that the particles of one cell are contiguous in memory;
// loops then gather over the block of cells around each particle (3 x 3, or 3 x 3 x 3 in 3D, at reach 1).
#include <algorithm>
#include <array>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "coralsph/core/particles.hpp"
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

struct Domain {
  Vec min = Vec::Zero();  // m
  Vec max = Vec::Zero();  // m
  std::array<bool, kDimension> periodic{};
  Vec length() const { return max - min; }
};

// A cell's integer coordinates, one per axis.
using Cell = std::array<int, kDimension>;

// The outermost axis of the cell numbering by default (y in 2D, z in 3D, the
// vertical): a decomposed run cuts its slabs across the outermost axis, so
// that a rank's particles are one contiguous range after the sort and the
// pair loop's lane groups (rows along the innermost axis, 2 x 2 tiles of
// rows in 3D) are those of one process. A grid may number its cells with
// another axis outermost (CellGrid::slab, numbering_with_slab_axis).
constexpr int kSlabAxis = kDimension - 1;

// The axes of a cell numbering from the fastest to the outermost: the
// others in increasing order, then slab_axis (the identity for kSlabAxis).
constexpr std::array<int, kDimension> numbering_with_slab_axis(int slab_axis) {
  std::array<int, kDimension> order{};
  int k = 0;
  for (int d = 0; d < kDimension; ++d)
    if (d != slab_axis) order[k++] = d;
  order[kDimension - 1] = slab_axis;
  return order;
}

struct CellGrid {
  Vec origin = Vec::Zero();
  Vec cell_size = Vec::Ones();
  std::array<int, kDimension> cells{};
  std::array<bool, kDimension> periodic{};
  int reach = 1;                          // cells visited on each side: cell_size * reach >= support
  // The outermost axis of the cell numbering (numbering_with_slab_axis),
  // whose layers a decomposed run cuts into slabs; a row of cells along the
  // first of the others is contiguous in memory after sort_by_cell.
  int slab = kSlabAxis;
  // How far a particle may be from the cell it was sorted into, m: half the
  // skin of the solver's grid (make_neighbour_grid), 0 for a grid sorted
  // before each use. Searches that scan cells for points in a region widen
  // it by this much.
  double slack = 0.0;
  Vec period = Vec::Zero();               // domain length along each periodic axis
  // The layers of cells along the outermost axis (slab_axis()) that this grid
  // stores, in the global numbering: [window_begin, window_begin +
  // window_layers). One process stores the whole axis (0, cells); a rank of
  // a decomposed run (parallel/domain_slabs.hpp) its own layers and their
  // halo, where a layer below 0 or from cells up is a periodic axis's image
  // of the layer a period away. Layers outside the window hold no particle.
  int window_begin = 0;
  int window_layers = 0;  // 0: the whole axis
  // The layers whose particles this process owns (computes), within the window.
  int owned_begin = 0;
  int owned_end = 0;  // 0: the whole axis
  std::vector<std::uint32_t> cell_start;  // particles of cell c: [cell_start[c], cell_start[c+1])
  std::vector<std::uint32_t> cell_of;     // scratch: cell index per particle (before reordering)
  std::vector<std::uint32_t> order;       // scratch: the reordering permutation
  std::vector<std::uint32_t> cursor;      // scratch: per-cell write position

  // The axis whose layers are outermost in the numbering (kSlabAxis by default).
  int slab_axis() const { return slab; }
  // The axes of the cell numbering, fastest first.
  std::array<int, kDimension> axis_order() const { return numbering_with_slab_axis(slab); }
  // The axis of the rows of cells that are contiguous in memory.
  int row_axis() const { return axis_order()[0]; }
  // Cells are numbered along axis_order(), the first fastest (x, then y,
  // then z by default); c[slab_axis()] is a stored layer (global numbering, within the window).
  int cell_index(const Cell& c) const {
    const std::array<int, kDimension> axis = axis_order();
    return cell_index_by(c, [&](int level) { return axis[level]; });
  }
  // cell_index with axis(level) the numbering's axis at each level (0 the
  // fastest): the block walk passes constants (detail::SlabNumbering).
  template <class AxisOf>
  int cell_index_by(const Cell& c, AxisOf axis) const {
    int k = c[axis(kDimension - 1)] - window_begin;
    for (int l = kDimension - 2; l >= 0; --l) k = k * cells[axis(l)] + c[axis(l)];
    return k;
  }
  int stored_layers() const { return window_layers > 0 ? window_layers : cells[slab_axis()]; }
  int owned_layer_end() const { return owned_end > 0 ? owned_end : cells[slab_axis()]; }
  // Cells in one layer along the slab axis.
  std::size_t layer_cells() const {
    std::size_t n = 1;
    for (int d = 0; d < kDimension; ++d)
      if (d != slab) n *= static_cast<std::size_t>(cells[d]);
    return n;
  }
  std::size_t cell_count() const { return layer_cells() * static_cast<std::size_t>(stored_layers()); }
  bool stores_layer(int layer) const { return layer >= window_begin && layer < window_begin + stored_layers(); }
  // Whether the cells are numbered x fastest, then y (then z): the slab axis the vertical.
  bool default_numbering() const { return slab == kSlabAxis; }
  // Whether this grid is a rank's window of a decomposed run.
  bool decomposed() const { return window_layers > 0; }
  // The particles this process owns after sort_by_cell, [first, second): of
  // a grid that is not decomposed, all count of them.
  std::pair<std::uint32_t, std::uint32_t> owned_particles(std::size_t count) const {
    if (!decomposed()) return {0u, static_cast<std::uint32_t>(count)};
    const std::size_t per = layer_cells();
    return {cell_start[static_cast<std::size_t>(owned_begin - window_begin) * per],
            cell_start[static_cast<std::size_t>(owned_layer_end() - window_begin) * per]};
  }
};

// Sets up the grid geometry for a domain and a support radius, with cells of
// at least support/reach (reach cells on each side cover the support). Half
// the support (reach 2, a block of 5 x 5 cells, 5 x 5 x 5 in 3D) tests 30 % fewer candidate pairs
// than the classic block of 3 cells a side of cells of the support. Periodic axes need at
// least 2 reach + 1 cells so that the block never visits one cell twice.
CellGrid make_cell_grid(const Domain& domain, double support_radius, int reach = 2);
// The same grid without its storage (cells, sizes, reach): what the memory
// estimate sizes before anything is allocated.
CellGrid cell_grid_shape(const Domain& domain, double support_radius, int reach = 2);

// The solver's neighbour grid. With a skin > 0 (m): cells of at least
// (support + skin) / 3, a block of 7 cells a side, which finds every neighbour within the
// support while no particle has moved more than skin / 2 since it was sorted
// into its cell (slack), so that the particles need re-sorting only then (the
// sort and the reordering of every field cost a fifth of a step; the larger
// block about as many candidates as the block of 5 cells a side of the support's
// half at skin 0.2 h). Skin 0: make_cell_grid's block of 5 a side, sorted every step.
CellGrid make_neighbour_grid(const Domain& domain, double support_radius, double skin);
CellGrid neighbour_grid_shape(const Domain& domain, double support_radius, double skin);

// Sorts the particles by cell, and by id within a cell. Fills grid.order
// (new index -> old index) and grid.cell_start for the reordered set.
// image (a decomposed run's halo, parallel/domain_slabs.hpp): per particle,
// the periods along the slab axis by which its stored layer lies beyond its
// position's (-1, 0 or 1); null: 0 for all.
void sort_by_cell(const std::vector<Vec>& position, const std::vector<std::uint64_t>& id, CellGrid& grid,
                  const std::vector<std::int8_t>* image = nullptr);

// The same for a subset of the particles that is neither sorted nor
// contiguous (members: indices into position and id, e.g. the solids of a
// break-down). Leaves the particles where they are; returns the members in
// cell order (by cell, by id within a cell): the members of cell c are
// sorted[grid.cell_start[c]] .. sorted[grid.cell_start[c+1] - 1]. Query it
// with for_each_member_near.
std::vector<std::uint32_t> sort_members_by_cell(const std::vector<Vec>& position,
                                                const std::vector<std::uint64_t>& id,
                                                const std::vector<std::uint32_t>& members, CellGrid& grid);

// The cell of a point (anything with p[d], m), clamped into the grid.
template <class Point>
inline Cell cell_of_point(const CellGrid& grid, const Point& p) {
  Cell c;
  for (int d = 0; d < kDimension; ++d) {
    const int k = static_cast<int>((p[d] - grid.origin[d]) / grid.cell_size[d]);
    c[d] = k < 0 ? 0 : (k >= grid.cells[d] ? grid.cells[d] - 1 : k);
  }
  return c;
}

// The points a block search serves (for_each_block_range_near): their box
// and the square of the distance within which a candidate may matter. A
// cell whose particles all lie farther from the box (each within the grid's
// slack of its cell) is left out.
struct BlockReach {
  Vec lo = Vec::Zero(), hi = Vec::Zero();  // m
  double radius2 = 0.0;                    // m^2
};

namespace detail {
// The whole block: no cell left out.
struct WholeBlock {};

// The axis at each level (0 the fastest) of the numbering with slab axis
// kSlab, as constants: the block walk compiles as for a fixed order (read
// from the grid at run time, the axes cost the pair loop 17-25 % of its
// speed, coralsph_bench).
template <int kSlab>
struct SlabNumbering {
  static constexpr int axis(int level) { return numbering_with_slab_axis(kSlab)[level]; }
};

// CellGrid::cell_index with Numbering's axes.
template <class Numbering>
inline int cell_index_in(const CellGrid& grid, const Cell& c) {
  return grid.cell_index_by(c, [](int level) { return Numbering::axis(level); });
}

// The squared gap along axis d between reach's box and the particles of cell
// layer o (unwrapped: an image layer beyond a periodic end lies there). An
// edge layer also holds the particles clamped into it from beyond the grid.
inline double layer_gap2(const CellGrid& grid, const BlockReach& reach, int d, int o) {
  const int n = grid.cells[d];  // o lies within a period of the grid: [-n, 2n)
  const double low = o == 0 || o == n ? -1e300 : grid.origin[d] + o * grid.cell_size[d] - grid.slack;
  const double high = o == n - 1 || o == -1 ? 1e300 : grid.origin[d] + (o + 1) * grid.cell_size[d] + grid.slack;
  const double gap = std::max(std::max(reach.lo[d] - high, low - reach.hi[d]), 0.0);
  return gap * gap;
}

// The rows of for_each_block_range: the numbering's axes from level kLevel
// down to 1 (the outermost at kDimension - 1) of the widened block in
// increasing order, each row's cell and periodic shift in row and shift;
// f(gap2) with the row's squared gap to reach's box (0 for the whole block).
template <int kLevel, class Numbering, class Reach, class F>
inline void for_each_block_row(const CellGrid& grid, const Cell& lo, const Cell& hi, const Reach& reach,
                               double gap2, Cell& row, Vec& shift, F& f) {
  if constexpr (kLevel == 0) {
    f(gap2);
  } else {
    const int axis = Numbering::axis(kLevel);
    const int n = grid.cells[axis], width = grid.reach;
    for (int o = lo[axis] - width; o <= hi[axis] + width; ++o) {
      double row_gap2 = gap2;
      if constexpr (!std::is_same_v<Reach, WholeBlock>) {
        row_gap2 += layer_gap2(grid, reach, axis, o);
        if (row_gap2 > reach.radius2) continue;
      }
      int c = o;
      double s = 0.0;
      if (c < 0 || c >= n) {
        if (!grid.periodic[axis]) continue;
        s = c < 0 ? -grid.period[axis] : grid.period[axis];
        c = c < 0 ? c + n : c - n;
      }
      if constexpr (kLevel == kDimension - 1) {
        // A rank's window holds a periodic image as the layer o itself; one
        // process holds the whole axis, the image's layer c.
        if (grid.stores_layer(o)) c = o;
        else if (!grid.stores_layer(c)) continue;
      }
      row[axis] = c;
      shift[axis] = s;
      for_each_block_row<kLevel - 1, Numbering>(grid, lo, hi, reach, row_gap2, row, shift, f);
    }
  }
}

// The first and last cell along the row axis of a row of for_each_block_range:
// the block's, or with a BlockReach those whose particles may lie within its
// radius of the box given the row's gap2.
template <class Numbering, class Reach>
inline std::pair<int, int> row_cells(const CellGrid& grid, const Cell& lo, const Cell& hi, const Reach& reach,
                                     double gap2) {
  const int axis = Numbering::axis(0);
  int first = lo[axis] - grid.reach, last = hi[axis] + grid.reach;
  if constexpr (!std::is_same_v<Reach, WholeBlock>) {
    while (first <= last && gap2 + layer_gap2(grid, reach, axis, first) > reach.radius2) ++first;
    while (last >= first && gap2 + layer_gap2(grid, reach, axis, last) > reach.radius2) --last;
  }
  return {first, last};
}

template <class Numbering, class Reach, class F>
inline void for_each_block_range_in(const CellGrid& grid, const Cell& lo, const Cell& hi, const Reach& reach, F& f) {
  const int axis = Numbering::axis(0), nx = grid.cells[axis];
  Cell row = lo;
  Vec shift = Vec::Zero();
  auto each_row = [&](double gap2) {
    const auto [first_x, last_x] = row_cells<Numbering>(grid, lo, hi, reach, gap2);
    if (first_x > last_x) return;
    if (first_x >= 0 && last_x < nx) {
      Cell first = row, last = row;
      first[axis] = first_x;
      last[axis] = last_x;
      f(grid.cell_start[cell_index_in<Numbering>(grid, first)],
        grid.cell_start[cell_index_in<Numbering>(grid, last) + 1], static_cast<const Vec&>(shift));
      return;
    }
    for (int x = first_x; x <= last_x; ++x) {
      int c = x;
      shift[axis] = 0.0;
      if (c < 0 || c >= nx) {
        if (!grid.periodic[axis]) continue;
        shift[axis] = c < 0 ? -grid.period[axis] : grid.period[axis];
        c = c < 0 ? c + nx : c - nx;
      }
      row[axis] = c;
      const int k = cell_index_in<Numbering>(grid, row);
      f(grid.cell_start[k], grid.cell_start[k + 1], static_cast<const Vec&>(shift));
    }
    shift[axis] = 0.0;
  };
  for_each_block_row<kDimension - 1, Numbering>(grid, lo, hi, reach, 0.0, row, shift, each_row);
}

// The walk of a grid whose slab axis is not the vertical. Every numbering's
// walk has constant axes; the hot passes that walk for each particle are
// flattened (boundary_fields, smooth_density) and the lanes' loads and
// stores inlined by force, so that the default's inlining stays as it is
// without the others (otherwise the 3D step runs at 0.95-0.98 of the
// speed, coralsph_bench).
template <class Reach, class F>
inline void for_each_block_range_across(const CellGrid& grid, const Cell& lo, const Cell& hi, const Reach& reach,
                                        F& f) {
  if constexpr (kDimension == 3)
    if (grid.slab == 1) return for_each_block_range_in<SlabNumbering<1>>(grid, lo, hi, reach, f);
  for_each_block_range_in<SlabNumbering<0>>(grid, lo, hi, reach, f);
}

template <class Reach, class F>
inline void for_each_block_range_of(const CellGrid& grid, const Cell& lo, const Cell& hi, const Reach& reach, F& f) {
  if (__builtin_expect(grid.default_numbering(), 1))
    for_each_block_range_in<SlabNumbering<kSlabAxis>>(grid, lo, hi, reach, f);
  else
    for_each_block_range_across(grid, lo, hi, reach, f);
}
}  // namespace detail

// Calls f(begin, end, shift) for the contiguous index ranges that hold the
// union of the blocks of (2 reach + 1)^D cells around the cells lo..hi (per
// axis, inclusive). The cells of a row along the row axis are adjacent in
// memory after sort_by_cell, so an interior row is one range. The image of a
// particle j in a range sits at r_j + shift. Rows come in increasing cell
// index (the numbering's outermost axis first), so a particle of the box
// meets its neighbours in the order for_each_neighbour_range gives them (with more candidates between). On a
// periodic axis a cell comes once per image the widened box reaches (the box
// must not reach beyond one period on either side); block_fits says whether
// each comes once.
template <class F>
inline void for_each_block_range(const CellGrid& grid, const Cell& lo, const Cell& hi, F&& f) {
  detail::for_each_block_range_of(grid, lo, hi, detail::WholeBlock{}, f);
}

// for_each_block_range without the cells whose particles all lie beyond
// reach.radius2 of reach's box (lo..hi the cells of the box's points): the
// same candidates in the same order, less those that cannot be neighbours.
template <class F>
inline void for_each_block_range_near(const CellGrid& grid, const Cell& lo, const Cell& hi, const BlockReach& reach,
                                      F&& f) {
  detail::for_each_block_range_of(grid, lo, hi, reach, f);
}

// Whether for_each_block_range visits each cell once for this box: it is
// narrower than each periodic axis once widened by reach.
inline bool block_fits(const CellGrid& grid, const Cell& lo, const Cell& hi) {
  for (int d = 0; d < kDimension; ++d)
    if (grid.periodic[d] && hi[d] - lo[d] + 2 * grid.reach >= grid.cells[d]) return false;
  return true;
}

// The block around one cell.
template <class F>
inline void for_each_neighbour_range(const CellGrid& grid, const Cell& cell, F&& f) {
  for_each_block_range(grid, cell, cell, f);
}

// The fluid particles of a set in the order sort_by_cell gave it, for the
// passes that sum over fluid neighbours alone (the boundary particles'
// fields): they walk a block's fluid particles without testing the rest,
// in the same order, so their sums are those of the whole block's walk.
struct FluidRuns {
  std::vector<std::uint32_t> before;  // before[k]: how many of particles [0, k) are fluid, k = 0 .. n
  std::vector<std::uint32_t> index;   // the fluid particles' indices, ascending
};

// FluidRuns of the particles' kinds as they are now (the fluid kind alone).
inline void build_fluid_runs(const ParticleSet& p, FluidRuns& runs) {
  const std::size_t n = p.size();
  runs.before.resize(n + 1);
  runs.index.clear();
  for (std::size_t i = 0; i < n; ++i) {
    runs.before[i] = static_cast<std::uint32_t>(runs.index.size());
    if (is_fluid(p.kind[i])) runs.index.push_back(static_cast<std::uint32_t>(i));
  }
  runs.before[n] = static_cast<std::uint32_t>(runs.index.size());
}

// for_each_neighbour_range over the fluid alone: f(first, last, shift) with
// [first, last) the fluid particles' indices of each range, in its order.
template <class F>
inline void for_each_fluid_range(const CellGrid& grid, const FluidRuns& runs, const Cell& cell, F&& f) {
  const std::uint32_t* index = runs.index.data();
  for_each_neighbour_range(grid, cell, [&](std::uint32_t begin, std::uint32_t end, const Vec& s) {
    const std::uint32_t b = runs.before[begin], e = runs.before[end];
    if (b != e) f(index + b, index + e, s);
  });
}

// Calls f(j, r_ij, r2) for every particle j != i with |r_ij| < support, where
// r_ij = r_i - r_j taken across periodic boundaries. Positions must be in the
// order that sort_by_cell produced.
template <class F>
inline void for_each_neighbour(const CellGrid& grid, const std::vector<Vec>& position, std::size_t i,
                               double support2, F&& f) {
  const Vec ri = position[i];
  for_each_neighbour_range(grid, cell_of_point(grid, ri), [&](std::uint32_t begin, std::uint32_t end, const Vec& s) {
    // Plain components: the vector r_ij is built only for the neighbours
    // (an Eigen expression per candidate is slower in this hot loop).
    Components base;
    for (int a = 0; a < kDimension; ++a) base[a] = ri[a] - s[a];
    for (std::uint32_t j = begin; j < end; ++j) {
      Components d;
      for (int a = 0; a < kDimension; ++a) d[a] = base[a] - position[j][a];
      const double r2 = dot(d, d);
      if (r2 < support2 && j != i) f(j, Vec(Eigen::Map<const Vec>(d.data())), r2);
    }
  });
}

// for_each_neighbour over the fluid particles alone (runs of the same set).
// Its own loop: for_each_neighbour's shared through an index function ran
// the 3D step at 0.98-0.99 of this speed (coralsph_bench, 40 000 particles).
template <class F>
inline void for_each_fluid_neighbour(const CellGrid& grid, const FluidRuns& runs, const std::vector<Vec>& position,
                                     std::size_t i, double support2, F&& f) {
  const Vec ri = position[i];
  for_each_fluid_range(grid, runs, cell_of_point(grid, ri), [&](const std::uint32_t* first, const std::uint32_t* last,
                                                                const Vec& s) {
    Components base;
    for (int a = 0; a < kDimension; ++a) base[a] = ri[a] - s[a];
    for (const std::uint32_t* k = first; k != last; ++k) {
      const std::uint32_t j = *k;
      Components d;
      for (int a = 0; a < kDimension; ++a) d[a] = base[a] - position[j][a];
      const double r2 = dot(d, d);
      if (r2 < support2 && j != i) f(j, Vec(Eigen::Map<const Vec>(d.data())), r2);
    }
  });
}

// For a grid built by sort_members_by_cell: calls f(j, d) for every member j
// (a particle index) in the block of cells around point, with d = point - r_j
// taken to the image of j next to the point (across periodic axes). No
// distance test: the caller filters. Positions are read from position as they
// are now, so members may have moved since the grid was built, by less than
// cell_size * reach minus the radius the caller needs.
template <class F>
inline void for_each_member_near(const CellGrid& grid, const std::vector<std::uint32_t>& sorted,
                                 const std::vector<Vec>& position, const Vec& point, F&& f) {
  for_each_neighbour_range(grid, cell_of_point(grid, point), [&](std::uint32_t begin, std::uint32_t end, const Vec& s) {
    const Vec base = point - s;
    for (std::uint32_t k = begin; k < end; ++k) {
      const std::uint32_t j = sorted[k];
      f(static_cast<std::size_t>(j), Vec(base - position[j]));
    }
  });
}

// Reference O(N^2) search for tests: all j != i within the support, across periodic axes.
std::vector<std::vector<std::uint32_t>> brute_force_neighbours(const std::vector<Vec>& position,
                                                               const Domain& domain, double support_radius);

// Wraps positions on periodic axes back into [min, max).
void wrap_periodic(std::vector<Vec>& position, const Domain& domain);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
