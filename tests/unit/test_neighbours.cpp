#include <catch2/catch.hpp>
#include <algorithm>
#include <random>

#include "coralsph/neighbours.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
void compare_with_brute_force(bool periodic_x, bool periodic_y) {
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
  CellGrid g = coralsph_test::sorted_grid(p, d, support);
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
  SECTION("walls on all sides") { compare_with_brute_force(false, false); }
  SECTION("periodic in x") { compare_with_brute_force(true, false); }
  SECTION("periodic in x and y") { compare_with_brute_force(true, true); }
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
      REQUIRE(g.cell_index(cx, cy) == c);
    }
}
