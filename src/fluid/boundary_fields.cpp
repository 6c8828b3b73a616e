#include "coralsph/fluid/boundary_fields.hpp"

#include <cmath>

#include "coralsph/fluid/equations/continuity.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

namespace {
// The model's choice for boundary particle i: its pressure extrapolated from
// the fluid (Eq. 27) or its density by continuity. Rubble falling through
// the water (a break-down, coral/collapse.hpp) is not at rest, as continuity
// takes a boundary particle (Eq. 3): its density would drift from that of
// the water around it (measured: -0.8 to +0.9 B in a 3D break-down,
// pressures that pressed water through the seabed). It takes the pressure of
// the water around it and lands with it.
bool extrapolates(const BoundaryModel& model, const ParticleSet& p, std::size_t i) {
  return model.extrapolate_pressure || (model.extrapolate_falling_rubble && is_falling(p, i));
}

// The pressure and density of Eq. 27 from the sums, Eq. 6 for the density.
void set_extrapolated_pressure(ParticleSet& p, std::size_t i, const WallFluidSums& sums, const FluidProperties& fluid) {
  const double b = fluid.tait_pressure_constant();
  const double pw = extrapolated_wall_pressure(sums, fluid.body_force, b);
  p.pressure[i] = pw;
  p.density[i] = tait_density(pw, fluid.reference_density, b);
  p.density_previous[i] = p.density[i];  // with a zero rate, the Verlet update then keeps it
}
}  // namespace

// Flattened: its walks of every cell numbering inlined, as the default's
// alone would be (core/neighbours.hpp, for_each_block_range_across).
__attribute__((flatten)) std::size_t boundary_fields(ParticleSet& p, const std::vector<Vec>& level, const CellGrid& grid,
                                                     const WendlandKernel& kernel, const FluidProperties& fluid,
                                                     const BoundaryModel& model, std::vector<Vec>& viscous_velocity,
                                                     const FluidRuns& fluid_runs,
                                                     std::vector<double>* wall_density_rate) {
  const std::size_t n = p.size();
  viscous_velocity.resize(n);
  if (wall_density_rate) wall_density_rate->assign(n, 0.0);
  const double support2 = kernel.support_radius() * kernel.support_radius();
  const bool linear = model.linear_ghost_velocity;
  // 0.1 h (0.13-0.18 dx at h = 1.3-1.8 dx): below the first fluid row's 0.5 dx,
  // so that it acts only where fluid has strayed to the face.
  const double min_height = 0.1 * kernel.smoothing_length;
  std::size_t extrapolated_rubble = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : extrapolated_rubble)
  for (std::size_t i = 0; i < n; ++i) {
    // Fluid: level itself; buffers: pack_pair_fields, update_buffer_fields.
    if (is_fluid(p.kind[i]) || is_buffer(p.kind[i])) continue;
    // Only a wall particle beside a plane face and a body's particle have a
    // way to their face; the others (coral, seabed, a wall's extended ends)
    // keep the mirror.
    const bool face = linear && p.wall_face[i] != Vec::Zero();
    const bool extrapolate = extrapolates(model, p, i);
    if (extrapolate && is_coral(p.kind[i])) ++extrapolated_rubble;
    WallFluidSums sums;
    double drho = 0.0;
    for_each_fluid_neighbour(grid, fluid_runs, p.position, i, support2, [&](std::uint32_t j, const Vec& rij, double r2) {
      if (wall_density_rate) {  // Eq. 3: a boundary particle does not move (its velocity in continuity is zero)
        Components u, d;
        for (int k = 0; k < kDimension; ++k) {
          u[k] = 0.0 - p.velocity[j][k];
          d[k] = rij[k];
        }
        drho += continuity_term(p.mass[j] * kernel.gradient_factor(r2), u, d);
      }
      const double w = kernel.value(std::sqrt(r2));
      add_ghost_velocity_neighbour(sums, w, level[j]);
      if (face) add_ghost_offset_neighbour(sums, w, rij);
      if (extrapolate) add_wall_pressure_neighbour(sums, w, p.pressure[j], p.density[j], rij);
    });
    if (wall_density_rate) (*wall_density_rate)[i] = extrapolate ? 0.0 : drho;
    viscous_velocity[i] = face ? linear_ghost_velocity(sums, p.velocity[i], p.wall_face[i], min_height)
                               : ghost_velocity(sums, p.velocity[i]);
    if (extrapolate) set_extrapolated_pressure(p, i, sums, fluid);
  }
  return extrapolated_rubble;
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
