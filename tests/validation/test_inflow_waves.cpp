// A non-reflecting inflow (geometry.inflow.non_reflecting): a plane sound
// pulse that reaches the inlet leaves through it, where the inflow that
// imposes its profile sends it back into the channel.
#include <catch2/catch.hpp>
#include <cmath>

#include "coralsph/config/case_config.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
// The open channel (L = 0.4 m, c = 3 m/s, a non-reflecting outflow) started
// on its parabolic profile, with a pressure pulse of amplitude `pulse` (Pa)
// across it at x = 0.2 m (the fluid's density raised by pulse / c^2, a
// Gaussian of 0.02 m); at time t, the fluid's mean pressure (Pa).
double mean_pressure_at(bool non_reflecting_inflow, double pulse, double t) {
  CaseConfig c = load_case(coralsph_test::source_path("tests/data/open_channel.yaml"));
  c.outflow.non_reflecting = true;
  c.inflow.non_reflecting = non_reflecting_inflow;
  ParticleSet p = build_particles(c);
  const double height = 0.1, u_max = 0.15, c0 = 3.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i])) continue;
    const Vec r = p.position[i];
    p.velocity[i] = p.velocity_previous[i] = Vec(4.0 * u_max * r[1] * (height - r[1]) / (height * height), 0.0);
    const double bump = pulse / (c0 * c0) * std::exp(-std::pow((r[0] - 0.2) / 0.02, 2));
    p.density[i] = p.density_previous[i] = p.density[i] + bump;
  }
  SolverState s = make_solver(make_solver_settings(c), std::move(p));
  REQUIRE_FALSE(advance_to(s, t).failed);
  double sum = 0.0, count = 0.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    if (is_fluid(s.particles.kind[i])) sum += s.particles.pressure[i], count += 1.0;
  return sum / count;
}
}  // namespace

TEST_CASE("A non-reflecting inflow lets a sound pulse leave upstream", "[open][validation]") {
  // The pulse splits into halves running up and down the channel at c; by
  // t = 0.1 s the downstream half has left through the outflow (0.2 m at
  // 3 m/s: 0.067 s) and the upstream one has reached the inlet, where the
  // imposed profile reflects it back in. The pulse's share of the mean
  // pressure, against the same channel without it, is what is left inside.
  const double pulse = 20.0, t = 0.1;  // Pa, s
  const double reflected = mean_pressure_at(false, pulse, t) - mean_pressure_at(false, 0.0, t);
  const double left = mean_pressure_at(true, pulse, t) - mean_pressure_at(true, 0.0, t);
  // Half the pulse's area over the channel: 10 Pa * sqrt(pi) 0.02 m / 0.4 m.
  const double half = 0.5 * pulse * std::sqrt(M_PI) * 0.02 / 0.4;
  INFO("the pulse's mean pressure left at t = " << t << " s: " << reflected << " Pa with the profile imposed, "
                                                << left << " Pa non-reflecting (half the pulse: " << half << " Pa)");
  CHECK(std::abs(reflected) > 0.5 * half);  // the reflected half is there to be removed
  CHECK(std::abs(left) < 0.2 * std::abs(reflected));
}

TEST_CASE("A run with a non-reflecting inflow restarted mid-way equals the straight run bitwise", "[open][restart]") {
  // The inflow's p_mean is restart state (open_inflow_mean_pressure).
  CHECK(coralsph_test::restart_difference("tests/data/open_channel.yaml",
                                          {{"time.end", "0.6"},
                                           {"output.every", "0.2"},
                                           {"geometry.inflow.non_reflecting", "true"},
                                           {"geometry.inflow.relaxation_time", "0.2"},
                                           {"geometry.outflow.non_reflecting", "true"}},
                                          "0.4", "inflow_waves") == "");
}
