#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <random>

#include "coralsph/boundaries.hpp"
#include "coralsph/config.hpp"
#include "coralsph/io.hpp"
#include "coralsph/physics.hpp"
#include "coralsph/solver.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
// Rates for a sorted particle set, with the viscous term acting on v^n.
void compute_rates(const ParticleSet& p, const CellGrid& g, const WendlandKernel& k, const FluidProperties& f,
                   InteractionRates& rates) {
  PairFields fields;
  pack_pair_fields(p, p.velocity, fields);
  compute_interactions(fields, g, k, f, WallRepulsion{}, BoundaryModel{}, rates);
}
}  // namespace

TEST_CASE("Tait equation of state, Eq. 6-7", "[physics]") {
  FluidProperties f;
  f.reference_density = 1000.0;
  f.sound_speed = 20.0;
  const double b = f.tait_pressure_constant();
  CHECK(b == Approx(1000.0 * 400.0 / 7.0));
  CHECK(tait_pressure(1000.0, 1000.0, b) == 0.0);
  for (double rho : {990.0, 1001.0, 1010.0, 1100.0})
    CHECK(tait_pressure(rho, 1000.0, b) == Approx(b * (std::pow(rho / 1000.0, 7.0) - 1.0)).epsilon(1e-13));
  // Linearised: dp/drho = c^2 at rho0.
  const double dp = tait_pressure(1000.001, 1000.0, b) - tait_pressure(999.999, 1000.0, b);
  CHECK(dp / 0.002 == Approx(400.0).epsilon(1e-6));
}

TEST_CASE("Time-step limits: acoustic, viscous and force", "[physics]") {
  const TimeStepLimits l = time_step_limits(0.1, 10.0, 2.0, 1e-3, 4.0);
  CHECK(l.acoustic == Approx(0.25 * 0.1 / 12.0));
  CHECK(l.viscous == Approx(0.125 * 0.01 / 1e-3));
  CHECK(l.force == Approx(0.25 * std::sqrt(0.1 / 4.0)));
  CHECK(l.min() == Approx(l.acoustic));
  const TimeStepLimits inviscid = time_step_limits(0.1, 10.0, 0.0, 0.0, 0.0);
  CHECK(std::isinf(inviscid.viscous));
  CHECK(std::isinf(inviscid.force));
  CHECK(inviscid.min() == Approx(0.25 * 0.1 / 10.0));
}

namespace {
// A fully periodic box of fluid with perturbed positions and densities.
ParticleSet periodic_box(int n, double dx, Domain& d, unsigned seed) {
  d.min = Vec(0, 0);
  d.max = Vec(n * dx, n * dx);
  d.periodic = {true, true};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  ParticleSet p;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      p.push_back(Vec((i + 0.5 + u(rng)) * dx, (j + 0.5 + u(rng)) * dx), Vec(u(rng), u(rng)),
                  1000.0 * (1.0 + 0.01 * u(rng)), 1000.0 * dx * dx, Kind::fluid);
  return p;
}
}  // namespace

TEST_CASE("Pressure forces and continuity conserve momentum and mass", "[physics]") {
  Domain d;
  const double dx = 0.01;
  ParticleSet p = periodic_box(24, dx, d, 3);
  const WendlandKernel k = make_wendland_kernel(1.3 * dx);
  FluidProperties f;
  f.sound_speed = 10.0;
  f.dynamic_viscosity = 0.0;
  CellGrid g = coralsph_test::sorted_grid(p, d, k.support_radius());
  update_pressure(p, f);
  InteractionRates rates;
  compute_rates(p, g, k, f, rates);
  Vec momentum_rate = Vec::Zero();
  double scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    momentum_rate += p.mass[i] * rates.acceleration[i];
    scale += p.mass[i] * rates.acceleration[i].norm();
  }
  REQUIRE(scale > 0.0);
  // The symmetric pressure term of Eq. 4 conserves linear momentum pairwise.
  CHECK(momentum_rate.norm() < 1e-12 * scale);
}

TEST_CASE("Continuity (Eq. 3) gives -rho div v for a uniform expansion", "[physics]") {
  // v = a r on a regular periodic-free lattice: div v = 2a, so drho/dt = -2 a rho0
  // in the interior, up to the lattice-sum error of the kernel at h = 1.3 dx (2.6 %).
  Domain d;
  const double dx = 0.01, a = 0.5;
  const int n = 20;
  d.min = Vec(0, 0);
  d.max = Vec(n * dx, n * dx);
  ParticleSet p;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec r((i + 0.5) * dx, (j + 0.5) * dx);
      p.push_back(r, a * r, 1000.0, 1000.0 * dx * dx, Kind::fluid);
    }
  const WendlandKernel k = make_wendland_kernel(1.3 * dx);
  FluidProperties f;
  CellGrid g = coralsph_test::sorted_grid(p, d, k.support_radius());
  InteractionRates rates;
  compute_rates(p, g, k, f, rates);
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec r = p.position[i];
    if (r.minCoeff() < 3 * dx || r.maxCoeff() > (n - 3) * dx) continue;
    CHECK(rates.density_rate[i] == Approx(-2.0 * a * 1000.0).epsilon(0.03));
    CHECK(rates.density_rate[i] != Approx(-2.0 * a * 1000.0).epsilon(0.001));  // the lattice error is real
    ++checked;
  }
  CHECK(checked > 150);
}

TEST_CASE("The renormalised Morris operator is exact for a quadratic velocity field", "[physics]") {
  // u_x = y^2 / 2 on a regular lattice: laplacian = 1, so acceleration = nu.
  Domain d;
  const double dx = 0.01;
  const int n = 30;
  d.min = Vec(0, 0);
  d.max = Vec(n * dx, n * dx);
  d.periodic = {true, false};
  ParticleSet p;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec r((i + 0.5) * dx, (j + 0.5) * dx);
      p.push_back(r, Vec(0.5 * r[1] * r[1], 0.0), 1000.0, 1000.0 * dx * dx, Kind::fluid);
    }
  const WendlandKernel k = make_wendland_kernel(1.3 * dx);
  FluidProperties f;
  f.sound_speed = 1.0;
  f.dynamic_viscosity = 1e-3;
  CellGrid g = coralsph_test::sorted_grid(p, d, k.support_radius());
  update_pressure(p, f);
  InteractionRates rates;
  compute_rates(p, g, k, f, rates);
  const double nu = 1e-6;
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double y = p.position[i][1];
    if (y < 3 * dx || y > (n - 3) * dx) continue;  // away from the open edges
    CHECK(rates.acceleration[i][0] == Approx(nu).epsilon(1e-9));
    ++checked;
  }
  CHECK(checked > 500);
  // Without the renormalisation the plain lattice sum is a few per cent low.
  f.renormalise_viscous_operator = false;
  compute_rates(p, g, k, f, rates);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::abs(p.position[i][1] - 0.5 * n * dx) < 0.5 * dx) CHECK(rates.acceleration[i][0] / nu < 0.98);
}

TEST_CASE("Fluid at rest between walls stays at rest", "[physics]") {
  CaseConfig c = load_case(coralsph_test::source_path("cases/couette.yaml"),
                           {{"geometry.walls.1.velocity", "[0, 0]"}});
  SolverState s = make_solver(c);
  REQUIRE_FALSE(advance_to(s, 0.2).failed);
  CHECK(max_speed(s.particles) < 1e-12);
}

TEST_CASE("Total mass is conserved and the fluid stays weakly compressible", "[physics]") {
  CaseConfig c = load_case(coralsph_test::source_path("cases/poiseuille.yaml"));
  SolverState s = make_solver(c);
  const double m0 = total_mass(s.particles);
  const std::size_t n0 = s.particles.size();
  REQUIRE_FALSE(advance_to(s, 0.3).failed);
  CHECK(s.particles.size() == n0);
  CHECK(total_mass(s.particles) == Approx(m0).epsilon(1e-14));
  // Fluid volume sum_i m_i / rho_i stays within 1 % of its initial value (Monaghan 1994).
  double volume = 0.0, volume0 = 0.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    if (is_fluid(s.particles.kind[i])) {
      volume += s.particles.mass[i] / s.particles.density[i];
      volume0 += s.particles.mass[i] / c.density;
    }
  CHECK(std::abs(volume / volume0 - 1.0) < 0.01);
}

TEST_CASE("Results do not depend on the thread count (bitwise)", "[physics][threads]") {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    CaseConfig c = load_case(coralsph_test::source_path("cases/couette.yaml"),
                             {{"numerics.density_smoothing.period", "3"}});
    SolverState s = make_solver(c);
    for (int i = 0; i < 120; ++i) REQUIRE_FALSE(advance_step(s, 1.0).failed);
    return s;
  };
  const int threads0 = omp_get_max_threads();
  const SolverState one = run(1);
  const SolverState two = run(2);
  omp_set_num_threads(threads0);
  REQUIRE(one.time == two.time);
  const auto a = index_by_id(one.particles), b = index_by_id(two.particles);
  for (std::size_t k = 0; k < a.size(); ++k) {
    REQUIRE(one.particles.position[a[k]] == two.particles.position[b[k]]);
    REQUIRE(one.particles.velocity[a[k]] == two.particles.velocity[b[k]]);
    REQUIRE(one.particles.density[a[k]] == two.particles.density[b[k]]);
  }
  CHECK(max_speed(one.particles) > 0.0);
}
