// The mixed-precision pair loop's lanes (compute_interactions with
// mixed_precision) against the double loop and the delta-SPH term's own pass
// in double, the same tests in 2D and 3D on a disordered channel
// (tests/lattice.hpp): the same rates to single precision.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "coralsph/fluid/density_and_pressure.hpp"
#include "lattice.hpp"

using namespace coralsph;

namespace {
using coralsph_test::random_vec;

// Channel c's particles, its fluid disordered: positions jittered by 0.2 dx,
// densities within 1 % of their start, and with speed velocities of that
// order, so that every pair term is of order one.
ParticleSet disordered_channel(const coralsph_test::Channel& c, double speed, std::mt19937& rng) {
  ParticleSet p = coralsph_test::channel_particles(c);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i])) continue;
    p.position[i] += random_vec(rng, 0.2 * c.dx);
    p.velocity[i] = random_vec(rng, speed);
    p.density[i] *= 1.0 + 0.01 * u(rng);
  }
  return p;
}
}  // namespace

TEST_CASE("The mixed-precision pair loop agrees with the double one to single-precision round-off",
          "[physics][precision]") {
  // Wide, and narrow: 6 or 4 cells across, so that most groups' blocks wrap
  // the periodic axis, some onto themselves (those fall back to double).
  const bool wide = GENERATE(true, false);
  const int width = wide ? (kDimension == 2 ? 40 : 10) : (kDimension == 2 ? 9 : 6);
  const bool transport = GENERATE(false, true);
  // The cells' outermost axis (numerics.slab_axis): the lanes' rows and 3D tiles lie along the others.
  const int slab_axis = GENERATE(range(0, kDimension));
  INFO(kDimension << "D, " << width << " sites across" << (transport ? ", the transport velocity" : "")
                  << ", slab axis " << slab_axis);
  coralsph_test::Channel c;
  c.rows = kDimension == 2 ? 20 : 8;
  c.width = width;
  c.dx = 0.01;
  c.sound_speed = 10.0;
  c.mu = 0.5;  // a viscous term as large as the pressure term
  SolverSettings s = coralsph_test::channel_settings(c);
  s.fluid.body_force = Vec::Constant(0.2);
  s.fluid.body_force[0] = 0.3;
  s.fluid.body_force[kUp] = -1.0;
  std::mt19937 rng(7);
  ParticleSet p = disordered_channel(c, 1.0, rng);
  CellGrid grid = coralsph_test::sorted_grid(p, s.domain, s.kernel.support_radius(), slab_axis);
  update_pressure(p, s.fluid);
  PairFields fields;
  pack_pair_fields(p, p.velocity, p.velocity, fields, true);
  // With the transport velocity: a correction dv of order 0.1 m/s and p_b of
  // the order of the pressure, so that its terms matter.
  const double background = transport ? 1e4 : 0.0;
  if (transport) {
    std::vector<Vec> a_b(p.size());
    for (Vec& v : a_b) v = random_vec(rng, 100.0);
    pack_transport_fields(a_b, 1e-3, fields);
  }
  InteractionRates exact, mixed;
  compute_interactions(fields, grid, s.kernel, s.fluid, WallRepulsion{}, BoundaryModel{}, background, exact, 0.0,
                       false);
  compute_interactions(fields, grid, s.kernel, s.fluid, WallRepulsion{}, BoundaryModel{}, background, mixed, 0.0,
                       true);
  const coralsph_test::RateDifferences e = coralsph_test::rate_differences(exact, mixed, transport);
  INFO("largest differences: d rho/dt " << e.density << ", dv/dt " << e.acceleration << ", grad C " << e.gradient
                                        << ", a_b " << e.background << " of their largest values");
  // Single precision carries 6e-8; a pair term lost or doubled would be O(1).
  CHECK(e.density < 1e-5);
  CHECK(e.acceleration < 1e-5);
  CHECK(e.gradient < 1e-5);
  if (transport) CHECK(e.background < 1e-5);
  CHECK(mixed.max_acceleration == Approx(exact.max_acceleration).epsilon(1e-5));
  if (wide) CHECK(e.acceleration > 0.0);  // the lanes did run
}

TEST_CASE("The lanes' delta-SPH term is density_diffusion_rate's to single precision", "[physics][diffusion]") {
  // 16 sites across, and 9 (6 cells: groups whose block would wrap the
  // periodic axis onto itself fall back to double, particle by particle).
  const int width = GENERATE(16, 9);
  const bool transport = GENERATE(false, true);  // the transport velocity's lanes sum one row more
  INFO(kDimension << "D, " << width << " sites across" << (transport ? ", the transport velocity" : ""));
  coralsph_test::Channel c;
  c.rows = 12;
  c.width = width;
  c.dx = 0.01;
  c.sound_speed = 20.0;
  c.gravity = 9.81;
  c.hydrostatic_start = true;
  SolverSettings s = coralsph_test::channel_settings(c);
  // Disordered, the densities off the hydrostatic column: the term has work
  // to do, where a column at rest alone would give zero everywhere.
  std::mt19937 rng(11);
  ParticleSet p = disordered_channel(c, 0.0, rng);
  CellGrid grid = coralsph_test::sorted_grid(p, s.domain, s.kernel.support_radius());
  update_pressure(p, s.fluid);
  const double delta = 0.1;
  std::vector<double> exact;
  density_diffusion_rate(p, grid, s.kernel, s.fluid, delta, exact);

  PairFields fields;
  pack_pair_fields(p, p.velocity, p.velocity, fields, true);
  pack_diffusion_fields(p, s.fluid.reference_density, fields);
  const double background = transport ? 1e4 : 0.0;  // p_b, Pa
  if (transport) {
    std::vector<Vec> a_b(p.size());
    for (Vec& v : a_b) v = random_vec(rng, 100.0);
    pack_transport_fields(a_b, 1e-3, fields);
  }
  InteractionRates rates;
  compute_interactions(fields, grid, s.kernel, s.fluid, WallRepulsion{}, BoundaryModel{}, background, rates, 0.0,
                       true, true, delta);
  REQUIRE(rates.density_diffusion_rate.size() == p.size());
  double scale = 0.0, error = 0.0, mass_rate = 0.0, mass_scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double lane = rates.density_diffusion_rate[i];
    if (!is_fluid(p.kind[i])) CHECK(lane == 0.0);
    scale = std::max(scale, std::abs(exact[i]));
    error = std::max(error, std::abs(lane - exact[i]));
    const double volume = p.mass[i] / p.density[i];
    mass_rate += volume * lane;
    mass_scale += volume * std::abs(lane);
  }
  INFO("largest difference " << error / scale << " of the largest rate " << scale << " kg/m^3/s");
  REQUIRE(scale > 0.0);
  // Single precision carries 6e-8 of rho - rho0; a pair term lost, a wall
  // neighbour counted or the hydrostatic part left in would be O(1).
  CHECK(error < 1e-5 * scale);
  // Antisymmetric pair terms: sum_i V_i drho_i/dt vanishes to the float sums' rounding.
  CHECK(std::abs(mass_rate) < 1e-6 * mass_scale);

  // Without the term the rates are the same bits as ever and carry no delta-SPH rate.
  InteractionRates plain, with;
  compute_interactions(fields, grid, s.kernel, s.fluid, WallRepulsion{}, BoundaryModel{}, background, plain, 0.0,
                       true);
  compute_interactions(fields, grid, s.kernel, s.fluid, WallRepulsion{}, BoundaryModel{}, background, with, 0.0,
                       true, true, delta);
  CHECK(plain.density_diffusion_rate.empty());
  CHECK(plain.density_rate == with.density_rate);
  CHECK(plain.acceleration == with.acceleration);
  CHECK(plain.concentration_gradient == with.concentration_gradient);
  CHECK(plain.background_acceleration == with.background_acceleration);
}
