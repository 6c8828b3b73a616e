#pragma once
// The geometry of the bodies in the flow (geometry.obstacles; circles and polygons in the vertical plane
// x, up, PlaneVec; spheres, boxes and cylinders in 3D): which points
// an obstacle covers, its outline as a polygon, and the crossing tests that
// the case validation uses (an obstacle overlapping a wall or another one, a
// polygon crossing itself). Pure functions of points, no particles.
#include <vector>

#include "coralsph/core/geometry.hpp"
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// True when p lies inside the closed polygon (even-odd rule; a point on an edge may go either way).
bool point_in_polygon(const std::vector<PlaneVec>& polygon, const PlaneVec& p);

// True when the open segments ab and cd cross at one point inside both (touching ends do not count).
bool segments_cross(const PlaneVec& a, const PlaneVec& b, const PlaneVec& c, const PlaneVec& d);

// The first pair of edges (i, j), i < j, of the polyline that cross (closed:
// the polygon with its closing edge); {-1, -1} when none do. Neighbouring
// edges share a corner and are not tested against each other.
std::pair<int, int> first_self_crossing(const std::vector<PlaneVec>& points, bool closed);

// The distance from p to the segment ab, and to the nearest segment of an
// open polyline (the seabed), m.
double distance_to_segment(const PlaneVec& p, const PlaneVec& a, const PlaneVec& b);
double distance_to_polyline(const std::vector<PlaneVec>& points, const PlaneVec& p);

// Piecewise-linear interpolation in rows (x, y) sorted by x, for x within
// [rows.front()[0], rows.back()[0]] (a seabed's z(x), an inflow table's u(y)).
double interpolate_rows(const std::vector<PlaneVec>& rows, double x);

// The seabed's height under r, m (2D: the profile's z at r's x; 3D: the
// height map bilinear at r's x, y); NaN outside the profile or the map.
double seabed_height(const Seabed& bed, const Vec& r);

// The part of a 3D seabed's height map that holds the bed along the vertical
// plane at this x: the two columns of nodes around it, so that seabed_height
// there is the map's (bilinear); disabled where x lies off the map, and in 2D.
Seabed seabed_strip(const Seabed& bed, double x);

// sqrt(1 + |grad z|^2) of the seabed under r (1 in 2D): a thickness along
// the normal over the vertical one, for a bed that is locally a plane.
double seabed_slope_factor(const Seabed& bed, const Vec& r);

// Signed area of the polygon, m^2 (positive counter-clockwise).
double polygon_area(const std::vector<PlaneVec>& polygon);

// True when p lies inside the obstacle (a circle: |p - c| < D/2).
bool inside_obstacle(const Obstacle& o, const PlaneVec& p);

// True when p lies inside the body of any shape (a 2D shape: p's plane
// section inside it; a box: strictly between its corners).
bool inside_body(const Obstacle& o, const Vec& p);

// The volume a closed triangulated surface encloses (three corners a
// triangle, either orientation), m^3; 3D.
double surface_volume(const std::vector<Vec>& corners);

// The body's area (2D: m^2, a body of the vertical plane) or volume (3D: m^3).
double body_size(const Obstacle& o);

// The way from a particle at p inside a body to the nearest point of its
// surface, m: the outward normal times the depth for a round body (circle,
// sphere; a cylinder's radial, its ends usually standing on a wall; zero on
// the centre or the axis), to the nearest face of a box, to the nearest
// point of a polygon's outline (in the plane) or of an STL surface's
// triangles (Ericson 2005, 5.1.5). Where two faces are as near, the first.
Vec body_face(const Obstacle& o, const Vec& p);

// The body's bounding box, m (a 2D shape's in the vertical plane).
void body_bounds(const Obstacle& o, Vec& lo, Vec& hi);

// The obstacle's outline: its vertices, or for a circle a regular 72-gon
// around it (for the overlap tests of the validation).
std::vector<PlaneVec> obstacle_outline(const Obstacle& o);

// Its bounding box.
void obstacle_box(const Obstacle& o, PlaneVec& lo, PlaneVec& hi);

// True when two polygons share an area: a corner of one strictly inside the
// other, or edges that cross.
bool polygons_overlap(const std::vector<PlaneVec>& a, const std::vector<PlaneVec>& b);

// The rectangle lo-hi as a polygon.
std::vector<PlaneVec> rectangle(const PlaneVec& lo, const PlaneVec& hi);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
