#pragma once
// Density smoothing, the paper's Eq. 5 (Ozbulut et al. 2014):
//   rho_i <- rho_i - epsilon sum_j m_j (rho_i - rho_j) W_ij / ((rho_i + rho_j) / 2),
// for fluid particles over all neighbours, every smoothing_period steps. The
// pass: smooth_density() in src/fluid/density_and_pressure.cpp.
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// One pair's term of the sum; w = W_ij.
inline double density_smoothing_term(double m_j, double rho_i, double rho_j, double w) {
  return m_j * (rho_i - rho_j) * w / (0.5 * (rho_i + rho_j));
}

// Eq. 5: the smoothed density from the sum of density_smoothing_term.
inline double smoothed_density(double rho_i, double coefficient, double sum) { return rho_i - coefficient * sum; }

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
