#pragma once
// The state of a run in progress (run.cpp) and the outputs and log lines it
// writes (run_outputs.cpp).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "coralsph/app/progress.hpp"
#include "coralsph/app/run.hpp"
#include "coralsph/coral/growth_loop.hpp"
#include "coralsph/fluid/forces_on_bodies.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/output/force_table.hpp"
#include "coralsph/output/growth_table.hpp"
#include "coralsph/output/output_dir.hpp"
#include "coralsph/output/snapshots.hpp"

namespace coralsph::app_detail {

// The state before a step that time.end may clip (keep_state_before_end_step, run.cpp).
struct BeforeEndStep {
  bool kept = false;
  SolverState solver;  // its particles, time, step, last dt and open-boundary flux
  GrowthLoopState loop;
  double next_output = 0.0;
};

// A run in progress: what the loop reads and writes. The lock comes first, so
// that it is released last, after every file in dir is closed.
struct Run {
  explicit Run(const RunOptions& o) : options(o) {}
  const RunOptions& options;
  OutputDirLock lock;
  RunLog log;
  CaseConfig config;
  std::string dir;
  bool restarting = false;
  SolverState s;
  GrowthLoopState loop;
  double next_output = 0.0;       // s, when the next scheduled snapshot falls due
  std::vector<XdmfEntry> series;  // the snapshots written, for the XDMF index
  GrowthTable growth_csv;
  ForceTable forces_csv;           // open when output.forces_every is set
  EnergyTable energy_csv;          // open when output.energy_every is set
  std::vector<BodyIds> bodies;     // the obstacles' particle ids
  CollapseContext collapse;
  ProgressLine progress;
  double wall0 = 0.0;             // wall time at the start of the loop, s
  std::uint64_t step0 = 0;        // the step the loop started from
  BeforeEndStep before_end;
  ParticleSet initial;             // a new run's particles, built and checked before the output directory
  bool mach_warned = false;        // run.log has the warning that the fluid outran fluid.reference_speed
  Communicator comm;               // the run's processes: the root writes every file

  bool growing() const { return config.growth.enabled; }
  bool growth_steps_done() const {
    return growing() && loop.growth_step >= static_cast<std::uint64_t>(config.growth.steps);
  }
};

// A snapshot of now, added to the XDMF index. Its phase: "collapse" during a
// break-down and for the snapshot that ends it (ends_collapse), "flow" otherwise.
void write_output(Run& r, bool ends_collapse = false);
// The rows of forces.csv and energy.csv, when due (output.forces_every, output.energy_every).
void write_due_tables(Run& r);
// Before the time step: the break-down due after this growth step starts (run_growth.cpp).
void start_due_break_down(Run& r);
// After the time step: the growth loop's event. A snapshot ends a break-down
// and follows each growth step (and its row in growth.csv); returns whether
// one was written.
bool growth_loop_event(Run& r);
// The exit code of a start phase as every process of the run sees it (run_processes.cpp).
int agreed(const Run& r, int code);
// Runs f (a write) on the root; an IoError there is thrown on every rank.
void write_on_root(const Run& r, const std::function<void()>& f);
// A snapshot of state at path, written by the root, with its particles
// gathered there from every rank of a decomposed run; an IoError is thrown on every rank.
void write_state_snapshot(const Run& r, const std::string& path, const SolverState& state, const SnapshotInfo& info);
// A decomposed run's slabs for the end line: "; N processes: ..." ("" for one process).
std::string processes_text(const Run& r);
// The break-down's context from the particle set as built, which a
// decomposed run's root alone holds: the same on every rank (run_processes.cpp).
CollapseContext shared_collapse_context(const Communicator& comm, const ParticleSet& built);
// The particles of the run, over all its processes.
std::size_t particle_count(const Run& r);
// The part of the run done (growth steps), or -1 for a flow run (measured by time).
double progress_fraction(const Run& r);
// The progress line's growth part: growth step, live ratio and the growth loop's phase.
std::string growth_progress(const Run& r);
void start_progress(Run& r);
// The progress line, when due.
void show_progress(Run& r);

// Before a step that time.end may clip off the path of a longer run
// (end_step_leaves_path, within three steps of time.end): the state before it.
void keep_state_before_end_step(Run& r, double target);
// After the last step, when keep_state_before_end_step kept the state before
// it: that state, beside the last snapshot (before_last_step_path), which a
// restart from that snapshot continues from.
void write_state_before_end(Run& r);

// The growth loop's log lines.
std::string break_down_start_text(std::uint64_t growth_step, const CollapseRelease& release);
std::string broke_again_text(std::uint64_t growth_step, double time, const CollapseRelease& release);
std::string break_down_end_text(std::uint64_t growth_step, double time, const CollapseEvent& e);
std::string growth_step_text(std::uint64_t growth_step, double time, const GrowthEvent& e);
// Real time of one growth step, years: particles.spacing / growth.extension_rate
// (the front advances about one dx per growth step, docs/colony_measures.md).
double growth_step_years(const CaseConfig& config);
// The run.log line that says it.
std::string growth_step_years_text(const CaseConfig& config);

}  // namespace coralsph::app_detail
