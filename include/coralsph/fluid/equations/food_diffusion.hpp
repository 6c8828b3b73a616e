#pragma once
// Diffusion of the food concentration C (C / C_inf) carried by the fluid,
// dC/dt = (1 / rho) div(rho D grad C), in the conservative pairwise form of
// Cleary & Monaghan (1999, J. Comput. Phys. 148) with a uniform diffusivity D:
//   dC_i/dt = sum_j D m_j (1/rho_i + 1/rho_j) (C_i - C_j) (r_ij . grad_i W_ij) / (r_ij^2 + eta^2),
// eta^2 = 0.01 h^2 (Morris's); their 4 m_j / (rho_i + rho_j) is written
// m_j (1/rho_i + 1/rho_j), equal to O((rho_i - rho_j)^2) and free of a
// division per pair. The coefficient m_i m_j (1/rho_i + 1/rho_j) of the
// pair (i, j) is symmetric and (C_i - C_j) antisymmetric, so
// sum_i m_i dC_i/dt = 0: the food sum_i m_i C_i is conserved to round-off.
// With the Morris term's V_j F_ij r^2 / (r^2 + eta^2) (momentum.hpp) the pair
// term is D (1 + rho_j / rho_i) (Morris term) (C_i - C_j).
// Only fluid-fluid pairs: a wall or coral particle carries no food and passes
// none on (no flux through walls); uptake is the coral's (src/coral/food.cpp).
// The plain sum is low on a particle lattice (3.7 % at h = 1.3 dx, as the
// Morris viscous sum: momentum.hpp); the pair term is scaled by one constant,
// -d / sum_j V_j F_ij r_ij^4 / (r_ij^2 + eta^2) on the square lattice of
// spacing dx, which keeps it symmetric (a particle-by-particle factor, as for
// the viscosity, would not conserve the food).
// The pair loop: compute_interactions() in src/fluid/interactions.cpp; F_ij below is
// grad_i W_ij = r_ij F_ij (core/kernel.hpp).
#include <cmath>

#include "coralsph/fluid/equations/momentum.hpp"
#include "coralsph/core/kernel.hpp"
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// -D / (the Laplacian moment on the square (cubic) lattice of spacing dx, m): the
// factor that makes the pair sum exact for a quadratic field on that lattice.
inline double lattice_laplacian_scale(const WendlandKernel& kernel, double spacing) {
  const double support = kernel.support_radius();
  const int reach = static_cast<int>(std::ceil(support / spacing));
  const double eta2 = morris_eta2(kernel.smoothing_length);
  const double volume = std::pow(spacing, kDimension);
  double moment = 0.0;
  const int reach_z = kDimension == 3 ? reach : 0;  // the cubic lattice's third axis in 3D
  for (int c = -reach_z; c <= reach_z; ++c)
    for (int a = -reach; a <= reach; ++a)
      for (int b = -reach; b <= reach; ++b) {
        const double r2 = (a * a + b * b + c * c) * spacing * spacing;
        if (r2 == 0.0 || r2 >= support * support) continue;
        moment += volume * kernel.gradient_factor(r2) * r2 * r2 / (r2 + eta2);
      }
  return -static_cast<double>(kDimension) / moment;
}

// One pair's share of dC_i/dt, 1/s: d = D (times the lattice factor), m^2/s;
// morris = V_j F_ij r^2 / (r^2 + eta^2) (momentum.hpp, add_morris_term).
inline double food_diffusion_term(double d, double morris, double rho_j, double inv_rho_i, double food_i,
                                  double food_j) {
  return d * (1.0 + rho_j * inv_rho_i) * morris * (food_i - food_j);
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
