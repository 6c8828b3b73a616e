#pragma once
// The time-step limits (docs/model.md §3; docs/numerics.md, Defaults): the smallest of
//   acoustic (CFL)  0.25 h / (c + |v|max),
//   viscous         0.125 h^2 / nu,
//   force           0.25 sqrt(h / |f|max),
// recomputed every step (next_time_step() in src/fluid/solver.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

struct TimeStepLimits {
  double acoustic;  // 0.25 h / (c + |v|max), CFL
  double viscous;   // 0.125 h^2 / nu
  double force;     // 0.25 sqrt(h / |f|max)
  double min() const { return std::min({acoustic, viscous, force}); }
};

// A limit whose cause is absent (nu = 0, no acceleration) is infinite.
inline TimeStepLimits time_step_limits(double h, double c, double vmax, double nu, double amax) {
  const double inf = std::numeric_limits<double>::infinity();
  TimeStepLimits l;
  l.acoustic = 0.25 * h / (c + vmax);
  l.viscous = nu > 0.0 ? 0.125 * h * h / nu : inf;
  l.force = amax > 0.0 ? 0.25 * std::sqrt(h / amax) : inf;
  return l;
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
