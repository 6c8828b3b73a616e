// The neighbour grid in 3D against brute force, periodic on any axes.
#include <catch2/catch.hpp>
#include <algorithm>
#include <random>

#include "coralsph/core/neighbours.hpp"
#include "lattice.hpp"

using namespace coralsph;

namespace {
// 1500 random particles (and some on the edges) in a box of 2 x 1.2 x 0.9,
// support 0.13; the grid (with skin, reach 3, or without, reach 2) finds
// exactly the brute-force neighbours.
void compare_with_brute_force(const std::array<bool, 3>& periodic, double skin, int slab_axis) {
  Domain d;
  d.min = Vec(-0.5, 0.0, 0.1);
  d.max = Vec(1.5, 1.2, 1.0);
  d.periodic = periodic;
  const double support = 0.13;
  std::mt19937 rng(42);
  ParticleSet p;
  for (int i = 0; i < 1500; ++i) {
    Vec r;
    for (int a = 0; a < 3; ++a) r[a] = std::uniform_real_distribution<double>(d.min[a], d.max[a])(rng);
    p.push_back(r, Vec::Zero(), 1000, 1, Kind::fluid);
  }
  p.push_back(d.min, Vec::Zero(), 1000, 1, Kind::fluid);
  p.push_back(d.max - Vec::Constant(1e-12), Vec::Zero(), 1000, 1, Kind::fluid);
  CellGrid g = make_neighbour_grid(d, support, skin);
  g.slab = slab_axis;
  wrap_periodic(p.position, d);
  sort_by_cell(p.position, p.id, g);
  ParticleSet scratch;
  permute(p, g.order, scratch);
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
  CHECK(pairs > 1500 * 3);  // the test really has neighbours to find
}
}  // namespace

TEST_CASE("3D: the cell-linked list finds exactly the brute-force neighbours, periodic on 0 to 3 axes",
          "[3d][neighbours]") {
  const int mask = GENERATE(0, 1, 2, 4, 3, 5, 6, 7);
  const double skin = GENERATE(0.0, 0.026);
  const int slab_axis = GENERATE(2, 1, 0);  // the cells' outermost axis (numerics.slab_axis)
  const std::array<bool, 3> periodic{(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
  INFO("periodic x, y, z: " << periodic[0] << periodic[1] << periodic[2] << ", skin " << skin << ", slab axis "
                            << slab_axis);
  compare_with_brute_force(periodic, skin, slab_axis);
}

TEST_CASE("3D: sorting by cell groups the cells contiguously, x fastest", "[3d][neighbours]") {
  Domain d;
  d.max = Vec(1.0, 0.8, 0.6);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 0.6);
  ParticleSet p;
  for (int i = 0; i < 800; ++i) p.push_back(Vec(u(rng) / 0.6, u(rng) / 0.75, u(rng)), Vec::Zero(), 1000, 1, Kind::fluid);
  CellGrid g = coralsph_test::sorted_grid(p, d, 0.1);
  REQUIRE(g.cell_count() == static_cast<std::size_t>(g.cells[0]) * g.cells[1] * g.cells[2]);
  for (std::size_t c = 0; c < g.cell_count(); ++c)
    for (std::uint32_t i = g.cell_start[c]; i < g.cell_start[c + 1]; ++i) {
      const Cell cell = cell_of_point(g, p.position[i]);
      REQUIRE(g.cell_index(cell) == static_cast<int>(c));
      REQUIRE(g.cell_index(cell) == (cell[2] * g.cells[1] + cell[1]) * g.cells[0] + cell[0]);
    }
  // With x outermost (numerics.slab_axis: x): y fastest, then z, then x.
  ParticleSet q = p;
  const CellGrid gx = coralsph_test::sorted_grid(q, d, 0.1, 0);
  REQUIRE(gx.row_axis() == 1);
  for (std::size_t c = 0; c < gx.cell_count(); ++c)
    for (std::uint32_t i = gx.cell_start[c]; i < gx.cell_start[c + 1]; ++i) {
      const Cell cell = cell_of_point(gx, q.position[i]);
      REQUIRE(gx.cell_index(cell) == static_cast<int>(c));
      REQUIRE(gx.cell_index(cell) == (cell[0] * gx.cells[2] + cell[2]) * gx.cells[1] + cell[1]);
    }
}

TEST_CASE("3D: cell lists over an unsorted subset find the brute-force neighbours of any point", "[3d][neighbours]") {
  Domain d;
  d.max = Vec(1.0, 0.7, 0.5);
  d.periodic = {true, true, false};
  std::mt19937 rng(3);
  std::vector<Vec> position;
  std::vector<std::uint64_t> id;
  for (int i = 0; i < 1200; ++i) {
    Vec r;
    for (int a = 0; a < 3; ++a) r[a] = std::uniform_real_distribution<double>(d.min[a], d.max[a])(rng);
    position.push_back(r);
    id.push_back(static_cast<std::uint64_t>(i));
  }
  std::vector<std::uint32_t> members;
  for (std::uint32_t i = 0; i < 1200; i += 3) members.push_back(i);
  const double radius = 0.12;
  CellGrid g = make_cell_grid(d, radius, 1);
  const std::vector<std::uint32_t> sorted = sort_members_by_cell(position, id, members, g);
  for (std::size_t k = 0; k < 200; ++k) {
    const Vec point = position[k * 5];
    std::vector<std::uint32_t> found, expected;
    for_each_member_near(g, sorted, position, point, [&](std::size_t j, const Vec& r) {
      if (r.squaredNorm() < radius * radius) found.push_back(static_cast<std::uint32_t>(j));
    });
    for (std::uint32_t j : members) {
      Vec r = point - position[j];
      for (int a = 0; a < 2; ++a) r[a] -= (d.max[a] - d.min[a]) * std::round(r[a] / (d.max[a] - d.min[a]));
      if (r.squaredNorm() < radius * radius) expected.push_back(j);
    }
    std::sort(found.begin(), found.end());
    REQUIRE(found == expected);
  }
}
