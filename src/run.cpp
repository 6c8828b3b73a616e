#include "coralsph/run.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "coralsph/boundaries.hpp"
#include "coralsph/growth_loop.hpp"
#include "coralsph/growth_table.hpp"
#include "coralsph/io.hpp"
#include "coralsph/memory.hpp"
#include "coralsph/output_dir.hpp"
#include "coralsph/progress.hpp"
#include "coralsph/restart.hpp"
#include "coralsph/solver.hpp"

namespace coralsph {

namespace fs = std::filesystem;

namespace {

// Set by SIGINT/SIGTERM; the run loop finishes its step, writes a snapshot and stops.
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int signal) { stop_signal = signal; }

struct Counts {
  std::size_t fluid = 0, wall = 0, moving = 0, coral = 0;
};
Counts count_kinds(const ParticleSet& p) {
  Counts c;
  for (Kind k : p.kind) {
    if (k == Kind::fluid) ++c.fluid;
    else if (k == Kind::wall) ++c.wall;
    else if (k == Kind::moving_wall) ++c.moving;
    else ++c.coral;
  }
  return c;
}

void set_threads(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
}

// check's lines that need no particle: resolution, sound speed, time step, growth.
void print_case_numbers(const CaseConfig& c) {
  const SolverSettings st = make_solver_settings(c);
  const TimeStepLimits l = time_step_limits(st.kernel.smoothing_length, st.fluid.sound_speed, c.reference_speed,
                                            st.fluid.kinematic_viscosity(), st.fluid.body_force.norm());
  const double dt = c.fixed_dt > 0 ? c.fixed_dt : l.min();
  std::printf("  spacing dx     %.6g m\n  smoothing h    %.6g m (%.3g dx)\n", c.spacing, c.smoothing_length(),
              c.smoothing_ratio);
  std::printf("  sound speed c  %.6g m/s (%.3g x reference speed %.6g m/s)\n", c.sound_speed,
              c.sound_speed / c.reference_speed, c.reference_speed);
  std::printf("  time step dt   %.6g s%s (acoustic %.3g, viscous %.3g, force %.3g)\n", dt,
              c.fixed_dt > 0 ? " fixed" : "", l.acoustic, l.viscous, l.force);
  std::printf("  end time       %.6g s, about %.0f steps\n", c.end_time, std::ceil(c.end_time / dt));
  if (c.growth.enabled)
    std::printf("  growth         %d steps, theta %.3g, ER0 %.6g, band [%.4g, %.4g] m/s, %zu seed point(s)\n",
                c.growth.steps, c.growth.theta, c.growth.initial_reserves, c.growth.band_min, c.growth.band_max,
                c.growth.seed_points.size());
  for (const CollapseConfig& k : c.growth.collapses)
    std::printf("  break-down     after growth step %d: dead coral carries %.6g particles, live %.6g; rubble "
                "falls at %.3g m/s (g %.3g m/s^2, density ratio %.3g); at most %d steps, then %d recovery steps\n",
                k.after_step, k.load_capacity, k.live_load_capacity, k.fall_speed, k.gravity, k.density_ratio,
                k.max_steps, k.recovery_steps);
}

}  // namespace

int check_case(const RunOptions& o) {
  try {
    set_threads(o.threads);
    const CaseConfig c = load_case(o.case_path, o.overrides);
    // The estimate first, before any particle exists: a case too large for
    // this machine is answered at once instead of by an out-of-memory kill.
    const MemoryEstimate need = estimate_memory(c);
    const double available = available_memory_bytes();
    std::printf("%s: valid case '%s'\n", o.case_path.c_str(), c.name.c_str());
    std::printf("  estimate       %llu particles, %s of memory (%s available)\n",
                static_cast<unsigned long long>(need.particles), bytes_text(need.bytes).c_str(),
                bytes_text(available).c_str());
    std::fflush(stdout);
    const std::string refusal = o.ignore_memory_limit ? "" : memory_refusal(c, need, available);
    if (refusal.empty()) {
      ParticleSet particles = build_particles(c);
      if (c.growth.enabled) place_colony_seeds(particles, c);
      const Counts n = count_kinds(particles);
      std::printf("  particles      %zu (fluid %zu, wall %zu, moving wall %zu, coral %zu)\n", particles.size(),
                  n.fluid, n.wall, n.moving, n.coral);
    } else {
      std::printf("  particles      not built (the estimate exceeds the memory available)\n");
    }
    print_case_numbers(c);
    if (!refusal.empty()) {
      std::fflush(stdout);
      std::fprintf(stderr, "error: %s\n", refusal.c_str());
      return exit_bad_input;
    }
    return exit_ok;
  } catch (const CaseError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_bad_input;
  }
}

int run_case(const RunOptions& o) {
  CaseConfig config;
  try {
    config = load_case(o.case_path, o.overrides);
  } catch (const CaseError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_bad_input;
  }
  // Before any allocation and before the output directory is touched: a
  // case too large for this machine is refused at once, not killed later.
  const std::string too_large =
      o.ignore_memory_limit ? "" : memory_refusal(config, estimate_memory(config), available_memory_bytes());
  if (!too_large.empty()) {
    std::fprintf(stderr, "error: %s\n", too_large.c_str());
    return exit_bad_input;
  }
  set_threads(o.threads);
  const std::string dir = o.output_dir.empty() ? (fs::path("out") / config.name).string() : o.output_dir;
  const bool restarting = !o.restart.empty();
  OutputDirLock lock;  // held until run_case returns, after every file in dir is closed
  RunLog log;
  try {
    // First of all: another live run in dir must lose nothing to this one.
    lock = lock_output_dir(dir);
    if (!restarting && holds_a_run(dir)) {
      if (!o.overwrite)
        throw IoError(dir + " already holds a run: continue it with --restart latest, or replace it with --overwrite");
      clear_run(dir);
    }
    prepare_output_dir(dir);
    log = open_run_log(dir);
  } catch (const IoError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_output_error;
  }

  // The initial state: a new particle set, or a snapshot.
  const GrowthConfig& growth = config.growth;
  GrowthLoopState loop = make_growth_loop(growth);
  double next_output = config.output_every;
  std::vector<XdmfEntry> series;
  SolverState s;
  try {
    if (restarting) {
      ResumedRun resumed = resume_run(o.restart, dir, config, o.case_path);
      s = std::move(resumed.solver);
      loop = resumed.loop;
      next_output = resumed.next_output;
      series = std::move(resumed.series);
      const std::string& path = resumed.snapshot;
      if (growth.enabled) truncate_growth_table(dir, loop.growth_step);
      log.line("restart from " + path + " at t = " + std::to_string(s.time) + " s, step " + std::to_string(s.step));
    } else {
      ParticleSet initial = build_particles(config);
      if (growth.enabled) place_colony_seeds(initial, config);
      s = make_solver(make_solver_settings(config), std::move(initial));
    }
  } catch (const CaseError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    log.line("REFUSED: " + std::string(e.what()));
    return exit_bad_input;
  } catch (const IoError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_output_error;
  }

  GrowthTable growth_csv;
  if (growth.enabled) {
    try {
      growth_csv = open_growth_table(dir, restarting);
    } catch (const IoError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return exit_output_error;
    }
  }

  CollapseContext collapse_context;
  if (growth.enabled && !growth.collapses.empty()) collapse_context = make_collapse_context(build_particles(config));

  const Counts n = count_kinds(s.particles);
  log.line(std::string("coralsph " CORALSPH_VERSION " ") + (restarting ? "restarted" : "run") + " of " +
           o.case_path + " into " + dir);
  log.line("threads: " + std::to_string(omp_get_max_threads()));
  log.line("particles: " + std::to_string(s.particles.size()) + " (fluid " + std::to_string(n.fluid) + ", wall " +
           std::to_string(n.wall) + ", moving wall " + std::to_string(n.moving) + ", coral " +
           std::to_string(n.coral) + ")");
  log.line("case after overrides:\n" + config.case_text);
  if (!o.quiet)
    std::fprintf(stderr, "coralsph %s: %s, %zu particles, %d threads, output %s%s\n", CORALSPH_VERSION,
                 config.name.c_str(), s.particles.size(), omp_get_max_threads(), dir.c_str(),
                 restarting ? " (restart)" : "");

  const std::string xdmf = (fs::path(dir) / (config.name + ".xdmf")).string();
  // phase: "collapse" during a break-down and for the snapshot that ends it, "flow" otherwise.
  auto write_output = [&](bool ends_collapse = false) {
    const double t0 = omp_get_wtime();
    const std::string name = snapshot_name(series.size());
    const char* phase = loop.collapsing || ends_collapse ? "collapse" : "flow";
    write_snapshot((fs::path(dir) / name).string(), s.particles,
                   snapshot_info(config, s, loop, next_output, series.size(), phase));
    series.push_back({name, s.time, s.particles.size()});
    write_xdmf(xdmf, series);
    s.times.output += omp_get_wtime() - t0;
  };
  auto progress_extra = [&]() {
    if (!growth.enabled) return std::string();
    char phase[64], buf[192];
    if (loop.collapsing)
      std::snprintf(phase, sizeof phase, "collapse %llu steps, %zu falling",
                    static_cast<unsigned long long>(loop.collapse_steps), count_falling(s.particles));
    else
      std::snprintf(phase, sizeof phase, "%s %llu steps", loop.averaging ? "averaging" : "settling",
                    static_cast<unsigned long long>(loop.phase_steps));
    const ColonyMetrics m = colony_metrics(s.particles, growth.initial_reserves, config.spacing);
    std::snprintf(buf, sizeof buf, "  growth %llu/%d  live/total %.3f  phase %s",
                  static_cast<unsigned long long>(loop.growth_step), growth.steps, m.coral ? m.live_ratio : 1.0, phase);
    return std::string(buf);
  };
  auto progress_fraction = [&]() {
    return growth.enabled ? static_cast<double>(loop.growth_step) / growth.steps : -1.0;
  };

  stop_signal = 0;
  auto previous_int = std::signal(SIGINT, on_stop_signal);
  auto previous_term = std::signal(SIGTERM, on_stop_signal);
  const double wall0 = omp_get_wtime();
  const std::uint64_t step0 = s.step;
  ProgressLine progress = make_progress_line(o.quiet, config.progress_every, wall0, s.step, s.time);
  if (growth.enabled) progress.start_fraction = progress_fraction();
  int code = exit_ok;
  std::string ending = "finished at t = ";
  try {
    if (!restarting) write_output();
    while (!(growth.enabled && loop.growth_step >= static_cast<std::uint64_t>(growth.steps))) {
      if (s.time >= config.end_time * (1 - 1e-12)) {
        if (growth.enabled) {
          ending = "reached time.end before the last growth step, at t = ";
          log.line("time.end reached after " + std::to_string(loop.growth_step) + " of " +
                   std::to_string(growth.steps) + " growth steps");
        }
        break;
      }
      if (growth.enabled) {
        const CollapseEvent start = start_due_collapse(s, loop, growth, config.spacing, collapse_context);
        if (start.started)
          log.line("break-down after growth step " + std::to_string(loop.growth_step) + ": " +
                   std::to_string(start.release.broken) + " coral particles broke, " +
                   std::to_string(start.release.released) + " of " + std::to_string(start.release.coral) +
                   " released to fall; moving walls stopped");
      }
      const double target = std::min(next_output, config.end_time);
      const StepFailure f = advance_step(s, target - s.time);
      if (f.failed) {
        finish_progress(progress);
        // The last good snapshot stays as it is; the failed state goes to a diagnostic file.
        const std::string diag = diagnostic_snapshot_path(dir);
        try {
          write_snapshot(diag, s.particles, snapshot_info(config, s, loop, next_output, series.size(), "diagnostic"));
        } catch (const IoError&) {
        }
        std::fprintf(stderr,
                     "error: simulation stopped: %s\n  last good snapshot: %s/%s (t = %g s)\n"
                     "  diagnostic snapshot of the failed state: %s\n",
                     f.message.c_str(), dir.c_str(), series.back().file.c_str(), series.back().time, diag.c_str());
        log.line("FAILED: " + f.message + "; last good snapshot " + series.back().file + ", diagnostic " + diag);
        ending = "stopped by failure at t = ";
        code = exit_simulation_failed;
        break;
      }
      bool written = false;
      if (growth.enabled) {
        const GrowthEvent ev = after_flow_step(s, loop, growth, config.spacing, collapse_context);
        if (ev.collapse.released_again)
          log.line("break-down after growth step " + std::to_string(loop.growth_step) + ": the landed framework " +
                   "broke again at t = " + std::to_string(s.time) + " s: " + std::to_string(ev.collapse.release.broken) +
                   " coral particles broke, " + std::to_string(ev.collapse.release.released) + " released to fall");
        if (ev.collapse.ended != CollapseEnd::none) {
          std::ostringstream line;
          line << "break-down after growth step " << loop.growth_step << " ended after " << ev.collapse.steps
               << " steps at t = " << s.time << " s: ";
          if (ev.collapse.ended == CollapseEnd::settled) line << "settled (all rubble at rest)";
          else
            line << "by collapse max_steps, " << ev.collapse.fixed_falling
                 << " rubble particles still falling were fixed where they were";
          line << "; moving walls restarted";
          log.line(line.str());
          write_output(true);
          written = true;
        }
        if (ev.growth_step_done) {
          const ColonyMetrics& m = ev.metrics;
          write_growth_row(growth_csv, {loop.growth_step, s.time, m, ev.flow_steps, ev.forced});
          std::ostringstream line;
          line << "growth step " << loop.growth_step << " at t = " << s.time << " s after " << ev.flow_steps
               << " flow steps" << (ev.forced ? " (FORCED: no steady state within max_steps)" : " (steady)")
               << ": +" << ev.result.newly_grown << " grown, +" << ev.result.newly_dead << " died, live "
               << m.live << ", dead " << m.dead;
          log.line(line.str());
          write_output();
          written = true;
        }
      }
      if (s.time >= target * (1 - 1e-12)) {
        if (target == next_output) next_output += config.output_every;
        if (!written) write_output();
        written = true;
      }
      if (stop_signal != 0) {
        if (!written) write_output();
        finish_progress(progress);
        const std::string how = "coralsph " + o.case_path + " --output " + dir + " --restart latest";
        std::fprintf(stderr, "interrupted by signal %d at t = %g s: wrote %s/%s\n  resume with: %s\n",
                     static_cast<int>(stop_signal), s.time, dir.c_str(), series.back().file.c_str(), how.c_str());
        log.line("INTERRUPTED by signal " + std::to_string(stop_signal) + "; resume with: " + how);
        ending = "interrupted at t = ";
        code = exit_interrupted;
        break;
      }
      // The colony metrics behind the progress line are an O(N) pass: only when printing.
      const double wall = omp_get_wtime();
      if (progress_due(progress, wall))
        report_progress(progress, wall, s.time, config.end_time, s.step, progress_extra(), false, progress_fraction());
    }
    if (code == exit_ok && (series.empty() || series.back().time != s.time)) write_output();
  } catch (const IoError& e) {
    finish_progress(progress);
    std::fprintf(stderr, "error: %s\n", e.what());
    log.line("FAILED writing output: " + std::string(e.what()) + " (earlier snapshots are intact)");
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
    return exit_output_error;
  }
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  if (code != exit_interrupted)
    report_progress(progress, omp_get_wtime(), s.time, config.end_time, s.step, progress_extra(), true,
                    progress_fraction());
  finish_progress(progress);
  const double wall = omp_get_wtime() - wall0;
  std::ostringstream end;
  end << ending << s.time << " s after " << s.step << " steps in " << wall << " s wall ("
      << (wall > 0 ? (s.step - step0) * s.particles.size() / wall : 0.0) << " particle-steps/s); phases: grid "
      << s.times.neighbour_grid << " s, interactions " << s.times.interactions << " s, integration "
      << s.times.integration << " s, shifting " << s.times.shifting << " s, smoothing " << s.times.smoothing
      << " s, output " << s.times.output << " s";
  log.line(end.str());
  if (!o.quiet) std::fprintf(stderr, "%s\n", end.str().c_str());
  return code;
}

}  // namespace coralsph
