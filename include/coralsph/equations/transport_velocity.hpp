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
// compute_interactions() in src/physics.cpp, sums a_b for the next step's dv
// (pack_transport_fields); docs/numerics.md has why and what it costs.
#include "coralsph/equations/continuity.hpp"

namespace coralsph {

// One pair's term of a_b / (r_ij F_ij): fw = F_ij, inv_rho2_i = 1 / rho_i^2.
inline double background_pressure_term(double background_pressure, double m_j, double fw, double inv_rho2_i,
                                       double inv_rho_j) {
  return -background_pressure * m_j * fw * (inv_rho2_i + inv_rho_j * inv_rho_j);
}

// What the transport terms need of one particle.
struct TransportMotion {
  double vx, vy;    // v, m/s
  double dvx, dvy;  // v~ - v, m/s
  double inv_rho;   // 1 / rho, m^3/kg
};

// Eq. 3 with the transport velocities; m_fw = m_j F_ij.
inline double transport_continuity_term(double m_fw, const TransportMotion& i, const TransportMotion& j, double dx,
                                        double dy) {
  return continuity_term(m_fw, i.vx + i.dvx - j.vx - j.dvx, i.vy + i.dvy - j.vy - j.dvy, dx, dy);
}

// Adds one pair's div(rho v (v~ - v)) / rho to (ax, ay); m_fw = m_j F_ij.
inline void add_transport_momentum_term(double m_fw, const TransportMotion& i, const TransportMotion& j, double dx,
                                        double dy, double& ax, double& ay) {
  const double si = (i.dvx * dx + i.dvy * dy) * i.inv_rho, sj = (j.dvx * dx + j.dvy * dy) * j.inv_rho;
  ax += m_fw * (i.vx * si + j.vx * sj);
  ay += m_fw * (i.vy * si + j.vy * sj);
}

}  // namespace coralsph
