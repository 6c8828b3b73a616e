#pragma once
// What boundary (wall and coral) particles show the fluid, gathered from
// their fluid neighbours with kernel weights W_wf in one pass
// (boundary_fields() in src/fluid/boundary_fields.cpp):
// - the no-slip ghost velocity that the Morris viscous term sees (Adami, Hu &
//   Adams 2012): 2 v_wall - v~, v~ = sum_f W v_f / sum_f W (docs/numerics.md:
//   plain zero-velocity dynamic boundaries put the wall 0.7 dx too far out);
//   with BoundaryModel::linear_ghost_velocity, on a wall particle at depth d
//   below a plane face, v~ extrapolated linearly through v_wall at the face:
//     v_wall - (d / d~) (v~ - v_wall),  d~ = sum_f W n . (r_f - r_face) / sum_f W,
//   the fluid's mean height above the face; exact for a linear shear at every
//   layer, where the mirror is exact for none but the one at d = d~;
// - with BoundaryModel::extrapolate_pressure, the wall pressure (Adami et al.
//   2012, Eq. 27, walls that do not accelerate)
//     p_w = (sum_f p_f W + g . sum_f rho_f r_wf W) / sum_f W,
//   and the wall density from the inverse of the Tait equation (Eq. 6).
// Without it the walls are the paper's dynamic boundary particles, whose
// density follows continuity (Eq. 3, continuity.hpp).
#include <algorithm>

#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// How boundary particles enter the fluid's pressure (numerics.wall_pressure).
// (In the viscous term they always carry the ghost velocity.)
struct BoundaryModel {
  // false: dynamic boundary particles (Crespo et al. 2007, the paper), whose
  // density follows the continuity equation. true: each boundary particle's
  // pressure is extrapolated from the fluid around it (Adami et al. 2012,
  // Eq. 27) and its density follows from Eq. 6 (docs/numerics.md).
  bool extrapolate_pressure = false;
  // false: the mirror 2 v_wall - v~ on every boundary particle. true: the
  // linear extrapolation on the wall and body particles that know their way
  // to the surface (ParticleSet::wall_face), the mirror elsewhere (coral,
  // seabed, a wall's extended ends).
  bool linear_ghost_velocity = false;
  // true: rubble falling in a break-down (is_falling) takes its pressure as
  // under extrapolate_pressure, and lands with it; false: continuity, as
  // the other boundary particles (numerics.rubble_pressure).
  bool extrapolate_falling_rubble = true;
};

// The kernel-weighted sums over one boundary particle's fluid neighbours.
struct WallFluidSums {
  Vec velocity = Vec::Zero();        // sum_f W v_f
  Vec density_offset = Vec::Zero();  // sum_f rho_f (r_w - r_f) W
  double pressure = 0.0;             // sum_f p_f W
  double weight = 0.0;               // sum_f W
  Vec offset = Vec::Zero();          // sum_f (r_w - r_f) W (linear_ghost_velocity)
};

// Adds fluid neighbour f's velocity (v^n or v^{n-1}) with weight w = W_wf.
inline void add_ghost_velocity_neighbour(WallFluidSums& s, double w, const Vec& velocity) {
  s.velocity += w * velocity;
  s.weight += w;
}

// Adds fluid neighbour f's offset r_wf = r_w - r_f for the linear ghost velocity.
inline void add_ghost_offset_neighbour(WallFluidSums& s, double w, const Vec& r_wf) { s.offset += w * r_wf; }

// Adds fluid neighbour f's pressure and density; r_wf = r_w - r_f.
inline void add_wall_pressure_neighbour(WallFluidSums& s, double w, double pressure, double density, const Vec& r_wf) {
  s.pressure += w * pressure;
  s.density_offset += (w * density) * r_wf;
}

// 2 v_wall - v~; the wall's own velocity where no fluid is near.
inline Vec ghost_velocity(const WallFluidSums& s, const Vec& wall_velocity) {
  return s.weight > 0.0 ? Vec(2.0 * wall_velocity - s.velocity / s.weight) : wall_velocity;
}

// The linear ghost velocity of a wall particle whose face lies wall_face away
// (ParticleSet::wall_face: the inward normal n times the depth d), the
// mirror where it has none or no fluid is near. The fluid's mean height d~
// is kept at least min_height: a fluid particle that strays to the face
// would otherwise make d / d~, and the ghost velocity, unbounded.
inline Vec linear_ghost_velocity(const WallFluidSums& s, const Vec& wall_velocity, const Vec& wall_face,
                                 double min_height) {
  const double depth = wall_face.norm();
  if (!(s.weight > 0.0) || depth == 0.0) return ghost_velocity(s, wall_velocity);
  const Vec normal = wall_face / depth;
  const double height = std::max(-normal.dot(s.offset) / s.weight - depth, min_height);  // n . (r_f - r_w) - d
  return wall_velocity - (depth / height) * (s.velocity / s.weight - wall_velocity);
}

// Eq. 27 of Adami et al. (2012) for the body force g, kept above -B (B the
// Tait constant, Eq. 7), below which Eq. 6 has no density; 0 with no fluid near.
inline double extrapolated_wall_pressure(const WallFluidSums& s, const Vec& g, double pressure_constant) {
  const double pw = s.weight > 0.0 ? (s.pressure + g.dot(s.density_offset)) / s.weight : 0.0;
  return std::max(pw, -0.999 * pressure_constant);
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
