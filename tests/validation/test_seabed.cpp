// The seabed of any shape (geometry.seabed): a wall of boundary particles
// along a polyline read from a CSV, that holds a hydrostatic column at rest,
// and is refused when it crosses itself or leaves the domain.
#include <catch2/catch.hpp>
#include <cmath>


#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
const char* kTank = "tests/data/seabed_tank.yaml";

double mound(double x) {  // seabed_mound.csv
  if (x < 0.1 || x > 0.2) return 0.03;
  return 0.03 + 0.04 * (1.0 - std::abs(x - 0.15) / 0.05);
}
}  // namespace

TEST_CASE("A seabed with a mound holds a hydrostatic column at rest", "[seabed][validation]") {
  const CaseConfig c = load_case(coralsph_test::source_path(kTank));
  ParticleSet p = build_particles(c);
  REQUIRE(estimate_particle_count(c) == p.size());
  const double g = 9.81, lid = 0.2;
  const double b = tait_pressure_constant(c.fluid.reference_density, c.fluid.sound_speed);
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double pressure = c.fluid.reference_density * g * (lid - p.position[i][1]);
    p.density[i] = p.density_previous[i] = tait_density(pressure, c.fluid.reference_density, b);
    if (!is_fluid(p.kind[i])) continue;
    ++fluid;
    CHECK(p.position[i][1] > mound(p.position[i][0]));  // the fluid lies above the bed
  }
  // The fluid fills the tank above the bed: 0.3 x 0.17 m less the mound's 0.002 m^2.
  const double fill = fluid * c.spacing * c.spacing / (0.3 * 0.17 - 0.5 * 0.1 * 0.04) - 1.0;
  INFO("fluid area / the tank's above the bed - 1 = " << fill);
  CHECK(std::abs(fill) < 1e-9);  // the lattice fills it exactly: measured 0
  SolverState s = make_solver(make_solver_settings(c), std::move(p));
  double worst_speed = 0.0;
  for (int k = 1; k <= 30; ++k) {
    REQUIRE_FALSE(advance_to(s, 0.01 * k).failed);
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      if (is_fluid(s.particles.kind[i])) worst_speed = std::max(worst_speed, s.particles.velocity[i].norm());
  }
  // At rest: the pressure is rho g (H - y) and nothing moves, nothing passes the bed.
  double p_error = 0.0, below = 0.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    if (!is_fluid(s.particles.kind[i])) continue;
    const Vec& r = s.particles.position[i];
    p_error = std::max(p_error, std::abs(s.particles.pressure[i] - c.fluid.reference_density * g * (lid - r[1])));
    below = std::max(below, mound(r[0]) - r[1]);
  }
  const double rho_g_h = c.fluid.reference_density * g * lid;
  INFO("largest fluid speed " << worst_speed << " m/s, largest pressure error " << p_error << " Pa (rho g H = "
                              << rho_g_h << " Pa), deepest below the bed " << below << " m");
  // Measured: 0.00123 m/s (0.09 % of sqrt(g H)), 20.5 Pa (1.04 % of rho g H),
  // no fluid below the bed.
  CHECK(worst_speed < 0.0025);
  CHECK(p_error < 0.02 * rho_g_h);
  CHECK(below <= 0.0);
}

namespace {
// The tank with its seabed file replaced by `points`, and the error it gives ("" if none).
std::string seabed_error(const std::string& points) {
  return coralsph_test::edited_case_error_with_file(kTank, "file: seabed_mound.csv", "file: @FILE@", "seabed_test",
                                                    ".csv", "x,z\n" + points);
}
}  // namespace

TEST_CASE("A seabed that crosses itself, turns back or leaves the domain is refused", "[seabed][config]") {
  using Catch::Matchers::Contains;
  CHECK(seabed_error("0,0.03\n0.3,0.03\n") == "");
  CHECK_THAT(seabed_error("0,0.03\n0.2,0.1\n0.2,0.03\n0.1,0.08\n0.3,0.03\n"),
             Contains("geometry.seabed.file") && Contains("crosses itself"));
  CHECK_THAT(seabed_error("0,0.03\n0.2,0.03\n0.15,0.05\n0.3,0.05\n"),
             Contains("geometry.seabed.file") && Contains("turns back at point 2"));
  CHECK_THAT(seabed_error("0,0.03\n0.3,0.25\n"), Contains("geometry.seabed.file") && Contains("leaves the domain"));
  CHECK_THAT(seabed_error("0,-0.005\n0.3,0.03\n"), Contains("with its 3 layers leaves the domain"));
  CHECK_THAT(seabed_error("0,0.03\n"), Contains("geometry.seabed.file") && Contains("at least two rows"));
  CHECK_THAT(seabed_error("0,0.03\n0.3,abc\n"), Contains("expected two numbers x (m), z (m)"));
}

TEST_CASE("An obstacle that reaches below the seabed is refused, one above it is not", "[seabed][config]") {
  using Catch::Matchers::Contains;
  const std::string fluid = "  seabed: {file: seabed_mound.csv}\n";
  // The mound: z = 0.03 m up to x = 0.1, its crest 0.07 m at x = 0.15.
  auto error = [&](const std::string& obstacle) {
    return coralsph_test::edited_case_error(kTank, fluid, fluid + "  obstacles:\n    - " + obstacle + "\n");
  };
  CHECK(error("{name: rock, shape: circle, centre: [0.05, 0.1], diameter: 0.02}") == "");
  CHECK_THAT(error("{name: rock, shape: circle, centre: [0.05, 0.035], diameter: 0.02}"),
             Contains("geometry.obstacles.0") && Contains("overlaps geometry.seabed"));
  // On the mound's flank: above the flat bed's level, below the line there.
  CHECK_THAT(error("{name: block, shape: polygon, vertices: [[0.12, 0.05], [0.14, 0.05], [0.14, 0.07], [0.12, 0.07]]}"),
             Contains("geometry.obstacles.0") && Contains("overlaps geometry.seabed"));
  CHECK(error("{name: block, shape: polygon, vertices: [[0.12, 0.1], [0.14, 0.1], [0.14, 0.12], [0.12, 0.12]]}") == "");
}
