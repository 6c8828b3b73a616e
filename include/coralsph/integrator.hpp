#pragma once
// Verlet time integration (Monaghan 1994) with an Euler step every N steps to
// keep odd and even steps coupled (paper Section 2.1).
#include "coralsph/particles.hpp"
#include "coralsph/physics.hpp"

namespace coralsph {

// Advances fluid positions, velocities and all densities by dt from the rates
// of the current state. Boundary particles keep their position and prescribed
// velocity; their density evolves (dynamic boundary particles). The buffer
// particles of open boundaries move with the velocity their face gave them,
// r+ = r + dt v, at the density it gave them (a zero rate).
//   Verlet: v+ = v- + 2 dt a,  rho+ = rho- + 2 dt Drho,  r+ = r + dt (v + dv) + dt^2 a / 2
//   Euler:  v+ = v  +   dt a,  rho+ = rho  +   dt Drho,  r+ = r + dt (v + dv) + dt^2 a / 2
// dv = rates.transport_correction (empty, dv = 0, without the transport velocity).
// The state before the step becomes the "previous" state.
void integrate_step(ParticleSet& particles, const InteractionRates& rates, double dt, bool euler_step);

}  // namespace coralsph
