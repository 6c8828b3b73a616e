// The readings of the growth front (docs/growth_study.md): the per-coral
// conversion limit (growth.conversions_per_coral), the whole-interval speed
// average (growth.speed_window) and the settled reserve speed
// (growth.reserve_speed), on small hand-built colonies; and the growth loop's
// wiring of the whole-interval window on the tests-sized case.
#include "coralsph/coral/flow_phase.hpp"
#include "coralsph/coral/growth.hpp"
#include "coralsph/coral/growth_loop.hpp"
#include "coralsph/app/run.hpp"
#include "coralsph/output/snapshots.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "growth_fixtures.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

using namespace coralsph;
using namespace coralsph_test::growth;

namespace {

GrowthRules one_per_coral() {
  GrowthRules r;
  r.optimal_speed_band = {0.25, 0.75};  // centre 0.5: the distances below are exact in binary
  r.reserve_radius_ratio = 1.5;
  r.theta = 0.5;
  r.initial_reserves = 3.1;
  r.conversions_per_coral = 1;
  return r;
}

}  // namespace

TEST_CASE("one conversion per coral: the in-band neighbour closest to the band's centre, ties by id",
          "[growth][readings]") {
  auto colony = [](double third, bool reversed) {
    struct Site { double ix, iy; Kind k; double speed, reserves; };
    std::vector<Site> s = {{0, 0, Kind::live_coral, 0.0, 3.1},
                           {1, 0, Kind::fluid, 0.3, 0.0},     // 0.2 off the centre
                           {0, 1, Kind::fluid, 0.625, 0.0},   // 0.125 off
                           {-1, 0, Kind::fluid, third, 0.0}};
    if (reversed) std::reverse(s.begin(), s.end());
    ParticleSet p;
    for (const Site& x : s) add(p, x.ix, x.iy, x.k, x.speed, x.reserves);
    return p;
  };
  for (bool reversed : {false, true}) {
    INFO("pushed in reverse: " << reversed);
    auto id = [&](std::uint64_t k) { return reversed ? 3 - k : k; };
    // A tie (0.375 and 0.625 both 0.125 off): the smaller id converts.
    ParticleSet tie = colony(0.375, reversed);
    const GrowthStepResult r = step(tie, one_per_coral());
    CHECK(r.newly_grown == 1);
    const std::uint64_t smaller = std::min(id(2), id(3));
    for (std::uint64_t k = 1; k <= 3; ++k)
      CHECK((tie.kind[at(tie, id(k))] == Kind::live_coral) == (id(k) == smaller));
    // The particle on the centre converts, the other two stay fluid.
    ParticleSet centre = colony(0.5, reversed);
    step(centre, one_per_coral());
    CHECK(centre.kind[at(centre, id(3))] == Kind::live_coral);
    CHECK(centre.kind[at(centre, id(1))] == Kind::fluid);
    CHECK(centre.kind[at(centre, id(2))] == Kind::fluid);
  }
  // Unlimited (today's default) converts all three.
  ParticleSet all = colony(0.5, false);
  GrowthRules unlimited = one_per_coral();
  unlimited.conversions_per_coral = 0;
  CHECK(step(all, unlimited).newly_grown == 3);
}

TEST_CASE("one conversion per coral: a flank particle grows again from the water it left", "[growth][readings]") {
  // A live flank particle with in-band water on two sides and fast water on a third.
  ParticleSet p;
  add(p, 0, 0, Kind::live_coral, 0.0, 3.1);
  add(p, 1, 0, Kind::fluid, 0.5);    // in band, on the centre
  add(p, 0, 1, Kind::fluid, 0.4);    // in band
  add(p, -1, 0, Kind::fluid, 0.9);   // above the band
  GrowthRules r = one_per_coral();
  step(p, r);
  CHECK(p.kind[at(p, 1)] == Kind::live_coral);
  CHECK(p.kind[at(p, 2)] == Kind::fluid);  // still water next to the flank
  // The next step, the flank (not the new tip alone) converts it; then the
  // fast water enters the band and the flank grows a third time.
  p.mean_speed[at(p, 2)] = 0.4;
  step(p, r);
  CHECK(p.kind[at(p, 2)] == Kind::live_coral);
  CHECK(p.kind[at(p, 3)] == Kind::fluid);
  p.mean_speed[at(p, 3)] = 0.6;
  step(p, r);
  CHECK(p.kind[at(p, 3)] == Kind::live_coral);
  CHECK(p.kind[at(p, 0)] == Kind::live_coral);
}

TEST_CASE("settled reserve speed: the water this step converts does not feed the coral", "[growth][readings]") {
  auto colony = [] {
    ParticleSet p;
    add(p, 0, 0, Kind::live_coral, 0.0, 3.0);
    add(p, 1, 0, Kind::fluid, 0.5);   // in band: converts
    add(p, -1, 0, Kind::fluid, 0.9);  // above the band: stays fluid
    return p;
  };
  GrowthRules r = one_per_coral();
  r.conversions_per_coral = 0;
  ParticleSet window = colony();
  step(window, r);  // window_fluid: (0.5 + 0.9) / 2 = 0.7, in band
  CHECK(window.local_speed[at(window, 0)] == Approx(0.7));
  CHECK(window.energetic_reserves[at(window, 0)] == 3.5);
  r.reserve_speed = ReserveSpeed::settled;
  ParticleSet settled = colony();
  step(settled, r);  // only the water that stays: 0.9, above the band
  CHECK(settled.local_speed[at(settled, 0)] == Approx(0.9));
  CHECK(settled.energetic_reserves[at(settled, 0)] == 2.0);
  CHECK(std::isnan(settled.local_speed[at(settled, 1)]));  // new coral: start_of_step, not updated
}

TEST_CASE("whole-interval speed: a transient that the steady window misses decides the band test",
          "[growth][readings]") {
  // Fluid particle 1 next to live coral: 0.2 m/s for 0.6 s of settling, then
  // 0.04 m/s over the 0.4 s averaging window (band 2-6 cm/s).
  auto grows = [](SpeedWindowSpan span) {
    ParticleSet p;
    add(p, 0, 0, Kind::live_coral, 0.0, 3.1);
    add(p, 1, 0, Kind::fluid);
    SpeedWindow w;
    p.velocity[1] = Vec(0.2, 0.0);
    for (int k = 0; k < 6; ++k)
      if (span == SpeedWindowSpan::whole_interval) accumulate_speed(p, w, 0.1);
    p.velocity[1] = Vec(0.0, 0.04);
    for (int k = 0; k < 4; ++k) accumulate_speed(p, w, 0.1);
    finish_speed_average(p, w);
    GrowthRules r = one_per_coral();
    r.optimal_speed_band = {0.02, 0.06};
    r.conversions_per_coral = 0;
    const double mean = p.mean_speed[1];
    step(p, r);
    return std::make_pair(mean, p.kind[at(p, 1)] == Kind::live_coral);
  };
  const auto steady = grows(SpeedWindowSpan::steady);
  const auto whole = grows(SpeedWindowSpan::whole_interval);
  CHECK(steady.first == Approx(0.04));
  CHECK(steady.second);
  CHECK(whole.first == Approx((0.2 * 0.6 + 0.04 * 0.4) / 1.0));  // 0.136 m/s
  CHECK_FALSE(whole.second);
}

TEST_CASE("the growth loop's whole-interval window spans the whole flow phase", "[growth][readings]") {
  for (const char* span : {"steady", "whole_interval"}) {
    INFO("growth.speed_window: " << span);
    const CaseConfig c = load_case(coralsph_test::source_path("tests/data/coral_tiny.yaml"),
                                   {{"growth.speed_window", span}, {"growth.steps", "1"}});
    ParticleSet initial = build_particles(c);
    place_colony_seeds(initial, c);
    SolverState s = make_solver(make_solver_settings(c), std::move(initial));
    GrowthLoopState loop = make_growth_loop(c.growth);
    const CollapseContext ctx;
    const bool whole = std::string(span) == "whole_interval";
    double phase_time = 0.0, averaged = 0.0;
    while (loop.growth_step < 1) {
      REQUIRE_FALSE(advance_step(s, 1.0).failed);
      phase_time += s.last_dt;
      const bool averaging = loop.averaging;
      const double before = loop.window.duration;
      const GrowthEvent e = after_flow_step(s, loop, c.growth, c.spacing, ctx);
      if (e.growth_step_done) averaged = before + s.last_dt;
      else if (!averaging && !loop.averaging) CHECK((loop.window.duration > 0.0) == whole);
    }
    if (whole) CHECK(averaged == Approx(phase_time).epsilon(1e-12));
    else CHECK(averaged < 0.9 * phase_time);
  }
}

TEST_CASE("the readings decide the same colony on one thread and on two", "[growth][readings][threads]") {
  const char* readings[][2] = {{"growth.conversions_per_coral", "one"}, {"growth.speed_window", "whole_interval"},
                               {"growth.reserve_speed", "settled"}};
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    std::vector<Override> sets = {{"growth.steps", "3"}};
    for (const auto& kv : readings) sets.push_back({kv[0], kv[1]});
    const CaseConfig c = load_case(coralsph_test::source_path("tests/data/coral_tiny.yaml"), sets);
    ParticleSet initial = build_particles(c);
    place_colony_seeds(initial, c);
    SolverState s = make_solver(make_solver_settings(c), std::move(initial));
    GrowthLoopState loop = make_growth_loop(c.growth);
    const CollapseContext ctx;
    while (loop.growth_step < 3) {
      REQUIRE_FALSE(advance_step(s, 1.0).failed);
      after_flow_step(s, loop, c.growth, c.spacing, ctx);
    }
    return s;
  };
  const int threads0 = omp_get_max_threads();
  const SolverState one = run(1);
  const SolverState two = run(2);
  omp_set_num_threads(threads0);
  CHECK(coralsph_test::first_field_difference(one.particles, two.particles, true) == "");
}

TEST_CASE("A growth run under the front readings restarted mid-phase equals the straight run",
          "[growth][readings][restart]") {
  const std::vector<Override> readings = {{"growth.speed_window", "whole_interval"},
                                          {"growth.conversions_per_coral", "one"},
                                          {"growth.reserve_speed", "settled"}};
  // time.end 1.5 s: an output time inside a flow phase.
  CHECK(coralsph_test::restart_difference("tests/data/coral_tiny.yaml", readings, "1.5", "readings") == "");
}
