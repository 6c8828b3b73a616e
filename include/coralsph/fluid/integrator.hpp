#pragma once
// Verlet time integration (Monaghan 1994) with an Euler step every N steps to
// keep odd and even steps coupled (paper Section 2.1), Skillen-Lind shifting
// (Eq. 8-9) and the check of every particle, in one pass over the particles
// (each pass over the whole set streams it from memory: three passes cost
// more than the arithmetic they do).
#include <cmath>
#include <cstddef>

#include "coralsph/core/neighbours.hpp"
#include "coralsph/core/particles.hpp"
#include "coralsph/fluid/interactions.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// What one step of integrate_step does besides the update itself.
struct StepMotion {
  double dt = 0.0;                   // s
  bool euler_step = false;           // an Euler step instead of a Verlet step
  double shifting_coefficient = 0.0; // A of Eq. 9; 0: no shifting
  double smoothing_length = 0.0;     // h, m (Eq. 9)
  // dv = transport velocity - velocity, m/s, per particle and axis
  // (PairFields::dv, packed for this step); null without the transport velocity.
  const double* transport_dv[kDimension] = {};
};

// Advances fluid positions, velocities and all densities by dt from the rates
// of the current state. Boundary particles keep their position and prescribed
// velocity; their density evolves (dynamic boundary particles). The buffer
// particles of open boundaries move with the velocity their face gave them,
// r+ = r + dt v, at the density it gave them (a zero rate).
//   Verlet: v+ = v- + 2 dt a,  rho+ = rho- + 2 dt Drho,  r+ = r + dt (v + dv) + dt^2 a / 2
//   Euler:  v+ = v  +   dt a,  rho+ = rho  +   dt Drho,  r+ = r + dt (v + dv) + dt^2 a / 2
// dv = motion.transport_dv (null: dv = 0, without the transport velocity).
// Then a fluid particle shifts by dr = -A h |v+| dt grad C (Eq. 8-9, rates.
// concentration_gradient; fluid/equations/shifting.hpp). (Taylor corrections of the
// shifted particle's velocity and density were tried and did not change the
// cavity results; docs/numerics.md.)
// The state before the step becomes the "previous" state.
// Returns the first particle that is_bad_particle after the step (the size
// of the set if none): the check_particles of the moved set.
std::size_t integrate_step(ParticleSet& particles, const InteractionRates& rates, const StepMotion& motion,
                           const Domain& domain);

// A particle with a NaN or Inf in its position, velocity or density, a
// density <= 0, or a position outside the domain on a non-periodic axis.
inline bool is_bad_particle(const ParticleSet& p, std::size_t i, const Domain& domain) {
  bool ok = true;
  for (int a = 0; a < kDimension; ++a) ok = ok && std::isfinite(p.position[i][a]);
  for (int a = 0; a < kDimension; ++a) ok = ok && std::isfinite(p.velocity[i][a]);
  ok = ok && std::isfinite(p.density[i]) && p.density[i] > 0.0;
  for (int a = 0; a < kDimension && ok; ++a)
    if (!domain.periodic[a]) ok = p.position[i][a] >= domain.min[a] && p.position[i][a] <= domain.max[a];
  return !ok;
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
