#include "coralsph/run.hpp"

#include <omp.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "coralsph/boundaries.hpp"
#include "coralsph/growth_loop.hpp"
#include "coralsph/io.hpp"
#include "coralsph/progress.hpp"
#include "coralsph/solver.hpp"

namespace coralsph {

namespace fs = std::filesystem;

namespace {

std::string now_text() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  return buf;
}

// Creates dir and dir/snapshots and proves they are writable.
void prepare_output_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "snapshots", ec);
  if (ec) throw IoError(dir + ": cannot create the output directory: " + ec.message());
  const std::string probe = (fs::path(dir) / ".write_test").string();
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (f == nullptr || std::fputs("ok", f) < 0 || std::fclose(f) != 0)
    throw IoError(dir + ": the output directory is not writable: " + std::strerror(errno));
  std::remove(probe.c_str());
}

struct RunLog {
  std::ofstream out;
  void line(const std::string& s) {
    out << "[" << now_text() << "] " << s << "\n";
    out.flush();
  }
};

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

}  // namespace

int check_case(const RunOptions& o) {
  try {
    set_threads(o.threads);
    const CaseConfig c = load_case(o.case_path, o.overrides);
    ParticleSet particles = build_particles(c);
    if (c.growth.enabled) place_colony_seeds(particles, c);
    const SolverState s = make_solver(make_solver_settings(c), std::move(particles));
    const Counts n = count_kinds(s.particles);
    const SolverSettings& st = s.settings;
    const TimeStepLimits l = time_step_limits(st.kernel.smoothing_length, st.fluid.sound_speed,
                                              c.reference_speed, st.fluid.kinematic_viscosity(),
                                              st.fluid.body_force.norm());
    const double dt = c.fixed_dt > 0 ? c.fixed_dt : l.min();
    std::printf("%s: valid case '%s'\n", o.case_path.c_str(), c.name.c_str());
    std::printf("  particles      %zu (fluid %zu, wall %zu, moving wall %zu, coral %zu)\n", s.particles.size(),
                n.fluid, n.wall, n.moving, n.coral);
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
  set_threads(o.threads);
  const std::string dir = o.output_dir.empty() ? (fs::path("out") / config.name).string() : o.output_dir;
  RunLog log;
  try {
    prepare_output_dir(dir);
    log.out.open((fs::path(dir) / "run.log").string(), std::ios::app);
    if (!log.out) throw IoError(dir + "/run.log: cannot open the log");
  } catch (const IoError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_output_error;
  }

  ParticleSet initial = build_particles(config);
  try {
    if (config.growth.enabled) place_colony_seeds(initial, config);
  } catch (const CaseError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_bad_input;
  }
  SolverState s = make_solver(make_solver_settings(config), std::move(initial));
  const GrowthConfig& growth = config.growth;
  GrowthLoopState loop = make_growth_loop(growth);
  std::ofstream growth_csv;
  if (growth.enabled) {
    growth_csv.open((fs::path(dir) / "growth.csv").string());
    growth_csv << "growth_step,time,coral,live,dead,live_ratio,mean_reserves_live,relative_reserves,colony_height,"
                  "colony_width,flow_steps,forced\n";
    growth_csv.flush();
    if (!growth_csv) {
      std::fprintf(stderr, "error: %s/growth.csv: cannot write\n", dir.c_str());
      return exit_output_error;
    }
  }
  const Counts n = count_kinds(s.particles);
  log.line("coralsph " CORALSPH_VERSION " run of " + o.case_path + " into " + dir);
  log.line("threads: " + std::to_string(omp_get_max_threads()));
  log.line("particles: " + std::to_string(s.particles.size()) + " (fluid " + std::to_string(n.fluid) + ", wall " +
           std::to_string(n.wall) + ", moving wall " + std::to_string(n.moving) + ")");
  log.line("case after overrides:\n" + config.case_text);
  if (!o.quiet)
    std::fprintf(stderr, "coralsph %s: %s, %zu particles, %d threads, output %s\n", CORALSPH_VERSION,
                 config.name.c_str(), s.particles.size(), omp_get_max_threads(), dir.c_str());

  std::vector<XdmfEntry> series;
  const std::string xdmf = (fs::path(dir) / (config.name + ".xdmf")).string();
  auto write_output = [&]() {
    const double t0 = omp_get_wtime();
    SnapshotInfo info;
    info.time = s.time;
    info.step = s.step;
    info.growth_step = loop.growth_step;
    info.spacing = config.spacing;
    info.smoothing_length = config.smoothing_length();
    info.last_dt = s.last_dt;
    info.case_yaml = config.case_text;
    info.version = CORALSPH_VERSION;
    const std::string name = snapshot_name(series.size());
    write_snapshot((fs::path(dir) / name).string(), s.particles, info);
    series.push_back({name, s.time, s.particles.size()});
    write_xdmf(xdmf, series);
    s.times.output += omp_get_wtime() - t0;
  };

  const double wall0 = omp_get_wtime();
  ProgressLine progress = make_progress_line(o.quiet, config.progress_every, wall0, s.step, s.time);
  int code = exit_ok;
  std::string ending = "finished at t = ";
  auto progress_extra = [&]() {
    if (!growth.enabled) return std::string();
    char buf[160];
    const ColonyMetrics m = colony_metrics(s.particles, growth.initial_reserves, config.spacing);
    std::snprintf(buf, sizeof buf, "  growth %llu/%d  live/total %.3f  phase %s %llu steps",
                  static_cast<unsigned long long>(loop.growth_step), growth.steps, m.coral ? m.live_ratio : 1.0,
                  loop.averaging ? "averaging" : "settling", static_cast<unsigned long long>(loop.phase_steps));
    return std::string(buf);
  };
  try {
    write_output();
    double next_output = config.output_every;
    while (!(growth.enabled && loop.growth_step >= static_cast<std::uint64_t>(growth.steps))) {
      if (s.time >= config.end_time * (1 - 1e-12)) {
        if (growth.enabled) {
          ending = "reached time.end before the last growth step, at t = ";
          log.line("time.end reached after " + std::to_string(loop.growth_step) + " of " +
                   std::to_string(growth.steps) + " growth steps");
        }
        break;
      }
      const double target = std::min(next_output, config.end_time);
      const StepFailure f = advance_step(s, target - s.time);
      if (f.failed) {
        finish_progress(progress);
        std::fprintf(stderr, "error: simulation stopped: %s\n", f.message.c_str());
        log.line("FAILED: " + f.message);
        ending = "stopped by failure at t = ";
        code = exit_simulation_failed;
        break;
      }
      if (growth.enabled) {
        const GrowthEvent ev = after_flow_step(s, loop, growth, config.spacing);
        if (ev.growth_step_done) {
          const ColonyMetrics& m = ev.metrics;
          growth_csv << loop.growth_step << "," << s.time << "," << m.coral << "," << m.live << "," << m.dead << ","
                     << m.live_ratio << "," << m.mean_reserves_live << "," << m.relative_reserves << ","
                     << m.colony_height << "," << m.colony_width << "," << ev.flow_steps << ","
                     << (ev.forced ? 1 : 0) << "\n";
          growth_csv.flush();
          if (!growth_csv) throw IoError(dir + "/growth.csv: write failed (disk full?)");
          std::ostringstream line;
          line << "growth step " << loop.growth_step << " at t = " << s.time << " s after " << ev.flow_steps
               << " flow steps" << (ev.forced ? " (FORCED: no steady state within max_steps)" : " (steady)")
               << ": +" << ev.result.newly_grown << " grown, +" << ev.result.newly_dead << " died, live "
               << m.live << ", dead " << m.dead;
          log.line(line.str());
          write_output();
        }
      }
      if (s.time >= target * (1 - 1e-12)) {
        if (!(growth.enabled && series.size() && series.back().time == s.time)) write_output();
        if (target == next_output) next_output += config.output_every;
      }
      report_progress(progress, omp_get_wtime(), s.time, config.end_time, s.step, progress_extra(), false);
    }
  } catch (const IoError& e) {
    finish_progress(progress);
    std::fprintf(stderr, "error: %s\n", e.what());
    log.line("FAILED writing output: " + std::string(e.what()));
    return exit_output_error;
  }
  report_progress(progress, omp_get_wtime(), s.time, config.end_time, s.step, progress_extra(), true);
  finish_progress(progress);
  const double wall = omp_get_wtime() - wall0;
  std::ostringstream end;
  end << ending << s.time << " s after " << s.step << " steps in " << wall << " s wall ("
      << (wall > 0 ? s.step * s.particles.size() / wall : 0.0) << " particle-steps/s); phases: grid "
      << s.times.neighbour_grid << " s, interactions " << s.times.interactions << " s, integration "
      << s.times.integration << " s, shifting " << s.times.shifting << " s, smoothing " << s.times.smoothing
      << " s, output " << s.times.output << " s";
  log.line(end.str());
  if (!o.quiet) std::fprintf(stderr, "%s\n", end.str().c_str());
  return code;
}

}  // namespace coralsph
