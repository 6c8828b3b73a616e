#pragma once
// The passes of the WCSPH scheme of the paper, Section 2.1, over the particle
// set: functions take arrays and fill arrays, one header and source each:
//   fluid_properties.hpp      the fluid's constants
//   density_and_pressure.hpp  Tait pressure (Eq. 6), density smoothing (Eq. 5)
//   boundary_fields.hpp       the wall particles' ghost velocity and pressure
//   pair_fields.hpp           the pair loop's packed fields
//   interactions.hpp          the pair loop (this header; src/fluid/interactions.cpp,
//                             pair_loop_double.cpp, pair_loop_lanes.cpp; their shared
//                             inline pair terms in detail/pair_terms.hpp)
// This header includes the others. The equations themselves, each pair term an
// inline function, are in equations/ by name:
//   equation_of_state.hpp     Tait, Eq. 6-7
//   continuity.hpp            Eq. 3
//   momentum.hpp              Eq. 4: pressure term, Morris viscosity, body force
//   density_smoothing.hpp     Eq. 5
//   density_diffusion.hpp     delta-SPH density diffusion (option)
//   shifting.hpp              Skillen-Lind, Eq. 8-10
//   wall_repulsion.hpp        Lennard-Jones wall force, Eq. 18
//   transport_velocity.hpp    Adami et al. 2013 (option)
//   wall_boundary_fields.hpp  ghost velocity, extrapolated wall pressure (option)
//   food_diffusion.hpp        Cleary & Monaghan 1999 diffusion of the food (option)
//   time_step.hpp             acoustic, viscous and force limits
// and the kernel and its gradient in core/kernel.hpp (Eq. 1-2).
#include <vector>

#include "coralsph/fluid/equations/continuity.hpp"
#include "coralsph/fluid/equations/density_smoothing.hpp"
#include "coralsph/fluid/equations/equation_of_state.hpp"
#include "coralsph/fluid/equations/food_diffusion.hpp"
#include "coralsph/fluid/equations/momentum.hpp"
#include "coralsph/fluid/equations/shifting.hpp"
#include "coralsph/fluid/equations/time_step.hpp"
#include "coralsph/fluid/equations/transport_velocity.hpp"
#include "coralsph/fluid/equations/wall_boundary_fields.hpp"
#include "coralsph/fluid/equations/wall_repulsion.hpp"
#include "coralsph/core/kernel.hpp"
#include "coralsph/core/neighbours.hpp"
#include "coralsph/core/particles.hpp"
#include "coralsph/fluid/boundary_fields.hpp"
#include "coralsph/fluid/density_and_pressure.hpp"
#include "coralsph/fluid/fluid_properties.hpp"
#include "coralsph/fluid/pair_fields.hpp"

#ifndef CORALSPH_PAIR_LANES
#define CORALSPH_PAIR_LANES 8
#endif

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// Fluid particles per group of the mixed-precision pair loop, one float
// vector: a build setting (CMake's CORALSPH_PAIR_LANES: 16 on AMD Zen 5 with
// AVX-512, else 8; docs/numerics.md). The groups' origins depend on it, so
// it changes the results in the last bits of float, as the build does.
inline constexpr int kPairLanes = CORALSPH_PAIR_LANES;
static_assert(kPairLanes == 8 || kPairLanes == 16, "CORALSPH_PAIR_LANES: 8 or 16");

// Per-particle rates from one pass over the neighbours.
struct InteractionRates {
  std::vector<double> density_rate;         // d rho / dt, kg/m^3/s (Eq. 3)
  std::vector<Vec> acceleration;            // dv/dt, m/s^2 (Eq. 4 + Eq. 18); zero for boundaries
  std::vector<Vec> concentration_gradient;  // grad C, 1/m (Eq. 10); fluid only
  std::vector<Vec> background_acceleration; // a_b of the transport velocity, m/s^2; empty without it
  std::vector<double> food_rate;            // dC/dt of the food's diffusion, 1/s; empty without food
  // The delta-SPH rate (density_diffusion_rate's), kg/m^3/s, where the
  // mixed-precision loop sums it (compute_interactions); else empty.
  std::vector<double> density_diffusion_rate;
  double max_acceleration = 0.0;            // max |dv/dt| over fluid, m/s^2
  std::vector<std::uint32_t> lane_groups;   // workspace of the mixed-precision pair loop: its groups
  void resize(std::size_t n, bool with_concentration_gradient = true);
};

// Whether compute_interactions runs the mixed-precision loop with these
// arguments (it needs pack_pair_fields' single-precision rows then).
inline bool mixed_precision_loop(bool mixed_precision, double food_diffusivity, const WallRepulsion& repulsion) {
  return mixed_precision && !(food_diffusivity > 0.0) && !(repulsion.enabled && repulsion.strength > 0.0);
}

// One fused gather pass: continuity for all particles, momentum and the shifting
// gradient for fluid particles (the pair terms: fluid/equations/continuity.hpp,
// momentum.hpp, shifting.hpp, wall_repulsion.hpp, transport_velocity.hpp).
// Results do not depend on the thread count.
// With a background_pressure p_b > 0 (the transport velocity;
// pack_transport_fields first), fields.dv holds the transport correction:
// continuity follows the transport velocity, the momentum equation gains
// div(rho v (v~ - v)) / rho (the position update takes dv from fields too:
// StepMotion), and rates.background_acceleration gets a_b for the next step
// (zero for boundary particles). With p_b = 0 it is empty.
// The viscous term acts on fields.w: the base level of the coming update
// (v^{n-1} for a Verlet step, v^n for an Euler step), so that the viscous part
// is a stable forward step rather than a leapfrog step, which is unstable for
// diffusion at the 0.125 h^2/nu limit (docs/numerics.md).
// With food_diffusivity D > 0 (m^2/s; pack_food_fields first), rates.food_rate
// gets dC/dt of the food's diffusion (fluid/equations/food_diffusion.hpp) for fluid
// particles, 0 for the others; with D = 0 it is empty and nothing is computed.
// With mixed_precision (numerics.pair_precision: mixed; pack_pair_fields'
// single-precision rows first) the paper's scheme and the transport velocity
// (without food and Eq. 18: mixed_precision_loop) evaluate their pair terms in
// single precision for kPairLanes fluid particles at once, the consecutive
// particles of one row of cells (in 3D of a tile of 2 x 2 rows), each
// neighbour j against all of them (SIMD
// over i: no gathers), with positions relative to the group's first particle (dr in
// float from a double difference), the sums over the neighbours in float and
// the per-particle terms (viscous scale, body force, the transport
// velocity's own terms) in double (docs/numerics.md: what it costs in
// accuracy and gains in speed). Boundary particles, food and Eq. 18 are
// always double.
// Without concentration_gradient (no shifting: it is Eq. 8's alone)
// rates.concentration_gradient is empty and grad C is not summed.
// With density_diffusion delta > 0 in the mixed-precision loop (the single
// rows with pack_diffusion_fields first), the lanes sum
// the delta-SPH term (fluid/equations/density_diffusion.hpp) into
// rates.density_diffusion_rate, in single precision as the other pair terms
// (the sum's factor delta h c in double); otherwise it is empty.
void compute_interactions(const PairFields& fields, const CellGrid& grid, const WendlandKernel& kernel,
                          const FluidProperties& fluid, const WallRepulsion& repulsion, const BoundaryModel& model,
                          double background_pressure, InteractionRates& rates, double food_diffusivity = 0.0,
                          bool mixed_precision = false, bool concentration_gradient = true,
                          double density_diffusion = 0.0);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
