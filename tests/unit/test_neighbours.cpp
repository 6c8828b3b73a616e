#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>

#include "coralsph/core/neighbours.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
void compare_with_brute_force(bool periodic_x, bool periodic_y, int slab_axis) {
  Domain d;
  d.min = Vec(-0.5, 0.0);
  d.max = Vec(1.5, 1.2);
  d.periodic = {periodic_x, periodic_y};
  const double support = 0.13;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(d.min[0], d.max[0]), uy(d.min[1], d.max[1]);
  ParticleSet p;
  for (int i = 0; i < 1500; ++i) p.push_back(Vec(ux(rng), uy(rng)), Vec::Zero(), 1000, 1, Kind::fluid);
  // Put some particles right on the boundaries and cell edges.
  p.push_back(d.min, Vec::Zero(), 1000, 1, Kind::fluid);
  p.push_back(Vec(d.max[0] - 1e-12, d.max[1] - 1e-12), Vec::Zero(), 1000, 1, Kind::fluid);
  CellGrid g = coralsph_test::sorted_grid(p, d, support, slab_axis);
  const auto reference = brute_force_neighbours(p.position, d, support);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<std::uint32_t> found;
    for_each_neighbour(g, p.position, i, support * support, [&](std::uint32_t j, const Vec& rij, double r2) {
      found.push_back(j);
      CHECK(rij.squaredNorm() == Approx(r2));
    });
    std::sort(found.begin(), found.end());
    REQUIRE(found == reference[i]);
    pairs += found.size();
  }
  CHECK(pairs > 1500 * 2);  // the test really has neighbours to find
}
}  // namespace

TEST_CASE("Cell-linked list finds exactly the brute-force neighbours", "[neighbours]") {
  // Cells numbered with y outermost (the default) or x (numerics.slab_axis: x).
  const int slab_axis = GENERATE(1, 0);
  INFO("slab axis " << slab_axis);
  SECTION("walls on all sides") { compare_with_brute_force(false, false, slab_axis); }
  SECTION("periodic in x") { compare_with_brute_force(true, false, slab_axis); }
  SECTION("periodic in x and y") { compare_with_brute_force(true, true, slab_axis); }
}

namespace {
// The solver's grid with a skin (make_neighbour_grid), sorted, then every
// particle moved by up to `moved` (m) in a random direction without sorting
// again; returns how many of the brute-force neighbour pairs at the new
// positions the grid's search misses.
std::size_t missed_after_moving(bool periodic, double skin, double moved) {
  Domain d;
  d.min = Vec(0.0, 0.0);
  d.max = Vec(1.3, 1.1);
  d.periodic = {periodic, periodic};
  const double support = 0.13;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.0, 1.3), uy(0.0, 1.1), angle(0.0, 2.0 * M_PI), fraction(0.0, 1.0);
  ParticleSet p;
  for (int i = 0; i < 2000; ++i) p.push_back(Vec(ux(rng), uy(rng)), Vec::Zero(), 1000, 1, Kind::fluid);
  CellGrid g = make_neighbour_grid(d, support, skin);
  REQUIRE(g.reach == 3);
  REQUIRE(g.slack == Approx(0.5 * skin));
  wrap_periodic(p.position, d);
  sort_by_cell(p.position, p.id, g);
  ParticleSet scratch;
  permute(p, g.order, scratch);
  for (Vec& r : p.position) {
    const double a = angle(rng), len = moved * std::sqrt(fraction(rng));
    const Vec moved_to = r + len * Vec(std::cos(a), std::sin(a));
    // On a wall-bounded axis a particle stays inside the domain (a run stops otherwise).
    if (periodic || (moved_to.array() > d.min.array()).all() && (moved_to.array() < d.max.array()).all()) r = moved_to;
  }
  const auto reference = brute_force_neighbours(p.position, d, support);
  std::size_t missed = 0, pairs = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<std::uint32_t> found;
    for_each_neighbour(g, p.position, i, support * support, [&](std::uint32_t j, const Vec&, double) { found.push_back(j); });
    std::sort(found.begin(), found.end());
    std::vector<std::uint32_t> lost;
    std::set_difference(reference[i].begin(), reference[i].end(), found.begin(), found.end(), std::back_inserter(lost));
    missed += lost.size();
    pairs += reference[i].size();
    CHECK(found.size() + lost.size() == reference[i].size());  // nothing found that is not a neighbour
  }
  CHECK(pairs > 2000 * 4);
  return missed;
}
}  // namespace

TEST_CASE("The grid with a skin finds every neighbour until a particle has moved half the skin", "[neighbours]") {
  const double skin = 0.2 * 0.065;  // 0.2 h, h = support / 2
  SECTION("walls on all sides") {
    CHECK(missed_after_moving(false, skin, 0.5 * skin * (1.0 - 1e-9)) == 0);
    CHECK(missed_after_moving(false, skin, 3.0 * skin) > 0);  // the test can tell
  }
  SECTION("periodic in x and y, particles moved across the periodic edges unwrapped") {
    CHECK(missed_after_moving(true, skin, 0.5 * skin * (1.0 - 1e-9)) == 0);
    CHECK(missed_after_moving(true, skin, 3.0 * skin) > 0);
  }
}

TEST_CASE("Sorting by cell is a permutation that groups cells contiguously", "[neighbours]") {
  Domain d;
  d.min = Vec(0, 0);
  d.max = Vec(1, 1);
  ParticleSet p;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 500; ++i) p.push_back(Vec(u(rng), u(rng)), Vec::Zero(), 1000, 1, Kind::fluid);
  CellGrid g = coralsph_test::sorted_grid(p, d, 0.1);
  std::vector<std::uint64_t> ids(p.id.begin(), p.id.end());
  std::sort(ids.begin(), ids.end());
  for (std::size_t i = 0; i < ids.size(); ++i) REQUIRE(ids[i] == i);
  for (int c = 0; c < g.cells[0] * g.cells[1]; ++c)
    for (std::uint32_t i = g.cell_start[c]; i < g.cell_start[c + 1]; ++i) {
      const int cx = std::min(static_cast<int>(p.position[i][0] / g.cell_size[0]), g.cells[0] - 1);
      const int cy = std::min(static_cast<int>(p.position[i][1] / g.cell_size[1]), g.cells[1] - 1);
      REQUIRE(g.cell_index({cx, cy}) == c);
    }
}

TEST_CASE("Cell lists over an unsorted subset find the brute-force neighbours of any point", "[neighbours]") {
  for (const bool periodic : {false, true}) {
    Domain d;
    d.min = Vec(-0.5, 0.0);
    d.max = Vec(1.5, 1.2);
    d.periodic = {periodic, periodic};
    const double radius = 0.13;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> ux(d.min[0], d.max[0]), uy(d.min[1], d.max[1]);
    std::vector<Vec> position;
    std::vector<std::uint64_t> id;
    std::vector<std::uint32_t> members;
    for (std::uint32_t i = 0; i < 1200; ++i) {
      position.emplace_back(ux(rng), uy(rng));
      id.push_back(1200 - i);  // ids against the index order
      if (i % 3 == 0) members.push_back(i);  // a third of the set, not contiguous
    }
    CellGrid g = make_cell_grid(d, radius);
    const std::vector<std::uint32_t> sorted = sort_members_by_cell(position, id, members, g);
    // A permutation of the members, by cell and by id within a cell.
    std::vector<std::uint32_t> a = sorted, b = members;
    std::sort(a.begin(), a.end());
    REQUIRE(a == b);
    for (int c = 0; c < g.cells[0] * g.cells[1]; ++c)
      for (std::uint32_t k = g.cell_start[c]; k + 1 < g.cell_start[c + 1]; ++k) REQUIRE(id[sorted[k]] < id[sorted[k + 1]]);
    const Vec len = d.length();
    for (int q = 0; q < 300; ++q) {
      const Vec point(ux(rng), uy(rng));
      std::vector<std::uint32_t> found, expected;
      for_each_member_near(g, sorted, position, point, [&](std::size_t j, const Vec& r) {
        if (r.norm() >= radius) return;
        found.push_back(static_cast<std::uint32_t>(j));
        Vec m = point - position[j];
        for (int k = 0; k < kDimension; ++k)
          if (d.periodic[k]) m[k] -= len[k] * std::round(m[k] / len[k]);
        CHECK((r - m).norm() < 1e-12);  // the image next to the point
      });
      for (std::uint32_t j : members) {
        Vec m = point - position[j];
        for (int k = 0; k < kDimension; ++k)
          if (d.periodic[k]) m[k] -= len[k] * std::round(m[k] / len[k]);
        if (m.norm() < radius) expected.push_back(j);
      }
      std::sort(found.begin(), found.end());
      REQUIRE(found == expected);
    }
  }
}
