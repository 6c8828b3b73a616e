#include "coralsph/fluid/density_and_pressure.hpp"

#include <cmath>

#include "coralsph/fluid/equations/density_diffusion.hpp"
#include "coralsph/fluid/equations/density_smoothing.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

void update_pressure(ParticleSet& p, const FluidProperties& fluid, double bulk_viscosity) {
  // A local copy, so that the stores into pressure cannot alias the constants
  // (p + 0.0 is p for every pressure Eq. 6 gives, so p_b = 0 costs an add, no bits).
  const FluidProperties f = fluid;
  const std::size_t n = p.size();
  double* pressure = p.pressure.data();
  const double* density = p.density.data();
  if (!(bulk_viscosity > 0.0)) {
#pragma omp parallel for simd schedule(static)
    for (std::size_t i = 0; i < n; ++i) pressure[i] = f.pressure(density[i]);
    return;
  }
  // The fluid's alone: a particle that a growth step made coral keeps its
  // last rate as fluid until the next pair loop.
  const double nu_b = bulk_viscosity;
  const double* rate = p.density_rate.data();
  const Kind* kind = p.kind.data();
#pragma omp parallel for simd schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    pressure[i] = is_fluid(kind[i]) ? f.pressure(density[i]) + nu_b * rate[i] : f.pressure(density[i]);
}

// Flattened: its walks of every cell numbering inlined, as the default's
// alone would be (core/neighbours.hpp, for_each_block_range_across).
__attribute__((flatten)) void smooth_density(ParticleSet& p, const CellGrid& grid, const WendlandKernel& kernel,
                                              double coefficient, std::vector<double>& scratch) {
  const std::size_t n = p.size();
  scratch.resize(n);
  const double support2 = kernel.support_radius() * kernel.support_radius();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    const double rhoi = p.density[i];
    if (!is_fluid(p.kind[i])) {
      scratch[i] = rhoi;
      continue;
    }
    double sum = 0.0;
    for_each_neighbour(grid, p.position, i, support2, [&](std::uint32_t j, const Vec&, double r2) {
      sum += density_smoothing_term(p.mass[j], rhoi, p.density[j], kernel.value(std::sqrt(r2)));  // Eq. 5
    });
    scratch[i] = smoothed_density(rhoi, coefficient, sum);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    p.density_previous[i] += scratch[i] - p.density[i];
    p.density[i] = scratch[i];
  }
}

void density_diffusion_rate(const ParticleSet& p, const CellGrid& grid, const WendlandKernel& kernel,
                            const FluidProperties& fluid, double delta, std::vector<double>& rate,
                            const FluidRuns& fluid_runs) {
  const std::size_t n = p.size();
  rate.assign(n, 0.0);
  const double support2 = kernel.support_radius() * kernel.support_radius();
  const double c = fluid.sound_speed;
  const double scale = delta * kernel.smoothing_length * c;
  const Vec hydrostatic_gradient = hydrostatic_density_gradient(fluid.reference_density, fluid.body_force, c * c);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_fluid(p.kind[i])) continue;
    const double rhoi = p.density[i];
    double sum = 0.0;
    for_each_fluid_neighbour(grid, fluid_runs, p.position, i, support2, [&](std::uint32_t j, const Vec& rij, double r2) {
      const double v_fw = p.mass[j] / p.density[j] * kernel.gradient_factor(r2);
      sum += density_diffusion_term(v_fw, rhoi, p.density[j], -hydrostatic_gradient.dot(rij));
    });
    rate[i] = scale * sum;
  }
}

void apply_density_diffusion(ParticleSet& p, const std::vector<double>& rate, double dt) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    p.density[i] += dt * rate[i];
    p.density_previous[i] += dt * rate[i];
  }
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
