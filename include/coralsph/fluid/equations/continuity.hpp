#pragma once
// Continuity, the paper's Eq. 3: d rho_i / dt = sum_j m_j (v_i - v_j) . grad_i W_ij,
// for fluid particles over all neighbours and for dynamic boundary particles
// over their fluid neighbours (Crespo et al. 2007; DualSPHysics). The pair
// loop: compute_interactions() in src/fluid/interactions.cpp; with the transport velocity
// v_i - v_j is the transport velocities' difference (transport_velocity.hpp).
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// One pair's term of Eq. 3: m_fw = m_j F_ij (grad_i W_ij = r_ij F_ij, the
// kernel's gradient_factor), u = v_i - v_j, d = r_ij.
inline double continuity_term(double m_fw, const Components& u, const Components& d) { return m_fw * dot(u, d); }

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
