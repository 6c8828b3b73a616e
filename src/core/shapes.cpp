#include "coralsph/core/shapes.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

namespace {
double cross(const PlaneVec& a, const PlaneVec& b) { return a[0] * b[1] - a[1] * b[0]; }

// Inside and not on an edge (within a relative 1e-9 of the polygon's size).
bool strictly_inside(const std::vector<PlaneVec>& poly, const PlaneVec& p) {
  if (!point_in_polygon(poly, p)) return false;
  PlaneVec lo = poly.front(), hi = poly.front();
  for (const PlaneVec& v : poly) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double tol = 1e-9 * (hi - lo).norm();
  for (std::size_t i = 0; i < poly.size(); ++i)
    if (distance_to_segment(p, poly[i], poly[(i + 1) % poly.size()]) <= tol) return false;
  return true;
}
}  // namespace

double distance_to_segment(const PlaneVec& p, const PlaneVec& a, const PlaneVec& b) {
  const PlaneVec u = b - a;
  const double l2 = u.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp(u.dot(p - a) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * u)).norm();
}

double distance_to_polyline(const std::vector<PlaneVec>& points, const PlaneVec& p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < points.size(); ++k) d = std::min(d, distance_to_segment(p, points[k], points[k + 1]));
  return d;
}

double interpolate_rows(const std::vector<PlaneVec>& rows, double x) {
  const auto hi = std::upper_bound(rows.begin(), rows.end(), x, [](double v, const PlaneVec& r) { return v < r[0]; });
  if (hi == rows.end()) return rows.back()[1];
  const PlaneVec& a = *(hi - 1);
  const PlaneVec& b = *hi;
  return a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]);
}

namespace {
// The height map's cell under (x, y): its lower node (i, j) and the fractions
// (tx, ty) across it; false outside the map.
bool map_cell(const HeightMap& m, double x, double y, int& i, int& j, double& tx, double& ty) {
  const double fx = (x - m.x0) / m.step_x, fy = (y - m.y0) / m.step_y;
  const double slack = 1e-9;
  if (!(fx >= -slack && fx <= m.nx - 1 + slack && fy >= -slack && fy <= m.ny - 1 + slack)) return false;
  i = std::clamp(static_cast<int>(std::floor(fx)), 0, m.nx - 2);
  j = std::clamp(static_cast<int>(std::floor(fy)), 0, m.ny - 2);
  tx = fx - i;
  ty = fy - j;
  return true;
}
}  // namespace

double seabed_height(const Seabed& bed, const Vec& r) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!bed.enabled) return nan;
  if constexpr (kDimension == 2) {
    const std::vector<PlaneVec>& p = bed.points;
    if (r[0] < p.front()[0] || r[0] > p.back()[0]) return nan;
    return interpolate_rows(p, r[0]);
  } else {
    const HeightMap& m = bed.map;
    int i = 0, j = 0;
    double tx = 0.0, ty = 0.0;
    if (!map_cell(m, r[0], r[1], i, j, tx, ty)) return nan;
    return (1 - tx) * (1 - ty) * m.at(i, j) + tx * (1 - ty) * m.at(i + 1, j) + (1 - tx) * ty * m.at(i, j + 1) +
           tx * ty * m.at(i + 1, j + 1);
  }
}

Seabed seabed_strip(const Seabed& bed, double x) {
  Seabed strip;
  strip.layers = bed.layers;
  const HeightMap& m = bed.map;
  int i = 0, j = 0;
  double tx = 0.0, ty = 0.0;
  if (kDimension == 2 || !bed.enabled || !map_cell(m, x, m.y0, i, j, tx, ty)) return strip;
  strip.enabled = true;
  HeightMap& c = strip.map;
  c.x0 = m.x0 + i * m.step_x;
  c.y0 = m.y0;
  c.step_x = m.step_x;
  c.step_y = m.step_y;
  c.nx = 2;
  c.ny = m.ny;
  c.heights.reserve(2 * static_cast<std::size_t>(m.ny));
  for (int row = 0; row < m.ny; ++row) c.heights.insert(c.heights.end(), {m.at(i, row), m.at(i + 1, row)});
  return strip;
}

double seabed_slope_factor(const Seabed& bed, const Vec& r) {
  if (kDimension == 2 || !bed.enabled) return 1.0;
  const HeightMap& m = bed.map;
  int i = 0, j = 0;
  double tx = 0.0, ty = 0.0;
  if (!map_cell(m, r[0], r[1], i, j, tx, ty)) return 1.0;
  const double gx = ((1 - ty) * (m.at(i + 1, j) - m.at(i, j)) + ty * (m.at(i + 1, j + 1) - m.at(i, j + 1))) / m.step_x;
  const double gy = ((1 - tx) * (m.at(i, j + 1) - m.at(i, j)) + tx * (m.at(i + 1, j + 1) - m.at(i + 1, j))) / m.step_y;
  return std::sqrt(1.0 + gx * gx + gy * gy);
}

bool point_in_polygon(const std::vector<PlaneVec>& poly, const PlaneVec& p) {
  bool in = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const PlaneVec& a = poly[i];
    const PlaneVec& b = poly[j];
    if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]) in = !in;
  }
  return in;
}

bool segments_cross(const PlaneVec& a, const PlaneVec& b, const PlaneVec& c, const PlaneVec& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  const double eps = 1e-12 * std::max((b - a).squaredNorm(), (d - c).squaredNorm());
  return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}

namespace {
// Collinear segments that share a stretch (not only an end).
bool collinear_overlap(const PlaneVec& a, const PlaneVec& b, const PlaneVec& c, const PlaneVec& d) {
  const PlaneVec u = b - a;
  const double l2 = u.squaredNorm();
  const double eps = 1e-12 * std::max(l2, (d - c).squaredNorm());
  if (l2 == 0.0 || std::abs(cross(u, c - a)) > eps || std::abs(cross(u, d - a)) > eps) return false;
  double t0 = u.dot(c - a) / l2, t1 = u.dot(d - a) / l2;
  if (t0 > t1) std::swap(t0, t1);
  return std::min(1.0, t1) - std::max(0.0, t0) > 1e-9;
}
}  // namespace

std::pair<int, int> first_self_crossing(const std::vector<PlaneVec>& pts, bool closed) {
  const int n = static_cast<int>(pts.size());
  const int edges = closed ? n : n - 1;
  for (int i = 0; i < edges; ++i) {
    for (int j = i + 1; j < edges; ++j) {
      const bool adjacent = j == i + 1 || (closed && i == 0 && j == edges - 1);
      const PlaneVec &a = pts[i], &b = pts[(i + 1) % n], &c = pts[j], &d = pts[(j + 1) % n];
      if (adjacent) {
        // Neighbours share a corner: they cross only by folding back onto each other.
        const PlaneVec u = b - a, v = d - c;
        if (std::abs(cross(u, v)) <= 1e-12 * std::max(u.squaredNorm(), v.squaredNorm()) && u.dot(v) < 0.0)
          return {i, j};
        continue;
      }
      if (segments_cross(a, b, c, d) || collinear_overlap(a, b, c, d)) return {i, j};
    }
  }
  return {-1, -1};
}

double polygon_area(const std::vector<PlaneVec>& poly) {
  double a = 0.0;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) a += cross(poly[i], poly[(i + 1) % n]);
  return 0.5 * a;
}

bool inside_obstacle(const Obstacle& o, const PlaneVec& p) {
  if (o.shape == ObstacleShape::circle) return (p - plane_of(o.centre)).squaredNorm() < 0.25 * o.diameter * o.diameter;
  return point_in_polygon(o.vertices, p);
}

namespace {
// Whether the ray p + s dir, s > 0, crosses triangle abc (Moller-Trumbore); 3D.
bool ray_crosses(const Vec& p, const Vec& dir, const Vec& a, const Vec& b, const Vec& c) {
  if constexpr (kDimension == 3) {
    const Vec e1 = b - a, e2 = c - a, q = dir.cross(e2);
    const double det = e1.dot(q);
    if (std::abs(det) < 1e-300) return false;
    const Vec t = p - a;
    const double u = t.dot(q) / det;
    if (u < 0.0 || u > 1.0) return false;
    const Vec r = t.cross(e1);
    const double v = dir.dot(r) / det;
    if (v < 0.0 || u + v > 1.0) return false;
    return e2.dot(r) / det > 0.0;
  } else {
    return false;
  }
}
}  // namespace

double surface_volume(const std::vector<Vec>& corners) {
  double v = 0.0;
  if constexpr (kDimension == 3)
    for (std::size_t t = 0; t + 2 < corners.size(); t += 3) v += corners[t].dot(corners[t + 1].cross(corners[t + 2]));
  return std::abs(v) / 6.0;  // the divergence theorem; either orientation
}

double body_size(const Obstacle& o) {
  const double d = o.diameter;
  switch (o.shape) {
    case ObstacleShape::circle: return 0.25 * kPi * d * d;
    case ObstacleShape::polygon: return std::abs(polygon_area(o.vertices));
    case ObstacleShape::sphere: return kPi / 6.0 * d * d * d;
    case ObstacleShape::box: return (o.max - o.min).prod();
    case ObstacleShape::cylinder: return 0.25 * kPi * d * d * o.length;
    case ObstacleShape::stl: return surface_volume(o.surface);
  }
  return 0.0;
}

bool inside_body(const Obstacle& o, const Vec& p) {
  const double r2 = 0.25 * o.diameter * o.diameter;
  switch (o.shape) {
    case ObstacleShape::circle:
    case ObstacleShape::polygon: return inside_obstacle(o, plane_of(p));
    case ObstacleShape::sphere: return (p - o.centre).squaredNorm() < r2;
    case ObstacleShape::box: return (p.array() > o.min.array()).all() && (p.array() < o.max.array()).all();
    case ObstacleShape::stl: {
      // Parity of the crossings of a ray slightly off the x axis (off every
      // lattice line, so that it meets no edge of a lattice-aligned surface).
      Vec dir = Vec::Zero();
      dir[0] = 1.0;
      for (int d = 1; d < kDimension; ++d) dir[d] = d == 1 ? 1.2345678e-4 : 2.3456789e-4;
      if (!((p.array() > o.min.array()).all() && (p.array() < o.max.array()).all())) return false;
      bool inside = false;
      for (std::size_t t = 0; t + 2 < o.surface.size(); t += 3)
        if (ray_crosses(p, dir, o.surface[t], o.surface[t + 1], o.surface[t + 2])) inside = !inside;
      return inside;
    }
    case ObstacleShape::cylinder: {
      Vec d = p - o.centre;
      const double along = d[o.axis];
      d[o.axis] = 0.0;
      return d.squaredNorm() < r2 && std::abs(along) < 0.5 * o.length;
    }
  }
  return false;
}

namespace {
// The point of segment a-b nearest p.
PlaneVec nearest_on_segment(const PlaneVec& a, const PlaneVec& b, const PlaneVec& p) {
  const PlaneVec ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

// The point of triangle abc nearest p (Ericson 2005, Real-Time Collision
// Detection, 5.1.5: the Voronoi regions of its corners, edges and face).
Vec nearest_on_triangle(const Vec& p, const Vec& a, const Vec& b, const Vec& c) {
  const Vec ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const Vec cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

// The way from p to the nearest face of the box lo-hi (p inside).
Vec box_face(const Vec& lo, const Vec& hi, const Vec& p) {
  Vec out = Vec::Zero();
  double depth = std::numeric_limits<double>::infinity();
  for (int d = 0; d < kDimension; ++d) {
    if (p[d] - lo[d] < depth) {
      depth = p[d] - lo[d];
      out = Vec::Zero();
      out[d] = -depth;
    }
    if (hi[d] - p[d] < depth) {
      depth = hi[d] - p[d];
      out = Vec::Zero();
      out[d] = depth;
    }
  }
  return out;
}

// The nearest to q of the points nearest(k) of pieces k = 0 .. count - 1.
template <class P, class Nearest>
P nearest_of_pieces(std::size_t count, const P& q, Nearest&& nearest) {
  P best = q;
  double best2 = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < count; ++k) {
    const P c = nearest(k);
    const double d2 = (c - q).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      best = c;
    }
  }
  return best;
}

// The way from p to the nearest point of the polygon's outline (in the plane).
Vec polygon_face(const std::vector<PlaneVec>& polygon, const Vec& p) {
  const PlaneVec q = plane_of(p);
  const std::size_t n = polygon.size();
  const auto edge = [&](std::size_t k) { return nearest_on_segment(polygon[k], polygon[(k + 1) % n], q); };
  return from_plane(nearest_of_pieces(n, q, edge) - q);
}

// The way from p to the nearest point of a triangulated surface.
Vec surface_face(const std::vector<Vec>& corners, const Vec& p) {
  const auto triangle = [&](std::size_t k) {
    return nearest_on_triangle(p, corners[3 * k], corners[3 * k + 1], corners[3 * k + 2]);
  };
  return nearest_of_pieces(corners.size() / 3, p, triangle) - p;
}
}  // namespace

Vec body_face(const Obstacle& o, const Vec& p) {
  Vec d = p - o.centre;
  switch (o.shape) {
    case ObstacleShape::circle:
    case ObstacleShape::sphere:
      break;
    case ObstacleShape::cylinder:
      d[o.axis] = 0.0;
      break;
    case ObstacleShape::box:
      return box_face(o.min, o.max, p);
    case ObstacleShape::polygon:
      return polygon_face(o.vertices, p);
    case ObstacleShape::stl:
      return surface_face(o.surface, p);
  }
  const double r = d.norm();
  return r > 0.0 ? Vec((0.5 * o.diameter - r) / r * d) : Vec::Zero();
}

void body_bounds(const Obstacle& o, Vec& lo, Vec& hi) {
  switch (o.shape) {
    case ObstacleShape::circle:
    case ObstacleShape::polygon: {
      PlaneVec plo, phi;
      obstacle_box(o, plo, phi);
      lo = from_plane(plo);
      hi = from_plane(phi);
      return;
    }
    case ObstacleShape::box:
    case ObstacleShape::stl:  // its bounding box, set where the surface is read
      lo = o.min;
      hi = o.max;
      return;

    case ObstacleShape::sphere:
    case ObstacleShape::cylinder:
      lo = o.centre - Vec::Constant(0.5 * o.diameter);
      hi = o.centre + Vec::Constant(0.5 * o.diameter);
      if (o.shape == ObstacleShape::cylinder) {
        lo[o.axis] = o.centre[o.axis] - 0.5 * o.length;
        hi[o.axis] = o.centre[o.axis] + 0.5 * o.length;
      }
      return;
  }
}

std::vector<PlaneVec> obstacle_outline(const Obstacle& o) {
  if (o.shape == ObstacleShape::polygon) return o.vertices;
  // Circumscribed, so that the outline holds the whole circle.
  constexpr int kSides = 72;
  const double r = 0.5 * o.diameter / std::cos(kPi / kSides);
  std::vector<PlaneVec> out;
  for (int k = 0; k < kSides; ++k) {
    const double a = 2.0 * kPi * k / kSides;
    out.push_back(plane_of(o.centre) + r * PlaneVec(std::cos(a), std::sin(a)));
  }
  return out;
}

void obstacle_box(const Obstacle& o, PlaneVec& lo, PlaneVec& hi) {
  if (o.shape == ObstacleShape::circle) {
    lo = plane_of(o.centre) - PlaneVec::Constant(0.5 * o.diameter);
    hi = plane_of(o.centre) + PlaneVec::Constant(0.5 * o.diameter);
    return;
  }
  lo = hi = o.vertices.front();
  for (const PlaneVec& v : o.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
}

bool polygons_overlap(const std::vector<PlaneVec>& a, const std::vector<PlaneVec>& b) {
  for (const PlaneVec& p : a)
    if (strictly_inside(b, p)) return true;
  for (const PlaneVec& p : b)
    if (strictly_inside(a, p)) return true;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (segments_cross(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return true;
  return false;
}

std::vector<PlaneVec> rectangle(const PlaneVec& lo, const PlaneVec& hi) {
  return {lo, PlaneVec(hi[0], lo[1]), hi, PlaneVec(lo[0], hi[1])};
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
