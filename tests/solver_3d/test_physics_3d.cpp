// The pair terms of fluid/ in 3D on hand-built lattices: conservation, the
// continuity and viscous operators, the mixed-precision loop against the
// double one, and the extrapolated wall pressure.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "coralsph/fluid/interactions.hpp"
#include "coralsph/fluid/solver.hpp"
#include "lattice.hpp"

using namespace coralsph;
using coralsph_test::random_vec;

namespace {
// Rates for a sorted particle set, with the viscous term acting on v^n.
void compute_rates(const ParticleSet& p, const CellGrid& g, const WendlandKernel& k, const FluidProperties& f,
                   InteractionRates& rates, bool mixed = false, double background = 0.0,
                   const std::vector<Vec>* a_b = nullptr) {
  PairFields fields;
  pack_pair_fields(p, p.velocity, p.velocity, fields, mixed);
  if (background > 0.0) pack_transport_fields(*a_b, 1e-3, fields);
  compute_interactions(fields, g, k, f, WallRepulsion{}, BoundaryModel{}, background, rates, 0.0, mixed);
}

// n^3 fluid particles on a lattice of spacing dx with the given velocity
// field, periodic on the axes asked for.
template <class Velocity>
ParticleSet fluid_lattice(int n, double dx, Domain& d, const std::array<bool, 3>& periodic, Velocity velocity) {
  d.min = Vec::Zero();
  d.max = Vec::Constant(n * dx);
  d.periodic = periodic;
  ParticleSet p;
  coralsph_test::for_each_site({n, n, n}, [&](const std::array<int, 3>& s) {
    const Vec r((s[0] + 0.5) * dx, (s[1] + 0.5) * dx, (s[2] + 0.5) * dx);
    p.push_back(r, velocity(r), 1000.0, 1000.0 * dx * dx * dx, Kind::fluid);
  });
  return p;
}

}  // namespace

TEST_CASE("3D: pressure forces and the transport-velocity terms conserve momentum", "[3d][physics]") {
  Domain d;
  const double dx = 0.01;
  std::mt19937 rng(3);
  ParticleSet p = fluid_lattice(10, dx, d, {true, true, true}, [&](const Vec&) { return random_vec(rng, 0.2); });
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.position[i] += random_vec(rng, 0.2 * dx);
    p.density[i] *= 1.0 + 0.002 * random_vec(rng, 1.0)[0];
  }
  const WendlandKernel k = make_wendland_kernel(1.3 * dx);
  FluidProperties f;
  f.sound_speed = 10.0;
  f.dynamic_viscosity = 0.0;
  CellGrid g = coralsph_test::sorted_grid(p, d, k.support_radius());
  update_pressure(p, f);
  InteractionRates rates, with;
  compute_rates(p, g, k, f, rates);
  std::vector<Vec> a_b(p.size());
  for (Vec& v : a_b) v = random_vec(rng, 100.0);
  compute_rates(p, g, k, f, with, false, 1e5, &a_b);
  Vec momentum_rate = Vec::Zero(), extra_rate = Vec::Zero();
  double scale = 0.0, extra_scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    momentum_rate += p.mass[i] * rates.acceleration[i];
    scale += p.mass[i] * rates.acceleration[i].norm();
    const Vec extra = with.acceleration[i] - rates.acceleration[i];
    extra_rate += p.mass[i] * extra;
    extra_scale += p.mass[i] * extra.norm();
  }
  REQUIRE(scale > 0.0);
  REQUIRE(extra_scale > 0.0);
  INFO("sum m a: " << momentum_rate.norm() / scale << " of sum m |a|; transport: " << extra_rate.norm() / extra_scale);
  CHECK(momentum_rate.norm() < 1e-12 * scale);  // the symmetric pressure term of Eq. 4, pairwise
  CHECK(extra_rate.norm() < 1e-12 * extra_scale);
}

TEST_CASE("3D: continuity (Eq. 3) gives -rho div v for a uniform expansion", "[3d][physics]") {
  // v = a r: div v = 3a, drho/dt = -3 a rho0 in the interior, up to the
  // kernel's lattice-sum error at h = 1.3 dx.
  Domain d;
  const double dx = 0.01, a = 0.5;
  const int n = 12;
  ParticleSet p = fluid_lattice(n, dx, d, {false, false, false}, [&](const Vec& r) { return Vec(a * r); });
  const WendlandKernel k = make_wendland_kernel(1.3 * dx);
  FluidProperties f;
  CellGrid g = coralsph_test::sorted_grid(p, d, k.support_radius());
  InteractionRates rates;
  compute_rates(p, g, k, f, rates);
  int checked = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec r = p.position[i];
    if (r.minCoeff() < 3 * dx || r.maxCoeff() > (n - 3) * dx) continue;
    worst = std::max(worst, std::abs(rates.density_rate[i] / (-3.0 * a * 1000.0) - 1.0));
    ++checked;
  }
  INFO("largest relative error " << worst << " over " << checked << " interior particles");
  CHECK(checked == 216);
  CHECK(worst < 0.03);
}

TEST_CASE("3D: the renormalised Morris operator is exact for a quadratic velocity field", "[3d][physics]") {
  // u_x = z^2 / 2: laplacian 1, so the acceleration is nu.
  Domain d;
  const double dx = 0.01;
  const int n = 12;
  ParticleSet p = fluid_lattice(n, dx, d, {true, true, false}, [](const Vec& r) { return Vec(0.5 * r[2] * r[2], 0, 0); });
  const WendlandKernel k = make_wendland_kernel(1.3 * dx);
  FluidProperties f;
  f.dynamic_viscosity = 1e-3;
  CellGrid g = coralsph_test::sorted_grid(p, d, k.support_radius());
  update_pressure(p, f);
  InteractionRates rates;
  compute_rates(p, g, k, f, rates);
  const double nu = 1e-6;
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double z = p.position[i][2];
    if (z < 3 * dx || z > (n - 3) * dx) continue;
    CHECK(rates.acceleration[i][0] == Approx(nu).epsilon(1e-9));
    ++checked;
  }
  CHECK(checked == n * n * (n - 6));
  // The plain lattice sum is a few per cent low.
  f.renormalise_viscous_operator = false;
  compute_rates(p, g, k, f, rates);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::abs(p.position[i][2] - 0.5 * n * dx) < 0.5 * dx) CHECK(rates.acceleration[i][0] / nu < 0.99);
}

TEST_CASE("3D: extrapolated wall pressure reproduces a hydrostatic column (Adami et al. 2012, Eq. 27)",
          "[3d][physics][boundaries]") {
  // Fluid above a three-layer wall (face at z = 0), periodic along x and y,
  // gravity down: the wall particles' extrapolated pressure continues
  // p = p_top + rho0 g (H - z) below the face (the 2D test's tolerance).
  Domain d;
  const double dx = 0.01, g_acc = 9.81, p_top = 50.0, rho0 = 1000.0;
  const int n = 8, nz = 10;
  const double height = nz * dx;
  d.min = Vec(0, 0, -4 * dx);
  d.max = Vec(n * dx, n * dx, height + 4 * dx);
  d.periodic = {true, true, false};
  ParticleSet p;
  coralsph_test::for_each_site({n, n, nz + 3}, [&](const std::array<int, 3>& s) {
    const bool wall = s[2] < 3;
    const double z = wall ? -(s[2] + 0.5) * dx : (s[2] - 3 + 0.5) * dx;
    p.push_back(Vec((s[0] + 0.5) * dx, (s[1] + 0.5) * dx, z), Vec::Zero(), rho0, rho0 * dx * dx * dx,
                wall ? Kind::wall : Kind::fluid);
  });
  const WendlandKernel k = make_wendland_kernel(1.3 * dx);
  FluidProperties f;
  f.sound_speed = 20.0;
  f.body_force = Vec(0.0, 0.0, -g_acc);
  CellGrid grid = coralsph_test::sorted_grid(p, d, k.support_radius());
  for (std::size_t i = 0; i < p.size(); ++i)
    p.pressure[i] = is_fluid(p.kind[i]) ? p_top + rho0 * g_acc * (height - p.position[i][2]) : 0.0;
  BoundaryModel model;
  model.extrapolate_pressure = true;
  std::vector<Vec> viscous_velocity;
  boundary_fields(p, p.velocity, grid, k, f, model, viscous_velocity);
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i])) continue;
    const double z = p.position[i][2];
    if (z < -2.0 * dx) {  // the third layer is beyond the fluid's reach
      CHECK(p.pressure[i] == 0.0);
      continue;
    }
    const double expected = p_top + rho0 * g_acc * (height - z);
    CHECK(p.pressure[i] == Approx(expected).epsilon(1e-10));
    CHECK(tait_pressure(p.density[i], rho0, f.tait_pressure_constant()) == Approx(expected).epsilon(1e-8));
    ++checked;
  }
  CHECK(checked == 2 * n * n);
}
