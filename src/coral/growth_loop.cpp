#include "coralsph/coral/growth_loop.hpp"

#include <cmath>
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <sstream>

namespace coralsph {

// A coral particle's exposed surface: dx per unit depth in 2D, dx^2 in 3D
// (the food's units: m^2 per unit depth, m^3).
double exposed_surface(double spacing) { return std::pow(spacing, kDimension - 1); }

FoodLimit food_limit(const FoodSettings& food, double spacing, double window) {
  FoodLimit f;
  f.enabled = food.enabled;
  f.growth_threshold = food.growth_threshold;
  f.demand = food.growth_threshold * food.uptake_rate * exposed_surface(spacing) * window;  // C_g k dx T
  return f;
}

FoodUptake food_uptake(const SolverState& state, const GrowthSettings& c, double spacing) {
  FoodUptake u;
  u.uptake_rate = state.settings.food.uptake_rate;
  u.spacing = exposed_surface(spacing);
  u.radius = c.rules.neighbour_radius_ratio * spacing;  // the growth cut-off (Algorithm 1 line 8)
  u.reference_density = state.settings.fluid.reference_density;
  return u;
}

const CollapseSettings* collapse_after(const GrowthSettings& c, std::uint64_t step) {
  for (const CollapseSettings& k : c.collapses)
    if (static_cast<std::uint64_t>(k.after_step) == step) return &k;
  return nullptr;
}

CollapseContext make_collapse_context(const ParticleSet& p) {
  CollapseContext c;
  c.anchored_by_id.assign(p.size(), 0);
  c.wall_velocity_by_id.assign(p.size(), Vec::Zero());
  for (std::size_t i = 0; i < p.size(); ++i) {
    c.anchored_by_id[p.id[i]] = p.kind[i] == Kind::wall;
    if (p.kind[i] == Kind::moving_wall) c.wall_velocity_by_id[p.id[i]] = p.velocity[i];
  }
  return c;
}

namespace {

// Moving walls at rest (factor 0, during a break-down) or at factor times
// their prescribed velocity.
void set_moving_walls(ParticleSet& p, const CollapseContext& ctx, double factor) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::moving_wall) {
      p.velocity[i] = factor != 0.0 ? Vec(factor * ctx.wall_velocity_by_id.at(p.id[i])) : Vec::Zero();
      p.velocity_previous[i] = p.velocity[i];
    }
}

CollapseRelease release_framework(SolverState& state, const CollapseSettings& k, double spacing,
                                  const CollapseContext& ctx) {
  ParticleSet& p = state.particles;
  std::vector<std::uint8_t> anchored(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) anchored[i] = ctx.anchored_by_id.at(p.id[i]);
  return release_unsupported_framework(p, anchored, state.settings.domain, spacing, k, state.last_dt);
}

// What the live coral captured over the window, and how many were fed, before
// the growth step (sums over every rank, as one process sums them).
void record_feeding(const SolverState& s, const GrowthRules& rules, const FoodLimit& food, GrowthEvent& event) {
  const ParticleSet& p = s.particles;
  std::vector<double> captured(p.size(), 0.0);
  std::vector<std::uint64_t> fed{0};
  for (const auto& [begin, end] : owned_runs(s.slabs, p, s.grid))
    for (std::size_t i = begin; i < end; ++i)
      if (p.kind[i] == Kind::live_coral) {
        captured[i] = p.food_captured[i];
        if (captured_enough_food(p.food_captured[i], rules, food)) ++fed[0];
      }
  sum_over_ranks(s.slabs.comm, fed);
  event.food_captured = deterministic_sum_owned(s.slabs, p, s.grid, captured);
  event.fed = fed[0];
}

// Sum of the coral particles' heights, m: what a break-down lowers.
double coral_height_sum(const ParticleSet& p) {
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_coral(p.kind[i])) sum += p.position[i][kUp];
  return sum;
}

CollapseEvent start_collapse(SolverState& state, GrowthLoopState& loop, const CollapseSettings& k, double spacing,
                             const CollapseContext& ctx) {
  CollapseEvent e;
  e.started = true;
  loop.collapsing = true;
  loop.collapse_steps = 0;
  loop.collapse_rounds = 0;
  loop.collapse_height_mark = coral_height_sum(state.particles);
  e.release = release_framework(state, k, spacing, ctx);
  loop.collapse_released = e.release.released;
  return e;
}

CollapseEvent collapse_step(SolverState& state, GrowthLoopState& loop, const CollapseSettings& k, double spacing,
                            const CollapseContext& ctx) {
  CollapseEvent e;
  ParticleSet& p = state.particles;
  const SettleStepResult r = settle_step(p, state.settings.domain, spacing, k, state.last_dt);
  ++loop.collapse_steps;
  if (r.falling == 0) {
    // Landed framework may be overloaded again (a canopy on a few broken
    // branches): it breaks down again, as long as that lowers the colony
    // (by a tenth of dx per released particle at least; rubble jammed where
    // it lies would otherwise break and "fall" without moving, for ever).
    const double heights = coral_height_sum(p);
    if (loop.collapse_rounds < static_cast<std::uint64_t>(k.rounds) &&
        loop.collapse_height_mark - heights >= 0.1 * spacing * loop.collapse_released) {
      ++loop.collapse_rounds;
      e.release = release_framework(state, k, spacing, ctx);
      e.released_again = e.release.released > 0;
      loop.collapse_height_mark = heights;
      loop.collapse_released = e.release.released;
    }
    if (!e.released_again) e.ended = CollapseEnd::settled;
  } else if (loop.collapse_steps >= static_cast<std::uint64_t>(k.max_steps)) {
    e.ended = CollapseEnd::max_steps;
    e.fixed_falling = stop_falling(p);
  }
  if (e.ended == CollapseEnd::none) return e;
  e.steps = loop.collapse_steps;
  loop.collapsing = false;
  loop.last_collapse = loop.growth_step;
  loop.collapse_steps = 0;
  loop.recovery_steps = static_cast<std::uint64_t>(k.recovery_steps);
  loop.phase_steps = 0;
  reset(loop.detector);
  return e;
}

// One flow step of the averaging window: speed (and food) sums; first: the
// window's first step, where the captured food starts from zero.
void accumulate_window(SolverState& state, GrowthLoopState& loop, bool food, bool first) {
  if (food && first) start_food_window(state.particles);
  accumulate_speed(state.particles, loop.window, state.last_dt);
  if (food) accumulate_food(state.particles, state.last_dt);
}

}  // namespace

double driving_factor(const GrowthSettings& c, std::uint64_t growth_step) {
  return c.driving_factors[growth_step % c.driving_factors.size()];
}

bool driving_varies(const GrowthSettings& c) {
  return !(c.driving_factors.size() == 1 && c.driving_factors[0] == 1.0);
}

void apply_driving_factor(SolverState& state, const GrowthLoopState& loop, const GrowthSettings& c,
                          const CollapseContext& walls, double from) {
  if (!driving_varies(c) || loop.collapsing) return;
  const double to = driving_factor(c, loop.growth_step);
  set_moving_walls(state.particles, walls, to);
  if (to == from) return;
  // The current changes slowly against the flow's settling time (a tide against
  // seconds of settling), so the flow starts from the last one scaled: at the
  // colony's Reynolds numbers (about 15) that is close to the new steady state.
  ParticleSet& p = state.particles;
  const double ratio = to / from;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_fluid(p.kind[i])) {
      p.velocity[i] *= ratio;
      p.velocity_previous[i] *= ratio;
    }
}

GrowthLoopState make_growth_loop(const GrowthSettings& c) {
  GrowthLoopState s;
  s.detector.tolerance = c.tolerance;
  s.detector.required_checks = c.required_checks;
  // The first flow phase develops the flow from its initial state: it runs at
  // least spin_up_steps, as a phase after a break-down its recovery_steps.
  s.recovery_steps = static_cast<std::uint64_t>(c.spin_up_steps);
  return s;
}

namespace {
// Fluid particle i lies in the box lo..hi.
bool fluid_in_box(const ParticleSet& p, std::size_t i, const Vec& lo, const Vec& hi) {
  const Vec& r = p.position[i];
  if (!is_fluid(p.kind[i])) return false;
  for (int d = 0; d < kDimension; ++d)
    if (!(r[d] >= lo[d] && r[d] <= hi[d])) return false;
  return true;
}

// The box of the coral of particles [begin, end) (infinite where there is none).
std::pair<Vec, Vec> coral_box(const ParticleSet& p, std::size_t begin, std::size_t end) {
  Vec lo = Vec::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = begin; i < end; ++i)
    if (is_coral(p.kind[i])) {
      lo = lo.cwiseMin(p.position[i]);
      hi = hi.cwiseMax(p.position[i]);
    }
  return {lo, hi};
}

// The box around the colony where colony_flow_speed averages.
std::pair<Vec, Vec> colony_margin_box(Vec lo, Vec hi, double margin) {
  if (!(lo[0] <= hi[0])) {  // no coral: the whole flow
    lo = Vec::Constant(-std::numeric_limits<double>::infinity());
    hi = -lo;
  }
  return {lo - Vec::Constant(margin), hi + Vec::Constant(margin)};
}

// The box of the coral of every rank's owned particles (exact reductions).
std::pair<Vec, Vec> colony_box(const SolverState& s) {
  const auto runs = owned_runs(s.slabs, s.particles, s.grid);
  auto [lo, hi] = coral_box(s.particles, runs.front().first, runs.back().second);
  for (int d = 0; d < kDimension; ++d) {
    lo[d] = -max_over_ranks(s.slabs.comm, -lo[d]);
    hi[d] = max_over_ranks(s.slabs.comm, hi[d]);
  }
  return {lo, hi};
}
}  // namespace

double mean_fluid_speed(const ParticleSet& p, const Vec& lo, const Vec& hi) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < p.size(); ++i) count += fluid_in_box(p, i, lo, hi) ? 1 : 0;
  const double sum =
      deterministic_sum(p.size(), [&](std::size_t i) { return fluid_in_box(p, i, lo, hi) ? p.velocity[i].norm() : 0.0; });
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

double colony_flow_speed(const ParticleSet& p, double margin) {
  auto [lo, hi] = coral_box(p, 0, p.size());
  const auto [box_lo, box_hi] = colony_margin_box(lo, hi, margin);
  return mean_fluid_speed(p, box_lo, box_hi);
}

namespace {

// colony_flow_speed over the whole set (of every rank of a decomposed run):
// the owned fluid's speeds in the box, summed as one process sums them.
double flow_speed_near_colony(const SolverState& s, double margin) {
  if (!s.slabs.active()) return colony_flow_speed(s.particles, margin);
  const auto [lo, hi] = colony_box(s);
  const auto [box_lo, box_hi] = colony_margin_box(lo, hi, margin);
  const ParticleSet& p = s.particles;
  std::vector<double> speed(p.size(), 0.0);
  std::vector<std::uint64_t> count{0};
  for (const auto& [begin, end] : owned_runs(s.slabs, p, s.grid))
    for (std::size_t i = begin; i < end; ++i)
      if (fluid_in_box(p, i, box_lo, box_hi)) {
        speed[i] = p.velocity[i].norm();
        ++count[0];
      }
  sum_over_ranks(s.slabs.comm, count);
  const double sum = deterministic_sum_owned(s.slabs, p, s.grid, speed);
  return count[0] > 0 ? sum / static_cast<double>(count[0]) : 0.0;
}

// How far beyond the colony's box a growth step or a break-down reads and
// changes particles, m: a growth step the new coral's reserve neighbours
// (Algorithm 1 lines 7-18: both cut-offs), a settling step the water and
// solids around the rubble (collapse_settle.cpp's rubble_grid: two contact
// distances and its 1.25 dx reach), a release the bonds to the seabed.
double colony_reach(const GrowthSettings& c, double spacing) {
  double contact = 0.0;
  for (const CollapseSettings& k : c.collapses) contact = std::max(contact, k.contact_ratio);
  const double growth = c.rules.neighbour_radius_ratio + c.rules.reserve_radius_ratio;
  return (std::max(growth, 2.0 * contact + 1.25) + 2.0) * spacing;
}

// f(state) on the particles within reach of the colony. One process: its
// state. A decomposed run: the owned particles of every rank within reach
// of the colony's box (the whole of a periodic axis that the grown box
// crosses), gathered on every rank in one process's order, then their new
// values taken back by their owners and their halo copies.
template <class F>
auto on_colony_region(SolverState& state, double reach, F&& f) {
  if (!state.slabs.active()) return f(state);
  const auto [colony_lo, colony_hi] = colony_box(state);
  auto [lo, hi] = colony_margin_box(colony_lo, colony_hi, reach);
  const Domain& domain = state.settings.domain;
  for (int d = 0; d < kDimension; ++d)
    if (domain.periodic[d] && (lo[d] < domain.min[d] || hi[d] > domain.max[d])) {
      lo[d] = -std::numeric_limits<double>::infinity();
      hi[d] = std::numeric_limits<double>::infinity();
    }
  const ParticleSet& p = state.particles;
  std::vector<std::uint8_t> keep(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    keep[i] = (p.position[i].array() >= lo.array()).all() && (p.position[i].array() <= hi.array()).all();
  SolverState region = gathered_state(state, &keep);
  state.slabs.colony_gathered = region.particles.size();
  auto result = f(region);
  take_back_owned(state, region.particles);
  return result;
}

// One step of the settling part of a flow phase: the steady-state test, and
// the start of the averaging window when it passes or max_steps is reached.
void settling_step(SolverState& state, GrowthLoopState& loop, const GrowthSettings& c) {
  // After a break-down the flow restarts from a stopped lid, and the first
  // phase from the initial state: the phase lasts at least recovery_steps
  // (spin_up_steps for the first), and at most that plus max_steps.
  const std::uint64_t min_steps = std::max<std::uint64_t>(c.min_steps, loop.recovery_steps);
  const std::uint64_t max_steps = loop.recovery_steps + static_cast<std::uint64_t>(c.max_steps);
  if (loop.phase_steps % static_cast<std::uint64_t>(c.check_every) == 0) {
    const bool steady = update(loop.detector, flow_speed_near_colony(state, c.steady_margin));
    if (steady && loop.phase_steps >= min_steps) loop.averaging = true;
  }
  if (!loop.averaging && loop.phase_steps >= max_steps) {
    loop.averaging = true;
    loop.forced = true;
  }
}

// The window is complete: one growth step (Algorithm 1 lines 7-23), and the
// loop set for the next flow phase.
void growth_step(SolverState& state, GrowthLoopState& loop, const GrowthSettings& c, double spacing,
                 const CollapseContext& ctx, GrowthEvent& event) {
  const bool food = state.settings.food.enabled;
  const FoodLimit limit = food_limit(state.settings.food, spacing, loop.window.duration);
  if (food) finish_food_average(state.particles, loop.window.duration);
  finish_speed_average(state.particles, loop.window);
  if (food) record_feeding(state, c.rules, limit, event);
  else event.food_captured = std::numeric_limits<double>::quiet_NaN();
  refresh_grid(state);
  on_colony_region(state, colony_reach(c, spacing), [&](SolverState& s) {
    event.result = apply_growth_step(s.particles, s.grid, spacing, s.settings.kernel, c.rules, limit);
    event.metrics = colony_metrics(s.particles, c.rules.initial_reserves, spacing);
    return 0;
  });
  event.growth_step_done = true;
  event.forced = loop.forced;
  event.flow_steps = loop.phase_steps;
  ++loop.growth_step;
  loop.averaging = false;
  loop.forced = false;
  loop.phase_steps = 0;
  loop.averaging_done = 0;
  loop.recovery_steps = 0;
  reset(loop.detector);
  // The next interval's current (a break-down due now stops the walls first
  // and restarts them at this factor).
  apply_driving_factor(state, loop, c, ctx, driving_factor(c, loop.growth_step - 1));
}

}  // namespace

GrowthEvent after_flow_step(SolverState& state, GrowthLoopState& loop, const GrowthSettings& c, double spacing,
                            const CollapseContext& ctx) {
  GrowthEvent event;
  if (loop.collapsing) {
    const CollapseSettings* k = collapse_after(c, loop.growth_step);
    if (k == nullptr) throw std::logic_error("collapse state without a break-down after this growth step");
    const double driving = driving_factor(c, loop.growth_step);
    event.collapse = on_colony_region(state, colony_reach(c, spacing),
                                      [&](SolverState& s) { return collapse_step(s, loop, *k, spacing, ctx); });
    if (event.collapse.ended != CollapseEnd::none) set_moving_walls(state.particles, ctx, driving);
    return event;
  }
  ++loop.phase_steps;
  const bool food = state.settings.food.enabled;
  if (food) {
    refresh_grid(state);  // the open faces may have changed the set since the step's grid
    take_up_food(state.particles, state.grid, food_uptake(state, c, spacing), state.last_dt, &state.slabs);
  }
  const bool whole = c.speed_window == SpeedWindowSpan::whole_interval;
  if (whole) accumulate_window(state, loop, food, loop.phase_steps == 1);
  if (!loop.averaging) {
    settling_step(state, loop, c);
    if (loop.averaging && food && !whole) start_food_window(state.particles);
    return event;
  }
  if (!whole) accumulate_window(state, loop, food, false);
  if (++loop.averaging_done < static_cast<std::uint64_t>(c.averaging_steps)) return event;
  growth_step(state, loop, c, spacing, ctx, event);
  return event;
}

CollapseEvent start_due_collapse(SolverState& state, GrowthLoopState& loop, const GrowthSettings& c, double spacing,
                                 const CollapseContext& ctx) {
  const CollapseSettings* k = collapse_after(c, loop.growth_step);
  if (loop.collapsing || k == nullptr || loop.last_collapse == loop.growth_step) return {};
  const CollapseEvent e = on_colony_region(state, colony_reach(c, spacing),
                                           [&](SolverState& s) { return start_collapse(s, loop, *k, spacing, ctx); });
  set_moving_walls(state.particles, ctx, 0.0);
  return e;
}

}  // namespace coralsph
