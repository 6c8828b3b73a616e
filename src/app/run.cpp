#include "coralsph/app/run.hpp"

#include "run_common.hpp"
#include "run_state.hpp"

#include <limits>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <new>
#include <sstream>
#include <stdexcept>

#include "coralsph/fluid/forces_on_bodies.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/output/force_table.hpp"
#include "coralsph/coral/growth_loop.hpp"
#include "coralsph/output/growth_table.hpp"
#include "coralsph/setup/initial_flow.hpp"
#include "coralsph/output/snapshots.hpp"
#include "coralsph/setup/geometry_check.hpp"
#include "coralsph/setup/memory_estimate.hpp"
#include "coralsph/output/output_dir.hpp"
#include "coralsph/app/progress.hpp"
#include "coralsph/setup/restart.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/solver_setup.hpp"

namespace coralsph {

namespace fs = std::filesystem;

using app_detail::BeforeEndStep;
using app_detail::break_down_end_text;
using app_detail::break_down_start_text;
using app_detail::broke_again_text;
using app_detail::growth_progress;
using app_detail::growth_step_text;
using app_detail::growth_step_years;
using app_detail::growth_step_years_text;
using app_detail::particle_counts_text;
using app_detail::shared_collapse_context;
using app_detail::print_error;
using app_detail::progress_fraction;
using app_detail::Run;
using app_detail::set_threads;
using app_detail::show_progress;
using app_detail::start_progress;
using app_detail::write_due_tables;
using app_detail::write_output;
using app_detail::keep_state_before_end_step;
using app_detail::write_state_before_end;

namespace {

// Set by SIGINT/SIGTERM; the run loop finishes its step, writes a snapshot and stops.
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int signal) { stop_signal = signal; }

// While it lives, SIGINT and SIGTERM set stop_signal; then the previous handlers come back.
struct StopSignals {
  using Handler = void (*)(int);
  Handler previous_int, previous_term;
  StopSignals() {
    stop_signal = 0;
    previous_int = std::signal(SIGINT, on_stop_signal);
    previous_term = std::signal(SIGTERM, on_stop_signal);
  }
  ~StopSignals() {
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

// ---- Starting: the case, the output directory, the initial state.

// The case with its overrides; refused (exit 2) when it is invalid or, before
// any allocation and before the output directory is touched, when it is too
// large for this machine (refused at once, not killed later).
int load_run_case(const RunOptions& o, CaseConfig& config) {
  try {
    config = load_case(o.case_path, o.overrides);
  } catch (const CaseError& e) {
    return print_error(exit_bad_input, e.what());
  }
  const MemoryEstimate need = estimate_memory(config);
  // The index types hold a run of at most kMaxParticles: no option overrides that.
  const std::string beyond_index = index_limit_refusal(config, need);
  if (!beyond_index.empty()) return print_error(exit_bad_input, beyond_index);
  const std::string too_large =
      o.ignore_memory_limit ? "" : memory_refusal(config, need, available_memory_bytes(), processes_on_this_machine());
  if (!too_large.empty()) return print_error(exit_bad_input, too_large);
  return exit_ok;
}

// First of all the lock: another live run in dir must lose nothing to this
// one. A new run refuses a directory that holds a run unless --overwrite,
// which clears it. Then snapshots/ and run.log.
int open_output(Run& r) {
  if (!r.comm.root()) return exit_ok;  // the root writes every file of a decomposed run
  try {
    r.lock = lock_output_dir(r.dir);
    if (!r.restarting && holds_a_run(r.dir)) {
      if (!r.options.overwrite)
        throw IoError(r.dir +
                      " already holds a run: continue it with --restart latest, or replace it with --overwrite");
      clear_run(r.dir);
    }
    prepare_output_dir(r.dir);
    r.log = open_run_log(r.dir);
  } catch (const IoError& e) {
    return print_error(exit_output_error, e.what());
  }
  return exit_ok;
}

// The fluid's initial velocity and density from geometry.initial_flow's
// snapshot. Throws CaseError when the snapshot leaves fluid uncovered.
void map_flow_from_snapshot(Run& r, const SolverSettings& settings, ParticleSet& initial) {
  const std::string& path = r.config.initial_flow;
  MappedFlowSource source;
  try {
    source = read_mapped_flow_source(path);
  } catch (const IoError& e) {
    throw CaseError(r.config.source_path + ": geometry.initial_flow: expected a coralsph snapshot: " + e.what());
  }
  const std::size_t uncovered = map_initial_flow(source, settings.domain, initial);
  if (uncovered > 0)
    throw CaseError(r.config.source_path + ": geometry.initial_flow: " + path + " has no fluid particle within 2h of " +
                    std::to_string(uncovered) + " of this case's fluid particles: expected a snapshot of a run of " +
                    "this geometry");
  r.log.line("initial flow interpolated from " + path + " (" + std::to_string(source.particles.size()) +
             " particles, h = " + std::to_string(source.smoothing_length) + " m)");
}

// A growth run with gravity break-downs or a varying current: it needs the
// particle set as built (the anchors, the walls' prescribed velocity).
bool needs_wall_context(const Run& r) {
  return r.growing() && (!r.config.growth.collapses.empty() || driving_varies(r.config.growth));
}

// The initial flow and the colony's seeds, on the set as built (the root's
// alone in a decomposed run); a refusal reaches every rank.
void prepare_initial(Run& r, const SolverSettings& settings, ParticleSet& initial) {
  std::string refusal;
  if (r.comm.root()) try {
      if (!r.config.initial_flow.empty()) map_flow_from_snapshot(r, settings, initial);
      if (r.growing()) place_colony_seeds(initial, r.config);
    } catch (const CaseError& e) {
      refusal = e.what();
    }
  refusal = agreed_refusal(r.comm, refusal, "");
  if (!refusal.empty()) throw CaseError(refusal);
}

void start_new(Run& r) {
  r.loop = make_growth_loop(r.config.growth);
  r.next_output = r.config.output_every;
  const SolverSettings settings = make_solver_settings(r.config);
  if (needs_wall_context(r)) r.collapse = shared_collapse_context(r.comm, r.initial);  // as built, before the seeds
  ParticleSet initial = std::move(r.initial);
  prepare_initial(r, settings, initial);
  r.s = make_solver(settings, std::move(initial), r.comm);
  if (r.growing()) apply_driving_factor(r.s, r.loop, r.config.growth, r.collapse, 1.0);
}

// What a restart continues from: the snapshot --restart names, or, when that
// is the last snapshot and its step was clipped to time.end off the path of a
// longer run, the state before that step (before_last_step_path).
std::string restart_source(const Run& r) {
  const std::string before = before_last_step_path(r.dir);
  const std::vector<std::string> files = snapshot_files(r.dir);
  if (files.empty() || !fs::exists(before)) return r.options.restart;
  std::error_code ec;
  if (r.options.restart != "latest" && !fs::equivalent(r.options.restart, files.back(), ec)) return r.options.restart;
  SnapshotInfo last, kept;
  try {
    read_snapshot(files.back(), last);
    read_snapshot(before, kept);
  } catch (const IoError&) {
    return r.options.restart;  // resume_run reports a snapshot it cannot read
  }
  return kept.step + 1 == last.step && kept.time < last.time ? before : r.options.restart;
}

void resume(Run& r) {
  ResumedRun resumed = resume_run(r.comm, restart_source(r), r.dir, r.config, r.options.case_path);
  r.s = std::move(resumed.solver);
  r.loop = resumed.loop;
  r.next_output = resumed.next_output;
  r.series = std::move(resumed.series);
  if (r.growing() && r.comm.root()) truncate_growth_table(r.dir, r.loop.growth_step);
  r.log.line("restart from " + resumed.snapshot + " at t = " + std::to_string(r.s.time) + " s, step " +
             std::to_string(r.s.step));
}

// An allocation that failed while building the initial state: the case is
// too large for the memory this process got (exit 2, as the memory guard).
int refuse_out_of_memory(Run& r) {
  const MemoryEstimate need = estimate_memory(r.config);
  std::ostringstream m;
  m << r.config.source_path << ": out of memory while " << (r.restarting ? "reading the restart snapshot" : "building the particles")
    << " (" << need.particles << " particles estimated, about " << bytes_text(need.bytes)
    << "): coarsen particles.spacing or free memory";
  r.log.line("REFUSED: " + m.str());
  return print_error(exit_bad_input, m.str());
}

// A new run's particles, built and put through the geometry check before the
// output directory is touched: a refused geometry creates nothing there. A
// decomposed run's root builds them, and sends each rank its slab at the
// first sort.
int build_initial(Run& r) {
  if (!r.comm.root()) return exit_ok;
  try {
    std::vector<ParticleRegion> regions;
    r.initial = build_particles(r.config, regions);
    check_geometry(r.config, r.initial, regions);
  } catch (const CaseError& e) {
    return print_error(exit_bad_input, e.what());
  } catch (const std::bad_alloc&) {
    return refuse_out_of_memory(r);
  } catch (const std::length_error&) {
    return refuse_out_of_memory(r);
  }
  return exit_ok;
}

// The initial state (a new particle set, or the snapshot a restart continues
// from) and growth.csv. A refused restart is logged.
int start_state(Run& r) {
  try {
    if (r.restarting) resume(r);
    else start_new(r);
    if (r.growing() && r.comm.root()) r.growth_csv = open_growth_table(r.dir, r.restarting);
    if (r.config.forces_every > 0.0) {
      r.bodies = obstacle_ids(r.config);
      if (r.comm.root())
        r.forces_csv = open_force_table(r.dir, r.config.fluid.reference_density, r.config.force_reference_speed,
                                       r.config.force_reference_length, r.restarting, r.s.time);
    }
    if (r.config.energy_every > 0.0 && r.comm.root()) r.energy_csv = open_energy_table(r.dir, r.restarting, r.s.time);
  } catch (const CaseError& e) {
    print_error(exit_bad_input, e.what());
    r.log.line("REFUSED: " + std::string(e.what()));
    return exit_bad_input;
  } catch (const IoError& e) {
    return print_error(exit_output_error, e.what());
  } catch (const std::bad_alloc&) {
    return refuse_out_of_memory(r);
  } catch (const std::length_error&) {
    return refuse_out_of_memory(r);
  }
  // A restart has no particle set as built: it builds one for the anchors and the walls' velocity.
  if (r.restarting && needs_wall_context(r)) {
    r.collapse = shared_collapse_context(r.comm, r.comm.root() ? build_particles(r.config) : ParticleSet{});
    apply_driving_factor(r.s, r.loop, r.config.growth, r.collapse, driving_factor(r.config.growth, r.loop.growth_step));
  }
  return exit_ok;
}

// Removes what a refused restart made in a directory that held nothing: run.log,
// the tables, snapshots/, the lock file (still held: no other run can have
// taken it) and the directory itself when this run created it.
void remove_refused_start(Run& r, bool dir_existed) {
  std::error_code ec;
  r.log.out.close();
  r.growth_csv = GrowthTable{};
  r.forces_csv = ForceTable{};
  r.energy_csv = EnergyTable{};
  clear_run(r.dir);
  fs::remove(fs::path(r.dir) / "snapshots", ec);  // only when empty
  if (!r.lock.path.empty()) fs::remove(r.lock.path, ec);
  r.lock = OutputDirLock{};
  if (!dir_existed) fs::remove(r.dir, ec);  // only when empty
}

void log_start(Run& r) {
  const RunOptions& o = r.options;
  r.log.line(std::string(kDimension == 3 ? "coralsph-3d " : "coralsph ") + CORALSPH_VERSION " " +
             (r.restarting ? "restarted" : "run") + " of " + o.case_path + " into " + r.dir);
  r.log.line("threads: " + std::to_string(omp_get_max_threads()));
  r.log.line("particles: " + particle_counts_text(r.s.particles));
  r.log.line("case after overrides:\n" + r.config.case_text);
  if (r.growing()) r.log.line(growth_step_years_text(r.config));
  if (!o.quiet)
    std::fprintf(stderr, "coralsph %s: %s, %zu particles, %d threads, output %s%s\n", CORALSPH_VERSION,
                 r.config.name.c_str(), r.s.particles.size(), omp_get_max_threads(), r.dir.c_str(),
                 r.restarting ? " (restart)" : "");
}

// ---- One pass of the loop.

// The scheduled snapshot, when the step reached it (target) and none was
// written at this step; returns whether a snapshot of this step is written.
bool write_due_output(Run& r, double target, bool written) {
  if (!(r.s.time >= target * (1 - 1e-12))) return written;
  if (target == r.next_output) r.next_output += r.config.output_every;
  if (!written) write_output(r);
  return true;
}

// time.end: the end of a flow run, a cap on a growth run (logged when it cuts
// the growth steps short).
bool time_end_reached(Run& r) {
  if (!(r.s.time >= r.config.end_time * (1 - 1e-12))) return false;
  if (r.growing())
    r.log.line("time.end reached after " + std::to_string(r.loop.growth_step) + " of " +
               std::to_string(r.config.growth.steps) + " growth steps");
  return true;
}

// A failed time step: the last good snapshot stays as it is; the failed state
// goes to a diagnostic file.
int stop_on_failure(Run& r, const StepFailure& f) {
  finish_progress(r.progress);
  const std::string diag = diagnostic_snapshot_path(r.dir);
  try {
    write_state_snapshot(r, diag, r.s, snapshot_info(r.config, r.s, r.loop, r.next_output, r.series.size(), "diagnostic"));
  } catch (const IoError&) {
  }
  const XdmfEntry& good = r.series.back();
  std::fprintf(stderr,
               "error: simulation stopped: %s\n  last good snapshot: %s/%s (t = %g s)\n"
               "  diagnostic snapshot of the failed state: %s\n",
               f.message.c_str(), r.dir.c_str(), good.file.c_str(), good.time, diag.c_str());
  r.log.line("FAILED: " + f.message + "; last good snapshot " + good.file + ", diagnostic " + diag);
  return exit_simulation_failed;
}

// SIGINT/SIGTERM: a snapshot of now (unless this step wrote one) to resume from.
int stop_on_signal(Run& r, bool written) {
  if (!written) write_output(r);
  write_state_before_end(r);
  finish_progress(r.progress);
  const std::string how = resume_command(r.options, r.dir);
  std::fprintf(stderr, "interrupted by signal %d at t = %g s: wrote %s/%s\n  resume with: %s\n",
               static_cast<int>(stop_signal), r.s.time, r.dir.c_str(), r.series.back().file.c_str(), how.c_str());
  r.log.line("INTERRUPTED by signal " + std::to_string(stop_signal) + "; resume with: " + how);
  return exit_interrupted;
}

// ---- The loop (paper Algorithm 1).

}  // namespace

bool end_step_leaves_path(double next_output, double end_time) {
  return end_time < next_output && !same_time(end_time, next_output);
}

bool same_time(double a, double b) { return std::abs(a - b) <= 1e-12 * std::abs(b); }

double step_target(double next_output, double end_time) {
  return same_time(end_time, next_output) ? next_output : std::min(next_output, end_time);
}

namespace {

// Time steps until the growth steps are done (a growth run) or time.end; after
// each one the growth loop's event, the outputs and the stop checks. Throws
// IoError when an output cannot be written.
int run_loop(Run& r) {
  if (!r.restarting) write_output(r);
  while (!r.growth_steps_done()) {
    if (time_end_reached(r)) break;
    start_due_break_down(r);
    // One time step, at most up to the next scheduled snapshot or time.end.
    const double target = step_target(r.next_output, r.config.end_time);
    keep_state_before_end_step(r, target);
    const StepFailure failure = advance_step(r.s, target - r.s.time);
    if (failure.failed) return stop_on_failure(r, failure);
    write_due_tables(r);
    bool written = growth_loop_event(r);  // a break-down step, or the flow phase and a growth step
    written = write_due_output(r, target, written);
    if (any_over_ranks(r.comm, stop_signal != 0)) return stop_on_signal(r, written);
    show_progress(r);
  }
  // The end state, unless the last snapshot holds it already.
  if (r.series.empty() || r.series.back().time != r.s.time) write_output(r);
  write_state_before_end(r);
  return exit_ok;
}

// ---- The end.

std::string ending_text(const Run& r, int code) {
  if (code == exit_simulation_failed) return "stopped by failure at t = ";
  if (code == exit_interrupted) return "interrupted at t = ";
  if (r.growing() && !r.growth_steps_done()) return "reached time.end before the last growth step, at t = ";
  return "finished at t = ";
}

// The last progress line and the end line: the time reached, the throughput
// and the time spent in each phase.
void report_end(Run& r, int code) {
  if (code != exit_interrupted)
    report_progress(r.progress, omp_get_wtime(), r.s.time, r.config.end_time, r.s.step, growth_progress(r), true,
                    progress_fraction(r));
  finish_progress(r.progress);
  const double wall = omp_get_wtime() - r.wall0;
  const PhaseTimes& t = r.s.times;
  std::ostringstream end;
  end << ending_text(r, code) << r.s.time << " s after " << r.s.step << " steps in " << wall << " s wall ("
      << (wall > 0 ? (r.s.step - r.step0) * particle_count(r) / wall : 0.0) << " particle-steps/s); phases: grid "
      << t.neighbour_grid << " s, interactions " << t.interactions << " s, integration " << t.integration
      << " s (with shifting), smoothing " << t.smoothing << " s, output " << t.output << " s";
  r.log.line(end.str() + processes_text(r));
  if (!r.options.quiet) std::fprintf(stderr, "%s\n", end.str().c_str());
}

// An allocation that failed while running (exit 3, as a failed write: the
// snapshots written are intact, and a restart continues from the last one).
int stop_out_of_memory(Run& r) {
  finish_progress(r.progress);
  std::ostringstream m;
  m << "out of memory while running, at t = " << r.s.time << " s, step " << r.s.step << ", with "
    << r.s.particles.size() << " particles";
  if (!r.series.empty()) m << " (the last snapshot, " << r.dir << "/" << r.series.back().file << ", is intact)";
  r.log.line("FAILED: " + m.str());
  return print_error(exit_output_error, m.str());
}

// The loop under SIGINT/SIGTERM, then the end line. A failed write ends the
// run at once (earlier snapshots are intact).
int run_and_report(Run& r) {
  int code = exit_ok;
  {
    const StopSignals signals;
    start_progress(r);
    try {
      code = run_loop(r);
    } catch (const IoError& e) {
      finish_progress(r.progress);
      print_error(exit_output_error, e.what());
      r.log.line("FAILED writing output: " + std::string(e.what()) + " (earlier snapshots are intact)");
      return exit_output_error;
    } catch (const std::bad_alloc&) {
      return stop_out_of_memory(r);
    } catch (const std::length_error&) {
      return stop_out_of_memory(r);
    } catch (const std::exception& e) {
      // A defect of coralsph, not of the case: stop as on a failed step, with
      // the failed state written for the report and the snapshots intact.
      code = stop_on_failure(r, {true, "internal error (please report it): " + std::string(e.what())});
    }
  }
  report_end(r, code);
  return code;
}

}  // namespace

int run_case(const RunOptions& o) {
  Run r(o);
  r.comm = world();
  if (const int code = agreed(r, load_run_case(o, r.config)); code != exit_ok) return code;
  set_threads(o.threads);
  r.dir = o.output_dir.empty() ? (fs::path("out") / r.config.name).string() : o.output_dir;
  r.restarting = !o.restart.empty();
  if (!r.restarting)
    if (const int code = agreed(r, build_initial(r)); code != exit_ok) return code;
  // A directory that holds nothing yet: a refused restart leaves nothing in it.
  std::error_code ec;
  const bool existed = fs::exists(r.dir, ec);
  const bool fresh = !existed || (fs::is_directory(r.dir, ec) && fs::is_empty(r.dir, ec));
  if (const int code = agreed(r, open_output(r)); code != exit_ok) return code;
  if (const int code = agreed(r, start_state(r)); code != exit_ok) {
    if (r.comm.root() && r.restarting && fresh && code == exit_bad_input) remove_refused_start(r, existed);
    return code;
  }
  log_start(r);
  return run_and_report(r);
}

}  // namespace coralsph
