// `coralsph check CASE.yaml`: the case validated, its memory estimate, its
// particles and the numbers that follow from it, without a run.
#include <cmath>
#include <cstdio>
#include <new>
#include <string>
#include <vector>

#include "coralsph/app/run.hpp"
#include "coralsph/core/shapes.hpp"
#include "coralsph/setup/geometry_check.hpp"
#include "coralsph/setup/memory_estimate.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "run_common.hpp"

namespace coralsph {

using app_detail::particle_counts_text;
using app_detail::print_error;
using app_detail::set_threads;

namespace {

// check's lines that need no particle: resolution, sound speed, time step, growth.
void print_case_numbers(const CaseConfig& c) {
  const SolverSettings st = make_solver_settings(c);
  const TimeStepLimits l = time_step_limits(st.kernel.smoothing_length, st.fluid.sound_speed, c.reference_speed,
                                            diffusion_limit_coefficient(st), st.fluid.body_force.norm());
  const double dt = c.numerics.fixed_dt > 0 ? c.numerics.fixed_dt : l.min();
  std::printf("  spacing dx     %.6g m\n  smoothing h    %.6g m (%.3g dx)\n", c.spacing, c.smoothing_length(),
              c.smoothing_ratio);
  std::printf("  sound speed c  %.6g m/s (%.3g x reference speed %.6g m/s)\n", c.fluid.sound_speed,
              c.fluid.sound_speed / c.reference_speed, c.reference_speed);
  std::printf("  time step dt   %.6g s%s (acoustic %.3g, viscous %.3g, force %.3g)\n", dt,
              c.numerics.fixed_dt > 0 ? " fixed" : "", l.acoustic, l.viscous, l.force);
  if (c.growth.enabled)
    std::printf("  end time       %.6g s, a cap only: the run ends after its %d growth steps, or at the end "
                "time if that comes first (at most about %.0f steps)\n",
                c.end_time, c.growth.steps, std::ceil(c.end_time / dt));
  else
    std::printf("  end time       %.6g s, about %.0f steps\n", c.end_time, std::ceil(c.end_time / dt));
  if (c.growth.enabled)
    std::printf("  growth         %d steps, theta %.3g, ER0 %.6g, band [%.4g, %.4g] m/s, %zu seed point(s)\n",
                c.growth.steps, c.growth.rules.theta, c.growth.rules.initial_reserves,
                c.growth.rules.optimal_speed_band.first, c.growth.rules.optimal_speed_band.second,
                c.growth.seed_points.size());
  for (const CollapseSettings& k : c.growth.collapses)
    std::printf("  break-down     after growth step %d: dead coral carries %.6g particles, live %.6g; rubble "
                "falls at %.3g m/s (g %.3g m/s^2, density ratio %.3g); at most %d steps, then %d recovery steps\n",
                k.after_step, k.load_capacity, k.live_load_capacity, k.fall_speed, k.gravity, k.density_ratio,
                k.max_steps, k.recovery_steps);
}

// Each body's particles (its region of the particles just built) against
// its size: a particle holds dx^D of the body, so the two agree within the
// lattice's (or the shells') rounding.
void print_bodies(const CaseConfig& c, const std::vector<ParticleRegion>& regions) {
  const double cell = std::pow(c.spacing, kDimension);
  const char* unit = kDimension == 3 ? "m^3" : "m^2";
  for (std::size_t k = 0; k < c.obstacles.size(); ++k) {
    const Obstacle& o = c.obstacles[k];
    const std::string key = "geometry.obstacles." + std::to_string(k) + " (" + o.name + ")";
    double n = 0.0;
    for (const ParticleRegion& r : regions)
      if (r.key == key) n = static_cast<double>(r.end - r.first);
    const double size = body_size(o);
    std::printf("  body %-9s %.0f particles, %.6g %s (%s %.6g %s: %+.2f %%)\n", o.name.c_str(), n, n * cell, unit,
                kDimension == 3 ? "its volume" : "its area", size, unit, 100.0 * (n * cell / size - 1.0));
  }
}

}  // namespace

int check_case(const RunOptions& o) {
  try {
    set_threads(o.threads);
    const CaseConfig c = load_case(o.case_path, o.overrides);
    // The estimate first, before any particle exists: a case too large for
    // this machine is answered at once instead of by an out-of-memory kill.
    const MemoryEstimate need = estimate_memory(c);
    const std::string beyond_index = index_limit_refusal(c, need);
    if (!beyond_index.empty()) return print_error(exit_bad_input, beyond_index);
    const double available = available_memory_bytes();
    std::printf("%s: valid case '%s'\n", o.case_path.c_str(), c.name.c_str());
    std::printf("  estimate       %llu particles, %s of memory (%s available)\n",
                static_cast<unsigned long long>(need.particles), bytes_text(need.bytes).c_str(),
                bytes_text(available).c_str());
    std::fflush(stdout);
    const std::string refusal = o.ignore_memory_limit ? "" : memory_refusal(c, need, available);
    if (refusal.empty()) {
      std::vector<ParticleRegion> regions;
      ParticleSet particles;
      try {
        particles = build_particles(c, regions);
        check_geometry(c, particles, regions);
      } catch (const std::bad_alloc&) {
        return print_error(exit_bad_input, c.source_path + ": out of memory while building the particles (" +
                                               std::to_string(need.particles) + " particles estimated, about " +
                                               bytes_text(need.bytes) + "): coarsen particles.spacing or free memory");
      }
      if (c.growth.enabled) place_colony_seeds(particles, c);
      std::printf("  particles      %s\n", particle_counts_text(particles).c_str());
      print_bodies(c, regions);
    } else {
      std::printf("  particles      not built (the estimate exceeds the memory available)\n");
    }
    print_case_numbers(c);
    if (refusal.empty()) return exit_ok;
    std::fflush(stdout);
    return print_error(exit_bad_input, refusal);
  } catch (const CaseError& e) {
    return print_error(exit_bad_input, e.what());
  }
}

}  // namespace coralsph
