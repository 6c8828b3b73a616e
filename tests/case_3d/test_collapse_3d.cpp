// The gravity break-down in 3D (coral/collapse.hpp) on hand-built particle
// sets, as the 2D tests (tests/unit/test_collapse.cpp): load paths to the
// seabed, rubble that falls, never passes through anything and comes to rest
// held from below on every side, a fragment that lands on the framework; and
// a 3D growth run with a break-down.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "coralsph/coral/collapse.hpp"
#include "../collapse_helpers.hpp"
#include "coralsph/output/snapshots.hpp"
#include "../test_helpers.hpp"

using namespace coralsph;
using coralsph_test::add_coral;
using coralsph_test::coral_top;
using coralsph_test::number_ids;
using coralsph_test::settle;

namespace {
constexpr double dx = 0.025;  // m

// A seabed of three wall layers under z = 0 across [0, width]^2.
ParticleSet seabed(double width) {
  ParticleSet p;
  const int columns = static_cast<int>(std::round(width / dx));
  for (int layer = 0; layer < 3; ++layer)
    for (int b = 0; b < columns; ++b)
      for (int a = 0; a < columns; ++a)
        p.push_back(Vec((a + 0.5) * dx, (b + 0.5) * dx, -(layer + 0.5) * dx), Vec::Zero(), 1000.0, 1.0, Kind::wall);
  return p;
}

Domain box(double width) {
  Domain d;
  d.min = Vec(0.0, 0.0, -0.1);
  d.max = Vec(width, width, 1.0);
  return d;
}

}  // namespace

TEST_CASE("3D framework loads follow the shortest path to the seabed", "[collapse][case3d]") {
  ParticleSet p = seabed(0.5);
  std::vector<std::size_t> column;
  for (int k = 0; k < 10; ++k) column.push_back(add_coral(p, Vec(0.2625, 0.2625, (k + 0.5) * dx)));
  // A branch out along y from the column's fifth particle: its load goes down the column.
  std::vector<std::size_t> branch;
  for (int k = 1; k <= 3; ++k) branch.push_back(add_coral(p, Vec(0.2625, 0.2625 + k * dx, 4.5 * dx)));
  const std::size_t floating = add_coral(p, Vec(0.1, 0.1, 0.6));
  number_ids(p);
  const std::vector<double> load = framework_loads(p, {}, box(0.5), dx, CollapseSettings{});
  // The branch's first particle is bonded to the column's fourth and fifth
  // (1.41 dx and dx away); its path down through the fourth is a hop shorter.
  for (int k = 0; k < 10; ++k) CHECK(load[column[k]] == Approx((k <= 3 ? 13 : 10) - k));
  for (int k = 0; k < 3; ++k) CHECK(load[branch[k]] == Approx(3 - k));
  CHECK(load[floating] == 0.0);
}

TEST_CASE("3D rubble falls, never passes through anything and settles into a heap", "[collapse][case3d]") {
  CollapseSettings params;
  params.fall_speed = 0.1;
  params.load_capacity = 5;
  const double dt = 1e-3;  // fall_speed dt = 0.004 dx
  ParticleSet p = seabed(0.5);
  // A column of 12, alternately live and dead, off the seabed's lattice in x and y.
  for (int k = 0; k < 12; ++k)
    add_coral(p, Vec(0.2625 + 0.3 * dx, 0.2625 + 0.2 * dx, (k + 0.5) * dx), k % 2 ? Kind::live_coral : Kind::dead_coral,
              k * 0.25);
  number_ids(p);
  const ParticleSet before = p;
  const Domain d = box(0.5);
  REQUIRE(release_unsupported_framework(p, {}, d, dx, params, dt).released == 12);
  REQUIRE(settle(p, d, dx, params, dt, 200000) <= 200000);
  CHECK(count_falling(p) == 0);
  REQUIRE(p.size() == before.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(p.kind[i] == before.kind[i]);
    CHECK(p.energetic_reserves[i] == before.energetic_reserves[i]);
    if (!is_coral(p.kind[i])) CHECK(p.position[i] == before.position[i]);
  }
  // Nothing closer than the contact distance to anything it was not already touching.
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_coral(p.kind[i])) continue;
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (j == i) continue;
      const double start = (before.position[i] - before.position[j]).norm();
      const double now = (p.position[i] - p.position[j]).norm();
      CHECK(now >= std::min(params.contact_ratio * dx, start) * (1 - 1e-9));
    }
  }
  // The column became a heap: lower than the column and spread over both horizontal axes.
  Vec lo = Vec::Constant(1e9), hi = Vec::Constant(-1e9);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_coral(p.kind[i])) lo = lo.cwiseMin(p.position[i]), hi = hi.cwiseMax(p.position[i]);
  INFO("heap " << (hi - lo).transpose() << " m, top " << coral_top(p) << " m");
  CHECK(coral_top(p) < 6 * dx);
  CHECK(hi[0] - lo[0] > 2 * dx);
  CHECK(hi[1] - lo[1] > 2 * dx);
}

TEST_CASE("A 3D fragment lands on the framework below it, not through it", "[collapse][case3d]") {
  CollapseSettings params;
  const double dt = 1e-3;
  ParticleSet p = seabed(0.5);
  // A standing live pillar 3 x 3 particles across, and a dead fragment above it.
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int k = 0; k < 6; ++k) add_coral(p, Vec(0.2375 + a * dx, 0.2375 + b * dx, (k + 0.5) * dx), Kind::live_coral, 1.0);
  const std::size_t fragment = add_coral(p, Vec(0.2625, 0.2625, 0.5), Kind::dead_coral);
  number_ids(p);
  const Domain d = box(0.5);
  REQUIRE(release_unsupported_framework(p, {}, d, dx, params, dt).released == 1);
  REQUIRE(settle(p, d, dx, params, dt, 200000) <= 200000);
  CHECK(p.position[fragment][2] > 5.5 * dx);  // on top of the pillar (z_top = 5.5 dx), within one contact
  CHECK(p.position[fragment][2] <= 6.5 * dx + 1e-12);
}

namespace {
// Nothing below the seabed's face (z = 0) but the seed that was a seabed
// particle (in its top layer, z = -dx/2), which never breaks.
bool above_seabed(const Vec& r) { return r[2] > 0.0 || r[2] == -0.5 * dx; }
}  // namespace

TEST_CASE("A 3D growth run with a break-down keeps every coral particle above the seabed and grows on",
          "[collapse][case3d][run]") {
  const std::filesystem::path dir = coralsph_test::fresh_dir("collapse_3d");
  REQUIRE(coralsph_test::run_quietly("tests/data/coral_tiny_3d.yaml", dir,
                                     {{"growth.steps", "4"},
                                      {"growth.collapse", "[{after_step: 2, load_capacity: 3}]"}}) == exit_ok);
  const std::string growth = coralsph_test::file_text(dir / "growth.csv");
  INFO(growth);
  std::size_t rows = 0;
  for (char ch : growth) rows += ch == '\n' ? 1 : 0;
  CHECK(rows >= 5);  // the header and growth steps 1-4
  const std::vector<std::string> snaps = snapshot_files(dir.string());
  std::size_t collapse_snapshots = 0, moved = 0;
  ParticleSet before;  // the last snapshot before the break-down
  for (const std::string& path : snaps) {
    SnapshotInfo info;
    const ParticleSet p = read_snapshot(path, info);
    if (info.phase != "collapse") {
      if (collapse_snapshots == 0) before = p;
      continue;
    }
    ++collapse_snapshots;
    REQUIRE(p.size() == before.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      REQUIRE(p.kind[i] == before.kind[i]);  // kinds kept through the break-down
      if (!is_coral(p.kind[i])) continue;
      CHECK(above_seabed(p.position[i]));
      if (p.position[i] != before.position[i]) ++moved;
    }
  }
  INFO(collapse_snapshots << " snapshots in the break-down, coral positions moved in them " << moved);
  CHECK(collapse_snapshots > 0);
  CHECK(moved > 0);
  SnapshotInfo last_info;
  const ParticleSet last = read_snapshot(snaps.back(), last_info);
  CHECK(last_info.growth_step == 4);  // growth went on after it
  for (std::size_t i = 0; i < last.size(); ++i)
    if (is_coral(last.kind[i])) CHECK(above_seabed(last.position[i]));
}
