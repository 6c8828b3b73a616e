#pragma once
// The solver loop: one time step is neighbour grid -> density smoothing ->
// equation of state -> interactions -> time step -> integration with shifting
// and the particle check (-> food).
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "coralsph/core/deterministic_sum.hpp"
#include "coralsph/fluid/food_transport.hpp"
#include "coralsph/core/kernel.hpp"
#include "coralsph/core/neighbours.hpp"
#include "coralsph/fluid/open_boundaries.hpp"
#include "coralsph/core/particles.hpp"
#include "coralsph/fluid/interactions.hpp"
#include "coralsph/parallel/domain_slabs.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// Wall-clock seconds spent in each phase (for the benchmark and the log).
struct PhaseTimes {
  double neighbour_grid = 0, interactions = 0, smoothing = 0, output = 0;
  double integration = 0;  // with the shifting, the particle check and the open faces' crossings
  double total() const { return neighbour_grid + interactions + integration + smoothing + output; }
};

// The numerics.* and time.* keys the solver takes as the case gives them;
// the member defaults are the schema's (tests/unit/test_config.cpp checks them).
struct SolverNumerics {
  int euler_every = 50;                 // an Euler step every N Verlet steps
  double smoothing_coefficient = 0.05;  // epsilon of Eq. 5
  int smoothing_period = 20;            // steps between density smoothings
  double density_diffusion = 0.0;       // delta of the delta-SPH term (0: off)
  double bulk_viscosity_coefficient = 0.0;  // beta of the bulk viscosity nu_b = beta h c (0: off)
  double shifting_coefficient = 2.0;    // A of Eq. 9
  bool mixed_precision_pairs = true;    // numerics.pair_precision (compute_interactions)
  double fixed_dt = 0.0;                // s; 0: from the three limits
  double dt_floor = 0.0;                // s; a step below it fails the run (0: 1e-6 of the first step)
  double rebalance_above = 0.1;         // SlabDecomposition::imbalance_limit of a run over several processes
  int slab_axis = kSlabAxis;            // numerics.slab_axis: the neighbour grid's outermost axis (CellGrid::slab)
};

struct SolverSettings {
  WendlandKernel kernel;
  FluidProperties fluid;
  WallRepulsion repulsion;
  Domain domain;
  SolverNumerics numerics;
  double neighbour_skin = 0.0;  // m: the grid is re-sorted once a particle has moved skin / 2 (core/neighbours.hpp)
  BoundaryModel boundary_model;
  double background_pressure = 0.0;  // p_b of the transport velocity, Pa; 0 = particles move with v
  OpenBoundaries open;  // inflow and outflow buffers (none: the step is that of a closed domain)
  FoodSettings food;  // off: the solver never touches the food fields
};

// The diffusivity that the viscous time-step limit 0.125 h^2 / nu must
// respect, m^2/s: nu, or the food's D where food is on and D > nu.
double diffusion_limit_coefficient(const SolverSettings& settings);
// The bulk viscosity nu_b = beta h c of numerics.bulk_viscosity, m^2/s (0: off).
double bulk_viscosity(const SolverSettings& settings);

struct SolverState {
  SolverSettings settings;
  ParticleSet particles;
  double time = 0.0;          // s
  std::uint64_t step = 0;     // steps taken
  double last_dt = 0.0;       // s
  OpenFlux open_flux;         // with open boundaries: ids given, mass in and out
  double inflow_face_pressure = 0.0;  // Pa: a non-reflecting inflow's p_face of the step (update_buffer_fields)
  // Working storage, reused every step (no allocation in the time loop).
  CellGrid grid;
  ParticleSet scratch;
  InteractionRates rates;
  std::vector<double> smoothing_scratch;
  FluidRuns fluid_runs;  // the fluid particles, rebuilt each step for the boundary particles' walk
  std::vector<double> diffusion_rate;  // the step's delta-SPH rate (density_diffusion_rate), kg/m^3/s
  PairFields pair_fields;
  // With open boundaries, the ids of pair_fields' particles: the crossings at
  // the end of a step reorder the particle set (body forces read the pair
  // fields after the step).
  std::vector<std::uint64_t> pair_ids;
  CrossingScratch crossing;
  std::uint64_t grid_sorts = 0;  // sorts into the neighbour grid so far (fewer than steps with a skin)
  PhaseTimes times;
  // The run's processes and this rank's slab (inactive for one process):
  // particles then holds the rank's own particles and their halo.
  SlabDecomposition slabs;
};

// A failed step: what went wrong, where and when.
struct StepFailure {
  bool failed = false;
  std::string message;
};

// A decomposed run (comm over several processes) starts from the whole
// particle set on the root (the other ranks pass none): the first sort
// sends each rank its slab.
SolverState make_solver(const SolverSettings& settings, ParticleSet particles, const Communicator& comm = {});

// A decomposed run's owned particles that keep picks (a flag a local
// particle; null: all), as one process holds them, on every rank, with the
// grid sorted as the run's last sort: the growth loop's colony-wide passes
// run on it (coral/growth_loop.cpp). Needs state.slabs.active().
SolverState gathered_state(const SolverState& state, const std::vector<std::uint8_t>* keep = nullptr);
// The owned particles' values from gathered (after gathered_state), by id,
// and their halo copies refreshed: the run goes on as one process would.
void take_back_owned(SolverState& state, const ParticleSet& gathered);

// The time step the three limits allow now (or the fixed one).
double next_time_step(const SolverState& state);

// One time step of at most max_dt seconds.
StepFailure advance_step(SolverState& state, double max_dt);

// Whether the neighbour grid must be sorted again before it is searched: it
// has no skin, a particle has moved more than half the skin since the last
// sort, or the open faces changed the set since (a particle's grid_position
// is NaN: new particles have no sort position, and the crossings mark the set
// in grid_position itself, so that a snapshot carries it to a restart).
bool grid_outdated(const SolverState& state);

// A grid that matches the particles as they are, for searches between steps
// (the growth loop's), sorted as at the start of a step when grid_outdated.
// The order is a function of the positions at the sort and the ids
// (sort_by_cell), so the next step finds the order it would have made anyway.
void refresh_grid(SolverState& state);

// Steps until time t (the last step is shortened to land on t exactly).
StepFailure advance_to(SolverState& state, double t);

// NaN/Inf in any field, or a particle outside the domain on a non-periodic
// axis (is_bad_particle, fluid/integrator.hpp): the failure that names the first.
StepFailure check_particles(const ParticleSet& particles, const Domain& domain, double time);
// The first particle that is_bad_particle (the size of the set if none).
std::size_t first_bad_particle(const ParticleSet& particles, const Domain& domain);
// The same among the particles the grid's process owns (a decomposed run's halo left out).
std::size_t first_bad_particle(const ParticleSet& particles, const Domain& domain, const CellGrid& grid);
// A decomposed run's failure: the bad particle of least id over all ranks
// (first_bad: this rank's, or the set's size), the same on every rank.
StepFailure failure_over_ranks(const Communicator& comm, const ParticleSet& particles, std::size_t first_bad,
                               const Domain& domain, double time);
// The failure of bad particle i at the given time, with what is wrong with it.
StepFailure particle_failure(const ParticleSet& particles, std::size_t i, const Domain& domain, double time);

// Sum over fluid particles of m |v|^2 / 2, J (per unit depth), in a fixed
// summation order so that it does not depend on the thread count.
double fluid_kinetic_energy(const ParticleSet& particles);
double total_mass(const ParticleSet& particles);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
