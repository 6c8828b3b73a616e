#pragma once
// Density diffusion (delta-SPH): the diffusive term of Molteni & Colagrossi
// (2009) and Antuono et al. (2010) added to the continuity equation (Eq. 3),
// with the hydrostatic part of the density removed as in Fourtakas et al.
// (2019), so that a column at rest under gravity stays at rest:
//   drho_i/dt += delta h c sum_j psi_ij . grad_i W_ij V_j,
//   psi_ij = 2 (rho_j - rho_i - rho^H_ij) (r_j - r_i) / |r_j - r_i|^2,
//   rho^H_ij = rho0 F . (r_j - r_i) / c^2   (the linearised Tait equation, Eq. 6),
// over fluid neighbours j only, F the body force per unit mass. It is a
// Laplacian of the density: it damps the short acoustic waves of the weakly
// compressible pressure and leaves a smooth density field, and the momentum,
// alone. The mixed-precision pair loop sums it with its other pair terms
// (src/fluid/pair_loop_lanes.cpp); otherwise density_diffusion_rate() is a
// pass of its own; apply_density_diffusion() adds it
// (src/fluid/density_and_pressure.cpp).
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// psi_ij . grad_i W_ij V_j for grad_i W_ij = F_ij r_ij (F_ij < 0, the kernel's
// gradient_factor): v_fw = V_j F_ij; hydrostatic = rho^H_ij.
inline double density_diffusion_term(double v_fw, double rho_i, double rho_j, double hydrostatic) {
  return -2.0 * (rho_j - rho_i - hydrostatic) * v_fw;
}

// The hydrostatic density's gradient rho0 g / c^2 for the body force g:
// rho^H_ij = -gradient . r_ij, r_ij = r_i - r_j.
inline Vec hydrostatic_density_gradient(double rho0, const Vec& g, double c2) { return (rho0 / c2) * g; }

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
