#pragma once
// The case's geometry as plain data (geometry.* keys): fluid blocks, walls,
// the seabed and the bodies in the flow. The builder (setup/particle_builder.hpp)
// fills them with particles; core/shapes.hpp tests points against them.
// Member defaults are the schema's (tests/unit/test_config.cpp checks them).
#include <string>
#include <vector>

#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// The face's side on which a wall's layers lie: below/above across the
// vertical (kUp), left/right across x, front/back across the lateral y (3D).
enum class WallSide { below, above, left, right, front, back };

// The axis across a wall's face (its normal: kUp for below/above, x for
// left/right, the lateral y for front/back), and the side of the face its
// layers lie on (-1: below, left, front).
inline int wall_across(WallSide s) {
  if (s == WallSide::below || s == WallSide::above) return kUp;
  return (s == WallSide::left || s == WallSide::right) ? 0 : 1;
}
inline double wall_sign(WallSide s) {
  return (s == WallSide::below || s == WallSide::left || s == WallSide::front) ? -1.0 : 1.0;
}

struct FluidBlock {
  Vec min = Vec::Zero(), max = Vec::Zero();  // m
  Vec velocity = Vec::Zero();                // initial velocity, m/s
  Vec velocity_gradient = Vec::Zero();       // d(u_x)/dy and d(u_y)/dx of a linear initial profile (3D: du_x/dz, du_y/dz, du_z/dx), 1/s
};

struct WallRegion {
  WallSide side = WallSide::below;
  Vec from = Vec::Zero(), to = Vec::Zero();  // the wall's face, m (axis-aligned; in 3D the corners of a rectangle)
  int layers = 3;
  Vec velocity = Vec::Zero();                // prescribed, m/s; non-zero makes a moving wall
  bool extend_ends = false;                  // extend by layers*dx past both ends of each axis along it (closed corners)
};

// A seabed's heights in 3D: z at the nodes x0 + i step_x, y0 + j step_y of a
// regular grid (i < nx, j < ny), bilinear between them.
struct HeightMap {
  double x0 = 0.0, y0 = 0.0, step_x = 0.0, step_y = 0.0;  // m
  int nx = 0, ny = 0;
  std::vector<double> heights;  // m, node (i, j) at j * nx + i
  double at(int i, int j) const { return heights[static_cast<std::size_t>(j) * nx + i]; }
  double x1() const { return x0 + (nx - 1) * step_x; }
  double y1() const { return y0 + (ny - 1) * step_y; }
};

// A wall along a polyline (geometry.seabed; in 3D a height map): the boundary
// particles of the domain's lattice within layers * dx below it; the fluid above it.
struct Seabed {
  bool enabled = false;
  std::vector<PlaneVec> points;  // 2D: (x, z), m, x increasing
  HeightMap map;                 // 3D
  int layers = 3;
};

// The bodies' shapes: circle and polygon in 2D (bodies of the vertical
// plane), sphere, box, cylinder and a closed triangulated surface in 3D.
enum class ObstacleShape { circle, polygon, sphere, box, cylinder, stl };

// A fixed body in the flow, filled with dynamic boundary particles like the
// walls (docs/open_boundaries.md); the force of the fluid on it goes to forces.csv.
struct Obstacle {
  std::string name;
  ObstacleShape shape = ObstacleShape::circle;
  Vec centre = Vec::Zero();         // circle, sphere, cylinder (the middle of its axis), m
  double diameter = 0.0;            // circle, sphere, cylinder, m
  std::vector<PlaneVec> vertices;   // polygon, m, in order (either sense), in the vertical plane (x, up)
  Vec min = Vec::Zero(), max = Vec::Zero();  // box, m; stl: the surface's bounding box
  int axis = 0;                     // cylinder: the axis it lies along (0 x, 1 y, 2 z)
  double length = 0.0;              // cylinder, m, along its axis
  std::vector<Vec> surface;         // stl: a closed surface, three corners a triangle, m
};

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
