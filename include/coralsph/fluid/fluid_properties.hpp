#pragma once
// The fluid's material constants and body force, as every pass over the
// particles reads them (fluid/interactions.hpp lists the passes).
#include "coralsph/core/vec.hpp"
#include "coralsph/fluid/equations/equation_of_state.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

struct FluidProperties {
  double reference_density = 1000.0;  // rho0, kg/m^3
  double dynamic_viscosity = 1e-3;    // mu, Pa s
  double sound_speed = 1.0;           // c, m/s
  Vec body_force = Vec::Zero();       // F, m/s^2 (force per unit mass)
  bool renormalise_viscous_operator = true;
  double background_pressure = 0.0;   // p_b added to Eq. 6, Pa (fluid.background_pressure)
  double kinematic_viscosity() const { return dynamic_viscosity / reference_density; }
  // Eq. 7 with gamma = 7.
  double tait_pressure_constant() const { return coralsph::tait_pressure_constant(reference_density, sound_speed); }
  // Eq. 6 plus the background pressure, Pa: every particle's pressure from its density.
  double pressure(double density) const {
    return tait_pressure(density, reference_density, tait_pressure_constant()) + background_pressure;
  }
};

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
