// The delta-SPH density diffusion (fluid/equations/density_diffusion.hpp):
// a Laplacian of the density that conserves mass, damps a density wave at the
// continuum rate and leaves a hydrostatic column at rest.
#include <catch2/catch.hpp>

#include <cmath>

#include "coralsph/fluid/density_and_pressure.hpp"
#include "lattice.hpp"

using namespace coralsph;

namespace {
constexpr double kRho0 = 1000.0;

// A periodic n x n block of fluid on the lattice (i + 1/2) dx, density rho(y).
template <class Density>
ParticleSet fluid_block(int n, double dx, Domain& d, Density&& rho) {
  d.min = Vec(0, 0);
  d.max = Vec(n * dx, n * dx);
  d.periodic = {true, true};
  ParticleSet p;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec r((i + 0.5) * dx, (j + 0.5) * dx);
      p.push_back(r, Vec::Zero(), rho(r), kRho0 * dx * dx, Kind::fluid);
    }
  return p;
}
}  // namespace

TEST_CASE("Density diffusion damps a density wave at delta h c k^2 and conserves mass", "[physics][diffusion]") {
  const int n = 40;
  const double dx = 0.01, eps = 1e-3;
  const double k = 2.0 * kPi / (n * dx);  // one wavelength across the periodic box
  Domain d;
  ParticleSet p = fluid_block(n, dx, d, [&](const Vec& r) { return kRho0 * (1.0 + eps * std::sin(k * r[1])); });
  const WendlandKernel kernel = make_wendland_kernel(1.3 * dx);
  FluidProperties f;
  f.reference_density = kRho0;
  f.sound_speed = 20.0;
  CellGrid g = coralsph_test::sorted_grid(p, d, kernel.support_radius());
  const double delta = 0.1;
  std::vector<double> rate;
  density_diffusion_rate(p, g, kernel, f, delta, rate);
  // d rho / dt = delta h c d^2 rho / dy^2 = -delta h c k^2 (rho - rho0): the
  // least-squares ratio of the rates to it. The lattice's second moment of the
  // kernel at h = 1.3 dx is 3 % off the continuum's (measured 0.97), the
  // error that the renormalised Morris operator corrects (docs/numerics.md).
  const double decay = delta * kernel.smoothing_length * f.sound_speed * k * k;
  double fit = 0.0, norm = 0.0, mass_rate = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double expected = -decay * (p.density[i] - kRho0);
    fit += rate[i] * expected;
    norm += expected * expected;
    mass_rate += p.mass[i] / p.density[i] * rate[i];
    scale += p.mass[i] / p.density[i] * std::abs(rate[i]);
  }
  CHECK(fit / norm == Approx(1.0).margin(0.05));
  double worst = 0.0;  // and the shape: a sine, within 1 % of the amplitude
  for (std::size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, std::abs(rate[i] + fit / norm * decay * (p.density[i] - kRho0)));
  CHECK(worst < 0.01 * decay * kRho0 * eps);
  // The pair terms are antisymmetric: sum_i V_i drho_i/dt vanishes.
  REQUIRE(scale > 0.0);
  CHECK(std::abs(mass_rate) < 1e-12 * scale);

  // Applied as its own forward-Euler step, to both Verlet levels.
  const std::vector<double> before = p.density;
  p.density_previous = p.density;
  apply_density_diffusion(p, rate, 1e-3);
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(p.density[i] == before[i] + 1e-3 * rate[i]);
    CHECK(p.density_previous[i] == p.density[i]);
  }
}

TEST_CASE("Density diffusion leaves a hydrostatic column over a wall at rest", "[physics][diffusion]") {
  // Fluid rows above three rows of wall particles: near the wall a fluid
  // particle's fluid neighbours lie on one side, where the plain term
  // (Molteni & Colagrossi 2009) of a linear density is not zero.
  const int n = 20, layers = 3;
  const double dx = 0.01, g = 9.81;
  FluidProperties f;
  f.reference_density = kRho0;
  f.sound_speed = 20.0;
  f.body_force = Vec(0.0, -g);
  const double height = n * dx;
  Domain d;
  d.min = Vec(0.0, -layers * dx);
  d.max = Vec(n * dx, height + 2 * dx);
  d.periodic = {true, false};
  ParticleSet p;
  for (int j = -layers; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec r((i + 0.5) * dx, (j + 0.5) * dx);
      const double rho = kRho0 * (1.0 + g * (height - r[1]) / (f.sound_speed * f.sound_speed));
      p.push_back(r, Vec::Zero(), rho, kRho0 * dx * dx, j < 0 ? Kind::wall : Kind::fluid);
    }
  const WendlandKernel kernel = make_wendland_kernel(1.3 * dx);
  CellGrid grid = coralsph_test::sorted_grid(p, d, kernel.support_radius());
  std::vector<double> rate, plain;
  density_diffusion_rate(p, grid, kernel, f, 0.1, rate);
  FluidProperties no_gravity = f;
  no_gravity.body_force = Vec::Zero();
  density_diffusion_rate(p, grid, kernel, no_gravity, 0.1, plain);
  double worst = 0.0, worst_plain = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i])) {
      CHECK(rate[i] == 0.0);
      continue;
    }
    worst = std::max(worst, std::abs(rate[i]));
    worst_plain = std::max(worst_plain, std::abs(plain[i]));
  }
  // The plain term drives the rows next to the wall (and the top) away from
  // hydrostatic; with the hydrostatic part removed (Fourtakas et al. 2019)
  // the rate is round-off.
  CHECK(worst_plain > 1e-3);
  CHECK(worst < 1e-9 * worst_plain);
}
