#pragma once
// The passes over the particles' densities (src/fluid/density_and_pressure.cpp):
// the pressure from the density (Eq. 6) and density smoothing (Eq. 5).
#include <vector>

#include "coralsph/core/kernel.hpp"
#include "coralsph/core/neighbours.hpp"
#include "coralsph/core/particles.hpp"
#include "coralsph/fluid/fluid_properties.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// p = tait_pressure(rho) + p_b for every particle (Eq. 6, fluid/equations/equation_of_state.hpp).
void update_pressure(ParticleSet& particles, const FluidProperties& fluid);

// Density smoothing, Eq. 5 (Ozbulut et al. 2014), for fluid particles over all
// neighbours. The same correction is applied to the Verlet previous density so
// that the next Verlet step does not undo it. scratch holds the new densities.
// Pair term: fluid/equations/density_smoothing.hpp.
void smooth_density(ParticleSet& particles, const CellGrid& grid, const WendlandKernel& kernel,
                    double coefficient, std::vector<double>& scratch);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
