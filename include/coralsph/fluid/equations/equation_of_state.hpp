#pragma once
// Tait equation of state, the paper's Eq. 6 (gamma = 7) with the pressure
// constant of Eq. 7, and its inverse (the density of a wall particle whose
// pressure is extrapolated from the fluid: wall_boundary_fields.hpp).
// The pass: update_pressure() in src/fluid/density_and_pressure.cpp.
#include <cmath>
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// Eq. 7: B = rho0 c^2 / gamma, gamma = 7.
inline double tait_pressure_constant(double reference_density, double sound_speed) {
  return reference_density * sound_speed * sound_speed / 7.0;
}

// Eq. 6: p = B ((rho / rho0)^7 - 1), without std::pow.
inline double tait_pressure(double density, double reference_density, double pressure_constant) {
  const double x = density / reference_density;
  const double x2 = x * x;
  const double x4 = x2 * x2;
  return pressure_constant * (x4 * x2 * x - 1.0);
}

// Eq. 6 solved for the density: rho = rho0 (p / B + 1)^(1/7), for p > -B.
inline double tait_density(double pressure, double reference_density, double pressure_constant) {
  return reference_density * std::pow(pressure / pressure_constant + 1.0, 1.0 / 7.0);
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
