// The delta-SPH term summed in the mixed-precision pair loop
// (compute_interactions with density_diffusion) against its own pass in
// double (density_diffusion_rate), in 2D and 3D: the same rates to single
// precision, fluid neighbours alone, the hydrostatic part removed, and the
// mass of the fluid kept.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "coralsph/fluid/density_and_pressure.hpp"
#include "lattice.hpp"

using namespace coralsph;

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
  ParticleSet p = coralsph_test::channel_particles(c);
  // Disordered, with density waves on the hydrostatic column: the term has
  // work to do, and a column at rest alone would give zero everywhere.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i])) continue;
    for (int d = 0; d < kDimension; ++d) p.position[i][d] += 0.2 * c.dx * u(rng);
    p.density[i] *= 1.0 + 2e-3 * u(rng);
  }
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
    for (Vec& v : a_b)
      for (int d = 0; d < kDimension; ++d) v[d] = 100.0 * u(rng);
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
  CHECK(error < 1e-4 * scale);
  // Antisymmetric pair terms: sum_i V_i drho_i/dt vanishes to the float sums' rounding.
  CHECK(std::abs(mass_rate) < 1e-5 * mass_scale);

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
