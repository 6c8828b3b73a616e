// The order of a step's passes at an open face: every pass that reads a
// buffer particle sees the fields its face gives it now.
#include <catch2/catch.hpp>

#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

TEST_CASE("The density smoothing reads the buffers' densities as their faces give them in that step",
          "[open][order]") {
  // Two copies of a channel run one step apart: in one the buffers' densities
  // are spoiled before a step that smooths. update_buffer_fields must set
  // them before smooth_density reads them, so that the step is bitwise the
  // same; smoothing against the spoiled (or the previous step's) densities
  // changes the fluid beside both faces.
  const CaseConfig c = load_case(coralsph_test::source_path("tests/data/open_channel.yaml"));
  SolverState s = make_solver(make_solver_settings(c), build_particles(c));
  const auto period = static_cast<std::uint64_t>(s.settings.numerics.smoothing_period);
  REQUIRE(s.settings.numerics.smoothing_coefficient > 0.0);
  while (s.step < 2 * period) REQUIRE_FALSE(advance_step(s, 1.0).failed);
  REQUIRE(s.step % period == 0);  // the next step smooths
  SolverState spoiled = s;
  std::size_t buffers = 0;
  for (std::size_t i = 0; i < spoiled.particles.size(); ++i) {
    if (!is_buffer(spoiled.particles.kind[i])) continue;
    spoiled.particles.density[i] *= 1.5;
    spoiled.particles.density_previous[i] *= 1.5;
    ++buffers;
  }
  REQUIRE(buffers > 40);
  REQUIRE_FALSE(advance_step(s, 1.0).failed);
  REQUIRE_FALSE(advance_step(spoiled, 1.0).failed);
  const ParticleSet &a = s.particles, &b = spoiled.particles;
  REQUIRE(a.size() == b.size());
  std::size_t fluid = 0, differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!is_fluid(a.kind[i])) continue;
    ++fluid;
    differ += a.density[i] != b.density[i] || a.position[i] != b.position[i] ? 1 : 0;
  }
  REQUIRE(fluid > 1000);
  CHECK(differ == 0);
}
