#pragma once
// Skillen-Lind particle shifting, the paper's Eq. 8-10: fluid particles move
// by dr = -D grad C (Eq. 8), D = A h |v| dt (Eq. 9), with the concentration
// gradient grad C_i = sum_j V_j grad_i W_ij (Eq. 10) summed in the fused pair
// loop. The passes: compute_interactions() (Eq. 10, src/fluid/interactions.cpp) and
// integrate_step() (Eq. 8-9, src/fluid/integrator.cpp).
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// Adds one pair's term of Eq. 10; v_fw = V_j F_ij (grad_i W_ij = r_ij F_ij).
// d = r_ij.
inline void add_concentration_gradient(double v_fw, const Components& d, Components& gc) {
  for (int k = 0; k < kDimension; ++k) gc[k] += v_fw * d[k];
}

// Eq. 8-9 for one fluid particle: A = shifting coefficient, h, dt.
inline void shift_particle(Vec& position, const Vec& velocity, const Vec& concentration_gradient, double a, double h,
                           double dt) {
  const double diffusion = a * h * velocity.norm() * dt;  // Eq. 9
  position -= diffusion * concentration_gradient;         // Eq. 8
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
