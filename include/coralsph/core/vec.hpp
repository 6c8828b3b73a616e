#pragma once
// The spatial dimension lives here and only here: the build compiles the
// solver (core/ and fluid/) once per dimension from the same sources, each
// with its CORALSPH_DIMENSION (CMake: coralsph_solver, 2, and
// coralsph_solver_3d, 3; docs/model.md §2). Axis 0 is x (streamwise), kUp
// the vertical (y in 2D, z in 3D); in 3D axis 1 is the lateral y.
#include <array>

#include <Eigen/Core>

#ifndef CORALSPH_DIMENSION
#define CORALSPH_DIMENSION 2
#endif
static_assert(CORALSPH_DIMENSION == 2 || CORALSPH_DIMENSION == 3, "CORALSPH_DIMENSION: 2 or 3");

// Every name of core/ and fluid/ lives in an inline namespace of its
// dimension (coralsph::dim2, coralsph::dim3): code names it coralsph::Vec as
// ever, and a 2D and a 3D build of the same function are two symbols, so that
// one binary may link both solvers (the 3D tests compare with the 2D solver).
#define CORALSPH_DIM_CAT2(a, b) a##b
#define CORALSPH_DIM_CAT(a, b) CORALSPH_DIM_CAT2(a, b)
#define CORALSPH_DIM_NAMESPACE CORALSPH_DIM_CAT(dim, CORALSPH_DIMENSION)

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

constexpr int kDimension = CORALSPH_DIMENSION;
constexpr int kUp = kDimension - 1;  // the vertical axis: gravity, the seabed's height, the walls' normals
inline constexpr double kPi = 3.14159265358979323846;
using Vec = Eigen::Matrix<double, kDimension, 1>;
// A point of the vertical plane section (x, up): an obstacle's outline, a
// seabed's profile, an inflow table's rows (core/shapes.hpp). The same type
// as Vec in 2D.
using PlaneVec = Eigen::Matrix<double, 2, 1>;
// A vector as plain components, for the pair terms (fluid/equations/): each
// operation stays as written, one scalar operation a component (Eigen's
// expressions would pick their own packets), so that the 2D arithmetic is
// the same for any D.
using Components = std::array<double, kDimension>;

// The point (x, up) of the vertical plane as a Vec (the lateral y of 3D at
// 0), and a Vec's plane section (x, up). In 2D both are the identity.
inline Vec from_plane(double x, double up) {
  Vec v = Vec::Zero();
  v[0] = x;
  v[kUp] = up;
  return v;
}
inline Vec from_plane(const PlaneVec& p) { return from_plane(p[0], p[1]); }
inline PlaneVec plane_of(const Vec& v) { return PlaneVec(v[0], v[kUp]); }
// An axis by name: x, y (lateral in 3D, the vertical in 2D), z.
inline char axis_name(int axis) { return "xyz"[axis]; }

// a . b, summed from axis 0 up.
inline double dot(const Components& a, const Components& b) {
  double s = a[0] * b[0];
  for (int d = 1; d < kDimension; ++d) s += a[d] * b[d];
  return s;
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
