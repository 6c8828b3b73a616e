#pragma once
// Lennard-Jones wall force, the paper's Eq. 18, with exponents p1 = 12 and
// p2 = 6 and dx = r0: boundary (wall and coral) particles push fluid
// particles closer than r0 away with
//   f_ij = D [(r0 / r)^12 - (r0 / r)^6] r_ij / r^2.
// The pair loop: compute_interactions() in src/fluid/interactions.cpp.
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// The option (case keys numerics.wall_repulsion.*).
struct WallRepulsion {
  bool enabled = false;
  double strength = 0.0;  // D, m^2/s^2 (paper: 120 dx g)
  double cutoff = 0.0;    // r0, m (default dx)
};

// Adds Eq. 18 for one fluid-boundary pair with r^2 = r2 < r0^2 = r02.
// d = r_ij; adds to the acceleration a.
inline void add_wall_repulsion(double strength, double r02, double r2, const Components& d, Components& a) {
  const double s2 = r02 / r2;
  const double s6 = s2 * s2 * s2;
  const double lj = strength * (s6 * s6 - s6) / r2;
  for (int k = 0; k < kDimension; ++k) a[k] += lj * d[k];
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
