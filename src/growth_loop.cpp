#include "coralsph/growth_loop.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace coralsph {

GrowthRules growth_rules(const GrowthConfig& c) {
  GrowthRules r;
  r.optimal_speed_band = {c.band_min, c.band_max};
  r.neighbour_radius_ratio = c.neighbour_radius_ratio;
  r.theta = c.theta;
  r.initial_reserves = c.initial_reserves;
  return r;
}

GrowthLoopState make_growth_loop(const GrowthConfig& c) {
  GrowthLoopState s;
  s.detector.tolerance = c.tolerance;
  s.detector.required_checks = c.required_checks;
  return s;
}

void place_colony_seeds(ParticleSet& p, const CaseConfig& c) {
  const GrowthConfig& g = c.growth;
  const double dx = c.spacing;
  for (std::size_t k = 0; k < g.seed_points.size(); ++k) {
    const Vec point = g.seed_points[k];
    if (!seed_on_seabed(p, point, dx, g.neighbour_radius_ratio)) {
      std::ostringstream m;
      m << c.source_path << ": growth.seed_points." << k << ": the seed point (" << point[0] << ", " << point[1]
        << ") is not on the exposed seabed: expected a point within " << g.neighbour_radius_ratio
        << " dx of a wall particle that touches fluid (e.g. on the seabed face)";
      throw CaseError(m.str());
    }
    const std::size_t seed = place_seed(p, point, g.initial_reserves);
    // The seed column: fluid straight above the seed particle, up to seed_height above the face.
    const Vec base = p.position[seed];
    const double face = base[1] + 0.5 * dx;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!is_fluid(p.kind[i])) continue;
      const Vec r = p.position[i];
      if (std::abs(r[0] - base[0]) < 0.5 * dx && r[1] > face && r[1] < face + g.seed_height) {
        p.kind[i] = Kind::live_coral;
        p.energetic_reserves[i] = g.initial_reserves;
        p.velocity[i].setZero();
        p.velocity_previous[i].setZero();
      }
    }
  }
}

double mean_fluid_speed(const ParticleSet& p, const Vec& lo, const Vec& hi) {
  auto counted = [&](std::size_t i) {
    const Vec& r = p.position[i];
    return is_fluid(p.kind[i]) && r[0] >= lo[0] && r[0] <= hi[0] && r[1] >= lo[1] && r[1] <= hi[1];
  };
  const double sum = deterministic_sum(p.size(), [&](std::size_t i) { return counted(i) ? p.velocity[i].norm() : 0.0; });
  const double count = deterministic_sum(p.size(), [&](std::size_t i) { return counted(i) ? 1.0 : 0.0; });
  return count > 0 ? sum / count : 0.0;
}

double colony_flow_speed(const ParticleSet& p, double margin) {
  Vec lo = Vec::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_coral(p.kind[i])) {
      lo = lo.cwiseMin(p.position[i]);
      hi = hi.cwiseMax(p.position[i]);
    }
  if (!(lo[0] <= hi[0])) {  // no coral: the whole flow
    lo = Vec::Constant(-std::numeric_limits<double>::infinity());
    hi = -lo;
  }
  return mean_fluid_speed(p, lo - Vec::Constant(margin), hi + Vec::Constant(margin));
}

GrowthEvent after_flow_step(SolverState& state, GrowthLoopState& loop, const GrowthConfig& c, double spacing) {
  GrowthEvent event;
  ++loop.phase_steps;
  if (!loop.averaging) {
    if (loop.phase_steps % static_cast<std::uint64_t>(c.check_every) == 0) {
      const bool steady = update(loop.detector, colony_flow_speed(state.particles, c.steady_margin));
      if (steady && loop.phase_steps >= static_cast<std::uint64_t>(c.min_steps)) loop.averaging = true;
    }
    if (!loop.averaging && loop.phase_steps >= static_cast<std::uint64_t>(c.max_steps)) {
      loop.averaging = true;
      loop.forced = true;
    }
    return event;
  }
  accumulate_speed(state.particles, loop.window, state.last_dt);
  if (++loop.averaging_done < static_cast<std::uint64_t>(c.averaging_steps)) return event;

  // The window is complete: one growth step (Algorithm 1 lines 7-23).
  finish_speed_average(state.particles, loop.window);
  event.result = apply_growth_step(state.particles, state.grid, spacing, growth_rules(c));
  event.metrics = colony_metrics(state.particles, c.initial_reserves, spacing);
  event.growth_step_done = true;
  event.forced = loop.forced;
  event.flow_steps = loop.phase_steps;
  ++loop.growth_step;
  loop.averaging = false;
  loop.forced = false;
  loop.phase_steps = 0;
  loop.averaging_done = 0;
  reset(loop.detector);
  return event;
}

}  // namespace coralsph
