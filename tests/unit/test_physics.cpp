#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/config/case_config.hpp"
#include "coralsph/fluid/integrator.hpp"
#include "coralsph/output/snapshots.hpp"
#include "coralsph/fluid/interactions.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
// Rates for a sorted particle set, with the viscous term acting on v^n.
void compute_rates(const ParticleSet& p, const CellGrid& g, const WendlandKernel& k, const FluidProperties& f,
                   InteractionRates& rates) {
  PairFields fields;
  pack_pair_fields(p, p.velocity, p.velocity, fields);
  compute_interactions(fields, g, k, f, WallRepulsion{}, BoundaryModel{}, 0.0, rates);
}

// The transport velocity's correction dv = dt a_b of a sorted particle set, as
// the next step's pair loop gets it: a_b from one pair loop (dv = 0 in it),
// then packed. Returns the packed fields (dv).
PairFields transport_correction(const ParticleSet& p, const CellGrid& g, const WendlandKernel& k,
                                double background, double dt) {
  FluidProperties f;
  PairFields fields;
  pack_pair_fields(p, p.velocity, p.velocity, fields);
  pack_transport_fields(std::vector<Vec>(p.size(), Vec::Zero()), dt, fields);
  InteractionRates rates;
  compute_interactions(fields, g, k, f, WallRepulsion{}, BoundaryModel{}, background, rates);
  pack_transport_fields(rates.background_acceleration, dt, fields);
  return fields;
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

TEST_CASE("Pressure forces and the transport-velocity terms conserve momentum", "[physics][transport]") {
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

  // So does the transport velocity's div(rho v (v~ - v)) / rho, in the same symmetric form.
  PairFields fields = transport_correction(p, g, k, 1e5, 1e-4);
  InteractionRates with;
  compute_interactions(fields, g, k, f, WallRepulsion{}, BoundaryModel{}, 1e5, with);
  Vec extra_rate = Vec::Zero();
  double extra_scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec extra = with.acceleration[i] - rates.acceleration[i];
    extra_rate += p.mass[i] * extra;
    extra_scale += p.mass[i] * extra.norm();
  }
  REQUIRE(extra_scale > 0.0);
  CHECK(extra_rate.norm() < 1e-12 * extra_scale);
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
      volume0 += s.particles.mass[i] / c.fluid.reference_density;
    }
  CHECK(std::abs(volume / volume0 - 1.0) < 0.01);
}

TEST_CASE("Results do not depend on the thread count (bitwise)", "[physics][threads]") {
  const std::string precision = GENERATE(as<std::string>{}, "mixed", "double");
  INFO("numerics.pair_precision: " << precision);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    CaseConfig c = load_case(coralsph_test::source_path("cases/couette.yaml"),
                             {{"numerics.density_smoothing.period", "3"}, {"numerics.pair_precision", precision}});
    SolverState s = make_solver(c);
    for (int i = 0; i < 120; ++i) REQUIRE_FALSE(advance_step(s, 1.0).failed);
    return s;
  };
  const int threads0 = omp_get_max_threads();
  const SolverState one = run(1);
  const SolverState two = run(2);
  omp_set_num_threads(threads0);
  REQUIRE(one.time == two.time);
  CHECK(coralsph_test::first_field_difference(one.particles, two.particles, true) == "");
  CHECK(max_speed(one.particles) > 0.0);
}

namespace {
// A uniform periodic lattice of n x n fluid particles at rest.
ParticleSet uniform_periodic_lattice(int n, double dx, Domain& d) {
  d.min = Vec(0, 0);
  d.max = Vec(n * dx, n * dx);
  d.periodic = {true, true};
  ParticleSet p;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      p.push_back(Vec((i + 0.5) * dx, (j + 0.5) * dx), Vec::Zero(), 1000.0, 1000.0 * dx * dx, Kind::fluid);
  return p;
}

std::size_t index_of_id(const ParticleSet& p, std::uint32_t id) {
  return std::find(p.id.begin(), p.id.end(), id) - p.id.begin();
}
}  // namespace

TEST_CASE("The transport-velocity correction vanishes on a uniform lattice and spreads crowded particles",
          "[physics][transport]") {
  Domain d;
  const double dx = 0.01, dt = 1e-4, background = 1e5;  // p_b = rho0 c^2 for c = 10 m/s
  ParticleSet p = uniform_periodic_lattice(20, dx, d);
  const WendlandKernel k = make_wendland_kernel(1.3 * dx);
  // |dv| of one particle displaced by a fraction of dx is of order p_b dt / (rho0 dx).
  const double scale = background * dt / (1000.0 * dx);
  {
    CellGrid g = coralsph_test::sorted_grid(p, d, k.support_radius());
    const PairFields fields = transport_correction(p, g, k, background, dt);
    for (std::size_t i = 0; i < p.size(); ++i) REQUIRE(std::hypot(fields.dv[0][i], fields.dv[1][i]) < 1e-10 * scale);
  }
  // Particle 210 (row 10, column 10) moved 0.3 dx towards its right-hand neighbour, 211.
  p.position[index_of_id(p, 210)][0] += 0.3 * dx;
  CellGrid g = coralsph_test::sorted_grid(p, d, k.support_radius());
  PairFields fields = transport_correction(p, g, k, background, dt);
  const std::size_t moved = index_of_id(p, 210), right = index_of_id(p, 211), left = index_of_id(p, 209);
  INFO("dv of the moved particle " << fields.dv[0][moved] << ", " << fields.dv[1][moved] << " m/s");
  CHECK(fields.dv[0][moved] < -0.1 * scale);  // pushed back towards its lattice site
  CHECK(std::abs(fields.dv[1][moved]) < 1e-10 * scale);
  CHECK(fields.dv[0][right] > 0.05 * scale);  // the crowded neighbour away from it
  CHECK(fields.dv[0][left] > 0.05 * scale);   // the neighbour behind into the gap
  // Linear in p_b dt.
  std::vector<double> once = fields.dv[0];
  fields = transport_correction(p, g, k, 2.0 * background, dt);
  for (std::size_t i = 0; i < p.size(); ++i) CHECK(fields.dv[0][i] == Approx(2.0 * once[i]).margin(1e-14 * scale));
}

namespace {
// The hydrostatic column of the wall-pressure tests: 20 x 12 particles
// (dx = 10 mm, rho0 = 1000) above a three-layer wall whose face is y = 0,
// periodic along x; kind_of(i, j) the kind of the particle in column i, row j.
struct ColumnGeometry {
  Domain domain;
  double dx;
  int nx;
  double height;  // m, the top of the column
};
ColumnGeometry column_geometry() {
  ColumnGeometry c{Domain{}, 0.01, 20, 0.12};
  c.domain.min = Vec(0, -4 * c.dx);
  c.domain.max = Vec(c.nx * c.dx, c.height + 4 * c.dx);
  c.domain.periodic = {true, false};
  return c;
}
template <class KindOf>
ParticleSet hydrostatic_column_particles(KindOf kind_of) {
  const ColumnGeometry c = column_geometry();
  const double rho0 = 1000.0, m = rho0 * c.dx * c.dx;
  ParticleSet p;
  for (int i = 0; i < c.nx; ++i) {
    for (int j = 0; j < 12; ++j)
      p.push_back(Vec((i + 0.5) * c.dx, (j + 0.5) * c.dx), Vec::Zero(), rho0, m, kind_of(i, j));
    for (int layer = 0; layer < 3; ++layer)
      p.push_back(Vec((i + 0.5) * c.dx, -(layer + 0.5) * c.dx), Vec::Zero(), rho0, m, Kind::wall);
  }
  return p;
}
}  // namespace

TEST_CASE("Extrapolated wall pressure reproduces a hydrostatic column (Adami et al. 2012, Eq. 27)",
          "[physics][boundaries]") {
  // Fluid above a three-layer wall (face at y = 0), periodic along x, gravity
  // down: p_f = p_top + rho0 g (H - y). The wall particles' extrapolated
  // pressure must continue the same line below the face.
  const double p_top = 50.0;
  const auto [d, dx, nx, height] = column_geometry();
  const double g_acc = 9.81, rho0 = 1000.0;
  ParticleSet p = hydrostatic_column_particles([](int, int) { return Kind::fluid; });
  const WendlandKernel k = make_wendland_kernel(1.3 * dx);
  FluidProperties f;
  f.sound_speed = 20.0;
  f.body_force = Vec(0.0, -g_acc);
  CellGrid grid = coralsph_test::sorted_grid(p, d, k.support_radius());
  for (std::size_t i = 0; i < p.size(); ++i)
    p.pressure[i] = is_fluid(p.kind[i]) ? p_top + rho0 * g_acc * (height - p.position[i][1]) : 0.0;
  BoundaryModel model;
  model.extrapolate_pressure = true;
  std::vector<Vec> viscous_velocity;
  boundary_fields(p, p.velocity, grid, k, f, model, viscous_velocity);
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i])) continue;
    const double y = p.position[i][1];
    if (y < -2.0 * dx) {  // the third layer is beyond the fluid's reach (2h = 2.6 dx from the first fluid row)
      CHECK(p.pressure[i] == 0.0);
      continue;
    }
    const double expected = p_top + rho0 * g_acc * (height - y);
    CHECK(p.pressure[i] == Approx(expected).epsilon(1e-10));
    CHECK(tait_pressure(p.density[i], rho0, f.tait_pressure_constant()) == Approx(expected).epsilon(1e-8));
    CHECK(p.density_previous[i] == p.density[i]);
    ++checked;
  }
  CHECK(checked == 2 * nx);
}

TEST_CASE("The linear ghost velocity continues a shear flow exactly into every wall layer the fluid reaches",
          "[physics][boundaries]") {
  // Fluid above a four-layer moving wall (face at y = 0, wall speed U),
  // periodic along x, in the shear flow u = U + gamma y. The exact no-slip
  // continuation below the face is U - gamma d at depth d: the linear ghost
  // velocity gives it on every layer; the mirror 2 U - v~ on none (its v~ is
  // the fluid's mean, at the mean height of the particle's fluid neighbours).
  Domain d;
  const double dx = 0.01, rho0 = 1000.0, wall_speed = 0.5, gamma = 20.0;  // m, kg/m^3, m/s, 1/s
  const int nx = 20, ny = 12, layers = 4;
  d.min = Vec(0, -(layers + 1) * dx);
  d.max = Vec(nx * dx, (ny + 1) * dx);
  d.periodic = {true, false};
  ParticleSet p;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double y = (j + 0.5) * dx;
      p.push_back(Vec((i + 0.5) * dx, y), Vec(wall_speed + gamma * y, 0.0), rho0, rho0 * dx * dx, Kind::fluid);
    }
    for (int layer = 0; layer < layers; ++layer) {
      p.push_back(Vec((i + 0.5) * dx, -(layer + 0.5) * dx), Vec(wall_speed, 0.0), rho0, rho0 * dx * dx,
                  Kind::moving_wall);
      p.wall_face.back() = Vec(0.0, (layer + 0.5) * dx);
    }
  }
  const WendlandKernel k = make_wendland_kernel(1.8 * dx);
  FluidProperties f;
  f.sound_speed = 20.0;
  CellGrid grid = coralsph_test::sorted_grid(p, d, k.support_radius());
  std::vector<Vec> linear, mirror;
  BoundaryModel model;
  boundary_fields(p, p.velocity, grid, k, f, model, mirror);
  model.linear_ghost_velocity = true;
  boundary_fields(p, p.velocity, grid, k, f, model, linear);
  int reached = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i])) continue;  // the viscous term reads the fluid's own velocity
    const double depth = -p.position[i][1];
    INFO("wall particle at depth " << depth / dx << " dx");
    if (depth > 3.0 * dx) {  // the fourth layer: 4 dx from the first fluid row, beyond 2h = 3.6 dx
      CHECK(linear[i] == Vec(wall_speed, 0.0));
      continue;
    }
    const double exact = wall_speed - gamma * depth;
    CHECK(linear[i][0] == Approx(exact).margin(1e-12));
    CHECK(linear[i][1] == 0.0);
    CHECK(std::abs(mirror[i][0] - exact) > 0.1 * gamma * dx);  // the mirror misses by a tenth of a spacing's shear or more
    ++reached;
  }
  CHECK(reached == 3 * nx);
  // A boundary particle without a plane face (coral, bodies) keeps the mirror.
  for (std::size_t i = 0; i < p.size(); ++i) p.wall_face[i] = Vec::Zero();
  boundary_fields(p, p.velocity, grid, k, f, model, linear);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!is_fluid(p.kind[i])) CHECK(linear[i] == mirror[i]);
}

TEST_CASE("The position update moves fluid with v + dv and keeps walls in place", "[physics][integrator]") {
  // r+ = r + dt (v + dv) + dt^2 a / 2 for fluid (fluid/integrator.hpp), dv from
  // StepMotion (the packed transport correction); walls keep their position.
  ParticleSet p;
  p.push_back(Vec(0.1, 0.2), Vec(1.0, -2.0), 1000.0, 1.0, Kind::fluid);
  p.push_back(Vec(0.3, 0.4), Vec(0.5, 0.0), 1000.0, 1.0, Kind::wall);
  InteractionRates rates;
  rates.resize(p.size(), false);
  rates.density_rate = {1.0, 2.0};
  rates.acceleration = {Vec(4.0, 6.0), Vec::Zero()};
  const std::vector<double> dvx = {0.25, 7.0}, dvy = {-0.5, 7.0};
  Domain domain;
  domain.min = Vec(-1.0, -1.0);
  domain.max = Vec(1.0, 1.0);
  const double dt = 0.01;
  for (const bool transport : {false, true}) {
    ParticleSet q = p;
    StepMotion motion{dt, true, 0.0, 0.01};  // an Euler step, no shifting
    if (transport) {
      motion.transport_dv[0] = dvx.data();
      motion.transport_dv[1] = dvy.data();
    }
    REQUIRE(integrate_step(q, rates, motion, domain) == q.size());
    const Vec drift = transport ? Vec(0.25, -0.5) : Vec::Zero();
    const Vec expected = Vec(0.1, 0.2) + dt * (Vec(1.0, -2.0) + drift) + 0.5 * dt * dt * Vec(4.0, 6.0);
    CHECK((q.position[0] - expected).norm() < 1e-15);
    CHECK((q.velocity[0] - (Vec(1.0, -2.0) + dt * Vec(4.0, 6.0))).norm() < 1e-15);
    CHECK(q.position[1] == Vec(0.3, 0.4));  // a wall does not move, whatever dv says
    CHECK(q.density[1] == Approx(1000.0 + dt * 2.0));
  }
}

TEST_CASE("Falling rubble takes the pressure of the water around it (Eq. 27) and resting coral keeps continuity",
          "[physics][boundaries][collapse]") {
  // The hydrostatic column of the test above with dynamic walls, and two
  // coral particles in place of two fluid ones at mid-height: one falling
  // (a velocity, coral/collapse.hpp), one at rest. The falling one's
  // pressure continues the water's line exactly (Eq. 27 is exact for a
  // linear field) and its continuity rate is zero: the Verlet update keeps
  // what it was given. With numerics.rubble_pressure: dynamic, and for the
  // resting one, the density follows continuity (the water converging on
  // it) and the pressure is left.
  const auto [d, dx, nx, height] = column_geometry();
  const double g_acc = 9.81, rho0 = 1000.0;
  ParticleSet p = hydrostatic_column_particles(
      [](int i, int j) { return j == 6 && (i == 5 || i == 12) ? Kind::dead_coral : Kind::fluid; });
  const WendlandKernel k = make_wendland_kernel(1.3 * dx);
  FluidProperties f;
  f.sound_speed = 20.0;
  f.body_force = Vec(0.0, -g_acc);
  CellGrid grid = coralsph_test::sorted_grid(p, d, k.support_radius());
  std::size_t falling = p.size(), resting = p.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.pressure[i] = rho0 * g_acc * (height - p.position[i][1]);
    if (!is_coral(p.kind[i])) continue;
    p.pressure[i] = -123.0;  // what continuity left it with
    (p.position[i][0] < 0.1 ? resting : falling) = i;
  }
  REQUIRE(falling < p.size());
  REQUIRE(resting < p.size());
  // The water compressed along y (continuity's rate nonzero), the rubble falling.
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_fluid(p.kind[i])) p.velocity[i] = Vec(0.0, -0.5 * (p.position[i][1] - 0.5 * height));  // m/s
  p.velocity[falling] = Vec(0.0, -0.1);  // m/s
  FluidRuns runs;
  build_fluid_runs(p, runs);
  std::vector<Vec> viscous_velocity;
  std::vector<double> rate;
  const double expected = rho0 * g_acc * (height - p.position[falling][1]);
  SECTION("water (the default)") {
    const BoundaryModel model;
    CHECK(boundary_fields(p, p.velocity, grid, k, f, model, viscous_velocity, runs, &rate) == 1);
    CHECK(p.pressure[falling] == Approx(expected).epsilon(1e-10));
    CHECK(tait_pressure(p.density[falling], rho0, f.tait_pressure_constant()) == Approx(expected).epsilon(1e-8));
    CHECK(p.density_previous[falling] == p.density[falling]);
    CHECK(rate[falling] == 0.0);
  }
  SECTION("dynamic") {
    BoundaryModel model;
    model.extrapolate_falling_rubble = false;
    CHECK(boundary_fields(p, p.velocity, grid, k, f, model, viscous_velocity, runs, &rate) == 0);
    CHECK(p.pressure[falling] == -123.0);
    CHECK(rate[falling] > 0.0);  // the water converging on it
  }
  CHECK(rate[resting] > 0.0);
  CHECK(p.pressure[resting] == -123.0);
  CHECK(p.density[resting] == rho0);
}
