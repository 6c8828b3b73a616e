#pragma once
// The growth cycle around the flow solver (paper Algorithm 1): a flow phase
// runs until the flow is steady (between a minimum and a maximum number of
// steps), then each fluid particle averages its speed over a window, then one
// growth step converts and updates coral; the next flow phase starts from the
// flow field as it is. After a growth step listed in growth.collapse comes a
// break-down (paper Section 3.6, coral/collapse.hpp): the moving walls stop, the
// unsupported framework falls and settles, then the walls move again and the
// next flow phase runs at least recovery_steps before it may count as steady.
#include <cstdint>
#include <vector>

#include "coralsph/coral/collapse.hpp"
#include "coralsph/coral/colony.hpp"
#include "coralsph/coral/food.hpp"
#include "coralsph/coral/flow_phase.hpp"
#include "coralsph/coral/growth.hpp"
#include "coralsph/core/vec.hpp"
#include "coralsph/fluid/food_transport.hpp"
#include "coralsph/fluid/solver.hpp"

namespace coralsph {

enum class SpeedWindowSpan : std::uint8_t { steady, whole_interval };

// The growth cycle's settings (growth.* keys; docs/model.md §4, paper
// Sections 2.2-2.3); the member defaults are the schema's.
struct GrowthSettings {
  bool enabled = false;
  int steps = 0;                          // growth steps to run
  GrowthRules rules;                      // of each growth step
  std::vector<Vec> seed_points;           // m, on the seabed face
  double seed_height = 0.0;               // m of live coral above each seed point
  // Steady state: relative change of the mean fluid speed between checks.
  int check_every = 50;                   // steps
  double tolerance = 1e-3;
  double steady_margin = 0.5;             // m around the colony where steadiness is measured
  int required_checks = 3;
  int min_steps = 200;                    // per flow phase, before averaging
  int max_steps = 20000;                  // per flow phase: then averaging is forced
  int spin_up_steps = 0;                  // least steps of the first flow phase (from the initial state)
  int averaging_steps = 200;              // steps of the per-particle speed average
  // What the band test of Algorithm 1 line 9 averages over (growth.speed_window):
  // steady, the averaging window after the steady state; or whole_interval,
  // every flow step since the last growth step (the transient included; the
  // food's window then spans it too).
  SpeedWindowSpan speed_window = SpeedWindowSpan::steady;
  // Real time of one growth step (growth.extension_rate, m/yr): the front
  // advances about one dx per growth step (docs/colony_measures.md), so a
  // step lasts spacing / extension_rate years.
  double extension_rate = 0.026;
  // The current between growth steps (growth.driving_factors): the flow phase
  // before growth step n + 1 drives the moving walls at
  // driving_factors[n mod size] times their prescribed velocity; {1}: steady.
  std::vector<double> driving_factors{1.0};
  std::vector<CollapseSettings> collapses;  // in increasing after_step
};

struct GrowthLoopState {
  std::uint64_t growth_step = 0;        // growth steps done
  bool averaging = false;               // in the speed-averaging window
  bool forced = false;                  // this phase's averaging was forced by max_steps
  std::uint64_t phase_steps = 0;        // time steps of the current flow phase (settling + averaging)
  std::uint64_t averaging_done = 0;     // time steps of the current window
  SteadyStateDetector detector;
  SpeedWindow window;
  bool collapsing = false;              // in a break-down (after growth step growth_step)
  std::uint64_t collapse_steps = 0;     // time steps of the current break-down
  std::uint64_t recovery_steps = 0;     // least steps of the current flow phase (the first, or after a break-down)
  std::uint64_t last_collapse = 0;      // growth step after which the last break-down ended (0: none)
  double collapse_height_mark = 0.0;    // sum of coral heights at the last release, m
  std::uint64_t collapse_released = 0;  // particles of the last release
  std::uint64_t collapse_rounds = 0;    // rounds of breaking again after landing (step 5 in coral/collapse.hpp)
};

// The factor of the moving walls' velocity in the flow phase after
// `growth_step` growth steps (GrowthSettings::driving_factors).
double driving_factor(const GrowthSettings& settings, std::uint64_t growth_step);
// Whether the current varies between growth steps (driving_factors is not {1}).
bool driving_varies(const GrowthSettings& settings);

// What a break-down, or a current that varies between growth steps, needs of
// the initial particle set, by particle id.
struct CollapseContext {
  std::vector<std::uint8_t> anchored_by_id;  // built as a wall particle: coral there is seabed
  std::vector<Vec> wall_velocity_by_id;      // prescribed velocity of the moving walls, m/s
};
// From the particle set as built (before the seeds are placed).
CollapseContext make_collapse_context(const ParticleSet& initial);

enum class CollapseEnd { none, settled, max_steps };

// What happened in one call of after_flow_step about a break-down.
struct CollapseEvent {
  bool started = false;
  bool released_again = false;  // the landed framework broke again
  CollapseRelease release;      // when started or released again
  CollapseEnd ended = CollapseEnd::none;
  std::uint64_t steps = 0;      // time steps of the break-down, when ended
  std::size_t fixed_falling = 0;  // rubble still falling when max_steps ended it
};

struct GrowthEvent {
  bool growth_step_done = false;
  bool forced = false;                  // the steady state was not reached within max_steps
  std::uint64_t flow_steps = 0;         // time steps of the flow phase that ended
  GrowthStepResult result;
  ColonyMetrics metrics;
  // Food captured over the window by the coral live before the step, m^2
  // (NaN without food), and how many of them were fed (E demand at least).
  double food_captured = 0.0;
  std::size_t fed = 0;
  CollapseEvent collapse;
};

// The food part of the growth rules for a window of `window` s:
// demand = C_g k dx T (coral/growth.hpp, FoodLimit).
FoodLimit food_limit(const FoodSettings& food, double spacing, double window);
// The break-down after growth step `step`, or nullptr.
const CollapseSettings* collapse_after(const GrowthSettings& settings, std::uint64_t step);
GrowthLoopState make_growth_loop(const GrowthSettings& settings);

// Mean |v| over the fluid particles inside the box [lo, hi], m/s, in a fixed
// summation order (independent of the thread count).
double mean_fluid_speed(const ParticleSet& particles, const Vec& lo, const Vec& hi);

// The steady-state measure: the mean fluid speed around the colony (its
// bounding box grown by margin, m), or over all fluid when there is no coral.
// A global mean would dilute the colony's wake in a large domain and call the
// flow steady while it is still adjusting to the last growth step.
double colony_flow_speed(const ParticleSet& particles, double margin);

// When the current varies: sets the moving walls to
// driving_factor(settings, loop.growth_step) times their prescribed velocity
// and scales the fluid's velocity by that factor over `from`, the factor the
// flow was driven at (1 at the start of a new run, the same at a restart).
void apply_driving_factor(SolverState& state, const GrowthLoopState& loop, const GrowthSettings& settings,
                          const CollapseContext& walls, double from);

// Call before every time step: after a growth step listed in growth.collapse
// (and its snapshot), starts the break-down: releases the unsupported
// framework and stops the moving walls. Returns started = false otherwise.
CollapseEvent start_due_collapse(SolverState& state, GrowthLoopState& loop, const GrowthSettings& settings,
                                 double spacing, const CollapseContext& collapse);

// Call after every time step: feeds the steady-state detector, the speed
// average and, when the window is complete, applies one growth step; while a
// break-down runs, moves the rubble instead and ends it by the settling test
// (nothing falls any more) or by max_steps (then the rubble is fixed where it
// is), and puts the moving walls back to their velocity.
GrowthEvent after_flow_step(SolverState& state, GrowthLoopState& loop, const GrowthSettings& settings, double spacing,
                            const CollapseContext& collapse);

}  // namespace coralsph
