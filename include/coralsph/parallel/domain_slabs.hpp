#pragma once
// Domain decomposition of one run over the processes of a Communicator:
// slabs of cell layers across the outermost axis of the neighbour grid
// (CellGrid::slab_axis, core/neighbours.hpp), each rank owning the particles sorted
// into its layers and holding copies (the halo) of the particles in the
// grid's reach of layers on either side, periodic images included.
//
// The results do not depend on the rank count: each rank sorts its particles
// and halo into the same cells, by id within a cell, as one process sorts
// them all, so every owned particle meets its neighbours in the same order;
// a rank computes only its owned particles (the pair loop's owned_particles,
// the lane groups of its layers) and copies the rest from their owners after
// each pass that changes them (refresh_halo). The global values (the time
// step, whether to sort) are exact reductions (parallel/communicator.hpp).
#include <cstdint>
#include <vector>

#include "coralsph/core/neighbours.hpp"
#include "coralsph/core/particles.hpp"
#include "coralsph/parallel/communicator.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

struct SlabDecomposition {
  Communicator comm;
  // Rank q owns the layers [first_layer[q], first_layer[q + 1]) along the grid's slab axis.
  std::vector<int> first_layer;
  // The partition is recomputed at a sort when the most loaded rank's load
  // (particle_load summed over its particles) exceeds the mean by more than
  // this fraction.
  double imbalance_limit = 0.1;
  std::uint64_t repartitions = 0;
  // Before the first sort: the root holds the whole particle set (as built
  // or read), the other ranks none; every particle a rank holds is its own.
  bool holds_whole_set = true;
  // Since the last sort: the local indices of the owned particles whose
  // copies rank q holds, in q's order (send[q]), and of the copies this rank
  // holds of rank q's particles (receive[q]).
  std::vector<std::vector<std::uint32_t>> send, receive;
  // Since open faces added or removed particles (cross_open_faces) and until
  // the next sort: the rank holds its own particles alone, owned_kept of
  // them as sorted then the new ones (one process holds every rank's kept
  // ones, in rank order, then every rank's new ones).
  bool owned_only = false;
  std::size_t owned_kept = 0;
  // The particles the growth loop's last colony-wide pass gathered on every
  // rank (coral/growth_loop.cpp: the colony and what lies within its reach).
  std::size_t colony_gathered = 0;
  bool active() const { return comm.parallel(); }
};

SlabDecomposition make_slab_decomposition(const Communicator& comm);

// A particle's share of a step's work, in fifths of a fluid particle's: 5
// for fluid and buffer particles, 2 for the rest (walls, bodies, seabed,
// coral), whose passes walk only the fluid near them (a wall particle costs
// 0.36 of a fluid one, measured in docs/parallel.md). Growth, which turns
// fluid into coral in place, thus lightens the colony's slabs.
constexpr std::uint64_t kFluidLoad = 5, kBoundaryLoad = 2;
inline std::uint64_t particle_load(Kind kind) {
  return is_fluid(kind) || is_buffer(kind) ? kFluidLoad : kBoundaryLoad;
}

// Slab boundaries for ranks from the load of each layer: each rank gets at
// least one unit of granularity layers (2 in 3D: whole 2 x 2 tiles of lane
// groups), each cut where the load before it is nearest its share.
// Deterministic: the same loads give the same partition on every rank.
std::vector<int> balance_slabs(const std::vector<std::uint64_t>& layer_load, int ranks, int granularity);
int owner_of_layer(const std::vector<int>& first_layer, int layer);
// The largest rank load over the mean, minus 1 (0: balanced).
double slab_imbalance(const std::vector<std::uint64_t>& layer_load, const std::vector<int>& first_layer);
// The partition to keep: first_layer while its imbalance is within limit,
// else balance_slabs' where that is better balanced. Whole layers may not
// split the load more evenly than the limit asks; two partitions as good
// would then trade places at every sort.
std::vector<int> rebalanced(const std::vector<int>& first_layer, const std::vector<std::uint64_t>& layer_load,
                            int granularity, double limit);

// The sort into the neighbour grid of a decomposed run: the owned particles
// wrapped on periodic axes, re-partitioned when unbalanced, moved to the
// rank that owns their layer, their halo copies sent, and the rank's set
// sorted by cell (by grid_position instead of position with
// by_grid_position: a restart's order). Fills the halo plan.
void sort_decomposed(SlabDecomposition& d, ParticleSet& particles, CellGrid& grid, ParticleSet& scratch,
                     const Domain& domain, bool by_grid_position);

// Copies the owners' values of fields into the halo copies, in one message a
// neighbour (instantiated for the solver's combinations of double and Vec).
template <class... T>
void refresh_halo(SlabDecomposition& d, std::vector<T>&... fields);
// The fields a time step changes (the Verlet state: position, velocity,
// density and their previous step, and the transport velocity's a_b), in
// one message a neighbour; the others change at a sort or a growth step,
// which send new copies, or the same way on the halo as on their owners.
void refresh_halo_step(SlabDecomposition& d, ParticleSet& particles);

// The owned particles of every rank at the root (the other ranks: empty), in
// rank order; write_snapshot writes them by id, as one process does. With
// keep (a flag a local particle), only those it picks.
ParticleSet gather_owned(const SlabDecomposition& d, const ParticleSet& particles, const CellGrid& grid,
                         const std::vector<std::uint8_t>* keep = nullptr);

// The same on every rank: the whole set in the order one process holds it
// after the same sort (the slabs' owned particles in rank order, each in
// cell order), for the colony-wide parts of the growth loop.
// With keep (a flag a local particle), only the owned particles it picks, in
// the same order: the colony's region of the growth loop.
ParticleSet allgather_owned(const SlabDecomposition& d, const ParticleSet& particles, const CellGrid& grid,
                            const std::vector<std::uint8_t>* keep = nullptr);

// Copies every field of the owned particles into their halo copies: after
// the growth loop changed fields that refresh_halo_step does not carry (a
// growth step's kinds and reserves, a break-down's rubble).
void refresh_halo_all(SlabDecomposition& d, ParticleSet& particles);

// deterministic_sum of term (a value a local particle) over the owned
// particles of every rank, in one process's order and blocks: the one
// process's sum to the bit, on every rank. The sum's state travels from
// rank to rank (pass_along_ranks), not the terms.
double deterministic_sum_owned(const SlabDecomposition& d, const ParticleSet& particles, const CellGrid& grid,
                               const std::vector<double>& term);

// The particles a rank owns, [first, second): of the grid's owned layers,
// or all of them when it holds its own alone (owned_only) or is one process.
std::pair<std::uint32_t, std::uint32_t> owned_range(const SlabDecomposition& d, const ParticleSet& particles,
                                                    const CellGrid& grid);
// A copy of the particles a rank owns (owned_range), in their order.
ParticleSet owned_set(const SlabDecomposition& d, const ParticleSet& particles, const CellGrid& grid);
// The owned particles as runs of indices whose values, each run joined over
// the ranks in rank order and the runs one after another, are in one
// process's order: the owned range, or with owned_only the kept ones and the new.
std::vector<std::pair<std::uint32_t, std::uint32_t>> owned_runs(const SlabDecomposition& d,
                                                                const ParticleSet& particles, const CellGrid& grid);

// The particles a rank owns and holds as halo, for tests and the log.
struct SlabCounts {
  std::size_t owned = 0, halo = 0;
  std::uint64_t load = 0;  // particle_load over the owned particles
};
SlabCounts slab_counts(const SlabDecomposition& d, const ParticleSet& particles, const CellGrid& grid);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
