#include "coralsph/fluid/integrator.hpp"

#include <algorithm>

#include "coralsph/fluid/equations/shifting.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

namespace {
// Particle i's dv of this step.
Vec transport_correction(const StepMotion& motion, std::size_t i) {
  Vec dv;
  for (int d = 0; d < kDimension; ++d) dv[d] = motion.transport_dv[d][i];
  return dv;
}
}  // namespace

std::size_t integrate_step(ParticleSet& p, const InteractionRates& rates, const StepMotion& motion,
                           const Domain& domain) {
  const std::size_t n = p.size();
  const double dt = motion.dt;
  const bool euler_step = motion.euler_step;
  const double half_dt2 = 0.5 * dt * dt;
  const bool transport = motion.transport_dv[0] != nullptr;
  const bool shift = motion.shifting_coefficient > 0.0;
  std::size_t first_bad = n;
#pragma omp parallel for schedule(static) reduction(min : first_bad)
  for (std::size_t i = 0; i < n; ++i) {
    const double rho = p.density[i];
    const double rho_base = euler_step ? rho : p.density_previous[i];
    const double rho_dt = euler_step ? dt : 2.0 * dt;
    p.density_previous[i] = rho;
    p.density[i] = rho_base + rho_dt * rates.density_rate[i];
    const Vec v = p.velocity[i];
    const Vec v_base = euler_step ? v : p.velocity_previous[i];
    p.velocity_previous[i] = v;
    if (is_buffer(p.kind[i])) p.position[i] += dt * v;  // an open boundary's buffer: its face's velocity
    if (is_fluid(p.kind[i])) {
      const Vec& a = rates.acceleration[i];
      p.position[i] += dt * (transport ? Vec(v + transport_correction(motion, i)) : v) + half_dt2 * a;
      p.velocity[i] = v_base + (euler_step ? dt : 2.0 * dt) * a;
      if (shift)
        shift_particle(p.position[i], p.velocity[i], rates.concentration_gradient[i], motion.shifting_coefficient,
                       motion.smoothing_length, dt);  // Eq. 8-9
    }
    if (is_bad_particle(p, i, domain)) first_bad = std::min(first_bad, i);
  }
  return first_bad;
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
