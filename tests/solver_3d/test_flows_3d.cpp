// Flows of the 3D solver on hand-built lattices: Couette flow against the
// analytical series (Eq. 16) and against the 2D solver's run of the same
// channel, and a hydrostatic column under gravity.
#include <catch2/catch.hpp>
#include <cmath>

#include "coralsph/fluid/solver.hpp"
#include "lattice.hpp"
#include "solver_3d/reference_2d.hpp"

using namespace coralsph;

namespace {
constexpr double kL = 1e-3, kNu = 1e-6, kV0 = 1.25e-5;
const std::vector<double> kMorrisTimes = {0.0225, 0.045, 0.1125, 0.225, 0.45, 1.0};

double couette_exact(double y, double t) {  // Eq. 16
  double u = kV0 * y / kL;
  for (int n = 1; n < 2000; ++n)
    u += 2 * kV0 / (n * M_PI) * (n % 2 ? -1.0 : 1.0) * std::sin(n * M_PI * y / kL) *
         std::exp(-kNu * n * n * M_PI * M_PI * t / (kL * kL));
  return u;
}

// Max over fluid particles of |u - u_exact(z, t)| / V0, and the largest
// speed across the flow (|v_y|, |v_z|) / V0.
void profile_errors(const ParticleSet& p, double t, double& error, double& across) {
  error = across = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i])) continue;
    error = std::max(error, std::abs(p.velocity[i][0] - couette_exact(p.position[i][kUp], t)) / kV0);
    across = std::max(across, std::hypot(p.velocity[i][1], p.velocity[i][2]) / kV0);
  }
}

// The largest difference between two runs' row speeds, / V0.
double largest_row_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]) / kV0);
  return d;
}
}  // namespace

TEST_CASE("3D Couette flow matches Eq. 16 within 0.5 % (as the 2D test) and the 2D solver's profile",
          "[3d][validation]") {
  // 20 particles across, 20 along x and 8 along y, periodic in x and y, the
  // case file's settings. Measured: 0.234 % at t = 0.0225 s, 0.032 % at 1 s
  // (2D: 0.236 % and 0.040 %); |v_y, v_z| up to 1.2e-3 V0 at 1 s (2D: |v_y|
  // 4.8e-4); the rows' mean u_x within 9e-5 to 3.9e-4 V0 of the 2D run's: the
  // kernel's 3D lattice sums differ from the 2D ones, so the transients do by
  // less than either's error.
  const coralsph_test::Channel c = coralsph_test::couette_channel(8);
  SolverState s = coralsph_test::channel_solver(c);
  const double m0 = total_mass(s.particles);
  const std::vector<std::vector<double>> rows_2d = coralsph_test::couette_rows_2d(false, false, kMorrisTimes);
  for (std::size_t k = 0; k < kMorrisTimes.size(); ++k) {
    const double t = kMorrisTimes[k];
    REQUIRE_FALSE(advance_to(s, t).failed);
    double error = 0.0, across = 0.0;
    profile_errors(s.particles, t, error, across);
    const double to_2d = largest_row_difference(coralsph_test::row_mean_speed(s.particles, c), rows_2d[k]);
    INFO("t = " << t << " s: error " << 100 * error << " %, largest |v_y, v_z| " << across
                << " V0, rows against the 2D run " << to_2d << " V0");
    CHECK(error < 0.005);
    CHECK(across < 2.5e-3);
    CHECK(to_2d < 1e-3);
  }
  CHECK(total_mass(s.particles) == Approx(m0).epsilon(1e-14));
  double volume = 0.0, volume0 = 0.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    if (is_fluid(s.particles.kind[i])) {
      volume += s.particles.mass[i] / s.particles.density[i];
      volume0 += s.particles.mass[i] / 1000.0;
    }
  CHECK(std::abs(volume / volume0 - 1.0) < 0.01);
}

TEST_CASE("3D Couette flow from the steady profile with the linear ghost velocity stays on the 2D run's",
          "[3d][validation]") {
  // The linear ghost velocity continues a linear shear exactly into every
  // wall layer, in 2D and 3D alike: started on the steady line, both runs
  // stay on it. After 4 steps the 3D rows equal the 2D ones to the mixed
  // precision's round-off (measured 2.0e-8 V0; 2.7e-8 V0 off the line); as
  // the rows slide the sheared lattice's pressure noise, which differs
  // between 2D and 3D, moves them apart: 9.0e-8 V0 at 0.05 s, 3.2e-6 V0 at
  // 0.25 s (off the line 2.2e-7 and 5.3e-6 V0).
  coralsph_test::Channel c = coralsph_test::couette_channel(8);
  c.linear_start = true;
  c.linear_ghost = true;
  SolverState s = coralsph_test::channel_solver(c);
  const std::vector<double> times = {0.002, 0.05, 0.25};
  const std::vector<double> off_bound = {1e-7, 1e-6, 2e-5}, to_2d_bound = {1e-7, 1e-6, 2e-5};
  const std::vector<std::vector<double>> rows_2d = coralsph_test::couette_rows_2d(true, true, times);
  for (std::size_t k = 0; k < times.size(); ++k) {
    REQUIRE_FALSE(advance_to(s, times[k]).failed);
    double error = 0.0, across = 0.0;
    profile_errors(s.particles, 1e3, error, across);  // the steady line
    const double to_2d = largest_row_difference(coralsph_test::row_mean_speed(s.particles, c), rows_2d[k]);
    INFO("t = " << times[k] << " s: off the line " << error << " V0, rows against the 2D run " << to_2d << " V0");
    CHECK(error < off_bound[k]);
    CHECK(to_2d < to_2d_bound[k]);
  }
}

TEST_CASE("3D hydrostatic column: the pressure is rho g (H - z) within 2 % of rho g H (as the 2D test)",
          "[3d][validation]") {
  // Water between a wall below and a wall above (both at rest), periodic in
  // x and y, under gravity, started from the hydrostatic density: after
  // 0.15 s (33 sound crossings) each fluid particle's pressure lies on
  // rho0 g (H - z) within the 2D column's bound (tests/validation/
  // test_seabed.cpp: 2 %), with the paper's dynamic boundary particles and
  // with the extrapolated wall pressure. The error is a slope, not noise:
  // the discrete pressure gradient that holds the column differs from
  // rho0 g by a few per cent, set by the kernel's lattice sums. At h = 1.5 dx
  // (here) it is 1.18 % (dynamic) and 1.41 % (extrapolated) of rho g H; at
  // 0.3 s 1.22 and 1.18 % (the same channel in 2D: 1.29 % and 0.90 %); at
  // h = 1.3 dx and 0.3 s 3.3 % and 2.2 % (2D: 2.1 % and 3.1 %).
  const bool extrapolated = GENERATE(false, true);
  coralsph_test::Channel c;
  c.rows = 20;
  c.width = 8;
  c.dx = 1e-3;
  c.smoothing_ratio = 1.5;
  c.gravity = 9.81;
  c.mu = 0.05;  // damps the start's sound waves within the run
  c.sound_speed = 10.0 * std::sqrt(c.gravity * c.rows * c.dx);
  c.hydrostatic_start = true;
  c.extrapolated_walls = extrapolated;
  SolverState s = coralsph_test::channel_solver(c);
  REQUIRE_FALSE(advance_to(s, 0.15).failed);
  update_pressure(s.particles, s.settings.fluid);  // from the densities the last step left
  const double scale = coralsph_test::channel_hydrostatic_pressure(c, 0.0);  // rho0 g H
  double worst = 0.0, speed = 0.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    if (!is_fluid(s.particles.kind[i])) continue;
    const double expected = coralsph_test::channel_hydrostatic_pressure(c, s.particles.position[i][kUp]);
    worst = std::max(worst, std::abs(s.particles.pressure[i] - expected) / scale);
    speed = std::max(speed, s.particles.velocity[i].norm());
  }
  INFO((extrapolated ? "extrapolated walls" : "dynamic boundary particles") << ": largest |p - rho g (H - z)| "
       << 100 * worst << " % of rho g H, largest speed " << speed / c.sound_speed << " c");
  CHECK(worst < 0.02);
  CHECK(speed < 1e-3 * c.sound_speed);
}
