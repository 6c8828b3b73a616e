#pragma once
// Transport-velocity formulation (Adami, Hu & Adams 2013, J. Comput. Phys.
// 241, 292-307), an option beside the paper's shifting (numerics.transport_velocity):
// particles move with v~ = v + dv, dv = dt a_b, where a_b is Eq. 4's symmetric
// pressure term for a uniform background pressure p_b,
//   a_b,i = -p_b sum_j m_j (1 / rho_i^2 + 1 / rho_j^2) grad_i W_ij;
// continuity (Eq. 3) follows v~, and the momentum equation gains
//   div(rho v (v~ - v)) / rho = sum_j m_j (v_i s_i + v_j s_j),
//   s = (dv . grad_i W_ij) / rho,
// in the symmetric form of the pressure term. The pair loop,
// compute_interactions() in src/fluid/interactions.cpp, sums a_b for the next step's dv
// (pack_transport_fields); docs/numerics.md has why and what it costs.
#include "coralsph/fluid/equations/continuity.hpp"
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// The pair loop sums i's own factors once per particle instead of once per
// pair: with M = sum_j m_j F_ij r_ij (transport_moment),
//   a_b,i = -p_b (M / rho_i^2 + sum_j m_j F_ij r_ij / rho_j^2),
//   sum_j m_j F_ij (v_i s_i + v_j s_j) = v_i (dv_i . M) / rho_i + sum_j m_j F_ij s_j v_j.

// Adds one pair to M; m_fw = m_j F_ij, d = r_ij.
inline void add_transport_moment(double m_fw, const Components& d, Components& m) {
  for (int k = 0; k < kDimension; ++k) m[k] += m_fw * d[k];
}

// Adds neighbour j's part of a_b / -p_b: m_fw r_ij / rho_j^2.
inline void add_background_pressure_neighbour(double m_fw, double inv_rho2_j, const Components& d, Components& b) {
  const double t = m_fw * inv_rho2_j;
  for (int k = 0; k < kDimension; ++k) b[k] += t * d[k];
}

// a_b from the sums: -p_b (M / rho_i^2 + b).
inline Vec background_acceleration_of(double background_pressure, double inv_rho2_i, const Components& m,
                                      const Components& b) {
  Vec a;
  for (int k = 0; k < kDimension; ++k) a[k] = -background_pressure * (inv_rho2_i * m[k] + b[k]);
  return a;
}

// What the transport terms read of a particle beyond its velocity, from its
// v, dv and 1 / rho (transport_row). The mixed-precision loop packs it in
// float once a step (PairFields::single, single_transport); the double loop
// computes it per pair rather than keep a second representation of the same
// fields (docs/numerics.md: what that costs).
struct TransportRow {
  Components t;     // the transport velocity v~ = v + dv, m/s (continuity)
  Components q;     // dv / rho, m^(D+2)/(kg s) (the momentum's transport term)
  double inv_rho2;  // 1 / rho^2 (a_b)
};

// Particle i's row from its velocity v, its dv and 1 / rho.
inline TransportRow transport_row(const Vec& v, const Vec& dv, double inv_rho) {
  TransportRow r;
  for (int k = 0; k < kDimension; ++k) {
    r.t[k] = v[k] + dv[k];
    r.q[k] = dv[k] * inv_rho;
  }
  r.inv_rho2 = inv_rho * inv_rho;
  return r;
}

// A particle as the transport terms see it.
struct TransportMotion {
  Components v;  // v, m/s
  TransportRow row;
};

// Eq. 3 with the transport velocities; m_fw = m_j F_ij.
inline double transport_continuity_term(double m_fw, const TransportMotion& i, const TransportMotion& j,
                                        const Components& d) {
  Components u;
  for (int k = 0; k < kDimension; ++k) u[k] = i.row.t[k] - j.row.t[k];
  return continuity_term(m_fw, u, d);
}

// Adds neighbour j's part of div(rho v (v~ - v)) / rho, m_fw s_j v_j, to a.
inline void add_transport_momentum_neighbour(double m_fw, const TransportMotion& j, const Components& d,
                                             Components& a) {
  const double w = m_fw * dot(j.row.q, d);
  for (int k = 0; k < kDimension; ++k) a[k] += w * j.v[k];
}

// Adds i's own part, v_i (dv_i . M) / rho_i, from the moment M = m.
inline void add_transport_momentum_own(const TransportMotion& i, const Components& m, Components& a) {
  const double s = dot(i.row.q, m);
  for (int k = 0; k < kDimension; ++k) a[k] += i.v[k] * s;
}

// Adds one pair's whole div(rho v (v~ - v)) / rho to a, for sums that are
// not per particle (the energy budget's groups of neighbours).
inline void add_transport_momentum_term(double m_fw, const TransportMotion& i, const TransportMotion& j,
                                        const Components& d, Components& a) {
  Components m{};
  add_transport_moment(m_fw, d, m);
  add_transport_momentum_neighbour(m_fw, j, d, a);
  add_transport_momentum_own(i, m, a);
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
