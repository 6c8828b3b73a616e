#pragma once
// What boundary particles show the fluid: the pass over them before the pair
// loop (src/fluid/boundary_fields.cpp; formulas in
// fluid/equations/wall_boundary_fields.hpp).
#include <vector>

#include "coralsph/core/kernel.hpp"
#include "coralsph/core/neighbours.hpp"
#include "coralsph/core/particles.hpp"
#include "coralsph/fluid/equations/wall_boundary_fields.hpp"
#include "coralsph/fluid/fluid_properties.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// One pass over boundary particles: the velocity field that the Morris viscous
// term sees and, with model.extrapolate_pressure, the boundary particles'
// pressure and density (fluid pressures must be current). Fluid particles see
// level[i] (v^n or v^{n-1}; their entries of viscous_velocity are left as
// they are: pack_pair_fields takes level); a boundary particle the no-slip ghost velocity
// 2 v_wall - v~, v~ the kernel (Shepard) average of level over its fluid
// neighbours (Adami, Hu & Adams 2012). Plain zero-velocity dynamic boundaries
// put the effective wall about 0.7 dx too far out (docs/numerics.md).
// fluid_runs: the set's fluid particles (build_fluid_runs), which are the
// only neighbours these sums take. With wall_density_rate, the same walk
// also sums each boundary particle's continuity rate (Eq. 3, over its fluid
// neighbours, the particle at rest: what the pair loop's
// boundary_density_rate sums, to the bit), 0 on fluid and buffers.
// Falling rubble (coral with a velocity, a break-down) takes its pressure
// from the fluid as under extrapolate_pressure; returns how many coral
// particles took their pressure from the fluid.
std::size_t boundary_fields(ParticleSet& particles, const std::vector<Vec>& level, const CellGrid& grid,
                     const WendlandKernel& kernel, const FluidProperties& fluid, const BoundaryModel& model,
                     std::vector<Vec>& viscous_velocity, const FluidRuns& fluid_runs,
                     std::vector<double>* wall_density_rate = nullptr);

// The same, with the fluid runs of the particles as they are now.
inline void boundary_fields(ParticleSet& particles, const std::vector<Vec>& level, const CellGrid& grid,
                            const WendlandKernel& kernel, const FluidProperties& fluid, const BoundaryModel& model,
                            std::vector<Vec>& viscous_velocity) {
  FluidRuns runs;
  build_fluid_runs(particles, runs);
  boundary_fields(particles, level, grid, kernel, fluid, model, viscous_velocity, runs);
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
