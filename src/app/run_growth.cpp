// The growth loop's events in a run (run.cpp): break-downs, growth steps,
// their rows in growth.csv and their snapshots.
#include "run_state.hpp"

#include <limits>
#include <string>

namespace coralsph::app_detail {

// Before the time step: the break-down due after this growth step starts.
void start_due_break_down(Run& r) {
  if (!r.growing()) return;
  const CollapseEvent start = start_due_collapse(r.s, r.loop, r.config.growth, r.config.spacing, r.collapse);
  if (start.started) r.log.line(break_down_start_text(r.loop.growth_step, start.release));
}

// After the time step: the growth loop's event. A snapshot ends a break-down
// and follows each growth step (and its row in growth.csv); returns whether
// one was written.
bool growth_loop_event(Run& r) {
  if (!r.growing()) return false;
  const GrowthEvent ev = after_flow_step(r.s, r.loop, r.config.growth, r.config.spacing, r.collapse);
  bool written = false;
  if (ev.collapse.released_again)
    r.log.line(broke_again_text(r.loop.growth_step, r.s.time, ev.collapse.release));
  if (ev.collapse.ended != CollapseEnd::none) {
    r.log.line(break_down_end_text(r.loop.growth_step, r.s.time, ev.collapse));
    write_output(r, true);
    written = true;
  }
  if (ev.growth_step_done) {
    const bool food = r.config.food.enabled;
    const double years = static_cast<double>(r.loop.growth_step) * growth_step_years(r.config);
    const GrowthRow row{r.loop.growth_step, r.s.time, years, ev.metrics, ev.flow_steps, ev.forced, ev.food_captured,
                        food ? static_cast<double>(ev.fed) : std::numeric_limits<double>::quiet_NaN()};
    write_on_root(r, [&] { write_growth_row(r.growth_csv, row); });
    r.log.line(growth_step_text(r.loop.growth_step, r.s.time, ev));
    // On several processes: the slabs and their balance as the colony grows (collective on every rank).
    if (const std::string slabs = processes_text(r); !slabs.empty()) r.log.line("  processes" + slabs.substr(1));
    if (driving_varies(r.config.growth))
      r.log.line("  current until the next growth step: " +
                 std::to_string(driving_factor(r.config.growth, r.loop.growth_step)) + " x the walls' velocity");
    write_output(r);
    written = true;
  }
  return written;
}

}  // namespace coralsph::app_detail
