// Inflow and outflow buffers in 3D (fluid/open_boundaries.hpp) on a square
// duct (tests/data/open_duct_3d.yaml): the duct profile's flow rate
// downstream, mass in = mass out, no void or pile-up at the faces, the
// developed profile of the duct's series solution, unique ids, and a restart
// that continues bitwise; the 2D channel's test (tests/validation/
// test_open_boundaries.cpp) on a rectangle face.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <vector>

#include "coralsph/config/case_config.hpp"
#include "coralsph/fluid/open_boundaries.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "../test_helpers.hpp"

using namespace coralsph;

namespace {
const char* kDuct = "tests/data/open_duct_3d.yaml";
constexpr double kSide = 0.1, kUmax = 0.15, kLength = 0.2;  // m, m/s, m
constexpr int kBins = 10;                                    // dx bins across each side

// The duct's fully developed u(y, z) on the unit square, up to a factor
// (the series of the square duct, as analytic.duct_poiseuille_velocity).
double duct_series_shape(double y, double z) {
  double u = 0.0;
  for (int n = 1; n < 60; n += 2) {
    const double k = n * kPi;  // a = b = 1/2: n pi y' / (2a) with y' = y - 1/2
    const double sign = ((n - 1) / 2) % 2 == 0 ? 1.0 : -1.0;
    u += sign / (n * n * n) * (1.0 - std::cosh(k * (z - 0.5)) / std::cosh(0.5 * k)) * std::cos(k * (y - 0.5));
  }
  return u;
}

// The fluid's mean u in kBins x kBins bins of the cross-section within
// |x - x0| < half_width, and its volume flow rate at rho0, m^3/s.
std::vector<double> section_at(const ParticleSet& p, double x0, double half_width, double rho0, double& flow_rate) {
  std::vector<double> sum(kBins * kBins, 0.0), count(kBins * kBins, 0.0);
  flow_rate = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i]) || std::abs(p.position[i][0] - x0) >= half_width) continue;
    const int a = std::clamp(static_cast<int>(p.position[i][1] / kSide * kBins), 0, kBins - 1);
    const int b = std::clamp(static_cast<int>(p.position[i][2] / kSide * kBins), 0, kBins - 1);
    sum[a * kBins + b] += p.velocity[i][0];
    count[a * kBins + b] += 1.0;
    flow_rate += p.mass[i] * p.velocity[i][0] / (2.0 * half_width);
  }
  flow_rate /= rho0;
  for (std::size_t k = 0; k < sum.size(); ++k) sum[k] = count[k] > 0 ? sum[k] / count[k] : 0.0;
  return sum;
}

std::size_t fluid_between(const ParticleSet& p, double x0, double x1) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_fluid(p.kind[i]) && p.position[i][0] >= x0 && p.position[i][0] < x1) ++n;
  return n;
}
}  // namespace

TEST_CASE("A 3D inflow delivers the duct profile's flow rate, it develops into the duct's, and mass in = mass out",
          "[open][case3d]") {
  const CaseConfig c = load_case(coralsph_test::source_path(kDuct));
  const double rho0 = c.fluid.reference_density, dx = c.spacing;
  ParticleSet p = build_particles(c);
  for (std::size_t i = 0; i < p.size(); ++i)  // the fluid started on the imposed profile
    if (is_fluid(p.kind[i])) p.velocity[i] = p.velocity_previous[i] = Vec(inflow_speed_at(c.inflow, p.position[i]), 0, 0);
  SolverState s = make_solver(make_solver_settings(c), std::move(p));
  const std::size_t fluid0 = fluid_between(s.particles, 0.0, kLength), per_slab = 8 * kBins * kBins;
  REQUIRE_FALSE(advance_to(s, 3.0).failed);  // the slowest mode of the duct, exp(-2 pi^2 nu t / H^2), at 5 %
  const double in0 = s.open_flux.mass_in, out0 = s.open_flux.mass_out;
  const double exact_rate = 4.0 / 9.0 * kUmax * kSide * kSide;  // m^3/s, the profile's mean 4/9 U_max
  std::vector<double> mean_u(kBins * kBins, 0.0);
  double rate[2] = {0.0, 0.0}, face_count[2] = {0.0, 0.0};
  constexpr int kSamples = 30;
  double fluid_mass0 = 0.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) fluid_mass0 += is_fluid(s.particles.kind[i]) ? s.particles.mass[i] : 0.0;
  for (int k = 1; k <= kSamples; ++k) {
    REQUIRE_FALSE(advance_to(s, 3.0 + 0.05 * k).failed);
    for (int x = 0; x < 2; ++x) {
      double q = 0.0;
      const std::vector<double> u = section_at(s.particles, x == 0 ? 0.06 : 0.14, 0.03, rho0, q);
      rate[x] += q / kSamples;
      if (x == 1)
        for (std::size_t b = 0; b < u.size(); ++b) mean_u[b] += u[b] / kSamples;
    }
    // No void and no pile-up: the 8 dx after the inlet and before the outlet
    // hold 8 x 10 x 10 particles; a void one dx thick would take 12.5 %.
    const std::size_t at_inlet = fluid_between(s.particles, 0.0, 8 * dx);
    const std::size_t at_outlet = fluid_between(s.particles, kLength - 8 * dx, kLength);
    INFO("t = " << s.time << " s: " << at_inlet << " fluid particles after the inlet, " << at_outlet
                << " before the outlet, " << fluid_between(s.particles, 0.0, kLength) << " in all (" << fluid0 << ")");
    CHECK(std::abs(static_cast<double>(at_inlet) / per_slab - 1.0) < 0.08);
    CHECK(std::abs(static_cast<double>(at_outlet) / per_slab - 1.0) < 0.08);
    face_count[0] += static_cast<double>(at_inlet) / kSamples;
    face_count[1] += static_cast<double>(at_outlet) / kSamples;
  }
  const double in = s.open_flux.mass_in - in0, out = s.open_flux.mass_out - out0;
  double fluid_mass = 0.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) fluid_mass += is_fluid(s.particles.kind[i]) ? s.particles.mass[i] : 0.0;
  CHECK(std::abs(fluid_mass - fluid_mass0 - (in - out)) < 1e-9 * fluid_mass);  // mass changes only through the faces
  const double conveyor = inflow_volume_flux(c.inflow, dx);  // the buffer's rows' sum: +1.0 % at 10 rows a side
  const double imposed = rho0 * conveyor * 1.5;                // kg over the 1.5 s
  // The developed profile: the series' shape with the measured flow rate.
  double shape_mean = 0.0;
  std::vector<double> shape(kBins * kBins);
  for (int a = 0; a < kBins; ++a)
    for (int b = 0; b < kBins; ++b) {
      shape[a * kBins + b] = duct_series_shape((a + 0.5) / kBins, (b + 0.5) / kBins);
      shape_mean += shape[a * kBins + b] / (kBins * kBins);
    }
  double worst = 0.0, worst_product = 0.0;
  const double mean_speed = rate[1] / (kSide * kSide);
  for (int a = 0; a < kBins; ++a)
    for (int b = 0; b < kBins; ++b) {
      const double u = mean_u[a * kBins + b];
      worst = std::max(worst, std::abs(u - mean_speed * shape[a * kBins + b] / shape_mean));
      Vec r(0.0, (a + 0.5) * dx, (b + 0.5) * dx);
      worst_product = std::max(worst_product, std::abs(u - inflow_speed_at(c.inflow, r)));
    }
  INFO("fluid " << fluid0 << " -> " << fluid_between(s.particles, 0.0, kLength) << "; mass in since t = 0 " << s.open_flux.mass_in << " kg, the conveyor's " << rho0 * inflow_volume_flux(c.inflow, dx) * s.time << " kg");
  INFO("over 1.5 s: mass in " << in << " kg, out " << out << " kg, imposed " << imposed << " kg; flow rate at x = 0.06 m "
                              << rate[0] << ", at 0.14 m " << rate[1] << " m^3/s (imposed " << exact_rate
                              << ", the conveyor's " << conveyor << "); u(y, z) at 0.14 m within " << 100 * worst / kUmax
                              << " % of U_max of the series, " << 100 * worst_product / kUmax
                              << " % of the inflow's product of parabolas");
  // Measured at 10 across: in since t = 0 / the conveyor +0.33 %; over the
  // window in / out -1.5 %, the flow rates +0.8 % and +1.9 % of the
  // conveyor's, u(y, z) within 2.9 % of U_max of the series (4.8 % of the
  // product), the fluid 2000 -> 1952, the mean counts -1.2 % after the inlet
  // and -3.1 % before the outlet. The drain is the resolution's: the 2D
  // channel (tests/data/open_channel.yaml) at H / 10 loses 3.0 % of its
  // fluid by 6 s as well, at H / 20 (its test) 0.9 %. Each bound is within
  // about twice these.
  CHECK(std::abs(s.open_flux.mass_in / (rho0 * conveyor * s.time) - 1.0) < 0.01);
  CHECK(std::abs(in / out - 1.0) < 0.03);
  for (double q : rate) CHECK(std::abs(q / conveyor - 1.0) < 0.04);
  CHECK(worst < 0.05 * kUmax);
  CHECK(worst_product > 1.5 * worst);  // the flow has left the imposed shape for the duct's
  INFO("mean fluid count after the inlet " << face_count[0] << ", before the outlet " << face_count[1] << " ("
                                            << per_slab << ")");
  for (double n : face_count) CHECK(std::abs(n / per_slab - 1.0) < 0.06);
  CHECK(std::abs(static_cast<double>(fluid_between(s.particles, 0.0, kLength)) / fluid0 - 1.0) < 0.05);
  std::set<std::uint64_t> ids(s.particles.id.begin(), s.particles.id.end());
  CHECK(ids.size() == s.particles.size());
  CHECK(s.open_flux.next_id > *ids.rbegin());
}

TEST_CASE("A 3D run with open boundaries restarted mid-way equals the straight run bitwise", "[open][case3d][restart]") {
  CHECK(coralsph_test::restart_difference(kDuct, {{"time.end", "0.5"}, {"output.every", "0.25"}}, "0.25",
                                          "open_duct_3d") == "");
}

TEST_CASE("A 3D open face is a vertical rectangle, and the duct profile fills it", "[open][case3d][config]") {
  using Catch::Matchers::Contains;
  const auto error = [](const std::string& from, const std::string& to) {
    return coralsph_test::edited_case_error(kDuct, from, to);
  };
  CHECK_THAT(error("to: [0.2, 0.1, 0.1]}", "to: [0.2, 0.0, 0.1]}"),
             Contains("geometry.outflow.to") && Contains("larger y and z"));
  CHECK_THAT(error("speed: 0.15}", "speed: 0.2}"), Contains("geometry.inflow.profile") && Contains("0.2"));
  OpenBoundarySettings b;
  b.enabled = true;
  b.profile = InflowProfile::duct;
  b.speed = 0.2;
  b.from = Vec(0.0, 0.0, 0.0);
  b.to = Vec(0.0, 0.4, 0.2);
  CHECK(inflow_speed_at(b, Vec(0.0, 0.2, 0.1)) == Approx(0.2));
  CHECK(inflow_speed_at(b, Vec(0.0, 0.1, 0.05)) == Approx(0.2 * 0.75 * 0.75));
  CHECK(inflow_speed_at(b, Vec(0.0, 0.0, 0.1)) == 0.0);
  // The conveyor's rows' sum: the midpoint rule's (1 + 1 / (2 N^2)) per axis on the exact (4/9) U W H.
  CHECK(inflow_volume_flux(b, 0.01) ==
        Approx(4.0 / 9.0 * 0.2 * 0.4 * 0.2 * (1.0 + 1.0 / 3200.0) * (1.0 + 1.0 / 800.0)).epsilon(1e-12));
}
