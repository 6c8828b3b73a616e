// A current that varies between growth steps (growth.driving_factors): the
// factor each flow phase drives the moving walls at, the flow scaled with it,
// the key's checks, and a restart inside a slack interval.
#include "coralsph/app/run.hpp"
#include "coralsph/config/case_config.hpp"
#include "coralsph/coral/growth_loop.hpp"
#include "coralsph/output/snapshots.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace coralsph;

namespace {

const std::string kTiny = "tests/data/coral_tiny.yaml";
const Vec kLid(0.25, 0.0);  // coral_tiny's moving wall, m/s


}  // namespace

TEST_CASE("driving factors cycle over the growth intervals", "[growth][current]") {
  GrowthSettings g;
  CHECK_FALSE(driving_varies(g));
  CHECK(driving_factor(g, 7) == 1.0);
  g.driving_factors = {1.0, 0.5, 2.0};
  CHECK(driving_varies(g));
  const double expected[] = {1.0, 0.5, 2.0, 1.0, 0.5, 2.0, 1.0};
  for (std::uint64_t n = 0; n < 7; ++n) CHECK(driving_factor(g, n) == expected[n]);
  g.driving_factors = {0.5};
  CHECK(driving_varies(g));
}

TEST_CASE("each flow phase drives the walls at its interval's factor, from the last flow scaled",
          "[growth][current]") {
  const CaseConfig c = load_case(coralsph_test::source_path(kTiny),
                                 {{"growth.driving_factors", "[0.5, -2, 1]"}, {"growth.steps", "3"},
                                  {"fluid.reference_speed", "0.5"}});
  ParticleSet initial = build_particles(c);
  const CollapseContext walls = make_collapse_context(initial);
  place_colony_seeds(initial, c);
  SolverState s = make_solver(make_solver_settings(c), std::move(initial));
  GrowthLoopState loop = make_growth_loop(c.growth);
  const std::vector<Vec> built = s.particles.velocity;
  apply_driving_factor(s, loop, c.growth, walls, 1.0);
  auto check_walls = [&](double factor) {
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      if (s.particles.kind[i] == Kind::moving_wall) {
        REQUIRE(s.particles.velocity[i] == Vec(factor * kLid));
        REQUIRE(s.particles.velocity_previous[i] == s.particles.velocity[i]);
      }
  };
  check_walls(0.5);
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    if (is_fluid(s.particles.kind[i])) REQUIRE(s.particles.velocity[i] == Vec(0.5 * built[i]));
  const double factors[] = {0.5, -2.0, 1.0};
  while (loop.growth_step < 3) {
    REQUIRE_FALSE(advance_step(s, 1.0).failed);
    const std::vector<Vec> before = s.particles.velocity;
    const std::uint64_t step = loop.growth_step;
    const GrowthEvent e = after_flow_step(s, loop, c.growth, c.spacing, walls);
    if (!e.growth_step_done) continue;
    check_walls(factors[loop.growth_step % 3]);
    const double ratio = factors[loop.growth_step % 3] / factors[step % 3];
    std::size_t scaled = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      if (is_fluid(s.particles.kind[i])) {
        REQUIRE(s.particles.velocity[i] == Vec(before[i] * ratio));
        ++scaled;
      }
    CHECK(scaled > 1000);
  }
}

TEST_CASE("a slack current lowers the flow around the colony by its factor", "[growth][current]") {
  // Re = U H / nu = 0.25 * 0.75 / 0.05 < 4: the Couette flow is linear in the
  // lid speed, so the settled flow under factor f is f times the steady one.
  auto settled_speed = [](const char* factors) {
    const CaseConfig c = load_case(coralsph_test::source_path(kTiny),
                                   {{"growth.driving_factors", factors}, {"growth.steps", "1"}});
    ParticleSet initial = build_particles(c);
    const CollapseContext walls = make_collapse_context(initial);
    place_colony_seeds(initial, c);
    SolverState s = make_solver(make_solver_settings(c), std::move(initial));
    GrowthLoopState loop = make_growth_loop(c.growth);
    apply_driving_factor(s, loop, c.growth, walls, 1.0);
    const Vec all = Vec::Constant(1e9);
    double speed = 0.0;  // over the whole channel, at the end of the window
    while (loop.growth_step < 1) {
      REQUIRE_FALSE(advance_step(s, 1.0).failed);
      speed = mean_fluid_speed(s.particles, -all, all);
      after_flow_step(s, loop, c.growth, c.spacing, walls);
    }
    return speed;
  };
  const double steady = settled_speed("[1]");
  const double slack = settled_speed("[0.3]");
  CHECK(slack / steady == Approx(0.3).epsilon(0.01));
}

TEST_CASE("driving factors are checked against the case", "[growth][current][config]") {
  auto error_of = [](const std::string& text, const std::vector<Override>& sets) {
    try {
      parse_case(text, "case.yaml", sets);
    } catch (const CaseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string tiny = coralsph_test::file_text(coralsph_test::source_path(kTiny));
  CHECK(error_of(tiny, {{"growth.driving_factors", "[1, 0.3]"}}).empty());
  const std::string zero = error_of(tiny, {{"growth.driving_factors", "[1, 0]"}});
  CHECK(zero.find("case.yaml") != std::string::npos);
  CHECK(zero.find("growth.driving_factors.1") != std::string::npos);
  CHECK(zero.find("non-zero") != std::string::npos);
  CHECK(error_of(tiny, {{"growth.driving_factors", "[1, -1]"}}).empty());
  // A surge must not outrun the sound speed: the lid at 2 x 0.25 m/s needs
  // fluid.reference_speed >= 0.5 m/s.
  const std::string surge = error_of(tiny, {{"growth.driving_factors", "[1, -2]"}});
  CHECK(surge.find("fluid.reference_speed") != std::string::npos);
  CHECK(surge.find("driving_factors") != std::string::npos);
  CHECK(surge.find(">= 0.5") != std::string::npos);
  CHECK(error_of(tiny, {{"growth.driving_factors", "[1, -2]"}, {"fluid.reference_speed", "0.5"}}).empty());
  CHECK(error_of(tiny, {{"growth.driving_factors", "[1, 101]"}}).find("[-100, 100]") != std::string::npos);
  CHECK(error_of(tiny, {{"growth.driving_factors", "[]"}}).find("non-empty list") != std::string::npos);
  CHECK(error_of(tiny, {{"growth.driving_factors", "0.5"}}).find("growth.driving_factors") != std::string::npos);
  const std::string still = error_of(tiny, {{"growth.driving_factors", "[1, 0.3]"},
                                            {"geometry.walls.1.velocity", "[0, 0]"}});
  CHECK(still.find("growth.driving_factors") != std::string::npos);
  CHECK(still.find("moving walls") != std::string::npos);
}

TEST_CASE("a run with a varying current restarted inside a slack interval equals the straight run",
          "[growth][current][restart]") {
  const std::vector<Override> current = {{"growth.driving_factors", "[1, 0.3, 2]"}, {"growth.steps", "4"},
                                         {"fluid.reference_speed", "0.5"}};
  CHECK(coralsph_test::restart_difference(kTiny, current, "1.5", "current") == "");
}
