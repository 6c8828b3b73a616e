#pragma once
// Wendland C2 kernel (paper Eq. 1-2), support radius 2h.
#include "coralsph/vec.hpp"

namespace coralsph {

struct WendlandKernel {
  double smoothing_length;  // h, m
  double alpha;             // alpha_D / h^D: 7/(4 pi h^2) in 2D
  double grad_factor;       // -5 alpha / h^2, so that grad W = r_ij * grad_factor * (1 - q/2)^3
  double support_radius() const { return 2.0 * smoothing_length; }

  // W(r) for r = |r_ij|, Eq. 1; zero beyond 2h (Eq. 2).
  double value(double r) const {
    const double q = r / smoothing_length;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    const double t2 = t * t;
    return alpha * t2 * t2 * (2.0 * q + 1.0);
  }
  // F(r) with grad_i W_ij = r_ij F(r): dW/dr / r = -5 alpha/h^2 (1 - q/2)^3.
  double gradient_over_r(double r) const {
    const double q = r / smoothing_length;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return grad_factor * t * t * t;
  }
};

WendlandKernel make_wendland_kernel(double smoothing_length);

}  // namespace coralsph
