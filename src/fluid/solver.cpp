#include "coralsph/fluid/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "coralsph/fluid/integrator.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

double bulk_viscosity(const SolverSettings& s) {
  return s.numerics.bulk_viscosity_coefficient * s.kernel.smoothing_length * s.fluid.sound_speed;
}

double diffusion_limit_coefficient(const SolverSettings& s) {
  const double nu = s.fluid.kinematic_viscosity();
  return s.food.enabled ? std::max(nu, s.food.diffusivity) : nu;
}

namespace {
// The neighbour grid of the particles as they are: wrap, counting sort by
// cell, reorder every field, and remember where each particle was sorted.
void sort_into_grid(SolverState& s) {
  if (s.slabs.active()) {
    sort_decomposed(s.slabs, s.particles, s.grid, s.scratch, s.settings.domain, false);
  } else {
    wrap_periodic(s.particles.position, s.settings.domain);
    sort_by_cell(s.particles.position, s.particles.id, s.grid);
    permute(s.particles, s.grid.order, s.scratch);
  }
  if (s.grid.slack > 0.0) s.particles.grid_position = s.particles.position;
  ++s.grid_sorts;
}

// A particle set read from a snapshot (in id order) put back into the order
// and cells of the run's last sort, from the positions at that sort, so that
// a restart sums in the order of the run it continues. Left unsorted (the
// first step sorts) when the snapshot has no such positions.
void restore_grid_order(SolverState& s) {
  const ParticleSet& p = s.particles;
  if (!(s.grid.slack > 0.0)) return;
  bool unsorted = false;
  for (const Vec& r : p.grid_position) unsorted = unsorted || !r.allFinite();
  if (any_over_ranks(s.slabs.comm, unsorted)) return;  // the root holds the set: the same answer on every rank
  if (s.slabs.active()) {
    sort_decomposed(s.slabs, s.particles, s.grid, s.scratch, s.settings.domain, true);
    return;
  }
  sort_by_cell(p.grid_position, p.id, s.grid);
  permute(s.particles, s.grid.order, s.scratch);
}
}  // namespace

SolverState make_solver(const SolverSettings& settings, ParticleSet particles, const Communicator& comm) {
  SolverState s;
  s.settings = settings;
  s.slabs = make_slab_decomposition(comm);
  s.slabs.imbalance_limit = settings.numerics.rebalance_above;
  s.particles = std::move(particles);
  s.grid = make_neighbour_grid(settings.domain, settings.kernel.support_radius(), settings.neighbour_skin);
  s.grid.slab = settings.numerics.slab_axis;
  if (s.settings.numerics.dt_floor <= 0.0) {
    // Default floor: a millionth of the time step the case starts with.
    const TimeStepLimits l = time_step_limits(settings.kernel.smoothing_length, settings.fluid.sound_speed,
                                              max_over_ranks(comm, max_speed(s.particles)),
                                              diffusion_limit_coefficient(settings), settings.fluid.body_force.norm());
    s.settings.numerics.dt_floor = 1e-6 * (settings.numerics.fixed_dt > 0 ? settings.numerics.fixed_dt : l.min());
  }
  update_pressure(s.particles, s.settings.fluid, bulk_viscosity(s.settings));
  restore_grid_order(s);
  for (std::uint64_t id : s.particles.id) s.open_flux.next_id = std::max(s.open_flux.next_id, id + 1);
  s.open_flux.next_id = std::numeric_limits<std::uint64_t>::max() -
                        min_over_ranks(comm, std::numeric_limits<std::uint64_t>::max() - s.open_flux.next_id);
  return s;
}

SolverState gathered_state(const SolverState& s, const std::vector<std::uint8_t>* keep) {
  SolverState w;
  w.settings = s.settings;
  w.time = s.time;
  w.step = s.step;
  w.last_dt = s.last_dt;
  w.open_flux = s.open_flux;
  w.grid_sorts = s.grid_sorts;
  w.particles = allgather_owned(s.slabs, s.particles, s.grid, keep);
  w.grid = make_neighbour_grid(s.settings.domain, s.settings.kernel.support_radius(), s.settings.neighbour_skin);
  w.grid.slab = s.grid.slab;
  // After open faces changed the set, one process's is unsorted too (its grid outdated): left as gathered.
  if (!s.slabs.holds_whole_set && !s.slabs.owned_only) {
    // The cells of the last sort (with a skin, by the positions then; without, any grid is outdated).
    const std::vector<Vec>& key = w.grid.slack > 0.0 ? w.particles.grid_position : w.particles.position;
    sort_by_cell(key, w.particles.id, w.grid);
    permute(w.particles, w.grid.order, w.scratch);
  }
  return w;
}

void take_back_owned(SolverState& s, const ParticleSet& gathered) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> by_id(gathered.size());
  for (std::size_t j = 0; j < gathered.size(); ++j) by_id[j] = {gathered.id[j], static_cast<std::uint32_t>(j)};
  std::sort(by_id.begin(), by_id.end());
  ParticleSet& p = s.particles;
  for (const auto& [begin, end] : owned_runs(s.slabs, p, s.grid))
    for (std::size_t i = begin; i < end; ++i) {
      const auto it = std::lower_bound(by_id.begin(), by_id.end(), std::make_pair(p.id[i], std::uint32_t{0}));
      if (it == by_id.end() || it->first != p.id[i]) continue;
      const std::size_t j = it->second;
      for_each_field([&](const FieldInfo&, auto member) { (p.*member)[i] = (gathered.*member)[j]; });
    }
  refresh_halo_all(s.slabs, p);
}

namespace {
// The time step of the state's settings and rates at this max |v|, m/s.
double time_step_at(const SolverState& s, double max_speed) {
  if (s.settings.numerics.fixed_dt > 0.0) return s.settings.numerics.fixed_dt;
  const TimeStepLimits l = time_step_limits(s.settings.kernel.smoothing_length, s.settings.fluid.sound_speed,
                                            max_speed, diffusion_limit_coefficient(s.settings),
                                            s.rates.max_acceleration);
  return l.min();
}
}  // namespace

double next_time_step(const SolverState& s) {
  return time_step_at(s, max_over_ranks(s.slabs.comm, max_speed(s.particles)));
}


namespace {
// The buffers' fields (update_buffer_fields); a decomposed run's halo copies
// take them from their owners, whose mirror points see all their fluid.
void update_buffers(SolverState& s) {
  const SolverSettings& cfg = s.settings;
  ParticleSet& p = s.particles;
  s.inflow_face_pressure = update_buffer_fields(p, s.grid, cfg.kernel, cfg.fluid, cfg.open, s.time,
                                                s.open_flux.inflow_mean_pressure, s.slabs.comm);
  refresh_halo(s.slabs, p.velocity, p.velocity_previous, p.density, p.density_previous, p.pressure);
}

// The neighbour grid (sorted when outdated) and, every smoothing_period steps,
// density smoothing (Eq. 5), after the buffers' fields; t0 is the clock at
// the start, returns the clock after them.
double sort_and_smooth(SolverState& s, double t0) {
  const SolverSettings& cfg = s.settings;
  ParticleSet& p = s.particles;
  if (grid_outdated(s)) sort_into_grid(s);
  double t1 = omp_get_wtime();
  s.times.neighbour_grid += t1 - t0;

  if (cfg.numerics.smoothing_coefficient > 0.0 && s.step % cfg.numerics.smoothing_period == 0) {
    // The smoothing reads the buffers' densities: set them from the fluid as
    // it is now (the particles have moved since compute_rates set them).
    if (cfg.open.any()) update_buffers(s);
    smooth_density(p, s.grid, cfg.kernel, cfg.numerics.smoothing_coefficient, s.smoothing_scratch);
    refresh_halo(s.slabs, p.density, p.density_previous);
    double t2 = omp_get_wtime();
    s.times.smoothing += t2 - t1;
    t1 = t2;
  }
  return t1;
}

// This step's rates (s.rates): pressure, the wall and buffer fields, the packed
// pair fields and the pair loop; euler picks the level the viscous term sees.
// Returns max |v|, m/s.
double compute_rates(SolverState& s, bool euler) {
  const SolverSettings& cfg = s.settings;
  ParticleSet& p = s.particles;
  const double nu_b = bulk_viscosity(cfg);
  update_pressure(p, cfg.fluid, nu_b);  // Eq. 6
  // The reorder's scratch set is idle until the next step: its velocity array
  // holds the viscous velocity field (saves 16 bytes per particle).
  std::vector<Vec>& viscous_velocity = s.scratch.velocity;
  const std::vector<Vec>& level = euler ? p.velocity : p.velocity_previous;
  // The boundary particles' sums walk the fluid alone, the dynamic boundary
  // particles' continuity in the same walk (the pair loop then reads it).
  build_fluid_runs(p, s.fluid_runs);
  const bool wall_continuity = !cfg.boundary_model.extrapolate_pressure;
  if (!wall_continuity) s.pair_fields.wall_density_rate.clear();
  const std::size_t rubble =
      boundary_fields(p, level, s.grid, cfg.kernel, cfg.fluid, cfg.boundary_model, viscous_velocity, s.fluid_runs,
                      wall_continuity ? &s.pair_fields.wall_density_rate : nullptr);
  if (s.slabs.active()) {  // the walls' fields, from the fluid of their owners
    refresh_halo(s.slabs, viscous_velocity);
    if (cfg.boundary_model.extrapolate_pressure || any_over_ranks(s.slabs.comm, rubble > 0))
      refresh_halo(s.slabs, p.pressure, p.density, p.density_previous);
  }
  const bool open = cfg.open.any();
  if (open) update_buffers(s);
  const double food_diffusivity = cfg.food.enabled ? cfg.food.diffusivity * cfg.food.diffusion_scale : 0.0;
  const bool single_rows =
      mixed_precision_loop(cfg.numerics.mixed_precision_pairs, food_diffusivity, cfg.repulsion);
  const bool transport = cfg.background_pressure > 0.0;
  const double speed = pack_pair_fields(p, level, viscous_velocity, s.pair_fields, single_rows,
                                        transport ? &p.background_acceleration : nullptr, s.last_dt);  // max |v|, m/s
  if (food_diffusivity > 0.0) pack_food_fields(p, s.pair_fields);
  if (transport && open) clamp_transport_near_inflow(s.pair_fields, cfg.open, cfg.kernel.support_radius());
  const double delta = cfg.numerics.density_diffusion;
  if (delta > 0.0 && single_rows) pack_diffusion_fields(p, cfg.fluid.reference_density, s.pair_fields);
  compute_interactions(s.pair_fields, s.grid, cfg.kernel, cfg.fluid, cfg.repulsion, cfg.boundary_model,
                       cfg.background_pressure, s.rates, food_diffusivity, cfg.numerics.mixed_precision_pairs,
                       cfg.numerics.shifting_coefficient > 0.0, delta);
  // The mixed-precision loop summed the delta-SPH term where it could; else its own pass.
  if (!s.rates.density_diffusion_rate.empty()) s.diffusion_rate.swap(s.rates.density_diffusion_rate);
  else if (delta > 0.0)
    density_diffusion_rate(p, s.grid, cfg.kernel, cfg.fluid, delta, s.diffusion_rate, s.fluid_runs);
  // The next step's correction (pack_transport_fields); the rates' old array is overwritten next step.
  if (transport) p.background_acceleration.swap(s.rates.background_acceleration);
  if (nu_b > 0.0) {  // the next step's bulk viscous pressure (update_pressure reads the fluid's)
    std::copy_n(s.rates.density_rate.begin(), p.size(), p.density_rate.begin());
    if (s.slabs.active()) refresh_halo(s.slabs, p.density_rate);
  }
  s.rates.max_acceleration = max_over_ranks(s.slabs.comm, s.rates.max_acceleration);
  return max_over_ranks(s.slabs.comm, speed);
}

// Moves the particles by dt with this step's rates, the food with them, and
// across the open faces; returns the first particle out of the domain or not
// finite (the particle count when there is none).
std::size_t move_particles(SolverState& s, double dt, bool euler) {
  const SolverSettings& cfg = s.settings;
  ParticleSet& p = s.particles;
  const bool transport = cfg.background_pressure > 0.0;
  StepMotion motion{dt, euler, cfg.numerics.shifting_coefficient, cfg.kernel.smoothing_length};
  if (transport)
    for (int d = 0; d < kDimension; ++d) motion.transport_dv[d] = s.pair_fields.dv[d].data();
  std::size_t first_bad = integrate_step(p, s.rates, motion, cfg.domain);
  // A decomposed run's halo moved with garbage rates: a bad particle among the owned alone.
  if (s.slabs.active()) first_bad = first_bad_particle(p, cfg.domain, s.grid);
  if (cfg.numerics.density_diffusion > 0.0) apply_density_diffusion(p, s.diffusion_rate, dt);
  if (cfg.food.enabled) {
    integrate_food(p, s.rates.food_rate, dt);  // diffusion; the advection is the particles' motion
    relax_food(p, cfg.food.relaxation_zones, cfg.food.relaxation_time, dt);
  }
  if (s.slabs.active()) {  // the halo takes its owners' state
    refresh_halo_step(s.slabs, p);
    if (cfg.food.enabled) refresh_halo(s.slabs, p.food);
  }
  if (cfg.open.any()) {
    if (cfg.open.non_reflecting_inflow) {  // p_mean: the face's pressure averaged over relaxation_time
      double& mean = s.open_flux.inflow_mean_pressure;
      mean += dt / cfg.open.inflow_config.relaxation_time * (s.inflow_face_pressure - mean);
    }
    s.pair_ids = p.id;
    // The particle count and order change here.
    // The set changed: marked in the particles (grid_outdated), so that the
    // next step sorts, and so does a restart from a snapshot of this state.
    if (s.slabs.active()) {
      cross_open_faces(p, cfg.open, s.time + dt, s.open_flux, s.crossing, s.scratch, s.slabs, s.grid);
      first_bad = s.slabs.owned_only ? first_bad_particle(p, cfg.domain) : first_bad_particle(p, cfg.domain, s.grid);
    } else {
      if (cross_open_faces(p, cfg.open, s.time + dt, s.open_flux, s.crossing, s.scratch) && p.size() > 0)
        p.grid_position[0] = Vec::Constant(std::numeric_limits<double>::quiet_NaN());
      first_bad = first_bad_particle(p, cfg.domain);
    }
  }
  return first_bad;
}
}  // namespace

StepFailure advance_step(SolverState& s, double max_dt) {
  const SolverSettings& cfg = s.settings;
  const double t1 = sort_and_smooth(s, omp_get_wtime());

  // The first step has no previous state, and every euler_every-th step is an Euler step.
  const bool euler = s.step == 0 || (s.step + 1) % cfg.numerics.euler_every == 0;
  const double speed = compute_rates(s, euler);  // max |v|, m/s
  double t2 = omp_get_wtime();
  s.times.interactions += t2 - t1;

  double dt = time_step_at(s, speed);
  if (dt < cfg.numerics.dt_floor && dt < max_dt) {
    std::ostringstream m;
    m << "time step collapsed to " << dt << " s (floor " << cfg.numerics.dt_floor << " s) at t = " << s.time << " s";
    return {true, m.str()};
  }
  dt = std::min(dt, max_dt);
  const std::size_t first_bad = move_particles(s, dt, euler);
  s.times.integration += omp_get_wtime() - t2;

  s.time += dt;
  s.last_dt = dt;
  ++s.step;
  const ParticleSet& p = s.particles;
  if (s.slabs.active()) return failure_over_ranks(s.slabs.comm, p, first_bad, cfg.domain, s.time);
  return first_bad == p.size() ? StepFailure{} : particle_failure(p, first_bad, cfg.domain, s.time);
}

bool grid_outdated(const SolverState& s) {
  if (!(s.grid.slack > 0.0)) return true;
  if (s.slabs.owned_only) return true;  // the same on every rank: the halo was dropped
  const ParticleSet& p = s.particles;
  const double slack2 = s.grid.slack * s.grid.slack;
  const std::size_t n = p.size();
  bool moved = false;  // the largest displacement is the same on any thread count
#pragma omp parallel for schedule(static) reduction(|| : moved)
  for (std::size_t i = 0; i < n; ++i) moved = moved || !((p.position[i] - p.grid_position[i]).squaredNorm() <= slack2);
  return any_over_ranks(s.slabs.comm, moved);
}

void refresh_grid(SolverState& s) {
  if (grid_outdated(s)) sort_into_grid(s);
}

StepFailure advance_to(SolverState& s, double t) {
  while (s.time < t * (1.0 - 1e-12)) {
    const StepFailure f = advance_step(s, t - s.time);
    if (f.failed) return f;
  }
  return {};
}

std::size_t first_bad_particle(const ParticleSet& p, const Domain& domain) {
  return first_bad_particle(p, domain, CellGrid{});
}

std::size_t first_bad_particle(const ParticleSet& p, const Domain& domain, const CellGrid& grid) {
  const std::size_t n = p.size();
  const auto [begin, end] = grid.owned_particles(n);
  std::size_t first_bad = n;
#pragma omp parallel for schedule(static) reduction(min : first_bad)
  for (std::size_t i = begin; i < end; ++i)
    if (is_bad_particle(p, i, domain)) first_bad = std::min(first_bad, i);
  return first_bad;
}

StepFailure failure_over_ranks(const Communicator& comm, const ParticleSet& p, std::size_t first_bad,
                               const Domain& domain, double time) {
  // The bad particle of least id on any rank: its owner words the failure.
  const std::uint64_t none = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t id = min_over_ranks(comm, first_bad < p.size() ? p.id[first_bad] : none);
  if (id == none) return {};
  const bool mine = first_bad < p.size() && p.id[first_bad] == id;
  int owner = 0;
  const std::vector<int> ranks = all_ints(comm, mine ? comm.rank : -1);
  for (int r : ranks) owner = std::max(owner, r);
  const std::string message = mine ? particle_failure(p, first_bad, domain, time).message : std::string();
  return {true, broadcast_text(comm, message, owner)};
}

StepFailure check_particles(const ParticleSet& p, const Domain& domain, double time) {
  const std::size_t i = first_bad_particle(p, domain);
  return i == p.size() ? StepFailure{} : particle_failure(p, i, domain, time);
}

StepFailure particle_failure(const ParticleSet& p, std::size_t i, const Domain& domain, double time) {
  std::ostringstream m;
  m.precision(6);
  m << "particle id " << p.id[i] << " ";
  const auto text = [](const Vec& v) {
    std::ostringstream s;
    s.precision(6);
    for (int d = 0; d < kDimension; ++d) s << (d ? ", " : "(") << v[d];
    s << ")";
    return s.str();
  };
  if (!std::isfinite(p.density[i]) || p.density[i] <= 0.0) m << "has density " << p.density[i] << " kg/m^3";
  else if (!p.velocity[i].allFinite()) m << "has velocity " << text(p.velocity[i]) << " m/s";
  else if (!p.position[i].allFinite()) m << "has position " << text(p.position[i]);
  else
    m << "left the domain at " << text(p.position[i]) << " m, domain " << text(domain.min) << "-" << text(domain.max);
  m << " at t = " << time << " s";
  return {true, m.str()};
}

double fluid_kinetic_energy(const ParticleSet& p) {
  return deterministic_sum(p.size(), [&](std::size_t i) {
    return is_fluid(p.kind[i]) ? 0.5 * p.mass[i] * p.velocity[i].squaredNorm() : 0.0;
  });
}

double total_mass(const ParticleSet& p) {
  return deterministic_sum(p.size(), [&](std::size_t i) { return p.mass[i]; });
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
