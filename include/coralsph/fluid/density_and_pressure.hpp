#pragma once
// The passes over the particles' densities (src/fluid/density_and_pressure.cpp):
// the pressure from the density (Eq. 6), density smoothing (Eq. 5) and
// density diffusion (delta-SPH).
#include <vector>

#include "coralsph/core/kernel.hpp"
#include "coralsph/core/neighbours.hpp"
#include "coralsph/core/particles.hpp"
#include "coralsph/fluid/fluid_properties.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// p = tait_pressure(rho) + p_b for every particle (Eq. 6, fluid/equations/equation_of_state.hpp),
// and with a bulk viscosity nu_b > 0 (m^2/s) + nu_b d rho / dt of the step
// before (ParticleSet::density_rate): -rho nu_b div v, the bulk viscous
// stress, which damps compression and leaves a divergence-free flow alone.
void update_pressure(ParticleSet& particles, const FluidProperties& fluid, double bulk_viscosity = 0.0);

// Density smoothing, Eq. 5 (Ozbulut et al. 2014), for fluid particles over all
// neighbours. The same correction is applied to the Verlet previous density so
// that the next Verlet step does not undo it. scratch holds the new densities.
// Pair term: fluid/equations/density_smoothing.hpp.
void smooth_density(ParticleSet& particles, const CellGrid& grid, const WendlandKernel& kernel,
                    double coefficient, std::vector<double>& scratch);

// The delta-SPH density diffusion rate of every particle, kg/m^3/s
// (fluid/equations/density_diffusion.hpp: delta h c sum_j psi_ij . grad W_ij V_j
// over fluid neighbours; 0 for the others), from the current densities.
// fluid_runs: the set's fluid particles (build_fluid_runs), the only neighbours it takes.
void density_diffusion_rate(const ParticleSet& particles, const CellGrid& grid, const WendlandKernel& kernel,
                            const FluidProperties& fluid, double delta, std::vector<double>& rate,
                            const FluidRuns& fluid_runs);
// The same, with the fluid runs of the particles as they are now.
inline void density_diffusion_rate(const ParticleSet& particles, const CellGrid& grid, const WendlandKernel& kernel,
                                   const FluidProperties& fluid, double delta, std::vector<double>& rate) {
  FluidRuns runs;
  build_fluid_runs(particles, runs);
  density_diffusion_rate(particles, grid, kernel, fluid, delta, rate, runs);
}

// Adds dt * rate to the density and to the Verlet previous density (the
// level the next Verlet step starts from), as smooth_density does with its
// correction: the diffusion is a forward-Euler step of its own. Added to the
// Verlet rate instead, a diffusion is unstable at any time step (the leapfrog
// amplifies its decaying modes by 1 + lambda dt a step).
void apply_density_diffusion(ParticleSet& particles, const std::vector<double>& rate, double dt);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
