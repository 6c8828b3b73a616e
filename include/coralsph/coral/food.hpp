#pragma once
// Food taken up by live coral (docs/food.md; the paper's Section 4 names it
// as the model's next step); the water carries it (fluid/food_transport.hpp).
//
// Every fluid particle carries a food concentration C = C / C_inf (1 in the
// far field). C moves with the particle (Lagrangian advection, exact),
// diffuses with D (fluid/equations/food_diffusion.hpp, in the fused pair loop of
// fluid/interactions.cpp) and relaxes to 1 inside relaxation zones (the supply). Each
// live coral particle a takes up food from the fluid within the growth
// cut-off at the rate k dx C_a (food units m^2 / s per unit depth: k the
// capture velocity in m/s, dx the particle's exposed surface, dx^2 in 3D
// with the food in m^3, C_a the mean C
// of those fluid particles). The food of a fluid particle i is m_i C_i / rho0
// (m^2 of far-field water whose food it holds); what the fluid loses the
// coral gains, to round-off. The growth rules' use of it is in coral/growth.hpp.
//
// Plain functions on the particle set; nothing reads a case file or prints.
#include <cstddef>
#include <vector>

#include "coralsph/core/neighbours.hpp"
#include "coralsph/core/particles.hpp"
#include "coralsph/core/vec.hpp"
#include "coralsph/fluid/food_transport.hpp"
#include "coralsph/parallel/domain_slabs.hpp"

namespace coralsph {

// The food captured by coral (live and dead), sum of food_captured, m^2.
double captured_food(const ParticleSet& particles);

// Uptake by live coral over dt (s): fluid particle b within the cut-off
// radius (m, strict) of n_a live coral particles loses food at the rate
// lambda_b = sum_a k dx rho0 / (m_b N_a) (N_a: the fluid particles within
// the cut-off of a), exactly integrated, C_b -> C_b exp(-lambda_b dt), so that
// C never becomes negative; coral a is credited (food_captured) its share
// k dx rho0 / (m_b N_a) / lambda_b of what b lost. The particles must be in
// the grid's order. Serial: the result does not depend on the thread count.
// Returns the food taken from the fluid, m^2 (of this rank's own fluid in a
// decomposed run: slabs, whose halo then holds its owners' food and
// food_captured; each coral's fluid count and each fluid particle's loss
// rate are its owner's, so the result is that of one process).
struct FoodUptake {
  double uptake_rate = 0.0;        // k, m/s
  double spacing = 0.0;            // the exposed surface per particle: dx, m (per unit depth; 3D: dx^2, m^2)
  double radius = 0.0;             // cut-off, m
  double reference_density = 0.0;  // rho0, kg/m^3
};
double take_up_food(ParticleSet& particles, const CellGrid& grid, const FoodUptake& uptake, double dt,
                    SlabDecomposition* slabs = nullptr);

// The window average of C for the growth rule, like the speed's (coral/growth.hpp):
// food_sum += C dt for fluid and inflow-buffer particles (in_growth_window);
// then mean_food = food_sum / window and food_sum = 0 (other kinds keep their
// mean_food).
void accumulate_food(ParticleSet& particles, double dt);
void finish_food_average(ParticleSet& particles, double window_duration);
// A new averaging window: what coral has captured is counted from now (food_captured = 0).
void start_food_window(ParticleSet& particles);

}  // namespace coralsph
