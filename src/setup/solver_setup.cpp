#include "coralsph/setup/solver_setup.hpp"

#include <cmath>
#include <sstream>

#include "coralsph/setup/particle_builder.hpp"

namespace coralsph {

SolverSettings make_solver_settings(const CaseConfig& c) {
  SolverSettings s;
  s.kernel = make_wendland_kernel(c.smoothing_length());
  s.fluid = c.fluid;
  s.repulsion = c.repulsion;
  s.boundary_model = c.boundary_model;
  s.numerics = c.numerics;
  const double rho0 = c.fluid.reference_density, sound = c.fluid.sound_speed;
  s.background_pressure = c.transport_velocity ? c.background_pressure_ratio * rho0 * sound * sound : 0.0;
  s.domain = make_domain(c);
  s.neighbour_skin = c.neighbour_skin();
  s.open = make_open_boundaries(c.inflow, c.outflow, c.spacing);
  s.food = c.food;
  s.food.diffusion_scale = lattice_laplacian_scale(s.kernel, c.spacing);
  return s;
}

SolverState make_solver(const CaseConfig& config) {
  return make_solver(make_solver_settings(config), build_particles(config));
}

void place_colony_seeds(ParticleSet& p, const CaseConfig& c) {
  const GrowthSettings& g = c.growth;
  const double dx = c.spacing;
  for (std::size_t k = 0; k < g.seed_points.size(); ++k) {
    const Vec point = g.seed_points[k];
    if (!seed_on_seabed(p, point, dx, g.rules.neighbour_radius_ratio)) {
      std::ostringstream m;
      m << c.source_path << ": growth.seed_points." << k << ": the seed point (" << point[0];
      for (int d = 1; d < kDimension; ++d) m << ", " << point[d];
      m << ") is not on the exposed seabed: expected a point within " << g.rules.neighbour_radius_ratio
        << " dx of a wall particle that touches fluid (e.g. on the seabed face)";
      throw CaseError(m.str());
    }
    const std::size_t seed = place_seed(p, point, g.rules.initial_reserves);
    // The seed column: fluid straight above the seed particle, up to seed_height above the face.
    const Vec base = p.position[seed];
    const double face = base[kUp] + 0.5 * dx;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!is_fluid(p.kind[i])) continue;
      const Vec r = p.position[i];
      bool above = true;  // within half a spacing of the seed's vertical line on every horizontal axis
      for (int d = 0; d < kUp; ++d) above = above && std::abs(r[d] - base[d]) < 0.5 * dx;
      if (above && r[kUp] > face && r[kUp] < face + g.seed_height) {
        p.kind[i] = Kind::live_coral;
        p.energetic_reserves[i] = g.rules.initial_reserves;
        p.velocity[i].setZero();
        p.velocity_previous[i].setZero();
      }
    }
  }
}

}  // namespace coralsph
