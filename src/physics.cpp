#include "coralsph/physics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace coralsph {

void InteractionRates::resize(std::size_t n) {
  density_rate.resize(n);
  acceleration.resize(n);
  concentration_gradient.resize(n);
}

void update_pressure(ParticleSet& p, const FluidProperties& fluid) {
  const double rho0 = fluid.reference_density;
  const double b = fluid.tait_pressure_constant();
  const std::size_t n = p.size();
  double* pressure = p.pressure.data();
  const double* density = p.density.data();
#pragma omp parallel for simd schedule(static)
  for (std::size_t i = 0; i < n; ++i) pressure[i] = tait_pressure(density[i], rho0, b);
}

void PairFields::resize(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &wx, &wy, &mass, &volume, &p_over_rho2}) v->resize(n);
  boundary.resize(n);
}

void pack_pair_fields(const ParticleSet& p, const std::vector<Vec>& viscous_velocity, PairFields& f) {
  const std::size_t n = p.size();
  f.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    f.x[i] = p.position[i][0];
    f.y[i] = p.position[i][1];
    // Continuity sees how particles really move: boundary particles keep their
    // positions, so their kinematic velocity is zero even on a moving wall
    // (a belt: its surface slides but does not move). The prescribed wall
    // velocity acts through the viscous term (viscous_velocity). Otherwise the
    // ends of a cavity lid pump density without bound into their end particles.
    const bool fluid = is_fluid(p.kind[i]);
    f.vx[i] = fluid ? p.velocity[i][0] : 0.0;
    f.vy[i] = fluid ? p.velocity[i][1] : 0.0;
    f.wx[i] = viscous_velocity[i][0];
    f.wy[i] = viscous_velocity[i][1];
    const double inv_rho = 1.0 / p.density[i];
    f.mass[i] = p.mass[i];
    f.volume[i] = p.mass[i] * inv_rho;
    f.p_over_rho2[i] = p.pressure[i] * inv_rho * inv_rho;
    f.boundary[i] = fluid ? 0 : 1;
  }
}

void transport_velocity_correction(PairFields& f, const CellGrid& grid, const WendlandKernel& kernel,
                                   double background_pressure, double dt) {
  const std::size_t n = f.x.size();
  f.dvx.resize(n);
  f.dvy.resize(n);
  f.inverse_density.resize(n);
  double* inverse_density = f.inverse_density.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) inverse_density[i] = f.volume[i] / f.mass[i];
  const double support2 = kernel.support_radius() * kernel.support_radius();
  const double* x = f.x.data();
  const double* y = f.y.data();
  const double* mass = f.mass.data();
#pragma omp parallel for schedule(dynamic, 512)
  for (std::size_t i = 0; i < n; ++i) {
    if (f.boundary[i]) {
      f.dvx[i] = f.dvy[i] = 0.0;
      continue;
    }
    const double xi = x[i], yi = y[i];
    const double inv_rho_i = inverse_density[i];
    const double inv_rho2_i = inv_rho_i * inv_rho_i;
    int cx, cy;
    cell_of_point(grid, xi, yi, cx, cy);
    double ax = 0.0, ay = 0.0;
    for_each_neighbour_range(grid, cx, cy, [&](std::uint32_t b, std::uint32_t e, double sx, double sy) {
      const double bx = xi - sx, by = yi - sy;
      for (std::uint32_t j = b; j < e; ++j) {
        const double dx = bx - x[j], dy = by - y[j];
        const double r2 = dx * dx + dy * dy;
        if (r2 >= support2) continue;
        const double fw = kernel.gradient_factor(r2);
        const double inv_rho_j = inverse_density[j];
        // The symmetric pressure term of Eq. 4 for a uniform pressure p_b: zero
        // on a uniform arrangement, pointing away from where particles crowd.
        const double t = -background_pressure * mass[j] * fw * (inv_rho2_i + inv_rho_j * inv_rho_j);
        ax += t * dx;
        ay += t * dy;
      }
    });
    f.dvx[i] = dt * ax;
    f.dvy[i] = dt * ay;
  }
}

namespace {
// The pair loop of compute_interactions; kTransport adds the transport-velocity
// terms (a template, so that the paper's scheme pays nothing for them).
template <bool kTransport>
void interactions(const PairFields& f, const CellGrid& grid, const WendlandKernel& kernel,
                  const FluidProperties& fluid, const WallRepulsion& repulsion, const BoundaryModel& model,
                  InteractionRates& rates) {
  const std::size_t n = f.x.size();
  rates.resize(n);
  if (kTransport) rates.transport_correction.resize(n);
  else rates.transport_correction.clear();  // particles move with v
  const double support2 = kernel.support_radius() * kernel.support_radius();
  const double two_mu = 2.0 * fluid.dynamic_viscosity;
  const double eta2 = 0.01 * kernel.smoothing_length * kernel.smoothing_length;  // Morris's eta^2 = 0.01 h^2
  const double r02 = repulsion.cutoff * repulsion.cutoff;
  const bool repel = repulsion.enabled && repulsion.strength > 0.0;
  const double lj_strength = repulsion.strength;
  const bool renormalise = fluid.renormalise_viscous_operator;
  const double fx = fluid.body_force[0], fy = fluid.body_force[1];
  const double* x = f.x.data();
  const double* y = f.y.data();
  const double* vx = f.vx.data();
  const double* vy = f.vy.data();
  const double* wx = f.wx.data();
  const double* wy = f.wy.data();
  const double* mass = f.mass.data();
  const double* volume = f.volume.data();
  const double* p_rho2 = f.p_over_rho2.data();
  const std::uint8_t* boundary = f.boundary.data();
  const bool boundary_continuity = !model.extrapolate_pressure;
  const double* dvx = f.dvx.data();  // transport velocity - velocity (kTransport only)
  const double* dvy = f.dvy.data();
  const double* inverse_density = f.inverse_density.data();
  double max_acc2 = 0.0;

#pragma omp parallel for schedule(dynamic, 512) reduction(max : max_acc2)
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i];
    int cx, cy;
    cell_of_point(grid, xi, yi, cx, cy);
    double drho = 0.0;
    if (boundary[i]) {
      rates.acceleration[i].setZero();
      rates.concentration_gradient[i].setZero();
      if (kTransport) rates.transport_correction[i].setZero();
      rates.density_rate[i] = 0.0;  // extrapolated walls take their density from the fluid's pressure
      if (!boundary_continuity) continue;
      // Dynamic boundary particles: continuity only (Crespo et al. 2007), summed
      // over fluid neighbours as in DualSPHysics: boundary-boundary pairs would
      // let a moving lid shear the density of the fixed wall beneath its ends.
      for_each_neighbour_range(grid, cx, cy, [&](std::uint32_t b, std::uint32_t e, double sx, double sy) {
        const double bx = xi - sx, by = yi - sy;
        for (std::uint32_t j = b; j < e; ++j) {
          const double dx = bx - x[j], dy = by - y[j];
          const double r2 = dx * dx + dy * dy;
          if (r2 >= support2 || boundary[j]) continue;  // the self pair is a boundary pair too
          const double fw = kernel.gradient_factor(r2);
          drho += mass[j] * fw * ((vxi - vx[j]) * dx + (vyi - vy[j]) * dy);  // Eq. 3
        }
      });
      rates.density_rate[i] = drho;
      continue;
    }
    const double pri = p_rho2[i], wxi = wx[i], wyi = wy[i];
    const double dvxi = kTransport ? dvx[i] : 0.0, dvyi = kTransport ? dvy[i] : 0.0;
    const double inv_rho_i = kTransport ? inverse_density[i] : volume[i] / mass[i];
    double ax = 0.0, ay = 0.0;      // pressure and wall repulsion
    double vsx = 0.0, vsy = 0.0;    // Morris viscous sum (times 2 mu / rho_i below)
    double gcx = 0.0, gcy = 0.0;    // grad C, Eq. 10
    double laplacian_moment = 0.0;  // sum V_j fw r^4/(r^2+eta^2); -D for an exact operator
    for_each_neighbour_range(grid, cx, cy, [&](std::uint32_t b, std::uint32_t e, double sx, double sy) {
      const double bx = xi - sx, by = yi - sy;
      for (std::uint32_t j = b; j < e; ++j) {
        const double dx = bx - x[j], dy = by - y[j];
        const double r2 = dx * dx + dy * dy;
        if (r2 >= support2) continue;  // the self pair adds nothing: every term carries r_ij
        const double fw = kernel.gradient_factor(r2);
        const double m_fw = mass[j] * fw;
        if (kTransport) {
          // Continuity follows the particles, which move with the transport
          // velocity; the momentum equation gains div(rho v (vt - v)) / rho,
          // in the symmetric form of the pressure term (Adami et al. 2013).
          drho += m_fw * ((vxi + dvxi - vx[j] - dvx[j]) * dx + (vyi + dvyi - vy[j] - dvy[j]) * dy);
          const double inv_rho_j = inverse_density[j];
          const double si = (dvxi * dx + dvyi * dy) * inv_rho_i, sj = (dvx[j] * dx + dvy[j] * dy) * inv_rho_j;
          ax += m_fw * (vxi * si + vx[j] * sj);
          ay += m_fw * (vyi * si + vy[j] * sj);
        } else {
          drho += m_fw * ((vxi - vx[j]) * dx + (vyi - vy[j]) * dy);  // Eq. 3
        }
        const double pressure_term = -(pri + p_rho2[j]) * m_fw;    // Eq. 4, symmetric pressure
        ax += pressure_term * dx;
        ay += pressure_term * dy;
        const double v_fw = volume[j] * fw;
        gcx += v_fw * dx;  // Eq. 10
        gcy += v_fw * dy;
        const double morris = v_fw * r2 / (r2 + eta2);  // (m_j/rho_j) r_ij.grad W / (r^2 + eta^2)
        vsx += morris * (wxi - wx[j]);
        vsy += morris * (wyi - wy[j]);
        laplacian_moment += morris * r2;
      }
      if (!repel) return;
      for (std::uint32_t j = b; j < e; ++j) {
        if (!boundary[j]) continue;
        const double dx = bx - x[j], dy = by - y[j];
        const double r2 = dx * dx + dy * dy;
        if (r2 >= r02) continue;
        // Eq. 18 with p1 = 12, p2 = 6 and dx = r0: D[(r0/r)^12 - (r0/r)^6] r_ij / r^2.
        const double s2 = r02 / r2;
        const double s6 = s2 * s2 * s2;
        const double lj = lj_strength * (s6 * s6 - s6) / r2;
        ax += lj * dx;
        ay += lj * dy;
      }
    });
    // Renormalised Morris operator: scaled so that it is exact for quadratic
    // velocity fields on the local particle arrangement (on the initial lattice
    // at h = 1.3 dx the plain sum is 3.7 % low; docs/numerics.md).
    double viscous_scale = two_mu * inv_rho_i;  // 2 mu / rho_i
    if (renormalise && laplacian_moment < 0.0) viscous_scale *= -static_cast<double>(kDimension) / laplacian_moment;
    ax += viscous_scale * vsx + fx;
    ay += viscous_scale * vsy + fy;
    rates.density_rate[i] = drho;
    rates.acceleration[i] = Vec(ax, ay);
    rates.concentration_gradient[i] = Vec(gcx, gcy);
    if (kTransport) rates.transport_correction[i] = Vec(dvxi, dvyi);
    max_acc2 = std::max(max_acc2, ax * ax + ay * ay);
  }
  rates.max_acceleration = std::sqrt(max_acc2);
}
}  // namespace

void compute_interactions(const PairFields& fields, const CellGrid& grid, const WendlandKernel& kernel,
                          const FluidProperties& fluid, const WallRepulsion& repulsion, const BoundaryModel& model,
                          bool transport_velocity, InteractionRates& rates) {
  if (transport_velocity)
    interactions<true>(fields, grid, kernel, fluid, repulsion, model, rates);
  else
    interactions<false>(fields, grid, kernel, fluid, repulsion, model, rates);
}

void boundary_fields(ParticleSet& p, const std::vector<Vec>& level, const CellGrid& grid,
                     const WendlandKernel& kernel, const FluidProperties& fluid, const BoundaryModel& model,
                     std::vector<Vec>& viscous_velocity) {
  const std::size_t n = p.size();
  viscous_velocity.resize(n);
  const double support2 = kernel.support_radius() * kernel.support_radius();
  const double rho0 = fluid.reference_density;
  const double b = fluid.tait_pressure_constant();
  const Vec g = fluid.body_force;
  const bool extrapolate = model.extrapolate_pressure;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (is_fluid(p.kind[i])) {
      viscous_velocity[i] = level[i];
      continue;
    }
    WallFluidSums sums;
    for_each_neighbour(grid, p.position, i, support2, [&](std::uint32_t j, const Vec& rij, double r2) {
      if (!is_fluid(p.kind[j])) return;
      const double w = kernel.value(std::sqrt(r2));
      add_ghost_velocity_neighbour(sums, w, level[j]);
      if (!extrapolate) return;
      add_wall_pressure_neighbour(sums, w, p.pressure[j], p.density[j], rij);
    });
    viscous_velocity[i] = ghost_velocity(sums, p.velocity[i]);
    if (!extrapolate) continue;
    const double pw = extrapolated_wall_pressure(sums, g, b);
    p.pressure[i] = pw;
    p.density[i] = tait_density(pw, rho0, b);
    p.density_previous[i] = p.density[i];  // with a zero rate, the Verlet update then keeps it
  }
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

void apply_shifting(ParticleSet& p, const std::vector<Vec>& grad_c, double a, double h, double dt) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (is_fluid(p.kind[i])) shift_particle(p.position[i], p.velocity[i], grad_c[i], a, h, dt);  // Eq. 8-9
  }
}

double max_speed(const ParticleSet& p) {
  double m2 = 0.0;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(max : m2)
  for (std::size_t i = 0; i < n; ++i) m2 = std::max(m2, p.velocity[i].squaredNorm());
  return std::sqrt(m2);
}

}  // namespace coralsph
