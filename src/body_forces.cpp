#include "coralsph/body_forces.hpp"

namespace coralsph {

namespace {
// The sums of one fluid particle over the particles of one body.
struct BodySums {
  double px = 0.0, py = 0.0;  // pressure (and repulsion) acceleration, m/s^2
  MorrisSum morris;           // the viscous sum before its factor
};

// The pair terms of fluid particle i with its neighbours: per body the sums
// above, and over every neighbour the Morris moment that sets i's
// renormalisation (as in the pair loop of src/physics.cpp).
void fluid_body_sums(const PairFields& f, const CellGrid& grid, const WendlandKernel& kernel, double support2,
                     double eta2, const WallRepulsion& repulsion, const std::vector<std::int32_t>& body_of,
                     std::size_t i, std::vector<BodySums>& sums, double& moment) {
  const double xi = f.x[i], yi = f.y[i];
  const double r02 = repulsion.cutoff * repulsion.cutoff;
  const bool repel = repulsion.enabled && repulsion.strength > 0.0;
  int cx, cy;
  cell_of_point(grid, xi, yi, cx, cy);
  MorrisSum all;
  for_each_neighbour_range(grid, cx, cy, [&](std::uint32_t b, std::uint32_t e, double sx, double sy) {
    const double bx = xi - sx, by = yi - sy;
    for (std::uint32_t j = b; j < e; ++j) {
      const double dx = bx - f.x[j], dy = by - f.y[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= support2 || j == i) continue;
      const double fw = kernel.gradient_factor(r2);
      const double v_fw = f.volume[j] * fw;
      add_morris_term(v_fw, r2, eta2, 0.0, 0.0, all);
      const std::int32_t body = body_of[j];
      if (body < 0) continue;
      BodySums& s = sums[body];
      add_pressure_term(f.p_over_rho2[i], f.p_over_rho2[j], f.mass[j] * fw, dx, dy, s.px, s.py);  // Eq. 4
      add_morris_term(v_fw, r2, eta2, f.wx[i] - f.wx[j], f.wy[i] - f.wy[j], s.morris);
      if (repel && r2 < r02) add_wall_repulsion(repulsion.strength, r02, r2, dx, dy, s.px, s.py);  // Eq. 18
    }
  });
  moment = all.laplacian_moment;
}
}  // namespace

std::vector<BodyForce> body_forces(const PairFields& f, const CellGrid& grid, const WendlandKernel& kernel,
                                   const FluidProperties& fluid, const WallRepulsion& repulsion,
                                   const std::vector<std::int32_t>& body_of, std::size_t bodies) {
  const std::size_t n = f.x.size();
  const double support2 = kernel.support_radius() * kernel.support_radius();
  const double eta2 = morris_eta2(kernel.smoothing_length);
  const double two_mu = 2.0 * fluid.dynamic_viscosity;
  // Per particle and body, so that the sum below runs in a fixed order.
  std::vector<BodyForce> part(n * bodies);
#pragma omp parallel
  {
    std::vector<BodySums> sums(bodies);
#pragma omp for schedule(dynamic, 512)
    for (std::size_t i = 0; i < n; ++i) {
      if (f.boundary[i]) continue;
      std::fill(sums.begin(), sums.end(), BodySums{});
      double moment = 0.0;
      fluid_body_sums(f, grid, kernel, support2, eta2, repulsion, body_of, i, sums, moment);
      MorrisSum scale_sum;
      scale_sum.laplacian_moment = moment;
      const double scale = morris_scale(scale_sum, two_mu, f.volume[i] / f.mass[i], fluid.renormalise_viscous_operator);
      for (std::size_t b = 0; b < bodies; ++b) {
        // The reaction on the body: minus what it does to fluid particle i.
        part[i * bodies + b].pressure = -f.mass[i] * Vec(sums[b].px, sums[b].py);
        part[i * bodies + b].viscous = -f.mass[i] * scale * Vec(sums[b].morris.x, sums[b].morris.y);
      }
    }
  }
  std::vector<BodyForce> out(bodies);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t b = 0; b < bodies; ++b) {
      out[b].pressure += part[i * bodies + b].pressure;
      out[b].viscous += part[i * bodies + b].viscous;
    }
  return out;
}

std::vector<std::int32_t> body_of_ids(const std::vector<std::uint64_t>& ids, const std::vector<BodyIds>& bodies) {
  std::vector<std::int32_t> body_of(ids.size(), -1);
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (std::size_t b = 0; b < bodies.size(); ++b)
      if (ids[i] >= bodies[b].first && ids[i] < bodies[b].end) body_of[i] = static_cast<std::int32_t>(b);
  return body_of;
}

std::vector<BodyForce> last_step_body_forces(const SolverState& s, const std::vector<BodyIds>& bodies) {
  const std::vector<std::uint64_t>& ids = s.settings.open.any() ? s.pair_ids : s.particles.id;
  const SolverSettings& cfg = s.settings;
  return body_forces(s.pair_fields, s.grid, cfg.kernel, cfg.fluid, cfg.repulsion, body_of_ids(ids, bodies),
                     bodies.size());
}

}  // namespace coralsph
