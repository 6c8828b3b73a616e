// Inflow and outflow buffers (fluid/open_boundaries.hpp) in an empty channel: the
// imposed profile and flow rate downstream, mass in = mass out, no voids or
// pile-up, ids unique, and a restart that continues bitwise.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <omp.h>

#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/fluid/open_boundaries.hpp"
#include "coralsph/output/snapshots.hpp"
#include "coralsph/app/run.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
const char* kChannel = "tests/data/open_channel.yaml";
constexpr double kH = 0.1, kUmax = 0.15;

double parabola(double y) { return 4.0 * kUmax * y * (kH - y) / (kH * kH); }

// The channel with the fluid started on the imposed profile.
SolverState channel(const CaseConfig& c) {
  ParticleSet p = build_particles(c);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_fluid(p.kind[i])) p.velocity[i] = p.velocity_previous[i] = Vec(parabola(p.position[i][1]), 0.0);
  return make_solver(make_solver_settings(c), std::move(p));
}

// The fluid's u(y) in bins of dx across the channel, in the slab |x - x0| < half_width,
// and its mass flow rate / rho0 (the volume flow rate of the fluid at rho0).
std::vector<double> profile_at(const ParticleSet& p, double x0, double half_width, double dx, double rho0,
                               double& flow_rate) {
  const int bins = static_cast<int>(std::lround(kH / dx));
  std::vector<double> sum(bins, 0.0), count(bins, 0.0);
  flow_rate = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i]) || std::abs(p.position[i][0] - x0) >= half_width) continue;
    const int b = std::clamp(static_cast<int>(p.position[i][1] / dx), 0, bins - 1);
    sum[b] += p.velocity[i][0];
    count[b] += 1.0;
    flow_rate += p.mass[i] * p.velocity[i][0] / (2.0 * half_width);  // integral of rho u dy, kg/m/s
  }
  flow_rate /= rho0;  // m^2/s
  for (int b = 0; b < bins; ++b) sum[b] = count[b] > 0 ? sum[b] / count[b] : 0.0;
  return sum;
}
}  // namespace

// Fluid particles within [x0, x1), and the same for one row of dx at the walls.
std::size_t fluid_between(const ParticleSet& p, double x0, double x1) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_fluid(p.kind[i]) && p.position[i][0] >= x0 && p.position[i][0] < x1) ++n;
  return n;
}

TEST_CASE("An inflow delivers its parabolic profile and flow rate downstream, and mass in = mass out",
          "[open][validation]") {
  // The paper's scheme, and the transport velocity with extrapolated walls
  // (what keeps a cylinder's wake filled: docs/open_boundaries.md).
  const bool transport = GENERATE(false, true);
  CAPTURE(transport);
  CaseConfig c = load_case(coralsph_test::source_path(kChannel));
  c.boundary_model.extrapolate_pressure = c.transport_velocity = transport;
  const double dx = c.spacing;
  SolverState s = channel(c);
  const std::size_t n0 = s.particles.size(), fluid0 = fluid_between(s.particles, 0.0, 0.4);
  REQUIRE_FALSE(advance_to(s, 3.0).failed);
  const double in0 = s.open_flux.mass_in, out0 = s.open_flux.mass_out;
  // From 3 s to 6 s (from about one flow-through after the start on the
  // profile, when the pressure field has settled), sampled every 0.25 s.
  const double exact_rate = 2.0 / 3.0 * kUmax * kH;  // m^2/s
  std::vector<double> mean_u(20, 0.0);
  double mass_rate[2] = {0.0, 0.0};
  double face_count[2] = {0.0, 0.0};  // mean fluid count within 8 dx of the inlet and of the outlet
  constexpr int kSamples = 12;
  for (int k = 1; k <= kSamples; ++k) {
    REQUIRE_FALSE(advance_to(s, 3.0 + 0.25 * k).failed);
    for (int x = 0; x < 2; ++x) {
      double q = 0.0;
      const std::vector<double> u =
          profile_at(s.particles, x == 0 ? 0.15 : 0.25, 0.02, dx, c.fluid.reference_density, q);
      mass_rate[x] += q / kSamples;
      if (x == 1)
        for (std::size_t b = 0; b < u.size(); ++b) mean_u[b] += u[b] / kSamples;
    }
    // No void and no pile-up at the faces: 8 columns of 20 rows within 8 dx of
    // each. A void one dx wide would take 20 of the 160 (12.5 %) from every
    // sample; the particle noise moves one sample's count by up to 8 (5 %):
    // each sample within 8 %, and their mean (below) within 2 %.
    const std::size_t at_inlet = fluid_between(s.particles, 0.0, 8 * dx);
    const std::size_t at_outlet = fluid_between(s.particles, 0.4 - 8 * dx, 0.4);
    INFO("t = " << s.time << " s: " << at_inlet << " fluid particles in the 8 dx after the inlet, " << at_outlet
                << " before the outlet, " << fluid_between(s.particles, 0.0, 0.4) << " in all (" << fluid0
                << " at the start)");
    CHECK(std::abs(static_cast<double>(at_inlet) / 160.0 - 1.0) < 0.08);
    CHECK(std::abs(static_cast<double>(at_outlet) / 160.0 - 1.0) < 0.08);
    face_count[0] += static_cast<double>(at_inlet) / kSamples;
    face_count[1] += static_cast<double>(at_outlet) / kSamples;
    CHECK(std::abs(static_cast<double>(fluid_between(s.particles, 0.0, 0.4)) / fluid0 - 1.0) < 0.02);  // measured 0.9 %
  }
  const double in = s.open_flux.mass_in - in0, out = s.open_flux.mass_out - out0;
  const double imposed = c.fluid.reference_density * exact_rate * 3.0;  // kg/m over the 3 s
  double worst = 0.0;
  for (std::size_t b = 0; b < mean_u.size(); ++b) worst = std::max(worst, std::abs(mean_u[b] - parabola((b + 0.5) * dx)));
  INFO("over 3 s: mass in " << in << " kg/m, out " << out << " kg/m, imposed " << imposed << " kg/m; mass flow rate / rho0 at x = 0.15 m "
                  << mass_rate[0] << ", at 0.25 m " << mass_rate[1] << " m^2/s (imposed " << exact_rate
                  << "); u(y) at x = 0.25 m within " << 100 * worst / kUmax << " % of U_max; particles " << n0 << " -> "
                  << s.particles.size());
  // Measured (dx = H / 20), the paper's scheme / the transport velocity,
  // with the 16-lane, the 8-lane and the double pair loop: in/out -0.50 % /
  // +0.08 to +0.42 %, in/imposed +0.5 %, flow rates within 0.60 % / 0.64 %,
  // the profile within 0.68 % / 0.49 % of U_max, the mean counts at the
  // faces within 0.94 %: each bound is within twice these.
  CHECK(std::abs(in / out - 1.0) < 0.01);
  CHECK(std::abs(in / imposed - 1.0) < 0.01);
  for (double q : mass_rate) CHECK(std::abs(q / exact_rate - 1.0) < 0.01);
  CHECK(worst < 0.01 * kUmax);
  INFO("mean fluid count within 8 dx of the inlet " << face_count[0] << ", of the outlet " << face_count[1] << " (160)");
  for (double n : face_count) CHECK(std::abs(n / 160.0 - 1.0) < 0.02);
  // Ids stay unique, and the new ones are above every id the run started with.
  std::set<std::uint64_t> ids(s.particles.id.begin(), s.particles.id.end());
  CHECK(ids.size() == s.particles.size());
  CHECK(s.open_flux.next_id > *ids.rbegin());
  const double rho0 = c.fluid.reference_density;
  CHECK(s.open_flux.next_id >= n0 + static_cast<std::uint64_t>(s.open_flux.mass_in / (rho0 * dx * dx)) - 1);
}

namespace {
// The transport velocity (the cavity's scheme) on the channel.
const std::vector<Override> kTransport = {
    {"numerics.wall_pressure", "extrapolated"}, {"numerics.transport_velocity.enabled", "true"}};

int run_channel(const std::filesystem::path& dir, const std::string& end, const std::string& restart = "",
                const std::vector<Override>& scheme = {}) {
  std::vector<Override> overrides = {{"time.end", end}, {"output.every", "0.25"}};
  overrides.insert(overrides.end(), scheme.begin(), scheme.end());
  return coralsph_test::run_quietly(kChannel, dir, overrides, restart);
}
}  // namespace

TEST_CASE("A run with open boundaries restarted mid-way equals the straight run bitwise and the XDMF follows N",
          "[open][restart]") {
  namespace fs = std::filesystem;
  const fs::path straight = coralsph_test::fresh_dir("open_straight"), split = coralsph_test::fresh_dir("open_split");
  REQUIRE(run_channel(straight, "1.0") == exit_ok);
  REQUIRE(run_channel(split, "0.5") == exit_ok);
  REQUIRE(run_channel(split, "1.0", "latest") == exit_ok);
  const std::vector<std::string> a = snapshot_files(straight.string()), b = snapshot_files(split.string());
  REQUIRE(a.size() == 5);
  REQUIRE(b.size() == 5);
  std::set<std::size_t> counts;
  const std::string xdmf = coralsph_test::file_text(straight / "open_channel.xdmf");
  for (std::size_t k = 0; k < a.size(); ++k) {
    SnapshotInfo ia;
    const ParticleSet pa = read_snapshot(a[k], ia);
    INFO("snapshot " << k << ": " << pa.size() << " particles");
    CHECK(coralsph_test::first_snapshot_difference(a[k], b[k]) == "");
    counts.insert(pa.size());
    // Each snapshot's entry in the XDMF index has its own particle count.
    CHECK(xdmf.find("Dimensions=\"" + std::to_string(pa.size()) + " 2\"") != std::string::npos);
  }
  CHECK(counts.size() > 1);  // the particle count changed during the run
  fs::remove_all(straight);
  fs::remove_all(split);
}

TEST_CASE("A transport-velocity run restarted mid-way equals the straight run bitwise", "[open][restart][transport]") {
  // The transport velocity moves each step with the previous step's a_b
  // (fluid/interactions.hpp): it is restart state, or the first step after a restart
  // moves without its correction.
  namespace fs = std::filesystem;
  const fs::path straight = coralsph_test::fresh_dir("tv_straight"), split = coralsph_test::fresh_dir("tv_split");
  REQUIRE(run_channel(straight, "0.5", "", kTransport) == exit_ok);
  REQUIRE(run_channel(split, "0.25", "", kTransport) == exit_ok);
  REQUIRE(run_channel(split, "0.5", "latest", kTransport) == exit_ok);
  const std::vector<std::string> a = snapshot_files(straight.string()), b = snapshot_files(split.string());
  REQUIRE(a.size() == 3);
  REQUIRE(b.size() == 3);
  CHECK(coralsph_test::first_snapshot_difference(a.back(), b.back()) == "");
  SnapshotInfo ia;
  const ParticleSet pa = read_snapshot(a.back(), ia);
  // The correction is on: a_b is non-zero in the fluid and zero elsewhere.
  double largest = 0.0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    if (is_fluid(pa.kind[i])) largest = std::max(largest, pa.background_acceleration[i].norm());
    else CHECK(pa.background_acceleration[i].norm() == 0.0);
  }
  CHECK(largest > 0.0);
  fs::remove_all(straight);
  fs::remove_all(split);
}

namespace {
// The channel case with one text replaced, and the error it gives ("" if none).
std::string channel_error(const std::string& from, const std::string& to) {
  return coralsph_test::edited_case_error(kChannel, from, to);
}
const std::string kInflowProfile = "profile: parabolic, speed: 0.15}";
}  // namespace

TEST_CASE("Bad open boundaries are refused with the key that is wrong", "[open][config]") {
  using Catch::Matchers::Contains;
  CHECK_THAT(channel_error("to: [0.0, 0.1], profile", "to: [0.01, 0.1], profile"),
             Contains("geometry.inflow.to") && Contains("vertical"));
  CHECK_THAT(channel_error("{side: right, from: [0.4, 0.0], to: [0.4, 0.1]}",
                           "{side: right, from: [0.4, 0.0], to: [0.4, 0.1], layers: 8}"),
             Contains("geometry.outflow") && Contains("outside the domain"));
  CHECK_THAT(channel_error("{side: right, from: [0.4, 0.0], to: [0.4, 0.1]}",
                           "{side: right, from: [0.4, 0.0], to: [0.4, 0.1], layers: 2}"),
             Contains("geometry.outflow.layers") && Contains("kernel support"));
  CHECK_THAT(channel_error("{side: right, from: [0.4, 0.0]", "{side: left, from: [0.4, 0.0]"),
             Contains("geometry.outflow") && Contains("overlaps geometry.fluid.0"));
  CHECK_THAT(channel_error("max: [0.43, 0.12]", "max: [0.43, 0.12]\n  periodic: [true, false]"),
             Contains("geometry.inflow") && Contains("periodic"));
  CHECK_THAT(channel_error(kInflowProfile, "profile: parabolic}"),
             Contains("geometry.inflow.speed") && Contains("needs speed"));
  CHECK_THAT(channel_error(kInflowProfile, "profile: parabolic, speed: 0.15, roughness_length: 0.001}"),
             Contains("geometry.inflow.roughness_length") && Contains("takes no"));
  CHECK_THAT(channel_error(kInflowProfile, "profile: parabolic, speed: 0.3}"),
             Contains("geometry.inflow.profile") && Contains("reference_speed"));
  CHECK_THAT(channel_error(kInflowProfile, "profile: uniform, speed: -0.1}"),
             Contains("geometry.inflow.profile") && Contains("out of the domain"));
  CHECK_THAT(channel_error(kInflowProfile, "profile: table, table_file: no_such_table.csv}"),
             Contains("geometry.inflow.table_file") && Contains("cannot open"));
  CHECK_THAT(channel_error(kInflowProfile, "profile: table, table_file: inflow_table_short.csv}"),
             Contains("geometry.inflow.table_file") && Contains("does not cover"));
  CHECK_THAT(channel_error("fluid:\n  density", "numerics: {wall_repulsion: {enabled: true}}\nfluid:\n  density"),
             Contains("numerics.wall_repulsion.enabled") && Contains("open boundaries"));
  CHECK_THAT(channel_error("profile: parabolic", "profile: cubic"),
             Contains("geometry.inflow.profile") && Contains("uniform|parabolic|table|log_law|duct"));
  CHECK_THAT(channel_error(kInflowProfile, "profile: duct, speed: 0.15}"),
             Contains("geometry.inflow.profile") && Contains("3D face"));
  CHECK_THAT(channel_error("  inflow: {side: left, from: [0.0, 0.0], to: [0.0, 0.1], profile: parabolic, speed: 0.15}\n"
                           "  outflow: {side: right, from: [0.4, 0.0], to: [0.4, 0.1]}",
                           "  outflow: {side: right, from: [0.4, 0.0], to: [0.4, 0.1], non_reflecting: true}"),
             Contains("geometry.outflow.non_reflecting") && Contains("needs geometry.inflow"));
  CHECK_THAT(channel_error("{side: right, from: [0.4, 0.0], to: [0.4, 0.1]}",
                           "{side: right, from: [0.4, 0.0], to: [0.4, 0.1], non_reflecting: maybe}"),
             Contains("geometry.outflow.non_reflecting"));
  CHECK_THAT(channel_error("profile: parabolic, speed: 0.15}", "profile: parabolic, speed: 0.15, relaxation_time: 0.5}"),
             Contains("geometry.inflow.relaxation_time") && Contains("non_reflecting: true"));
}

TEST_CASE("The inflow profiles: uniform, parabolic, a table and the log law", "[open]") {
  OpenBoundarySettings b;
  b.enabled = true;
  b.side = WallSide::left;
  b.from = Vec(0.0, 0.0);
  b.to = Vec(0.0, 0.4);
  b.profile = InflowProfile::uniform;
  b.speed = 0.2;
  CHECK(inflow_profile_speed(b, 0.1) == 0.2);
  b.side = WallSide::right;  // the buffer on the right: the flow enters towards -x
  CHECK(inflow_profile_speed(b, 0.1) == -0.2);
  b.side = WallSide::left;
  b.profile = InflowProfile::parabolic;
  CHECK(inflow_profile_speed(b, 0.2) == Approx(0.2));
  CHECK(inflow_profile_speed(b, 0.1) == Approx(0.15));
  CHECK(inflow_profile_speed(b, 0.0) == 0.0);
  // The conveyor's flux: the midpoint rule over 40 rows of the parabola,
  // 2/3 U H (1 + 1 / (2 rows^2)) exactly.
  CHECK(inflow_volume_flux(b, 0.01) == Approx(2.0 / 3.0 * 0.2 * 0.4 * (1.0 + 1.0 / 3200.0)).epsilon(1e-12));
  b.side = WallSide::right;  // the same flux entering towards -x
  CHECK(inflow_volume_flux(b, 0.01) == Approx(2.0 / 3.0 * 0.2 * 0.4 * (1.0 + 1.0 / 3200.0)).epsilon(1e-12));
  b.side = WallSide::left;
  b.profile = InflowProfile::table;
  b.table = {Vec(0.0, 0.0), Vec(0.1, 0.1), Vec(0.4, 0.4)};
  CHECK(inflow_profile_speed(b, 0.05) == Approx(0.05));
  CHECK(inflow_profile_speed(b, 0.25) == Approx(0.25));
  b.profile = InflowProfile::log_law;
  b.friction_velocity = 0.01;
  b.roughness_length = 0.001;
  // u = u*/kappa ln(z / z0), zero below z0.
  CHECK(inflow_profile_speed(b, 0.1) == Approx(0.01 / 0.41 * std::log(100.0)));
  CHECK(inflow_profile_speed(b, 0.0005) == 0.0);
  // The start ramp: half the profile at half the ramp time, all of it after.
  b.ramp_time = 2.0;
  CHECK(inflow_ramp(b, 0.0) == 0.0);
  CHECK(inflow_ramp(b, 1.0) == Approx(0.5));
  CHECK(inflow_ramp(b, 2.5) == 1.0);
  // The table is read from its CSV, relative to the case file.
  const CaseConfig c = load_case(coralsph_test::source_path(kChannel),
                                 {{"geometry.inflow", "{side: left, from: [0.0, 0.0], to: [0.0, 0.1], profile: table, "
                                                      "table_file: inflow_table.csv}"}});
  REQUIRE(c.inflow.table.size() == 3);
  CHECK(inflow_profile_speed(c.inflow, 0.025) == Approx(0.075));
}

TEST_CASE("A background pressure is added to the equation of state and held at the outflow", "[open]") {
  ParticleSet p;
  p.push_back(Vec(0.0, 0.0), Vec::Zero(), 1000.0, 1.0, Kind::fluid);
  p.push_back(Vec(1.0, 0.0), Vec::Zero(), 1001.0, 1.0, Kind::fluid);
  FluidProperties fluid;
  fluid.sound_speed = 10.0;
  update_pressure(p, fluid);
  const double p_at_1001 = p.pressure[1];
  CHECK(p.pressure[0] == 0.0);
  fluid.background_pressure = 50.0;
  update_pressure(p, fluid);
  CHECK(p.pressure[0] == 50.0);
  CHECK(p.pressure[1] == Approx(p_at_1001 + 50.0));
  // It needs the dynamic boundary particles (the extrapolated wall pressure inverts Eq. 6 without it).
  using Catch::Matchers::Contains;
  CHECK_THAT(channel_error("fluid:\n  density", "numerics: {wall_pressure: extrapolated}\nfluid:\n  background_pressure: 1.0\n  density"),
             Contains("numerics.wall_pressure") && Contains("background_pressure"));
}

TEST_CASE("The inflow carries food at the far-field concentration C = 1 into water that has less",
          "[open][food]") {
  CaseConfig c = load_case(coralsph_test::source_path(kChannel));
  c.food.enabled = true;
  c.food.diffusivity = 1e-3;  // m^2/s, nu: the default (Schmidt number 1)
  SolverState s = channel(c);
  std::uint64_t first_new_id = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    first_new_id = std::max<std::uint64_t>(first_new_id, s.particles.id[i] + 1);
    if (is_fluid(s.particles.kind[i])) s.particles.food[i] = 0.25;  // depleted water in the channel
  }
  REQUIRE_FALSE(advance_to(s, 1.0).failed);
  const ParticleSet& p = s.particles;
  std::size_t entered = 0;
  double entered_food = 0.0, lowest = 1.0, highest = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == Kind::inflow_buffer) CHECK(p.food[i] == 1.0);  // the imposed supply
    if (!is_fluid(p.kind[i])) continue;
    lowest = std::min(lowest, p.food[i]);
    highest = std::max(highest, p.food[i]);
    if (p.id[i] >= first_new_id) {
      ++entered;
      entered_food += p.food[i];
    }
  }
  // About 1 s x 0.1 m/s x 0.1 m of water entered: some 400 particles at dx = 5 mm.
  REQUIRE(entered > 200);
  // Diffusion mixes only the front between the two waters (sqrt(2 D t) = 0.045 m
  // against the 0.1 m that entered): the entered water keeps most of its food.
  CHECK(entered_food / static_cast<double>(entered) > 0.8);
  // A conservative diffusion creates no extremes.
  CHECK(lowest >= 0.25 - 1e-12);
  CHECK(highest <= 1.0 + 1e-12);
}

TEST_CASE("Buffer particles keep the density their face gives them: no continuity, no wall treatment", "[open]") {
  // update_buffer_fields sets a buffer particle's density (and its previous
  // density) from its face; the pair loop must not integrate it as a wall's,
  // or the density smoothing of the next step reads a wall's density there.
  SolverState s = channel(load_case(coralsph_test::source_path(kChannel)));
  for (int step = 0; step < 60; ++step) REQUIRE_FALSE(advance_step(s, 1.0).failed);
  const ParticleSet& p = s.particles;
  const double rho0 = s.settings.fluid.reference_density;
  std::size_t inflow = 0, outflow = 0;
  double inflow_min = 1e300, inflow_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_buffer(p.kind[i])) continue;
    INFO("particle id " << p.id[i] << " at x = " << p.position[i][0]);
    CHECK(p.density[i] == p.density_previous[i]);  // a zero rate through the step's update
    if (p.kind[i] == Kind::outflow_buffer) {
      ++outflow;
      CHECK(p.density[i] == rho0);  // the do-nothing outflow: p = 0
    } else {
      ++inflow;
      inflow_min = std::min(inflow_min, p.density[i]);
      inflow_max = std::max(inflow_max, p.density[i]);
    }
  }
  REQUIRE(inflow > 20);
  REQUIRE(outflow > 20);
  // The inflow's density is the fluid's near the face (zero pressure gradient):
  // within the channel's 0.5 % compressibility of rho0, not rho0 exactly.
  CHECK(inflow_min > 0.99 * rho0);
  CHECK(inflow_max < 1.01 * rho0);
  CHECK(inflow_max > inflow_min);
}

TEST_CASE("Water that enters during a growth window has a mean speed over the whole window", "[open][growth]") {
  // The inflow buffer is the water upstream: its speed is averaged too, and a
  // buffer particle that enters the domain mid-window brings its sums with it.
  // Averaged only from its entry on but divided by the whole window, a
  // particle that entered half-way would see half its speed, and the growth
  // decisions near an inlet (the open-current coral case) would see slow water.
  SolverState s = channel(load_case(coralsph_test::source_path(kChannel)));
  REQUIRE_FALSE(advance_to(s, 0.3).failed);
  const std::uint64_t first_new_id = s.open_flux.next_id;
  std::set<std::uint64_t> buffer_at_start;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    if (s.particles.kind[i] == Kind::inflow_buffer) buffer_at_start.insert(s.particles.id[i]);
  SpeedWindow window;
  while (s.time < 0.8 - 1e-12) {
    REQUIRE_FALSE(advance_step(s, 0.8 - s.time).failed);
    accumulate_speed(s.particles, window, s.last_dt);
  }
  finish_speed_average(s.particles, window);
  const ParticleSet& p = s.particles;
  std::size_t entered = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Fluid that was a buffer particle during part of the window, in the core
    // of the channel (the parabola's u >= 0.75 U_max).
    const double y = p.position[i][1];
    if (!is_fluid(p.kind[i]) || y < 0.025 || y > 0.075) continue;
    if (p.id[i] < first_new_id && buffer_at_start.count(p.id[i]) == 0) continue;  // fluid all the window
    ++entered;
    INFO("particle id " << p.id[i] << " at (" << p.position[i][0] << ", " << y << ")");
    worst = std::max(worst, std::abs(p.mean_speed[i] / parabola(y) - 1.0));
  }
  INFO("entered " << entered << " worst |mean / u(y) - 1| " << worst);
  REQUIRE(entered > 50);
  CHECK(worst < 0.05);
}

namespace {
// Every particle lies in the cell the grid files it under.
bool grid_matches(const ParticleSet& p, const CellGrid& g) {
  if (g.cell_start.empty() || g.cell_start.back() != p.size()) return false;
  for (std::size_t c = 0; c + 1 < g.cell_start.size(); ++c)
    for (std::uint32_t i = g.cell_start[c]; i < g.cell_start[c + 1]; ++i) {
      if (static_cast<std::size_t>(g.cell_index(cell_of_point(g, p.position[i]))) != c) return false;
    }
  return true;
}
}  // namespace

TEST_CASE("After particles cross an open face the grid is refreshed for the growth step, the flow unchanged",
          "[open][growth]") {
  // The growth step and the food uptake search neighbours between steps, in
  // the step's grid; the crossings at the end of a step add and remove
  // particles after it was built (a growth run with open boundaries stopped
  // with "the cell grid does not match the particle set").
  SolverState s = channel(load_case(coralsph_test::source_path(kChannel)));
  // Step until particles cross a face (a particle enters or leaves the set).
  int steps = 0;
  const OpenFlux start = s.open_flux;
  while (s.open_flux.next_id == start.next_id && s.open_flux.removed == start.removed) {
    REQUIRE_FALSE(advance_step(s, 1.0).failed);
    REQUIRE(++steps < 1000);
  }
  CHECK(grid_outdated(s));
  CHECK_FALSE(grid_matches(s.particles, s.grid));
  SolverState refreshed = s;
  refresh_grid(refreshed);
  CHECK_FALSE(grid_outdated(refreshed));
  CHECK(grid_matches(refreshed.particles, refreshed.grid));
  // The next step sorts the same particles into the same order either way.
  for (int k = 0; k < 5; ++k) {
    REQUIRE_FALSE(advance_step(s, 1.0).failed);
    REQUIRE_FALSE(advance_step(refreshed, 1.0).failed);
  }
  REQUIRE(s.particles.size() == refreshed.particles.size());
  CHECK(s.particles.id == refreshed.particles.id);
  CHECK(s.particles.position == refreshed.particles.position);
  CHECK(s.particles.velocity == refreshed.particles.velocity);
  CHECK(s.particles.density == refreshed.particles.density);
}

TEST_CASE("The transport velocity's correction never points back through an inflow face within 2h of it",
          "[open][transport]") {
  // Fluid on a row across x = 0.00 ... 0.10, dv = (+1, 2) on even and (-1, 2)
  // on odd particles, two boundary particles; the inflow face at x = 0.02 on
  // the left (the buffer at x < 0.02, the flow towards +x), then at x = 0.08
  // on the right (the flow towards -x).
  for (const double outward : {-1.0, 1.0}) {
    PairFields f;
    const std::size_t n = 11;
    f.resize(n);
    f.resize_transport(n);
    for (std::size_t i = 0; i < n; ++i) {
      f.dv[1][i] = 2.0;
      f.r[0][i] = 0.01 * static_cast<double>(i);
      f.r[1][i] = 0.05;
      f.dv[0][i] = i % 2 == 0 ? 1.0 : -1.0;
      f.boundary[i] = i == 4 || i == 5 ? kWallPair : kFluidPair;
    }
    const std::vector<double> before = f.dv[0];
    OpenBoundaries o;
    o.inflow.enabled = true;
    o.inflow.outward = outward;
    o.inflow.x = outward < 0.0 ? 0.02 : 0.08;
    const double width = 0.025;
    clamp_transport_near_inflow(f, o, width);
    std::size_t clamped = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double inside = -outward * (f.r[0][i] - o.inflow.x);  // distance into the domain
      const bool against = -outward * before[i] < 0.0;       // points back through the face
      INFO("x = " << f.r[0][i] << ", outward " << outward << ", dv " << before[i]);
      const bool clamp = !f.boundary[i] && inside < width && against;
      CHECK(f.dv[0][i] == (clamp ? 0.0 : before[i]));
      CHECK(f.dv[1][i] == 2.0);  // along the face: kept
      clamped += clamp;
    }
    CHECK(clamped == (outward < 0.0 ? 2u : 3u));  // left: x = 0.01, 0.03; right: 0.06, 0.08, 0.10
  }
  // Without an inflow nothing changes.
  PairFields f;
  f.resize(2);
  f.dv[0].assign(2, -1.0);
  f.dv[1].assign(2, 1.0);
  f.r[0][0] = f.r[0][1] = 0.0;
  f.boundary[0] = f.boundary[1] = kFluidPair;
  clamp_transport_near_inflow(f, OpenBoundaries{}, 1.0);
  CHECK(f.dv[0][0] == -1.0);
}

TEST_CASE("A non-reflecting outflow lets the start-up sound wave leave the channel", "[open][validation]") {
  // The channel started at rest under the full inflow: the water hammer's
  // wave runs between the inlet (velocity imposed) and the outlet. With p = 0
  // held at the outlet it stands there (period 4 L / c = 0.53 s here) and
  // decays only by viscosity; with non_reflecting it leaves through the
  // outlet. The swing of the fluid's mean pressure over 0.6-2 s, sampled
  // every 0.02 s, measures what is left.
  auto swing = [](bool non_reflecting, double& mean_speed) {
    CaseConfig c = load_case(coralsph_test::source_path(kChannel));
    c.outflow.non_reflecting = non_reflecting;
    SolverState s = make_solver(make_solver_settings(c), build_particles(c));  // at rest
    std::vector<double> samples;
    for (int k = 0; k <= 100; ++k) {
      REQUIRE_FALSE(advance_to(s, 0.6 + 0.014 * k).failed);
      double sum = 0.0, count = 0.0;
      for (std::size_t i = 0; i < s.particles.size(); ++i)
        if (is_fluid(s.particles.kind[i])) sum += s.particles.pressure[i], count += 1.0;
      samples.push_back(sum / count);
    }
    double q = 0.0;
    profile_at(s.particles, 0.25, 0.02, c.spacing, c.fluid.reference_density, q);
    mean_speed = q / kH;
    const auto [lo, hi] = std::minmax_element(samples.begin(), samples.end());
    return *hi - *lo;  // Pa
  };
  double u_reflecting = 0.0, u_open = 0.0;
  const double reflecting = swing(false, u_reflecting), open = swing(true, u_open);
  const double hammer = 1000.0 * 3.0 * 2.0 / 3.0 * kUmax;  // rho0 c U_mean, Pa: the wave's first amplitude
  INFO("mean-pressure swing over 0.6-2 s: " << reflecting << " Pa held at p = 0, " << open << " Pa non-reflecting (rho0 c U = "
                                           << hammer << " Pa); mean speed at x = 0.25 m: " << u_reflecting << ", " << u_open
                                           << " m/s (U_mean " << 2.0 / 3.0 * kUmax << ")");
  // Measured: 94.6 Pa held at p = 0, 3.6 Pa non-reflecting (26 times less).
  CHECK(open < 0.08 * reflecting);
  CHECK(reflecting > 0.1 * hammer);  // the wave is there to be removed
  // Letting the wave out keeps the flow it carries: the flow rate at x = 0.25 m
  // is the inflow's (measured +3.6 % at t = 2 s, still starting up; -5.4 %
  // with the standing wave).
  CHECK(u_open == Approx(2.0 / 3.0 * kUmax).epsilon(0.05));
}

TEST_CASE("Open boundaries with the transport velocity and a non-reflecting outflow do not depend on the thread count",
          "[open][threads]") {
  // The outflow's face speed is a sum over the fluid at the face, and the
  // inlet's clamp edits the correction: both must give the same bits on one
  // thread and on two.
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    CaseConfig c = load_case(coralsph_test::source_path(kChannel));
    c.outflow.non_reflecting = true;
    c.boundary_model.extrapolate_pressure = c.transport_velocity = true;
    SolverState s = make_solver(make_solver_settings(c), build_particles(c));  // at rest: the wave leaves
    REQUIRE_FALSE(advance_to(s, 0.3).failed);
    return s;
  };
  const int threads0 = omp_get_max_threads();
  const SolverState one = run(1), two = run(2);
  omp_set_num_threads(threads0);
  REQUIRE(one.time == two.time);
  CHECK(coralsph_test::first_field_difference(one.particles, two.particles) == "");
}
