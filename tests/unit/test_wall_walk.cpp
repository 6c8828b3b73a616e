// The boundary particles' walk over their fluid neighbours alone
// (FluidRuns): the same neighbours in the same order as the walk over the
// whole block, and the continuity it sums equal to the bit to the pair loop's.
// Dimension-generic: built into the 2D and the 3D test programs.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>

#include "coralsph/core/neighbours.hpp"
#include "coralsph/fluid/boundary_fields.hpp"
#include "coralsph/fluid/density_and_pressure.hpp"
#include "coralsph/fluid/interactions.hpp"
#include "coralsph/fluid/pair_fields.hpp"
#include "lattice.hpp"

using namespace coralsph;

namespace {
constexpr double kSpacing = 0.01;  // m

// A disordered cloud in a box periodic along x: fluid, walls and buffer
// particles mixed, with random velocities and densities.
ParticleSet mixed_cloud(Domain& d, std::size_t count) {
  d.min = Vec::Zero();
  d.max = Vec::Constant(12 * kSpacing);
  d.periodic.fill(false);
  d.periodic[0] = true;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0), speed(-0.1, 0.1), density(990.0, 1010.0);
  ParticleSet p;
  for (std::size_t n = 0; n < count; ++n) {
    Vec r, v;
    for (int k = 0; k < kDimension; ++k) {
      r[k] = d.min[k] + unit(rng) * (d.max[k] - d.min[k]);
      v[k] = speed(rng);
    }
    const double pick = unit(rng);
    const Kind kind = pick < 0.6 ? Kind::fluid : (pick < 0.9 ? Kind::wall : Kind::inflow_buffer);
    const double mass = 1000.0 * std::pow(kSpacing, kDimension) * (0.9 + 0.2 * unit(rng));
    p.push_back(r, kind == Kind::wall ? Vec::Zero() : v, density(rng), mass, kind);
  }
  return p;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST_CASE("The fluid walk meets each fluid neighbour in the whole walk's order, with the same r2", "[neighbours]") {
  Domain d;
  ParticleSet p = mixed_cloud(d, kDimension == 2 ? 1200 : 4000);
  const double support = 2.6 * kSpacing;
  CellGrid grid = coralsph_test::sorted_grid(p, d, support);
  FluidRuns runs;
  build_fluid_runs(p, runs);
  REQUIRE(runs.before.size() == p.size() + 1);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<std::pair<std::uint32_t, double>> whole, fluid;
    for_each_neighbour(grid, p.position, i, support * support, [&](std::uint32_t j, const Vec&, double r2) {
      if (is_fluid(p.kind[j])) whole.emplace_back(j, r2);
    });
    for_each_fluid_neighbour(grid, runs, p.position, i, support * support,
                             [&](std::uint32_t j, const Vec&, double r2) { fluid.emplace_back(j, r2); });
    REQUIRE(fluid.size() == whole.size());
    for (std::size_t k = 0; k < fluid.size(); ++k) {
      REQUIRE(fluid[k].first == whole[k].first);
      REQUIRE(same_bits(fluid[k].second, whole[k].second));
    }
    pairs += fluid.size();
  }
  CHECK(pairs > 10 * p.size());  // the cloud really has fluid neighbours
}

TEST_CASE("The boundary particles' continuity summed in the fluid walk is the pair loop's to the bit",
          "[physics][boundaries]") {
  Domain d;
  ParticleSet p = mixed_cloud(d, kDimension == 2 ? 1200 : 4000);
  const WendlandKernel kernel = make_wendland_kernel(1.3 * kSpacing);
  CellGrid grid = coralsph_test::sorted_grid(p, d, kernel.support_radius());
  FluidProperties fluid;
  fluid.sound_speed = 20.0;
  update_pressure(p, fluid);
  FluidRuns runs;
  build_fluid_runs(p, runs);
  // The viscous term's level (v^{n-1}) differs from v^n, which continuity takes.
  std::vector<Vec> level(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) level[i] = 0.5 * p.velocity[i] + Vec::Constant(0.01);
  std::vector<Vec> viscous_velocity;
  std::vector<double> walked;
  boundary_fields(p, level, grid, kernel, fluid, BoundaryModel{}, viscous_velocity, runs, &walked);
  // The pair loop's own sum over every neighbour (no wall_density_rate packed), in both loops.
  for (const bool mixed : {false, true}) {
    PairFields fields;
    pack_pair_fields(p, level, viscous_velocity, fields, mixed);
    InteractionRates rates;
    compute_interactions(fields, grid, kernel, fluid, WallRepulsion{}, BoundaryModel{}, 0.0, rates, 0.0, mixed);
    std::size_t walls = 0, moving = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != Kind::wall) {
        CHECK(walked[i] == 0.0);
        continue;
      }
      REQUIRE(same_bits(walked[i], rates.density_rate[i]));
      ++walls;
      if (walked[i] != 0.0) ++moving;
    }
    CHECK(moving > walls / 2);  // the sums are not empty
  }
}
