// The block walk cut to a box's reach (for_each_block_range_near, the lane
// loop's): the candidates of the whole block, in its order, less only those
// that cannot lie within the radius of the box, on a grid whose particles
// have moved since the sort (by less than its slack), across periodic axes
// and with particles clamped into the edge cells from beyond the grid.
// Dimension-generic: built into the 2D and the 3D test programs.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "coralsph/core/neighbours.hpp"

using namespace coralsph;

namespace {
constexpr double kSpacing = 0.01;  // m

// A candidate as a block walk yields it: the particle and its image's shift.
struct Candidate {
  std::uint32_t j;
  Vec shift;
};

template <class Walk>
std::vector<Candidate> candidates(Walk&& walk) {
  std::vector<Candidate> out;
  walk([&](std::uint32_t b, std::uint32_t e, const Vec& s) {
    for (std::uint32_t j = b; j < e; ++j) out.push_back({j, s});
  });
  return out;
}

bool same(const Candidate& a, const Candidate& b) { return a.j == b.j && a.shift == b.shift; }
}  // namespace

TEST_CASE("The block cut to a box's reach keeps every candidate within the radius, in the block's order",
          "[neighbours]") {
  Domain d;
  d.min = Vec::Zero();
  d.max = Vec::Constant(14 * kSpacing);
  d.periodic.fill(true);
  d.periodic[kDimension - 1] = false;  // the outermost axis bounded: its edge cells clamp
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec> position;
  std::vector<std::uint64_t> id;
  const std::size_t count = kDimension == 2 ? 1500 : 6000;
  for (std::size_t n = 0; n < count; ++n) {
    Vec r;
    for (int k = 0; k < kDimension; ++k) r[k] = d.min[k] + unit(rng) * (d.max[k] - d.min[k]);
    if (n % 10 == 0) r[kDimension - 1] = d.max[kDimension - 1] + (2 + unit(rng)) * 2.6 * kSpacing;  // beyond the grid
    position.push_back(r);
    id.push_back(n);
  }
  const double support = 2.6 * kSpacing, skin = 0.52 * kSpacing;
  CellGrid grid = make_neighbour_grid(d, support, skin);
  REQUIRE(grid.slack > 0.0);
  sort_by_cell(position, id, grid);
  std::vector<Vec> sorted(position.size());
  for (std::size_t k = 0; k < position.size(); ++k) sorted[k] = position[grid.order[k]];
  // Each particle moves by less than the slack after the sort.
  for (Vec& r : sorted) {
    Vec step;
    for (int k = 0; k < kDimension; ++k) step[k] = unit(rng) - 0.5;
    r += 0.99 * grid.slack * unit(rng) * step.normalized();
  }
  std::size_t kept = 0, whole = 0, neighbours = 0, groups = 0;
  const auto check_group = [&](const std::vector<std::size_t>& group) {
    BlockReach reach;
    reach.lo = reach.hi = sorted[group[0]];
    Cell lo = cell_of_point(grid, sorted[group[0]]), hi = lo;
    for (std::size_t i : group) {
      reach.lo = reach.lo.cwiseMin(sorted[i]);
      reach.hi = reach.hi.cwiseMax(sorted[i]);
      const Cell c = cell_of_point(grid, sorted[i]);
      for (int k = 0; k < kDimension; ++k) {
        lo[k] = std::min(lo[k], c[k]);
        hi[k] = std::max(hi[k], c[k]);
      }
    }
    if (!block_fits(grid, lo, hi)) return;
    ++groups;
    reach.radius2 = support * support;
    const auto all = candidates([&](auto f) { for_each_block_range(grid, lo, hi, f); });
    const auto near = candidates([&](auto f) { for_each_block_range_near(grid, lo, hi, reach, f); });
    // near is a subsequence of all that holds each candidate within the support of a point of the group.
    std::size_t k = 0;
    for (const Candidate& c : all) {
      const bool in_near = k < near.size() && same(near[k], c);
      if (in_near) ++k;
      bool neighbour = false;
      for (std::size_t i : group)
        neighbour = neighbour || (sorted[i] - (sorted[c.j] + c.shift)).squaredNorm() < support * support;
      if (neighbour) {
        ++neighbours;
        REQUIRE(in_near);
      }
    }
    REQUIRE(k == near.size());
    kept += near.size();
    whole += all.size();
  };
  // Groups of 16 consecutive particles, as the lanes take them.
  for (std::size_t first = 0; first + 16 <= sorted.size(); first += 37) {
    std::vector<std::size_t> group;
    for (std::size_t i = first; i < first + 16; ++i) group.push_back(i);
    check_group(group);
  }
  // The particles beyond the grid in each cell of its top layer: their
  // neighbours lie in the same edge cell, far from its extent.
  const double top = d.max[kDimension - 1];
  for (std::size_t c = 0; c + 1 < grid.cell_start.size(); ++c) {
    std::vector<std::size_t> group;
    for (std::uint32_t i = grid.cell_start[c]; i < grid.cell_start[c + 1]; ++i)
      if (sorted[i][kDimension - 1] > top + 2 * support) group.push_back(i);
    if (group.size() >= 2) check_group(group);
  }
  CHECK(neighbours > 20 * groups);  // the groups have neighbours
  CHECK(kept < whole);                            // and the cut leaves some of the block out
  CHECK(static_cast<double>(kept) / whole < (kDimension == 2 ? 0.95 : 0.8));
}
