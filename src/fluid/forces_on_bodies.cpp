#include "coralsph/fluid/forces_on_bodies.hpp"

#include <iterator>

#include <unordered_set>

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

namespace {
// The sums of one fluid particle over the particles of one group (a body, or
// a kind of neighbour for the energy budget).
struct BodySums {
  Components pressure{};   // pressure (and repulsion) acceleration, m/s^2
  MorrisSum morris;        // the viscous sum before its factor
  Components transport{};  // the transport velocity's momentum term, m/s^2 (where it is on)
};

Vec vec_of(const Components& c) {
  Vec v;
  for (int d = 0; d < kDimension; ++d) v[d] = c[d];
  return v;
}
Components components_at(const std::array<std::vector<double>, kDimension>& c, std::size_t i) {
  Components out;
  for (int d = 0; d < kDimension; ++d) out[d] = c[d][i];
  return out;
}

// The pair terms of fluid particle i with its neighbours: per group (the
// group of neighbour j is group_of[j], none where it is -1) the sums above,
// and over every neighbour the Morris moment that sets i's renormalisation
// (as in the pair loop of src/fluid/interactions.cpp).
void fluid_group_sums(const PairFields& f, const CellGrid& grid, const WendlandKernel& kernel, double support2,
                      double eta2, const WallRepulsion& repulsion, const std::vector<std::int32_t>& group_of,
                      bool transport_terms, std::size_t i, std::vector<BodySums>& sums, double& moment) {
  const Components ri = components_at(f.r, i), wi = components_at(f.w, i);
  const double r02 = repulsion.cutoff * repulsion.cutoff;
  const bool repel = repulsion.enabled && repulsion.strength > 0.0;
  // The transport term where asked for and on (pack_transport_fields filled its fields).
  const bool transport = transport_terms && f.dv[0].size() == f.size();
  MorrisSum all;
  for_each_neighbour_range(grid, cell_of_point(grid, ri), [&](std::uint32_t b, std::uint32_t e, const Vec& shift) {
    for (std::uint32_t j = b; j < e; ++j) {
      Components d;
      for (int k = 0; k < kDimension; ++k) d[k] = (ri[k] - shift[k]) - f.r[k][j];
      double r2 = d[0] * d[0];
      for (int k = 1; k < kDimension; ++k) r2 += d[k] * d[k];
      if (j == i) continue;
      const std::int32_t group = group_of[j];
      // Eq. 18: from boundary particles only, within r0 (which may reach past the support).
      if (repel && group >= 0 && f.boundary[j] && r2 < r02)
        add_wall_repulsion(repulsion.strength, r02, r2, d, sums[group].pressure);
      if (r2 >= support2) continue;
      const double fw = kernel.gradient_factor(r2);
      const double v_fw = f.volume[j] * fw;
      add_morris_term(v_fw, r2, eta2, Components{}, all);
      if (group < 0) continue;
      BodySums& s = sums[group];
      add_pressure_term(f.p_over_rho2[i], f.p_over_rho2[j], f.mass[j] * fw, d, s.pressure);  // Eq. 4
      Components u;
      for (int k = 0; k < kDimension; ++k) u[k] = wi[k] - f.w[k][j];
      add_morris_term(v_fw, r2, eta2, u, s.morris);
      if (!transport) continue;
      const TransportMotion mi{components_at(f.v, i), f.transport_row(i)};
      const TransportMotion mj{components_at(f.v, j), f.transport_row(j)};
      add_transport_momentum_term(f.mass[j] * fw, mi, mj, d, s.transport);
    }
  });
  moment = all.laplacian_moment;
}
// Calls each(i, sums, scale) for every fluid particle i, in parallel: its
// sums per group (fluid_group_sums, groups of them; the transport term only
// with transport_terms: the body forces do not use it) and the factor of its
// Morris sums (morris_scale, from the moment over all its neighbours).
template <class Each>
void for_each_fluid_group_sums(const PairFields& f, const CellGrid& grid, const WendlandKernel& kernel,
                               const FluidProperties& fluid, const WallRepulsion& repulsion,
                               const std::vector<std::int32_t>& group_of, std::size_t groups, bool transport_terms,
                               Each&& each) {
  const std::size_t n = f.size();
  const double support2 = kernel.support_radius() * kernel.support_radius();
  const double eta2 = morris_eta2(kernel.smoothing_length);
  const double two_mu = 2.0 * fluid.dynamic_viscosity;
  const auto [begin, end] = grid.owned_particles(n);  // a decomposed run's own particles
#pragma omp parallel
  {
    std::vector<BodySums> sums(groups);
#pragma omp for schedule(dynamic, 512)
    for (std::size_t i = begin; i < end; ++i) {
      if (f.boundary[i]) continue;
      std::fill(sums.begin(), sums.end(), BodySums{});
      MorrisSum all;
      fluid_group_sums(f, grid, kernel, support2, eta2, repulsion, group_of, transport_terms, i, sums,
                       all.laplacian_moment);
      each(i, sums, morris_scale(all, two_mu, f.volume[i] / f.mass[i], fluid.renormalise_viscous_operator));
    }
  }
}

}  // namespace

std::vector<BodyForce> body_forces(const PairFields& f, const CellGrid& grid, const WendlandKernel& kernel,
                                   const FluidProperties& fluid, const WallRepulsion& repulsion,
                                   const std::vector<std::int32_t>& body_of, std::size_t bodies,
                                   const Communicator& comm) {
  const std::size_t n = f.size();
  // Per particle and body, so that the sum below runs in a fixed order.
  std::vector<BodyForce> part(n * bodies);
  for_each_fluid_group_sums(f, grid, kernel, fluid, repulsion, body_of, bodies, false,
                            [&](std::size_t i, const std::vector<BodySums>& sums, double scale) {
                              for (std::size_t b = 0; b < bodies; ++b) {
                                // The reaction on the body: minus what it does to fluid particle i.
                                part[i * bodies + b].pressure = -f.mass[i] * vec_of(sums[b].pressure);
                                part[i * bodies + b].viscous = -f.mass[i] * scale * vec_of(sums[b].morris.sum);
                              }
                            });
  // The sum over the particles in one process's order: in a decomposed run
  // carried along the ranks, each adding its own particles.
  const auto [begin, end] = grid.owned_particles(n);
  const std::vector<double> sums =
      pass_along_ranks(comm, std::vector<double>(2 * kDimension * bodies, 0.0), [&](std::vector<double>& v) {
        for (std::size_t i = begin; i < end; ++i)
          for (std::size_t b = 0; b < bodies; ++b)
            for (int d = 0; d < kDimension; ++d) {
              v[(2 * b) * kDimension + d] += part[i * bodies + b].pressure[d];
              v[(2 * b + 1) * kDimension + d] += part[i * bodies + b].viscous[d];
            }
      });
  std::vector<BodyForce> out(bodies);
  for (std::size_t b = 0; b < bodies; ++b)
    for (int d = 0; d < kDimension; ++d) {
      out[b].pressure[d] = sums[(2 * b) * kDimension + d];
      out[b].viscous[d] = sums[(2 * b + 1) * kDimension + d];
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
                     bodies.size(), s.slabs.comm);
}

EnergyBudget energy_budget(const PairFields& f, const CellGrid& grid, const WendlandKernel& kernel,
                           const FluidProperties& fluid, const WallRepulsion& repulsion,
                           const std::vector<std::int32_t>& group_of, const Communicator& comm) {
  const Vec g = fluid.body_force;
  // Per fluid particle, so that the sum below runs in a fixed order.
  std::vector<EnergyBudget> part(f.size());
  for_each_fluid_group_sums(
      f, grid, kernel, fluid, repulsion, group_of, kEnergyGroups, true,
      [&](std::size_t i, const std::vector<BodySums>& sums, double scale) {
        const double m = f.mass[i];
        const Components v = components_at(f.v, i);
        auto viscous_power = [&](int group) { return m * scale * dot(v, sums[group].morris.sum); };
        auto pressure_power = [&](int group) { return m * dot(v, sums[group].pressure); };
        EnergyBudget& e = part[i];
        e.kinetic_energy = 0.5 * m * dot(v, v);
        e.fluid_viscous_power = viscous_power(kEnergyFluid);
        e.wall_viscous_power = viscous_power(kEnergyFixedBoundary);
        e.moving_wall_power = viscous_power(kEnergyMovingWall);
        e.wall_pressure_power = pressure_power(kEnergyFixedBoundary);
        e.moving_wall_pressure_power = pressure_power(kEnergyMovingWall);
        e.pressure_power = pressure_power(kEnergyFluid) + e.wall_pressure_power + e.moving_wall_pressure_power;
        Components gc;
        for (int d = 0; d < kDimension; ++d) gc[d] = g[d];
        for (const BodySums& group : sums) e.transport_power += m * dot(v, group.transport);
        e.body_force_power = m * dot(v, gc);
      });
  // The sum over the particles in one process's order: in a decomposed run
  // carried along the ranks, each adding its own particles.
  EnergyBudget out;
  const auto [begin, end] = grid.owned_particles(f.size());
  const std::vector<double> sums =
      pass_along_ranks(comm, std::vector<double>(std::size(kEnergyColumns), 0.0), [&](std::vector<double>& v) {
        for (std::size_t i = begin; i < end; ++i)
          for (std::size_t c = 0; c < v.size(); ++c) v[c] += part[i].*kEnergyColumns[c].value;
      });
  for (std::size_t c = 0; c < sums.size(); ++c) out.*kEnergyColumns[c].value = sums[c];
  return out;
}

std::vector<std::int32_t> energy_groups(const std::vector<std::uint8_t>& pair_kind, const std::vector<bool>& moving) {
  std::vector<std::int32_t> group(pair_kind.size());
  for (std::size_t i = 0; i < group.size(); ++i)
    group[i] = pair_kind[i] == kFluidPair ? kEnergyFluid : (moving[i] ? kEnergyMovingWall : kEnergyFixedBoundary);
  return group;
}

EnergyBudget last_step_energy_budget(const SolverState& s) {
  const SolverSettings& cfg = s.settings;
  const ParticleSet& p = s.particles;
  // Moving walls in the pair fields' order: that of the particle set, or with
  // open boundaries (which reorder it after the pair loop) that of pair_ids.
  std::vector<bool> moving(s.pair_fields.size());
  if (s.settings.open.any()) {
    std::unordered_set<std::uint64_t> moving_ids;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == Kind::moving_wall) moving_ids.insert(p.id[i]);
    for (std::size_t i = 0; i < moving.size(); ++i) moving[i] = moving_ids.count(s.pair_ids[i]) > 0;
  } else {
    for (std::size_t i = 0; i < moving.size(); ++i) moving[i] = p.kind[i] == Kind::moving_wall;
  }
  return energy_budget(s.pair_fields, s.grid, cfg.kernel, cfg.fluid, cfg.repulsion,
                       energy_groups(s.pair_fields.boundary, moving), s.slabs.comm);
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
