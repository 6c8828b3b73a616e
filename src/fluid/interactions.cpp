#include "coralsph/fluid/interactions.hpp"

#include <cmath>
#include <cstdint>

#include "coralsph/fluid/detail/pair_terms.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

void InteractionRates::resize(std::size_t n, bool with_concentration_gradient) {
  density_rate.resize(n);
  acceleration.resize(n);
  if (with_concentration_gradient) concentration_gradient.resize(n);
  else concentration_gradient.clear();
}

namespace {
using namespace detail;

PairArrays pair_arrays(const PairFields& f) {
  PairArrays a;
  for (int d = 0; d < kDimension; ++d) {
    a.r[d] = f.r[d].data();
    a.v[d] = f.v[d].data();
    a.w[d] = f.w[d].data();
    a.dv[d] = f.dv[d].data();
  }
  a.mass = f.mass.data();
  a.volume = f.volume.data();
  a.p_rho2 = f.p_over_rho2.data();
  a.food = f.food.data();
  a.density = f.density.data();
  a.boundary = f.boundary.data();
  a.single = f.single.data();
  a.single_transport = f.single_transport.data();
  if (f.wall_density_rate.size() == f.size()) a.wall_density_rate = f.wall_density_rate.data();
  if (f.single_diffusion.size() == f.size()) a.single_diffusion = f.single_diffusion.data();
  return a;
}

PairConstants pair_constants(const WendlandKernel& kernel, const FluidProperties& fluid,
                             const WallRepulsion& repulsion, double food_diffusivity, double background_pressure) {
  PairConstants c;
  c.kernel = kernel;
  c.support2 = kernel.support_radius() * kernel.support_radius();
  c.two_mu = 2.0 * fluid.dynamic_viscosity;
  c.eta2 = morris_eta2(kernel.smoothing_length);
  c.r02 = repulsion.cutoff * repulsion.cutoff;
  c.lj_strength = repulsion.strength;
  c.repel = repulsion.enabled && repulsion.strength > 0.0;
  c.renormalise = fluid.renormalise_viscous_operator;
  for (int d = 0; d < kDimension; ++d) c.f[d] = fluid.body_force[d];
  c.food_d = food_diffusivity;
  c.background_pressure = background_pressure;
  return c;
}

// The one fused pair loop of compute_interactions; kTransport adds the
// transport-velocity terms, kFood the food's diffusion (templates, so that
// the paper's scheme pays nothing for them). With mixed precision it runs
// over lane groups (pair_loop_lanes.cpp), else particle by particle in double
// (pair_loop_double.cpp).
template <bool kTransport, bool kFood>
void interactions(const PairFields& f, const CellGrid& grid, const WendlandKernel& kernel,
                  const FluidProperties& fluid, const WallRepulsion& repulsion, const BoundaryModel& model,
                  double food_diffusivity, double background_pressure, bool mixed_precision, bool gradient,
                  double density_diffusion, InteractionRates& rates) {
  const std::size_t n = f.size();
  rates.resize(n, gradient);
  if (kTransport) rates.background_acceleration.resize(n);
  else rates.background_acceleration.clear();
  if (kFood) rates.food_rate.resize(n);
  else rates.food_rate.clear();
  const PairArrays a = pair_arrays(f);
  PairConstants c = pair_constants(kernel, fluid, repulsion, food_diffusivity, background_pressure);
  const bool boundary_continuity = !model.extrapolate_pressure;
  // Without the single-precision rows (pack_pair_fields, pack_transport_fields) the double loop.
  const bool rows = f.single.size() == n && (!kTransport || f.single_transport.size() == n);
  const bool lanes = mixed_precision_loop(mixed_precision, food_diffusivity, repulsion) && rows;
  const bool diffusion = density_diffusion > 0.0 && lanes && a.single_diffusion;
  if (diffusion) {
    const double sound = fluid.sound_speed;
    c.diffusion_scale = density_diffusion * kernel.smoothing_length * sound;
    const Vec g = hydrostatic_density_gradient(fluid.reference_density, fluid.body_force, sound * sound);
    for (int d = 0; d < kDimension; ++d) c.hydrostatic[d] = g[d];
    rates.density_diffusion_rate.assign(n, 0.0);
  } else {
    rates.density_diffusion_rate.clear();
  }
  const double max_acc2 = lanes ? lane_pair_loop<kTransport, kFood>(a, c, grid, n, boundary_continuity, gradient, rates)
                                : double_pair_loop<kTransport, kFood>(a, c, grid, n, boundary_continuity, rates);
  rates.max_acceleration = std::sqrt(max_acc2);
}
}  // namespace

void compute_interactions(const PairFields& fields, const CellGrid& grid, const WendlandKernel& kernel,
                          const FluidProperties& fluid, const WallRepulsion& repulsion, const BoundaryModel& model,
                          double background_pressure, InteractionRates& rates, double food_diffusivity,
                          bool mixed_precision, bool concentration_gradient, double density_diffusion) {
  const bool transport = background_pressure > 0.0;
  const bool food = food_diffusivity > 0.0;
  const double d = food_diffusivity, pb = background_pressure;
  const bool m = mixed_precision, g = concentration_gradient;
  const double delta = density_diffusion;
  if (transport && food)
    interactions<true, true>(fields, grid, kernel, fluid, repulsion, model, d, pb, m, g, delta, rates);
  else if (transport)
    interactions<true, false>(fields, grid, kernel, fluid, repulsion, model, d, pb, m, g, delta, rates);
  else if (food)
    interactions<false, true>(fields, grid, kernel, fluid, repulsion, model, d, pb, m, g, delta, rates);
  else
    interactions<false, false>(fields, grid, kernel, fluid, repulsion, model, d, pb, m, g, delta, rates);
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
