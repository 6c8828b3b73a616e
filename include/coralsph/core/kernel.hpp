#pragma once
// Wendland C2 kernel (paper Eq. 1-2), support radius 2h, and its gradient:
// the one the pair loops (src/fluid/pair_loop_*.cpp) and the tests use.
#include <cmath>

#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

struct WendlandKernel {
  double smoothing_length;  // h, m
  double alpha;             // alpha_D / h^D: 7/(4 pi h^2) in 2D, 21/(16 pi h^3) in 3D
  double grad_factor;       // -5 alpha / h^2, so that grad W = r_ij * grad_factor * (1 - q/2)^3
  double half_inv_h;        // 1 / (2h), 1/m: (1 - q/2) = 1 - r / (2h)
  double support_radius() const { return 2.0 * smoothing_length; }

  // W(r) for r = |r_ij|, Eq. 1; zero beyond 2h (Eq. 2).
  double value(double r) const {
    const double q = r / smoothing_length;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    const double t2 = t * t;
    return alpha * t2 * t2 * (2.0 * q + 1.0);
  }
  // F of grad_i W_ij = r_ij F: dW/dr / r = -5 alpha/h^2 (1 - q/2)^3, from
  // r^2 = |r_ij|^2 (what the pair loops have), for r < 2h only: callers test
  // the support first, as every pair loop does for its other terms (cheaper
  // than a branch-free, vectorised loop over all candidates).
  double gradient_factor(double r2) const {
    const double t = 1.0 - std::sqrt(r2) * half_inv_h;
    return grad_factor * t * t * t;
  }
};

WendlandKernel make_wendland_kernel(double smoothing_length);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
