// The gravity break-down (coral/collapse.hpp) on hand-built particle sets: which
// framework breaks and falls, and how the rubble settles.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>

#include "coralsph/coral/collapse.hpp"
#include "collapse_helpers.hpp"

using namespace coralsph;
using coralsph_test::add_coral;
using coralsph_test::coral_top;
using coralsph_test::number_ids;
using coralsph_test::settle;

namespace {

constexpr double dx = 0.025;  // m

// A seabed of three wall layers under y = 0 across [0, width], nothing else.
ParticleSet seabed(double width) {
  ParticleSet p;
  const int columns = static_cast<int>(std::round(width / dx));
  for (int layer = 0; layer < 3; ++layer)
    for (int c = 0; c < columns; ++c)
      p.push_back(Vec((c + 0.5) * dx, -(layer + 0.5) * dx), Vec::Zero(), 1000.0, 1.0, Kind::wall);
  return p;
}

Domain box(double width) {
  Domain d;
  d.min = Vec(0.0, -0.1);
  d.max = Vec(width, 1.0);
  return d;
}

}  // namespace

TEST_CASE("Framework loads follow the shortest path to the seabed", "[collapse]") {
  ParticleSet p = seabed(1.0);
  std::vector<std::size_t> column;
  for (int k = 0; k < 10; ++k) column.push_back(add_coral(p, Vec(0.5125, (k + 0.5) * dx)));
  const std::size_t floating = add_coral(p, Vec(0.2, 0.6));
  number_ids(p);
  const std::vector<double> load = framework_loads(p, {}, box(1.0), dx, CollapseSettings{});
  // The column's base carries all ten, the top only itself.
  for (int k = 0; k < 10; ++k) CHECK(load[column[k]] == Approx(10 - k));
  CHECK(load[floating] == 0.0);  // no path to the ground
  CHECK(load[0] == 0.0);         // wall particles carry nothing in this count
}

TEST_CASE("Dead framework breaks above its capacity, live coral and the seabed do not", "[collapse]") {
  const double dt = 1e-3;
  auto column_case = [&](Kind kind) {
    ParticleSet p = seabed(1.0);
    for (int k = 0; k < 10; ++k) add_coral(p, Vec(0.5125, (k + 0.5) * dx), kind, 2.0);
    number_ids(p);
    return p;
  };
  CollapseSettings params;
  SECTION("a column within its capacity stands") {
    ParticleSet p = column_case(Kind::dead_coral);
    params.load_capacity = 10;
    const CollapseRelease r = release_unsupported_framework(p, {}, box(1.0), dx, params, dt);
    CHECK(r.broken == 0);
    CHECK(r.released == 0);
    CHECK(count_falling(p) == 0);
  }
  SECTION("an overloaded dead column breaks at its base and all of it falls") {
    ParticleSet p = column_case(Kind::dead_coral);
    params.load_capacity = 9;
    const CollapseRelease r = release_unsupported_framework(p, {}, box(1.0), dx, params, dt);
    CHECK(r.broken == 1);
    CHECK(r.released == 10);
    CHECK(count_falling(p) == 10);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (is_coral(p.kind[i])) CHECK(p.velocity[i] == Vec(0.0, -params.reduced_gravity() * dt));
  }
  SECTION("live coral carries any load by default") {
    ParticleSet p = column_case(Kind::live_coral);
    params.load_capacity = 1;
    CHECK(release_unsupported_framework(p, {}, box(1.0), dx, params, dt).released == 0);
    params.live_load_capacity = 5;
    CHECK(release_unsupported_framework(p, {}, box(1.0), dx, params, dt).released == 10);
  }
  SECTION("a dead trunk under a live canopy breaks where it is overloaded") {
    ParticleSet p = seabed(1.0);
    for (int k = 0; k < 6; ++k) add_coral(p, Vec(0.5125, (k + 0.5) * dx), Kind::dead_coral);
    for (int k = 6; k < 12; ++k) add_coral(p, Vec(0.5125, (k + 0.5) * dx), Kind::live_coral, 2.0);
    number_ids(p);
    params.load_capacity = 8;  // loads 12..7 on the dead trunk: the lowest four are overloaded
    const CollapseRelease r = release_unsupported_framework(p, {}, box(1.0), dx, params, dt);
    CHECK(r.broken == 1);      // the base breaks, then nothing above it has a load path
    CHECK(r.released == 12);
  }
  SECTION("coral that is part of the seabed (a seed) never breaks or falls") {
    ParticleSet p = seabed(1.0);
    // The seed: the seabed particle under the column became coral.
    std::size_t seed = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (std::abs(p.position[i][0] - 0.5125) < 1e-9 && std::abs(p.position[i][1] + 0.5 * dx) < 1e-9) seed = i;
    p.kind[seed] = Kind::dead_coral;
    for (int k = 0; k < 4; ++k) add_coral(p, Vec(0.5125, (k + 0.5) * dx));
    number_ids(p);
    std::vector<std::uint8_t> anchored(p.size(), 0);
    anchored[seed] = 1;
    params.load_capacity = 1;
    const CollapseRelease r = release_unsupported_framework(p, anchored, box(1.0), dx, params, dt);
    CHECK(r.released == 4);
    CHECK(!is_falling(p, seed));
  }
  SECTION("a floating fragment is released whatever its strength") {
    ParticleSet p = seabed(1.0);
    for (int k = 0; k < 3; ++k) add_coral(p, Vec(0.3 + k * dx, 0.5), Kind::live_coral, 2.0);
    number_ids(p);
    CHECK(release_unsupported_framework(p, {}, box(1.0), dx, params, dt).released == 3);
  }
}

TEST_CASE("Released rubble falls, never passes through anything and settles into a heap", "[collapse]") {
  CollapseSettings params;
  params.fall_speed = 0.1;
  params.load_capacity = 5;
  const double dt = 1e-3;  // fall_speed dt = 0.004 dx
  ParticleSet p = seabed(1.0);
  // A column of 12 coral particles on the seabed, alternately live and dead.
  for (int k = 0; k < 12; ++k)
    add_coral(p, Vec(0.5125, (k + 0.5) * dx), k % 2 ? Kind::live_coral : Kind::dead_coral, k * 0.25);
  number_ids(p);
  const ParticleSet before = p;
  const Domain d = box(1.0);
  REQUIRE(release_unsupported_framework(p, {}, d, dx, params, dt).released == 12);

  const std::size_t steps = settle(p, d, dx, params, dt, 200000);
  REQUIRE(steps <= 200000);
  CHECK(count_falling(p) == 0);
  // States, reserves, ids and count kept; walls untouched.
  REQUIRE(p.size() == before.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(p.kind[i] == before.kind[i]);
    CHECK(p.energetic_reserves[i] == before.energetic_reserves[i]);
    CHECK(p.id[i] == before.id[i]);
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
  // The column became a heap: lower and wider than one particle, every grain held.
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_coral(p.kind[i])) {
      lo = std::min(lo, p.position[i][0]);
      hi = std::max(hi, p.position[i][0]);
    }
  CHECK(coral_top(p) < 6 * dx);
  CHECK(hi - lo > 3 * dx);
}

TEST_CASE("A fragment lands on the framework below it, not through it", "[collapse]") {
  CollapseSettings params;
  const double dt = 1e-3;
  ParticleSet p = seabed(1.0);
  // A standing live wall three particles wide, and a dead fragment above it.
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 6; ++k) add_coral(p, Vec(0.4625 + c * dx, (k + 0.5) * dx), Kind::live_coral, 1.0);
  const std::size_t fragment = add_coral(p, Vec(0.4875, 0.5), Kind::dead_coral);
  number_ids(p);
  const Domain d = box(1.0);
  const CollapseRelease r = release_unsupported_framework(p, {}, d, dx, params, dt);
  REQUIRE(r.released == 1);
  REQUIRE(settle(p, d, dx, params, dt, 200000) <= 200000);
  // It rests on top of the wall (y_top = 5.5 dx), within one more contact.
  CHECK(p.position[fragment][1] > 5.5 * dx);
  CHECK(p.position[fragment][1] <= 6.5 * dx + 1e-12);
}

TEST_CASE("Collapse parameters are checked", "[collapse]") {
  CollapseSettings p;
  CHECK_NOTHROW(check_collapse_settings(p));
  p.density_ratio = 1.0;
  CHECK_THROWS_AS(check_collapse_settings(p), std::invalid_argument);
  p = CollapseSettings{};
  p.contact_ratio = 2.0;
  CHECK_THROWS_AS(check_collapse_settings(p), std::invalid_argument);
  p = CollapseSettings{};
  p.fall_speed = 0.0;
  CHECK_THROWS_AS(check_collapse_settings(p), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// The break-down in a whole growth run (tests/data/coral_tiny_collapse.yaml:
// break-down after growth step 3 of 6).

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "coralsph/output/snapshots.hpp"
#include "coralsph/app/run.hpp"
#include "test_helpers.hpp"

namespace {
namespace fs = std::filesystem;

struct Snapshot {
  SnapshotInfo info;
  ParticleSet particles;  // in id order
};

std::vector<Snapshot> read_run(const fs::path& dir) {
  std::vector<Snapshot> out;
  for (const std::string& f : snapshot_files(dir.string())) {
    Snapshot s;
    s.particles = read_snapshot(f, s.info);
    out.push_back(std::move(s));
  }
  return out;
}
}  // namespace

TEST_CASE("A growth run with a break-down: lid stopped, states kept, nothing below the seabed, growth resumes",
          "[collapse][run]") {
  const fs::path dir = coralsph_test::fresh_dir("collapse_run");
  fs::remove_all(dir);
  RunOptions o;
  o.case_path = coralsph_test::source_path("tests/data/coral_tiny_collapse.yaml");
  o.output_dir = dir.string();
  o.quiet = true;
  REQUIRE(run_case(o) == exit_ok);
  const std::vector<Snapshot> run = read_run(dir);

  // The snapshot right after growth step 3 (the colony before), the collapse snapshots, the rest.
  std::size_t before = run.size(), first_collapse = run.size(), last_collapse = run.size();
  for (std::size_t k = 0; k < run.size(); ++k) {
    if (before == run.size() && run[k].info.growth_step == 3) before = k;
    if (run[k].info.phase == "collapse") {
      if (first_collapse == run.size()) first_collapse = k;
      last_collapse = k;
    }
  }
  REQUIRE(before < run.size());
  REQUIRE(run[before].info.phase == "flow");
  REQUIRE(first_collapse == before + 1);
  REQUIRE(last_collapse > first_collapse);  // periodic snapshots during it, and the one at its end
  const ParticleSet& pre = run[before].particles;
  const ParticleSet& post = run[last_collapse].particles;

  std::size_t moved = 0;
  for (std::size_t k = first_collapse; k <= last_collapse; ++k) {
    const ParticleSet& p = run[k].particles;
    const ParticleSet& prev = run[k - 1].particles;
    CHECK(run[k].info.growth_step == 3);
    REQUIRE(p.size() == pre.size());
    double top_now = -1e300, top_prev = -1e300;
    for (std::size_t i = 0; i < p.size(); ++i) {
      // The lid is at rest until the snapshot that ends the break-down; kinds and reserves are kept.
      if (p.kind[i] == Kind::moving_wall && k < last_collapse) REQUIRE(p.velocity[i] == Vec::Zero());
      if (p.kind[i] == Kind::moving_wall && k == last_collapse) REQUIRE(p.velocity[i] == Vec(0.25, 0.0));
      REQUIRE(p.kind[i] == pre.kind[i]);
      REQUIRE(p.energetic_reserves[i] == pre.energetic_reserves[i]);
      if (!is_coral(p.kind[i])) continue;
      top_now = std::max(top_now, p.position[i][1]);
      top_prev = std::max(top_prev, prev.position[i][1]);
      // Coral that stood on the seabed never goes below its face (y = 0).
      if (pre.position[i][1] > 0.0) REQUIRE(p.position[i][1] > 0.0);
    }
    CHECK(top_now <= top_prev);  // the colony's top never rises
  }
  for (std::size_t i = 0; i < post.size(); ++i) {
    if (is_coral(post.kind[i])) {
      REQUIRE(post.velocity[i] == Vec::Zero());  // all rubble at rest at the end
      if ((post.position[i] - pre.position[i]).norm() > 0.5 * 0.025) ++moved;
    }
  }
  CHECK(moved >= 5);  // the colony did break down

  // After it: lid moving again, coral fixed where it settled, live -> dead only, growth to step 6.
  for (std::size_t k = last_collapse + 1; k < run.size(); ++k) {
    const ParticleSet& p = run[k].particles;
    const ParticleSet& prev = run[k - 1].particles;
    CHECK(run[k].info.phase == "flow");
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == Kind::moving_wall) REQUIRE(p.velocity[i] == Vec(0.25, 0.0));
      if (is_coral(prev.kind[i])) {
        REQUIRE(is_coral(p.kind[i]));
        REQUIRE(p.position[i] == prev.position[i]);
        if (prev.kind[i] == Kind::dead_coral) REQUIRE(p.kind[i] == Kind::dead_coral);
      }
    }
  }
  CHECK(run.back().info.growth_step == 6);
  const std::string log = coralsph_test::file_text(dir / "run.log");
  CHECK(log.find("break-down after growth step 3:") != std::string::npos);
  CHECK(log.find("settled (all rubble at rest)") != std::string::npos);
  CHECK(log.find("the landed framework broke again") != std::string::npos);
  // The growth rules act again on the rubble: the colony grows, or its
  // live coral dies (a frozen colony would keep both counts). Which of the
  // two depends on where the rubble landed, and so on the build's round-off:
  // the 8-lane and the double pair loop grow it (17 -> 32, 33 coral), the
  // 16-lane loop starves it (9 -> 0 live).
  std::size_t coral_post = 0, coral_end = 0, live_post = 0, live_end = 0;
  for (std::size_t i = 0; i < post.size(); ++i) {
    coral_post += is_coral(post.kind[i]);
    coral_end += is_coral(run.back().particles.kind[i]);
    live_post += post.kind[i] == Kind::live_coral;
    live_end += run.back().particles.kind[i] == Kind::live_coral;
  }
  INFO("coral " << coral_post << " -> " << coral_end << ", live " << live_post << " -> " << live_end);
  CHECK((coral_end > coral_post || live_end != live_post));
  fs::remove_all(dir);
}

TEST_CASE("A break-down that hits collapse.max_steps fixes the rubble and says so", "[collapse][run]") {
  const fs::path dir = coralsph_test::fresh_dir("collapse_max");
  fs::remove_all(dir);
  RunOptions o;
  o.case_path = coralsph_test::source_path("tests/data/coral_tiny_collapse.yaml");
  o.output_dir = dir.string();
  o.quiet = true;
  o.overrides = {{"growth.collapse.0.max_steps", "20"}, {"growth.steps", "4"}};
  REQUIRE(run_case(o) == exit_ok);
  const std::string log = coralsph_test::file_text(dir / "run.log");
  CHECK(log.find("ended after 20 steps") != std::string::npos);
  CHECK(log.find("by collapse max_steps") != std::string::npos);
  fs::remove_all(dir);
}
