// The seabed in 3D (geometry.seabed with a height map): the lattice fills the
// water above the bed, a CSV grid and an ESRI ASCII grid of the same heights
// build the same particles, the bed holds a hydrostatic column at rest, bad
// maps are refused with the key, and an open face over the bed follows it
// (no buffer particle below it, the log law's height above it).
#include <catch2/catch.hpp>
#include <cmath>


#include "coralsph/config/case_config.hpp"
#include "coralsph/core/shapes.hpp"
#include "coralsph/fluid/equations/equation_of_state.hpp"
#include "coralsph/fluid/open_boundaries.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/memory_estimate.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "../test_helpers.hpp"

using namespace coralsph;

namespace {
const char* kTank = "tests/data/seabed_tank_3d.yaml";

// seabed_mound_3d.csv at its nodes: flat at 0.03 m, a cone 0.04 m high of radius 0.05 m at (0.1, 0.05).
double cone(double x, double y) { return 0.03 + 0.04 * std::max(0.0, 1.0 - std::hypot(x - 0.1, y - 0.05) / 0.05); }
}  // namespace

TEST_CASE("A 3D seabed from a height map fills the water above it and holds a hydrostatic column at rest",
          "[seabed][case3d]") {
  const CaseConfig c = load_case(coralsph_test::source_path(kTank));
  ParticleSet p = build_particles(c);
  REQUIRE(estimate_particle_count(c) == p.size());
  const double g = 9.81, lid = 0.15, dx = c.spacing;
  const double b = tait_pressure_constant(c.fluid.reference_density, c.fluid.sound_speed);
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec& r = p.position[i];
    p.density[i] = p.density_previous[i] = tait_density(c.fluid.reference_density * g * (lid - r[2]),
                                                        c.fluid.reference_density, b);
    if (!is_fluid(p.kind[i])) continue;
    ++fluid;
    CHECK(r[2] >= seabed_height(c.seabed, r));  // the fluid lies above the bed
  }
  // The tank above the flat bed less the cone, pi R^2 h / 3 (the bilinear
  // map's cone holds 0.1 % more): each column's lowest point is kept when it
  // lies at or above the bed, half a spacing at most from the exact volume.
  const double volume = 0.2 * 0.1 * 0.12 - kPi * 0.05 * 0.05 * 0.04 / 3.0;
  const double fill = fluid * dx * dx * dx / volume - 1.0;
  INFO("fluid volume / the tank's above the bed - 1 = " << fill);
  CHECK(std::abs(fill) < 0.005);  // measured +0.03 %
  SolverState s = make_solver(make_solver_settings(c), std::move(p));
  double worst_speed = 0.0;
  for (int k = 1; k <= 30; ++k) {
    REQUIRE_FALSE(advance_to(s, 0.01 * k).failed);
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      if (is_fluid(s.particles.kind[i])) worst_speed = std::max(worst_speed, s.particles.velocity[i].norm());
  }
  double p_error = 0.0, below = -1.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    if (!is_fluid(s.particles.kind[i])) continue;
    const Vec& r = s.particles.position[i];
    p_error = std::max(p_error, std::abs(s.particles.pressure[i] - c.fluid.reference_density * g * (lid - r[2])));
    below = std::max(below, cone(r[0], r[1]) - r[2]);
  }
  const double rho_g_h = c.fluid.reference_density * g * lid;
  INFO("largest fluid speed " << worst_speed << " m/s, largest pressure error " << p_error << " Pa (rho g H = "
                              << rho_g_h << " Pa), deepest below the bed " << below << " m");
  // Measured: 0.00094 m/s (0.08 % of sqrt(g H)), 17.9 Pa (1.2 % of rho g H),
  // the fluid at least 0.65 mm above the bed; the 2D tank's bounds
  // (tests/validation/test_seabed.cpp).
  CHECK(worst_speed < 0.0025);
  CHECK(p_error < 0.02 * rho_g_h);
  CHECK(below < 0.0);
}

TEST_CASE("An ESRI ASCII grid and a CSV grid of the same heights build the same seabed", "[seabed][case3d]") {
  const CaseConfig a = load_case(coralsph_test::source_path(kTank));
  const CaseConfig b = load_case(coralsph_test::source_path(kTank), {{"geometry.seabed.file", "seabed_mound_3d.asc"}});
  const ParticleSet pa = build_particles(a), pb = build_particles(b);
  REQUIRE(pa.size() == pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    CHECK(pa.position[i] == pb.position[i]);
    CHECK(pa.kind[i] == pb.kind[i]);
  }
  // On the flat, every column has the seabed's 3 layers below the bed.
  std::size_t under_corner = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    const Vec& r = pa.position[i];
    if (pa.kind[i] == Kind::wall && r[0] > 0.0 && r[0] < 0.01 && r[1] > 0.0 && r[1] < 0.01 && r[2] < 0.03) ++under_corner;
  }
  CHECK(under_corner == 3);
}

namespace {
// The tank with its height map replaced by `text` (in a file of extension ext), and the error it gives.
std::string map_error(const std::string& text, const std::string& ext = ".csv") {
  return coralsph_test::edited_case_error_with_file(kTank, "file: seabed_mound_3d.csv", "file: @FILE@",
                                                    "seabed_3d_test", ext, text);
}
}  // namespace

TEST_CASE("A height map that is not a regular grid, has NODATA or leaves the domain is refused", "[seabed][case3d]") {
  using Catch::Matchers::Contains;
  const std::string flat = "x,y,z\n0,0,0.03\n0.2,0,0.03\n0,0.1,0.03\n0.2,0.1,0.03\n";
  CHECK(map_error(flat) == "");
  CHECK_THAT(map_error("x,y,z\n0,0,0.03\n0.2,0,0.03\n0,0.1,0.03\n"),
             Contains("geometry.seabed.file") && Contains("3 points for a grid of 2 x 2 nodes"));
  CHECK_THAT(map_error(flat + "0.2,0.1,0.04\n"), Contains("given twice"));
  CHECK_THAT(map_error("x,y,z\n0,0,0.03\n0.05,0,0.03\n0.2,0,0.03\n0,0.1,0.03\n0.05,0.1,0.03\n0.2,0.1,0.03\n"),
             Contains("not evenly spaced"));
  CHECK_THAT(map_error("x,y,z\n0,0,0.03\n0.2,0,0.03\n0,0.1,0.03\n0.2,0.1,0.2\n"),
             Contains("geometry.seabed.file") && Contains("leaves the domain"));
  CHECK_THAT(map_error("x,y\n0,0\n0.2,0.1\n"), Contains("expected three comma-separated columns x (m), y (m), z (m)"));
  const std::string asc = "ncols 2\nnrows 2\nxllcenter 0\nyllcenter 0\ncellsize 0.2\nNODATA_value -9999\n";
  CHECK(map_error(asc + "0.03 0.03\n0.03 0.03\n", ".asc") == "");
  CHECK_THAT(map_error(asc + "0.03 -9999\n0.03 0.03\n", ".asc"),
             Contains(".asc:7") && Contains("row 1, column 2 is NODATA"));
  CHECK_THAT(map_error(asc + "0.03 0.03\n0.03\n", ".asc"), Contains("expected ncols x nrows = 4 heights, got 3"));
  CHECK_THAT(map_error("ncols 2\nnrows 2\ncellsize 0.2\n0 0\n0 0\n", ".asc"), Contains("neither xllcorner"));
  CHECK_THAT(coralsph_test::edited_case_error(kTank, "seabed: {file: seabed_mound_3d.csv}",
                                              "seabed: {file: seabed_mound_3d.csv}\n  obstacles: [{name: rock, "
                                              "shape: sphere, centre: [0.1, 0.05, 0.08], diameter: 0.04}]"),
             Contains("geometry.obstacles.0") && Contains("reaches below geometry.seabed"));
  CHECK(coralsph_test::edited_case_error(kTank, "seabed: {file: seabed_mound_3d.csv}",
                                         "seabed: {file: seabed_mound_3d.csv}\n  obstacles: [{name: rock, "
                                         "shape: sphere, centre: [0.04, 0.05, 0.1], diameter: 0.04}]") == "");
}

TEST_CASE("A 3D open face over the seabed holds no buffer particle below it, and the log law rises from it",
          "[seabed][open][case3d]") {
  OpenBoundarySettings b;
  b.enabled = true;
  b.side = WallSide::left;
  b.profile = InflowProfile::log_law;
  b.friction_velocity = 0.01;
  b.roughness_length = 0.001;
  b.from = Vec(0.0, 0.0, 0.0);
  b.to = Vec(0.0, 0.1, 0.1);
  b.layers = 3;
  // A bed rising across the face, 0.02 m at y = 0 to 0.04 m at y = 0.1 m.
  b.bed.enabled = true;
  b.bed.map.x0 = -0.1;
  b.bed.map.step_x = 0.2;
  b.bed.map.step_y = 0.1;
  b.bed.map.nx = b.bed.map.ny = 2;
  b.bed.map.heights = {0.02, 0.02, 0.04, 0.04};
  const double log100 = 0.01 / kVonKarman * std::log(100.0);
  CHECK(inflow_speed_at(b, Vec(0.0, 0.0, 0.12)) == Approx(log100));  // 0.1 m above the bed at 0.02 m
  CHECK(inflow_speed_at(b, Vec(0.0, 0.05, 0.13)) == Approx(log100));  // 0.1 m above the bed at 0.03 m
  CHECK(inflow_speed_at(b, Vec(0.0, 0.05, 0.0305)) == 0.0);          // within z0 of the bed
  const std::vector<Vec> points = buffer_points(b, 0.01);
  std::size_t expected = 0;
  for (int m = 0; m < 10; ++m)
    for (int j = 0; j < 10; ++j) expected += (j + 0.5) * 0.01 >= 0.02 + 0.02 * (m + 0.5) / 10.0 ? 3 : 0;
  CHECK(points.size() == expected);
  for (const Vec& r : points) CHECK(r[2] >= 0.02 + 0.2 * r[1]);
}

TEST_CASE("A log-law current over a 3D seabed enters above the bed and leaves as it enters", "[seabed][open][case3d]") {
  const CaseConfig c = load_case(coralsph_test::source_path("tests/data/open_current_3d.yaml"));
  ParticleSet p = build_particles(c);
  REQUIRE(estimate_particle_count(c) == p.size());
  std::size_t buffer = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_buffer(p.kind[i])) {
      ++buffer;
      CHECK(p.position[i][2] >= seabed_height(c.seabed, p.position[i]));
    }
  // 2 faces x 4 layers x 10 x 10 less the first row where the ridge rises above it (4 columns a face).
  CHECK(buffer == 2 * 4 * (100 - 4));
  // Each face holds the two columns of the map's nodes around it, whose bed
  // along the face is the map's (the faces lie on node columns and between).
  for (const OpenBoundarySettings* b : {&c.inflow, &c.outflow}) {
    REQUIRE(b->bed.enabled);
    CHECK(b->bed.map.nx == 2);
    CHECK(b->bed.map.ny == c.seabed.map.ny);
    for (int k = 0; k <= 40; ++k) {
      Vec r = b->from;
      r[1] += (b->to[1] - b->from[1]) * k / 40.0;
      CHECK(bed_under_face(*b, r) == Approx(seabed_height(c.seabed, r)).margin(1e-12));
    }
  }
  CHECK_FALSE(seabed_strip(c.seabed, c.seabed.map.x1() + c.seabed.map.step_x).enabled);  // off the map
  const double rho0 = c.fluid.reference_density, conveyor = inflow_volume_flux(c.inflow, c.spacing);
  SolverState s = make_solver(make_solver_settings(c), std::move(p));
  auto fluid_count = [&]() {
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) n += is_fluid(s.particles.kind[i]) ? 1 : 0;
    return n;
  };
  REQUIRE_FALSE(advance_to(s, 4.0).failed);  // half a flow-through at the mean speed 0.05 m/s
  const double in0 = s.open_flux.mass_in, out0 = s.open_flux.mass_out;
  const std::size_t fluid0 = fluid_count();
  double deepest = -1.0;
  for (int k = 1; k <= 8; ++k) {
    REQUIRE_FALSE(advance_to(s, 4.0 + 0.5 * k).failed);
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      if (is_fluid(s.particles.kind[i]))
        deepest = std::max(deepest, seabed_height(c.seabed, s.particles.position[i]) - s.particles.position[i][2]);
  }
  const double in = s.open_flux.mass_in - in0, out = s.open_flux.mass_out - out0;
  INFO("over 4-8 s: mass in " << in << " kg, out " << out << " kg; in since t = 0 " << s.open_flux.mass_in
                              << " kg, the conveyor's " << rho0 * conveyor * s.time << " kg; fluid " << fluid0
                              << " -> " << fluid_count() << "; the deepest fluid below the bed " << deepest << " m");
  // Measured: in / out 1.000, in / the conveyor's -0.07 %, fluid 1934 -> 1934,
  // the deepest fluid 0.31 dx below the bed's face in the current: the
  // seabed's particles lie up to dx below the face, and the dynamic boundary
  // holds the fluid about half a spacing off them. The conveyor's count of
  // entries is exact to one particle a column (0.5 % of 8 s's inflow).
  CHECK(std::abs(in / out - 1.0) < 0.01);
  CHECK(std::abs(s.open_flux.mass_in / (rho0 * conveyor * s.time) - 1.0) < 0.01);
  CHECK(std::abs(static_cast<double>(fluid_count()) / fluid0 - 1.0) < 0.02);
  CHECK(deepest < 0.5 * c.spacing);
  // A map under part of a face's width is refused (seabed_mound_3d reaches y = 0.1 m of its 0.2 m).
  CHECK_THAT(coralsph_test::edited_case_error("tests/data/open_current_3d.yaml", "file: open_current_3d_bed.csv",
                                              "file: seabed_mound_3d.csv"),
             Catch::Matchers::Contains("geometry.inflow") && Catch::Matchers::Contains("in part only"));
}
