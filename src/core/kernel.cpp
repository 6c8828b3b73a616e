#include "coralsph/core/kernel.hpp"

#include <cmath>

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

WendlandKernel make_wendland_kernel(double smoothing_length) {
  WendlandKernel k;
  k.smoothing_length = smoothing_length;
  const double h = smoothing_length;
  // The paper (Eq. 1) omits the h^-D of the normalisation; docs/model.md §3 restores it.
  k.alpha = (kDimension == 2) ? 7.0 / (4.0 * kPi * h * h) : 21.0 / (16.0 * kPi * h * h * h);
  k.grad_factor = -5.0 * k.alpha / (h * h);
  k.half_inv_h = 0.5 / h;
  return k;
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
