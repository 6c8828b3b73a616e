#pragma once
// Momentum, the paper's Eq. 4: the symmetric pressure term
//   -sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) grad_i W_ij,
// Morris et al. (1997) laminar viscosity
//   (2 mu / rho_i) sum_j V_j (r_ij . grad_i W_ij) / (r_ij^2 + eta^2) (v_i - v_j),
// eta^2 = 0.01 h^2, V_j = m_j / rho_j, optionally renormalised so that it is
// exact for quadratic velocity fields (docs/numerics.md), and the body force F.
// The wall force of Eq. 18 is in wall_repulsion.hpp, the transport-velocity
// term in transport_velocity.hpp. The pair loop: compute_interactions() in
// src/fluid/interactions.cpp; F_ij below is grad_i W_ij = r_ij F_ij (core/kernel.hpp).
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// Adds one pair's pressure term; m_fw = m_j F_ij, p_rho2 = p / rho^2.
// d = r_ij; adds to the acceleration a.
inline void add_pressure_term(double p_rho2_i, double p_rho2_j, double m_fw, const Components& d, Components& a) {
  const double pressure_term = -(p_rho2_i + p_rho2_j) * m_fw;
  for (int k = 0; k < kDimension; ++k) a[k] += pressure_term * d[k];
}

// Morris's eta^2 = 0.01 h^2, m^2.
inline double morris_eta2(double smoothing_length) { return 0.01 * smoothing_length * smoothing_length; }

// The Morris sum over the neighbours of one particle, before its factor
// 2 mu / rho_i, and the moment sum_j V_j F_ij r^4 / (r^2 + eta^2), which is
// -D for an operator exact on quadratic fields (the renormalisation; D the dimension).
struct MorrisSum {
  Components sum{};  // sum_j V_j F_ij r^2 / (r^2 + eta^2) (v_i - v_j), per axis
  double laplacian_moment = 0.0;
};

// One pair's Morris factor V_j r_ij.grad W / (r^2 + eta^2); v_fw = V_j F_ij.
inline double morris_factor(double v_fw, double r2, double eta2) { return v_fw * r2 / (r2 + eta2); }

// Adds one pair of Morris factor `morris` (morris_factor): u = v_i - v_j
// of the viscous velocity.
inline void add_morris_pair(double morris, double r2, const Components& u, MorrisSum& s) {
  for (int k = 0; k < kDimension; ++k) s.sum[k] += morris * u[k];
  s.laplacian_moment += morris * r2;
}

// Adds one pair: v_fw = V_j F_ij, u = v_i - v_j of the viscous velocity.
inline void add_morris_term(double v_fw, double r2, double eta2, const Components& u, MorrisSum& s) {
  add_morris_pair(morris_factor(v_fw, r2, eta2), r2, u, s);
}

// The factor of the Morris sum: 2 mu / rho_i, renormalised by -D / moment
// (on the initial lattice at h = 1.3 dx the plain sum is 3.7 % low).
inline double morris_scale(const MorrisSum& s, double two_mu, double inv_rho_i, bool renormalise) {
  double scale = two_mu * inv_rho_i;
  if (renormalise && s.laplacian_moment < 0.0) scale *= -static_cast<double>(kDimension) / s.laplacian_moment;
  return scale;
}

// Adds the viscous acceleration and the body force f to the acceleration a.
inline void add_viscous_and_body_force(const MorrisSum& s, double scale, const Components& f, Components& a) {
  for (int k = 0; k < kDimension; ++k) a[k] += scale * s.sum[k] + f[k];
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
