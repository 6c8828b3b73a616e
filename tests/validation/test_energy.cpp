// The fluid's energy budget (energy_budget, fluid/forces_on_bodies.hpp; energy.csv): in
// a steady Couette flow the moving plate's power is the viscous dissipation
// and the kinetic energy is the analytical one; energy.csv continues exactly
// across a restart and does not depend on the thread count.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "coralsph/fluid/forces_on_bodies.hpp"
#include "coralsph/fluid/equations/wall_repulsion.hpp"
#include "coralsph/app/run.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
const char* kCouette = "cases/couette.yaml";
}  // namespace

TEST_CASE("In a steady Couette flow the plate's power is the viscous dissipation", "[energy][validation]") {
  const CaseConfig c = load_case(coralsph_test::source_path(kCouette));
  SolverState s = make_solver(c);
  // t = 1 s is 2.5 viscous times H^2 / nu: the profile is linear within 0.1 %.
  REQUIRE_FALSE(advance_to(s, 1.0).failed);
  const EnergyBudget e = last_step_energy_budget(s);
  const double mu = c.fluid.dynamic_viscosity, rho = c.fluid.reference_density;
  const double u = 1.25e-5, gap = 1e-3, length = 1e-3;  // m/s, m, m (the case's plate speed, gap, period)
  const double kinetic = rho * length * u * u * gap / 6.0;   // J/m: 1/2 rho L int (U y / H)^2 dy
  const double dissipation = mu * u * u * length / gap;      // W/m: mu (U / H)^2 H L
  const double viscous = e.moving_wall_power + e.wall_viscous_power + e.fluid_viscous_power;
  INFO("kinetic " << e.kinetic_energy << " J/m (analytical " << kinetic << "); plate " << e.moving_wall_power
                  << " W/m, fixed wall " << e.wall_viscous_power << ", fluid " << e.fluid_viscous_power
                  << ", pressure " << e.pressure_power << "; analytical dissipation " << dissipation
                  << "; of the plate's power: viscous sum " << viscous / e.moving_wall_power << ", pressure "
                  << e.pressure_power / e.moving_wall_power << ", plate pressure "
                  << e.moving_wall_pressure_power / e.moving_wall_power << ", wall pressure "
                  << e.wall_pressure_power / e.moving_wall_power);
  // Measured: kinetic -0.099 %; of the plate's power, the viscous sum
  // 1.5e-4, the pressure power -2.5e-5, the plate's pressure power -2.6e-5,
  // the fixed wall's 7e-10; the dissipation 3.2 % below mu U^2 L / H (the
  // no-slip planes of dynamic boundary particles lie about dx/2 beyond the
  // walls' lines, so the SPH gap is wider than H by up to dx = H / 20).
  CHECK(std::abs(e.kinetic_energy / kinetic - 1.0) < 0.002);
  CHECK(std::abs(viscous) < 3e-4 * e.moving_wall_power);
  CHECK(std::abs(e.pressure_power) < 5e-5 * e.moving_wall_power);
  CHECK(std::abs(e.moving_wall_pressure_power) < 5e-5 * e.moving_wall_power);
  CHECK(std::abs(e.wall_pressure_power) < 1e-8 * e.moving_wall_power);
  CHECK(e.body_force_power == 0.0);
  CHECK(e.transport_power == 0.0);  // the paper's scheme
  CHECK(e.fluid_viscous_power < 0.0);
  CHECK(e.wall_viscous_power < 0.0);
  const double total_dissipation = -(e.wall_viscous_power + e.fluid_viscous_power);
  CHECK(total_dissipation < dissipation);
  CHECK(total_dissipation > 0.95 * dissipation);
}

namespace {
int run_couette(const std::filesystem::path& dir, const std::string& end, int threads, const std::string& restart = "") {
  return coralsph_test::run_quietly(kCouette, dir, {{"time.end", end}, {"output.every", "0.05"}, {"output.energy_every", "0.01"}},
                                    restart, threads);
}
}  // namespace

TEST_CASE("energy.csv has a row every energy_every, a restart continues it exactly, and threads do not change it",
          "[energy][restart]") {
  namespace fs = std::filesystem;
  const fs::path straight = coralsph_test::fresh_dir("energy_straight"), split = coralsph_test::fresh_dir("energy_split"),
                 two = coralsph_test::fresh_dir("energy_two_threads");
  REQUIRE(run_couette(straight, "0.1", 1) == exit_ok);
  const std::string table = coralsph_test::file_text(straight / "energy.csv");
  std::istringstream lines(table);
  std::string line;
  std::getline(lines, line);
  CHECK(line ==
        "time,kinetic_energy,moving_wall_power,wall_viscous_power,fluid_viscous_power,pressure_power,body_force_power,"
        "transport_power,moving_wall_pressure_power,wall_pressure_power");
  int rows = 0;
  double last_time = -1.0, last_kinetic = -1.0;
  while (std::getline(lines, line)) {
    std::istringstream row(line);
    std::string time, kinetic;
    std::getline(row, time, ',');
    std::getline(row, kinetic, ',');
    CHECK(std::stod(time) > last_time);
    CHECK(std::stod(kinetic) >= last_kinetic);  // the plate spins the fluid up
    last_time = std::stod(time);
    last_kinetic = std::stod(kinetic);
    ++rows;
  }
  CHECK(rows == 10);  // t = 0, 0.01, ..., 0.09
  REQUIRE(run_couette(split, "0.05", 1) == exit_ok);
  REQUIRE(run_couette(split, "0.1", 1, "latest") == exit_ok);
  CHECK(coralsph_test::file_text(split / "energy.csv") == table);
  REQUIRE(run_couette(two, "0.1", 2) == exit_ok);
  CHECK(coralsph_test::file_text(two / "energy.csv") == table);
  // And so are the snapshots, every field of them.
  const std::string last = snapshot_files(straight.string()).back();
  CHECK(coralsph_test::first_snapshot_difference(last, snapshot_files(split.string()).back()) == "");
  CHECK(coralsph_test::first_snapshot_difference(last, snapshot_files(two.string()).back()) == "");
  for (const fs::path& d : {straight, split, two}) fs::remove_all(d);
}

TEST_CASE("The energy budget's wall force is that of the boundary particles within r0 alone", "[energy]") {
  const CaseConfig c = load_case(coralsph_test::source_path(kCouette));
  SolverState s = make_solver(c);
  REQUIRE_FALSE(advance_to(s, 0.05).failed);
  const PairFields& f = s.pair_fields;
  std::vector<bool> moving(f.size());
  for (std::size_t i = 0; i < moving.size(); ++i) moving[i] = s.particles.kind[i] == Kind::moving_wall;
  const std::vector<std::int32_t> groups = energy_groups(f.boundary, moving);
  WallRepulsion off = s.settings.repulsion, on = off;
  off.enabled = false;
  on.enabled = true;
  on.strength = 1e-6;          // m^2/s^2
  on.cutoff = 1.5 * c.spacing;  // the fluid's first layer, dx from the wall's first, feels it
  const EnergyBudget without = energy_budget(f, s.grid, s.settings.kernel, s.settings.fluid, off, groups);
  const EnergyBudget with = energy_budget(f, s.grid, s.settings.kernel, s.settings.fluid, on, groups);
  // Eq. 18 by brute force: every fluid-boundary pair closer than r0, across the periodic x axis.
  const double period = c.domain_max[0] - c.domain_min[0], r02 = on.cutoff * on.cutoff;
  double power = 0.0;
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.boundary[i]) continue;
    for (std::size_t j = 0; j < f.size(); ++j) {
      if (!f.boundary[j]) continue;
      double dx = f.r[0][i] - f.r[0][j];
      dx -= period * std::round(dx / period);
      const double dy = f.r[1][i] - f.r[1][j], r2 = dx * dx + dy * dy;
      if (r2 >= r02) continue;
      Components a{};
      add_wall_repulsion(on.strength, r02, r2, {dx, dy}, a);
      power += f.mass[i] * (f.v[0][i] * a[0] + f.v[1][i] * a[1]);
      ++pairs;
    }
  }
  INFO(pairs << " fluid-wall pairs within r0; their power " << power << " W/m");
  REQUIRE(pairs > 0);
  CHECK(std::abs((with.pressure_power - without.pressure_power) - power) <=
        1e-9 * (std::abs(power) + std::abs(without.pressure_power)));
  // Eq. 18 acts between fluid and boundary particles only: all of it is the
  // walls' part of the pressure power, none the fluid pairs'.
  const auto walls = [](const EnergyBudget& e) { return e.moving_wall_pressure_power + e.wall_pressure_power; };
  CHECK(std::abs((walls(with) - walls(without)) - power) <= 1e-9 * (std::abs(power) + std::abs(without.pressure_power)));
  CHECK(std::abs((with.pressure_power - walls(with)) - (without.pressure_power - walls(without))) <=
        1e-9 * (std::abs(power) + std::abs(without.pressure_power) + std::abs(walls(without))));
  CHECK(with.fluid_viscous_power == without.fluid_viscous_power);
}
