#include "coralsph/fluid/density_and_pressure.hpp"

#include <cmath>

#include "coralsph/fluid/equations/density_smoothing.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

void update_pressure(ParticleSet& p, const FluidProperties& fluid) {
  // A local copy, so that the stores into pressure cannot alias the constants
  // (p + 0.0 is p for every pressure Eq. 6 gives, so p_b = 0 costs an add, no bits).
  const FluidProperties f = fluid;
  const std::size_t n = p.size();
  double* pressure = p.pressure.data();
  const double* density = p.density.data();
#pragma omp parallel for simd schedule(static)
  for (std::size_t i = 0; i < n; ++i) pressure[i] = f.pressure(density[i]);
}

void smooth_density(ParticleSet& p, const CellGrid& grid, const WendlandKernel& kernel, double coefficient,
                    std::vector<double>& scratch) {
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

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
