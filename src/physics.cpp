#include "coralsph/physics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

void compute_interactions(const ParticleSet& p, const std::vector<Vec>& viscous_velocity, const CellGrid& grid,
                          const WendlandKernel& kernel, const FluidProperties& fluid, const WallRepulsion& repulsion,
                          InteractionRates& rates) {
  const std::size_t n = p.size();
  rates.resize(n);
  const double support2 = kernel.support_radius() * kernel.support_radius();
  const double inv_h = 1.0 / kernel.smoothing_length;
  const double grad_factor = kernel.grad_factor;
  const double mu = fluid.dynamic_viscosity;
  const double eta2 = 0.01 * kernel.smoothing_length * kernel.smoothing_length;  // Morris's eta^2 = 0.01 h^2
  const double r0 = repulsion.cutoff;
  const double r02 = r0 * r0;
  const double lj_strength = repulsion.enabled ? repulsion.strength : 0.0;
  const Vec body_force = fluid.body_force;
  const bool renormalise = fluid.renormalise_viscous_operator;
  double max_acc2 = 0.0;

#pragma omp parallel for schedule(dynamic, 256) reduction(max : max_acc2)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec vi = p.velocity[i];
    const double rhoi = p.density[i];
    double drho = 0.0;
    if (!is_fluid(p.kind[i])) {
      // Dynamic boundary particles: continuity only (Crespo et al. 2007).
      for_each_neighbour(grid, p.position, i, support2, [&](std::uint32_t j, const Vec& rij, double r2) {
        const double r = std::sqrt(r2);
        const double t = 1.0 - 0.5 * r * inv_h;
        const double fw = grad_factor * t * t * t;
        drho += p.mass[j] * fw * (vi - p.velocity[j]).dot(rij);  // Eq. 3
      });
      rates.density_rate[i] = drho;
      rates.acceleration[i].setZero();
      rates.concentration_gradient[i].setZero();
      continue;
    }
    const double pi_term = p.pressure[i] / (rhoi * rhoi);
    const Vec wi = viscous_velocity[i];
    Vec acc = Vec::Zero();
    Vec viscous = Vec::Zero();
    Vec grad_c = Vec::Zero();
    double laplacian_moment = 0.0;  // sum V_j fw r^4/(r^2+eta^2); -D for an exact operator
    for_each_neighbour(grid, p.position, i, support2, [&](std::uint32_t j, const Vec& rij, double r2) {
      const double r = std::sqrt(r2);
      const double t = 1.0 - 0.5 * r * inv_h;
      const double fw = grad_factor * t * t * t;  // grad W = r_ij fw
      const double mj = p.mass[j];
      const double rhoj = p.density[j];
      const Vec vij = vi - p.velocity[j];
      drho += mj * fw * vij.dot(rij);  // Eq. 3
      // Eq. 4: symmetric pressure term and Morris viscosity, r_ij . grad W = r^2 fw.
      const double pressure_term = -mj * (pi_term + p.pressure[j] / (rhoj * rhoj)) * fw;
      const double morris = fw * r2 / (r2 + eta2);
      acc += pressure_term * rij;
      viscous += (mj * 2.0 * mu * morris / (rhoi * rhoj)) * (wi - viscous_velocity[j]);
      const double vj_fw = mj / rhoj * fw;
      grad_c += vj_fw * rij;  // Eq. 10
      laplacian_moment += vj_fw * r2 * r2 / (r2 + eta2);
      if (r2 < r02 && !is_fluid(p.kind[j])) {
        // Eq. 18 with p1 = 12, p2 = 6 and dx = r0: D[(r0/r)^12 - (r0/r)^6] r_ij / r^2.
        const double s2 = r02 / r2;
        const double s6 = s2 * s2 * s2;
        acc += (lj_strength * (s6 * s6 - s6) / r2) * rij;
      }
    });
    // Renormalised Morris operator: scaled so that it is exact for quadratic
    // velocity fields on the local particle arrangement (on the initial lattice
    // at h = 1.3 dx the plain sum is 3.7 % low; docs/numerics.md).
    if (renormalise && laplacian_moment < 0.0) viscous *= -static_cast<double>(kDimension) / laplacian_moment;
    acc += viscous + body_force;
    rates.density_rate[i] = drho;
    rates.acceleration[i] = acc;
    rates.concentration_gradient[i] = grad_c;
    max_acc2 = std::max(max_acc2, acc.squaredNorm());
  }
  rates.max_acceleration = std::sqrt(max_acc2);
}

void viscous_velocity_field(const ParticleSet& p, const std::vector<Vec>& level, const CellGrid& grid,
                            const WendlandKernel& kernel, bool ghost_no_slip, std::vector<Vec>& out) {
  const std::size_t n = p.size();
  out.resize(n);
  const double support2 = kernel.support_radius() * kernel.support_radius();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (is_fluid(p.kind[i]) || !ghost_no_slip) {
      out[i] = level[i];
      continue;
    }
    Vec sum = Vec::Zero();
    double weight = 0.0;
    for_each_neighbour(grid, p.position, i, support2, [&](std::uint32_t j, const Vec&, double r2) {
      if (!is_fluid(p.kind[j])) return;
      const double w = kernel.value(std::sqrt(r2));
      sum += w * level[j];
      weight += w;
    });
    out[i] = weight > 0.0 ? Vec(2.0 * p.velocity[i] - sum / weight) : p.velocity[i];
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
      const double rhoj = p.density[j];
      sum += p.mass[j] * (rhoi - rhoj) * kernel.value(std::sqrt(r2)) / (0.5 * (rhoi + rhoj));  // Eq. 5
    });
    scratch[i] = rhoi - coefficient * sum;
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
    if (!is_fluid(p.kind[i])) continue;
    const double diffusion = a * h * p.velocity[i].norm() * dt;  // Eq. 9
    p.position[i] -= diffusion * grad_c[i];                       // Eq. 8
  }
}

double TimeStepLimits::min() const { return std::min({acoustic, viscous, force}); }

TimeStepLimits time_step_limits(double h, double c, double vmax, double nu, double amax) {
  const double inf = std::numeric_limits<double>::infinity();
  TimeStepLimits l;
  l.acoustic = 0.25 * h / (c + vmax);
  l.viscous = nu > 0.0 ? 0.125 * h * h / nu : inf;
  l.force = amax > 0.0 ? 0.25 * std::sqrt(h / amax) : inf;
  return l;
}

double max_speed(const ParticleSet& p) {
  double m2 = 0.0;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(max : m2)
  for (std::size_t i = 0; i < n; ++i) m2 = std::max(m2, p.velocity[i].squaredNorm());
  return std::sqrt(m2);
}

}  // namespace coralsph
