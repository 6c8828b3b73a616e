#pragma once
// Food carried by the water (docs/food.md): every fluid particle carries a
// concentration C = C / C_inf that moves with it, diffuses
// (fluid/equations/food_diffusion.hpp, in the pair loop) and relaxes to 1
// inside relaxation zones (the supply). The coral's uptake is coral/food.hpp.
#include <vector>

#include "coralsph/core/particles.hpp"
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// An axis-aligned box of the domain, m.
struct Box {
  Vec min = Vec::Zero(), max = Vec::Zero();
};

// What the solver and the growth loop need of the food (case keys food.*).
struct FoodSettings {
  bool enabled = false;
  double diffusivity = 0.0;           // D, m^2/s
  std::vector<Box> relaxation_zones;  // where C relaxes to 1
  double relaxation_time = 0.5;       // tau, s
  double uptake_rate = 5e-5;          // k, m/s
  double growth_threshold = 0.5;      // C_g (coral/growth.hpp)
  // The lattice factor of the diffusion's pair sum (fluid/equations/food_diffusion.hpp);
  // set by make_solver_settings (setup/solver_setup.hpp), not a case key.
  double diffusion_scale = 1.0;
};

// C += dt dC/dt for fluid particles: a forward (Euler) step in every time
// step, Verlet and Euler steps alike. A leapfrog step (the Verlet scheme's
// C+ = C- + 2 dt dC/dt) is unstable for diffusion; the forward step is
// stable below dt = 0.125 h^2 / D, which the time step respects
// (fluid/solver.cpp). food_rate empty (D = 0): nothing changes.
void integrate_food(ParticleSet& particles, const std::vector<double>& food_rate, double dt);

// C -> 1 + (C - 1) exp(-dt / tau) for the fluid particles inside any zone
// (the exact solution of dC/dt = (1 - C) / tau over dt).
void relax_food(ParticleSet& particles, const std::vector<Box>& zones, double relaxation_time, double dt);

// The food in the fluid, sum_i m_i C_i / rho0, m^2 per unit depth, in a fixed
// summation order.
double fluid_food(const ParticleSet& particles, double reference_density);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
