#pragma once
// The force of the fluid on the bodies in the flow (geometry.obstacles),
// N per metre of depth. A body is made of dynamic boundary particles, which
// only the fluid feels: the momentum equation (Eq. 4) accelerates fluid
// particle i by a_ij for each body neighbour j. By the third law the fluid
// pushes the body with
//   F = - sum_i sum_{j in body} m_i a_ij,
// split into the pressure part (the symmetric pressure term of Eq. 4, which is
// antisymmetric in i and j, plus the wall repulsion of Eq. 18 where it is on)
// and the viscous part (the Morris term with the fluid particle's
// renormalisation factor, which takes the ghost velocity of the body's
// particles). It is what the fluid loses, so that the fluid's momentum
// balance and the body's force agree exactly (docs/open_boundaries.md).
#include <cstdint>
#include <string>
#include <vector>

#include "coralsph/fluid/interactions.hpp"
#include "coralsph/fluid/solver.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// A body's particles by id, [first, end) (setup/particle_builder.hpp,
// obstacle_ids, gives them in build order).
struct BodyIds {
  std::string name;
  std::uint64_t first = 0, end = 0;
};

struct BodyForce {
  Vec pressure = Vec::Zero();  // N/m
  Vec viscous = Vec::Zero();   // N/m
  Vec total() const { return pressure + viscous; }
};

// The force on each body from the pair fields and the cell grid of one step
// (those of compute_interactions); body_of[i] is the body of particle i
// (an index into the result) or -1. Results do not depend on the thread count,
// nor on the ranks of a decomposed run (comm: each rank's own particles'
// parts, summed over all in the order one process sums them).
std::vector<BodyForce> body_forces(const PairFields& fields, const CellGrid& grid, const WendlandKernel& kernel,
                                   const FluidProperties& fluid, const WallRepulsion& repulsion,
                                   const std::vector<std::int32_t>& body_of, std::size_t bodies,
                                   const Communicator& comm = {});

// body_of for the particles of the ids: the index of the body whose id range holds each, or -1.
std::vector<std::int32_t> body_of_ids(const std::vector<std::uint64_t>& ids, const std::vector<BodyIds>& bodies);

// The force on each body in the last step of the solver: from its pair
// fields, in their order (with open boundaries the particles were reordered
// after the pair loop; state.pair_ids holds the order).
std::vector<BodyForce> last_step_body_forces(const SolverState& state, const std::vector<BodyIds>& bodies);

// The fluid's energy budget at the start of one step, per metre of depth:
// its kinetic energy and the power of each part of Eq. 4 on it, sum_i m_i v_i
// . a_i over the fluid particles, split by the kind of neighbour. Over a
// window, the change of the kinetic energy is the integral of the powers'
// sum, up to the time integration's error and the density smoothing's and
// the shifting's work (docs/cavity_re10000.md, the energy budget).
struct EnergyBudget {
  double kinetic_energy = 0.0;       // J/m
  double moving_wall_power = 0.0;    // W/m: the moving walls' viscous force (a lid's work, less the dissipation beside it)
  double wall_viscous_power = 0.0;   // W/m: the other boundaries' viscous force (dissipation at fixed walls; <= 0)
  double fluid_viscous_power = 0.0;  // W/m: fluid-fluid viscous force, minus the dissipation in the fluid
  double pressure_power = 0.0;       // W/m: the pressure terms of all pairs and the wall force (Eq. 18)
  double body_force_power = 0.0;     // W/m: sum m v . F
  double transport_power = 0.0;      // W/m: the transport velocity's momentum term (0 without it)
  // The parts of pressure_power from boundary neighbours, Eq. 18 included,
  // W/m: the moving walls', and the other boundaries' (fixed walls, bodies,
  // coral, open-boundary buffers). The rest, the fluid-fluid pairs', is the
  // work of the fluid's own pressure, which under continuity pays or takes
  // the compressed water's elastic energy; these are the walls' work, which
  // no elastic energy of theirs pays for.
  double moving_wall_pressure_power = 0.0;
  double wall_pressure_power = 0.0;
};

// Every member of the budget with its name, in energy.csv's order after the
// time: the one list that the table's header, its rows and the sum follow.
struct EnergyColumn {
  const char* name;
  double EnergyBudget::*value;
};
inline constexpr EnergyColumn kEnergyColumns[] = {
    {"kinetic_energy", &EnergyBudget::kinetic_energy},
    {"moving_wall_power", &EnergyBudget::moving_wall_power},
    {"wall_viscous_power", &EnergyBudget::wall_viscous_power},
    {"fluid_viscous_power", &EnergyBudget::fluid_viscous_power},
    {"pressure_power", &EnergyBudget::pressure_power},
    {"body_force_power", &EnergyBudget::body_force_power},
    {"transport_power", &EnergyBudget::transport_power},
    {"moving_wall_pressure_power", &EnergyBudget::moving_wall_pressure_power},
    {"wall_pressure_power", &EnergyBudget::wall_pressure_power},
};

// The groups of neighbour that the budget tells apart.
inline constexpr int kEnergyFluid = 0, kEnergyFixedBoundary = 1, kEnergyMovingWall = 2, kEnergyGroups = 3;

// The budget from the pair fields and the cell grid of one step; group_of[j]
// is the group of particle j (energy_groups). Does not depend on the thread
// count, nor on the ranks of a decomposed run (comm, as body_forces).
EnergyBudget energy_budget(const PairFields& fields, const CellGrid& grid, const WendlandKernel& kernel,
                           const FluidProperties& fluid, const WallRepulsion& repulsion,
                           const std::vector<std::int32_t>& group_of, const Communicator& comm = {});

// The group of each particle of the pair fields: fluid (pair_kind, the pair
// fields' boundary flags), moving wall (moving), or another boundary.
std::vector<std::int32_t> energy_groups(const std::vector<std::uint8_t>& pair_kind, const std::vector<bool>& moving);

// The budget of the last step of the solver (its pair fields, in their order).
EnergyBudget last_step_energy_budget(const SolverState& state);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
