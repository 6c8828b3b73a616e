// The outputs of a run in progress: snapshots, the tables in time, the
// progress line and the growth loop's log lines (run_state.hpp).
#include "run_state.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>

#include "coralsph/fluid/pair_fields.hpp"
#include "coralsph/setup/restart.hpp"

namespace coralsph::app_detail {

namespace fs = std::filesystem;

namespace {

std::string break_down_text(std::uint64_t growth_step) {
  return "break-down after growth step " + std::to_string(growth_step);
}

// A word for a POSIX shell: as it is when it holds only safe characters, else
// in single quotes (a ' inside as '\'').
std::string shell_word(const std::string& w) {
  const bool safe = !w.empty() && w.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                      "0123456789_./:,+-=@%") == std::string::npos;
  if (safe) return w;
  std::string q = "'";
  for (char ch : w) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

}  // namespace

// A snapshot of now, added to the XDMF index. Its phase: "collapse" during a
// break-down and for the snapshot that ends it (ends_collapse), "flow" otherwise.
// The sound speed is set for fluid speeds up to fluid.reference_speed (a Mach
// number of 1 / sound_speed_factor, 0.1 by default): past it the density
// varies by more than the weakly compressible model assumes (about Mach^2).
// Returns the progress line's warning ("" below it) and logs the first one.
std::string mach_warning(Run& r) {
  // Every particle: the moving walls count too (a growth.driving_factors
  // surge drives them past the speed the sound speed was set for).
  const double fastest = max_over_ranks(r.comm, max_speed(r.s.particles));
  if (!(fastest > r.config.reference_speed)) return std::string();
  char buf[224];
  std::snprintf(buf, sizeof buf,
                "  WARNING: flow at %.4g m/s > fluid.reference_speed %.4g m/s (Mach %.3f; raise fluid.reference_speed)",
                fastest, r.config.reference_speed, fastest / r.config.fluid.sound_speed);
  if (!r.mach_warned) {
    r.log.line("t = " + std::to_string(r.s.time) + " s:" + std::string(buf).substr(1));
    r.mach_warned = true;
  }
  return std::string(buf);
}

namespace {
// f on the ranks where it runs (here); an IoError on any of them is thrown
// on every rank, in the words of the first that failed.
void write_agreed(const Run& r, bool here, const std::function<void()>& f) {
  std::string failure;
  if (here) {
    try {
      f();
    } catch (const IoError& e) {
      failure = e.what();
    }
  }
  const std::vector<int> failed = all_ints(r.comm, failure.empty() ? 0 : 1);
  const auto first = std::find(failed.begin(), failed.end(), 1);
  if (first != failed.end()) throw IoError(broadcast_text(r.comm, failure, static_cast<int>(first - failed.begin())));
}
}  // namespace

void write_on_root(const Run& r, const std::function<void()>& f) {
  if (!r.comm.parallel()) return f();
  write_agreed(r, r.comm.root(), f);
}

void write_state_snapshot(const Run& r, const std::string& path, const SolverState& s, const SnapshotInfo& info) {
  if (s.slabs.active() && !s.slabs.holds_whole_set && collective_snapshots()) {
    // Every rank writes its own particles into the one file (parallel HDF5).
    const ParticleSet own = owned_set(s.slabs, s.particles, s.grid);
    write_agreed(r, true, [&] { write_snapshot_collective(path, own, info, r.comm); });
    return;
  }
  if (!s.slabs.active() || s.slabs.holds_whole_set) {  // before the first sort the root holds the whole set
    write_on_root(r, [&] { write_snapshot(path, s.particles, info); });
    return;
  }
  const ParticleSet whole = gather_owned(s.slabs, s.particles, s.grid);
  write_on_root(r, [&] { write_snapshot(path, whole, info); });
}

std::size_t particle_count(const Run& r) {
  if (!r.s.slabs.active()) return r.s.particles.size();
  // Before the first sort every rank holds the whole set.
  const bool whole = r.s.slabs.holds_whole_set;
  std::vector<std::uint64_t> n{whole ? (r.comm.root() ? r.s.particles.size() : 0)
                                     : slab_counts(r.s.slabs, r.s.particles, r.s.grid).owned};
  sum_over_ranks(r.comm, n);
  return static_cast<std::size_t>(n[0]);
}

void write_output(Run& r, bool ends_collapse) {
  const double t0 = omp_get_wtime();
  const std::string name = snapshot_name(r.series.size());
  const char* phase = r.loop.collapsing || ends_collapse ? "collapse" : "flow";
  write_state_snapshot(r, (fs::path(r.dir) / name).string(), r.s,
                       snapshot_info(r.config, r.s, r.loop, r.next_output, r.series.size(), phase));
  r.series.push_back({name, r.s.time, particle_count(r)});
  write_on_root(r, [&] { write_xdmf((fs::path(r.dir) / (r.config.name + ".xdmf")).string(), r.series); });
  mach_warning(r);  // also for --quiet runs, which print no progress line
  r.s.times.output += omp_get_wtime() - t0;
}

// The rows of forces.csv and energy.csv, when due: the forces and the
// budget of the step just taken, from its pair fields (in the particle order
// of that step's pair loop), at the time that step started.
void write_due_tables(Run& r) {
  const double t = r.s.time - r.s.last_dt;
  auto due = [&](double every) { return every > 0.0 && table_row_due(t, r.s.time, every); };
  // Computed on every rank (a decomposed run's sums run over all), written by the root.
  if (due(r.config.forces_every)) {
    const std::vector<BodyForce> forces = last_step_body_forces(r.s, r.bodies);
    write_on_root(r, [&] { write_force_rows(r.forces_csv, t, r.bodies, forces); });
  }
  if (due(r.config.energy_every)) {
    const EnergyBudget budget = last_step_energy_budget(r.s);
    write_on_root(r, [&] { write_energy_row(r.energy_csv, t, budget); });
  }
}

// The part of the run done (growth steps), or -1 for a flow run (measured by time).
double progress_fraction(const Run& r) {
  return r.growing() ? static_cast<double>(r.loop.growth_step) / r.config.growth.steps : -1.0;
}

// The progress line's growth part: growth step, live ratio and the growth loop's phase.
std::string growth_progress(const Run& r) {
  if (!r.growing()) return std::string();
  // A decomposed run: the colony gathered at the root, which prints the line.
  const bool gather = r.s.slabs.active();
  std::vector<std::uint8_t> coral(gather ? r.s.particles.size() : 0);
  for (std::size_t i = 0; i < coral.size(); ++i) coral[i] = is_coral(r.s.particles.kind[i]);
  const ParticleSet gathered = gather ? gather_owned(r.s.slabs, r.s.particles, r.s.grid, &coral) : ParticleSet{};
  const ParticleSet& p = gather ? gathered : r.s.particles;
  char phase[64], buf[192];
  if (r.loop.collapsing)
    std::snprintf(phase, sizeof phase, "collapse %llu steps, %zu falling",
                  static_cast<unsigned long long>(r.loop.collapse_steps), count_falling(p));
  else
    std::snprintf(phase, sizeof phase, "%s %llu steps", r.loop.averaging ? "averaging" : "settling",
                  static_cast<unsigned long long>(r.loop.phase_steps));
  const ColonyMetrics m = colony_metrics(p, r.config.growth.rules.initial_reserves, r.config.spacing);
  std::snprintf(buf, sizeof buf, "  growth %llu/%d  live/total %.3f  phase %s",
                static_cast<unsigned long long>(r.loop.growth_step), r.config.growth.steps,
                m.coral ? m.live_ratio : 1.0, phase);
  return std::string(buf);
}

void start_progress(Run& r) {
  r.wall0 = omp_get_wtime();
  r.step0 = r.s.step;
  r.progress = make_progress_line(r.options.quiet, r.config.progress_every, r.wall0, r.s.step, r.s.time);
  if (r.growing()) r.progress.start_fraction = progress_fraction(r);
}

// The colony metrics and the fastest fluid behind the progress line are O(N)
// passes: only when printing.
void show_progress(Run& r) {
  const double wall = omp_get_wtime();
  // Every rank of a decomposed run takes part in the line's gathers: due when it is due at any.
  if (any_over_ranks(r.comm, progress_due(r.progress, wall)))
    report_progress(r.progress, wall, r.s.time, r.config.end_time, r.s.step, growth_progress(r) + mach_warning(r),
                    false, progress_fraction(r));
}

// ---- The growth loop's log lines.

std::string break_down_start_text(std::uint64_t growth_step, const CollapseRelease& release) {
  return break_down_text(growth_step) + ": " + std::to_string(release.broken) + " coral particles broke, " +
         std::to_string(release.released) + " of " + std::to_string(release.coral) +
         " released to fall; moving walls stopped";
}

std::string broke_again_text(std::uint64_t growth_step, double time, const CollapseRelease& release) {
  return break_down_text(growth_step) + ": the landed framework broke again at t = " + std::to_string(time) +
         " s: " + std::to_string(release.broken) + " coral particles broke, " + std::to_string(release.released) +
         " released to fall";
}

std::string break_down_end_text(std::uint64_t growth_step, double time, const CollapseEvent& e) {
  std::ostringstream line;
  line << break_down_text(growth_step) << " ended after " << e.steps << " steps at t = " << time << " s: ";
  if (e.ended == CollapseEnd::settled) line << "settled (all rubble at rest)";
  else line << "by collapse max_steps, " << e.fixed_falling << " rubble particles still falling were fixed where they were";
  line << "; moving walls restarted";
  return line.str();
}

std::string growth_step_text(std::uint64_t growth_step, double time, const GrowthEvent& e) {
  std::ostringstream line;
  line << "growth step " << growth_step << " at t = " << time << " s after " << e.flow_steps << " flow steps"
       << (e.forced ? " (FORCED: no steady state within max_steps)" : " (steady)") << ": +" << e.result.newly_grown
       << " grown, +" << e.result.newly_dead << " died, live " << e.metrics.live << ", dead " << e.metrics.dead;
  return line.str();
}

// Before a step that time.end may clip off the path of a longer run
// (end_step_leaves_path), within three steps of time.end: the state before it.
void keep_state_before_end_step(Run& r, double target) {
  r.before_end.kept = false;
  if (target != r.config.end_time || !end_step_leaves_path(r.next_output, r.config.end_time)) return;
  if (!(r.config.end_time - r.s.time < 3.0 * r.s.last_dt)) return;
  SolverState& b = r.before_end.solver;
  b.settings = r.s.settings;
  b.particles = r.s.particles;
  b.time = r.s.time;
  b.step = r.s.step;
  b.last_dt = r.s.last_dt;
  b.open_flux = r.s.open_flux;
  r.before_end.loop = r.loop;
  r.before_end.next_output = r.next_output;
  r.before_end.kept = true;
}

// After the last step, when it was one keep_state_before_end_step kept the
// state before: that state, beside the last snapshot, which it continues.
void write_state_before_end(Run& r) {
  if (!r.before_end.kept || r.series.empty()) return;
  const double t0 = omp_get_wtime();
  const BeforeEndStep& b = r.before_end;
  write_state_snapshot(r, before_last_step_path(r.dir), b.solver,
                       snapshot_info(r.config, b.solver, b.loop, b.next_output, r.series.size() - 1, "before_last_step"));
  r.s.times.output += omp_get_wtime() - t0;
}

double growth_step_years(const CaseConfig& config) { return config.spacing / config.growth.extension_rate; }

std::string growth_step_years_text(const CaseConfig& config) {
  std::ostringstream line;
  line << "one growth step = " << growth_step_years(config) << " years (particles.spacing " << config.spacing
       << " m / growth.extension_rate " << config.growth.extension_rate << " m/yr)";
  return line.str();
}

}  // namespace coralsph::app_detail

namespace coralsph {

std::string resume_command(const RunOptions& o, const std::string& dir) {
  using app_detail::shell_word;
  std::string how = "coralsph " + shell_word(o.case_path) + " --output " + shell_word(dir);
  for (const Override& v : o.overrides) how += " --set " + shell_word(v.path + "=" + v.value);
  if (o.threads > 0) how += " --threads " + std::to_string(o.threads);
  if (o.ignore_memory_limit) how += " --ignore-memory-limit";
  return how + " --restart latest";
}

}  // namespace coralsph
