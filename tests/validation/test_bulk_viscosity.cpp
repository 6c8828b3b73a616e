// The bulk viscosity (numerics.bulk_viscosity): the pressure gains
// nu_b d rho / dt, -rho nu_b div v, so that a standing sound wave decays at
// nu_b k^2 / 2 on top of what damps it without, and a divergence-free flow
// is left alone.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "coralsph/config/case_config.hpp"
#include "coralsph/fluid/density_and_pressure.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
// A periodic box of water, 0.4 m x 0.08 m at dx = 0.01 m, c = 10 m/s, no
// shifting or density smoothing (which damp the wave as well).
const char* kBox = R"(name: bulk_box
particles: {spacing: 0.01, smoothing_ratio: 1.3}
domain: {min: [0.0, 0.0], max: [0.4, 0.08], periodic: [true, true]}
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [0.4, 0.08]}
fluid: {density: 1000.0, viscosity: 1.0e-3, reference_speed: 1.0, sound_speed: 10.0}
numerics:
  shifting: {coefficient: 0}
  density_smoothing: {coefficient: 0}
time: {end: 0.2}
output: {every: 0.2}
)";

constexpr double kLength = 0.4, kRho0 = 1000.0;

// The amplitude of rho - rho0 on cos(k x), kg/m^3.
double mode_amplitude(const ParticleSet& p, double k) {
  double on = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double c = std::cos(k * p.position[i][0]);
    on += (p.density[i] - kRho0) * c;
    norm += c * c;
  }
  return on / norm;
}

// The standing wave rho0 (1 + 1e-4 cos k x), at rest, over `periods` of
// 2 pi / (c k): the decay rate of its amplitude's peaks, 1/s (a least-squares
// fit of log |peak| against time), with the bulk viscosity beta.
double decay_rate(double beta, int periods) {
  CaseConfig c = parse_case(kBox, "bulk_box.yaml", {{"numerics.bulk_viscosity.coefficient", std::to_string(beta)}});
  ParticleSet p = build_particles(c);
  const double k = 2.0 * M_PI / kLength;
  for (std::size_t i = 0; i < p.size(); ++i)
    p.density[i] = p.density_previous[i] = kRho0 * (1.0 + 1e-4 * std::cos(k * p.position[i][0]));
  SolverState s = make_solver(make_solver_settings(c), std::move(p));
  const double end = periods * 2.0 * M_PI / (10.0 * k);
  std::vector<double> t, a;
  while (s.time < end) {
    REQUIRE_FALSE(advance_step(s, end - s.time).failed);
    t.push_back(s.time);
    a.push_back(std::abs(mode_amplitude(s.particles, k)));
  }
  double st = 0, sy = 0, stt = 0, sty = 0, n = 0;
  for (std::size_t j = 1; j + 1 < a.size(); ++j) {
    if (!(a[j] > a[j - 1] && a[j] >= a[j + 1])) continue;  // a peak of |amplitude|, every half period
    const double y = std::log(a[j]);
    st += t[j], sy += y, stt += t[j] * t[j], sty += t[j] * y, n += 1;
  }
  REQUIRE(n >= 2 * periods - 1);
  return -(n * sty - st * sy) / (n * stt - st * st);
}
}  // namespace

TEST_CASE("The bulk viscosity damps a standing sound wave at nu_b k^2 / 2", "[physics][bulk_viscosity]") {
  const double k = 2.0 * M_PI / kLength, h = 0.013, c = 10.0;
  const double without = decay_rate(0.0, 3);
  for (double beta : {0.5, 1.0}) {
    const double nu_b = beta * h * c;  // m^2/s
    const double expected = 0.5 * nu_b * k * k;
    const double extra = decay_rate(beta, 3) - without;
    INFO("beta " << beta << ": decay " << extra << " 1/s beyond the " << without << " 1/s without; nu_b k^2 / 2 = "
                 << expected << " 1/s");
    CHECK(extra == Approx(expected).epsilon(0.08));
  }
}

TEST_CASE("A run with a bulk viscosity restarted mid-way equals the straight run bitwise", "[physics][bulk_viscosity][restart]") {
  // The pressure reads the step before's d rho / dt: restart state (ParticleSet::density_rate).
  CHECK(coralsph_test::restart_difference("tests/data/open_channel.yaml",
                                          {{"time.end", "0.3"},
                                           {"output.every", "0.1"},
                                           {"numerics.bulk_viscosity.coefficient", "1"}},
                                          "0.2", "bulk_viscosity") == "");
}

TEST_CASE("The bulk viscous pressure is the fluid's alone", "[physics][bulk_viscosity]") {
  // A particle that a growth step made coral still holds its last rate as fluid.
  ParticleSet p;
  p.push_back(Vec::Zero(), Vec::Zero(), 1001.0, 1.0, Kind::fluid);
  p.push_back(Vec::Constant(1.0), Vec::Zero(), 1001.0, 1.0, Kind::live_coral);
  p.density_rate = {5.0, 5.0};  // kg/m^3/s
  FluidProperties f;
  f.reference_density = kRho0;
  f.sound_speed = 10.0;
  update_pressure(p, f, 0.1);
  const double eos = f.pressure(1001.0);  // Pa
  CHECK(p.pressure[0] == Approx(eos + 0.1 * 5.0).epsilon(1e-12));
  CHECK(p.pressure[1] == Approx(eos).epsilon(1e-12));
  update_pressure(p, f);  // off: the equation of state alone
  CHECK(p.pressure[0] == Approx(eos).epsilon(1e-12));
}
