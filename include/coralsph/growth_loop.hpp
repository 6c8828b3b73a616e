#pragma once
// The growth cycle around the flow solver (paper Algorithm 1): a flow phase
// runs until the flow is steady (between a minimum and a maximum number of
// steps), then each fluid particle averages its speed over a window, then one
// growth step converts and updates coral; the next flow phase starts from the
// flow field as it is.
#include <cstdint>

#include "coralsph/config.hpp"
#include "coralsph/growth.hpp"
#include "coralsph/solver.hpp"

namespace coralsph {

struct GrowthLoopState {
  std::uint64_t growth_step = 0;        // growth steps done
  bool averaging = false;               // in the speed-averaging window
  bool forced = false;                  // this phase's averaging was forced by max_steps
  std::uint64_t phase_steps = 0;        // time steps of the current flow phase (settling + averaging)
  std::uint64_t averaging_done = 0;     // time steps of the current window
  SteadyStateDetector detector;
  SpeedWindow window;
};

struct GrowthEvent {
  bool growth_step_done = false;
  bool forced = false;                  // the steady state was not reached within max_steps
  std::uint64_t flow_steps = 0;         // time steps of the flow phase that ended
  GrowthStepResult result;
  ColonyMetrics metrics;
};

GrowthRules growth_rules(const GrowthConfig& config);
GrowthLoopState make_growth_loop(const GrowthConfig& config);

// Places the seed colony: the seabed particle nearest to each seed point, and
// the fluid particles of that column up to seed_height above the seabed face,
// become live coral with ER0. Throws CaseError (naming growth.seed_points.N)
// when a seed point is not on the exposed seabed.
void place_colony_seeds(ParticleSet& particles, const CaseConfig& config);

// Mean |v| over the fluid particles inside the box [lo, hi], m/s, in a fixed
// summation order (independent of the thread count).
double mean_fluid_speed(const ParticleSet& particles, const Vec& lo, const Vec& hi);

// The steady-state measure: the mean fluid speed around the colony (its
// bounding box grown by margin, m), or over all fluid when there is no coral.
// A global mean would dilute the colony's wake in a large domain and call the
// flow steady while it is still adjusting to the last growth step.
double colony_flow_speed(const ParticleSet& particles, double margin);

// Call after every flow time step: feeds the steady-state detector, the speed
// average and, when the window is complete, applies one growth step.
GrowthEvent after_flow_step(SolverState& state, GrowthLoopState& loop, const GrowthConfig& config, double spacing);

}  // namespace coralsph
