// Validation of the geometry: fluid blocks, walls, the seabed, bodies and
// the open boundaries against each other and the domain, once every key has
// been read. Each refuses the key it names, at its line.
#include "case_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "coralsph/core/shapes.hpp"
#include "coralsph/fluid/open_boundaries.hpp"

namespace coralsph::case_file {

namespace {

bool boxes_overlap(const Vec& lo_a, const Vec& hi_a, const Vec& lo_b, const Vec& hi_b) {
  for (int d = 0; d < kDimension; ++d)
    if (!(lo_a[d] < hi_b[d] && lo_b[d] < hi_a[d])) return false;
  return true;
}

// Two blocks that share area would fill the same lattice sites twice: refused
// here, before the particles are built (the geometry check would find the
// coincident pairs only after building them all).
void validate_fluid_block(const Section& s, std::size_t index, const CaseConfig& c) {
  const FluidBlock& b = c.fluid_blocks[index];
  if (!all_above(b.max, b.min)) s.fail("max", "expected a corner above and to the right of min");
  if (!inside(b.min, c.domain_min, c.domain_max) || !inside(b.max, c.domain_min, c.domain_max))
    s.fail_here("the block " + pair(b.min) + "-" + pair(b.max) + " is outside the domain " + domain_text(c));
  for (std::size_t k = 0; k < index; ++k) {
    const FluidBlock& o = c.fluid_blocks[k];
    if (boxes_overlap(b.min, b.max, o.min, o.max))
      s.fail_here("the block " + pair(b.min) + "-" + pair(b.max) + " overlaps geometry.fluid." + std::to_string(k) +
                  " " + pair(o.min) + "-" + pair(o.max) + "; expected blocks that share no area");
  }
}

// The layers of a wall, the seabed or a buffer fill the kernel support 2h of
// the fluid next to them: fewer leave that fluid a truncated kernel (a wall
// pressure and a wall shear too small, without an error).
void require_layers_cover_support(const Section& s, int layers, const CaseConfig& c) {
  if (layers * c.spacing >= 2.0 * c.smoothing_length() * (1 - 1e-9)) return;
  std::ostringstream m;
  m << "expected layers * dx >= the kernel support 2h = " << 2 * c.smoothing_length() << " m (at least "
    << static_cast<int>(std::ceil(2 * c.smoothing_ratio - 1e-9)) << " layers at h = " << c.smoothing_ratio
    << " dx), got " << layers;
  s.fail("layers", m.str());
}

// The box lo-hi that a wall's layers fill.
void wall_box(const WallRegion& w, double dx, Vec& lo, Vec& hi) {
  const int across = wall_across(w.side);
  const double thick = w.layers * dx;
  const double ext = w.extend_ends ? thick : 0.0;
  lo = w.from;
  hi = w.to;
  for (int d = 0; d < kDimension; ++d)
    if (d != across) lo[d] -= ext, hi[d] += ext;
  if (wall_sign(w.side) < 0.0) lo[across] -= thick;
  else hi[across] += thick;
}

// The box that an open boundary's buffer fills.
void buffer_box(const OpenBoundarySettings& b, double dx, Vec& lo, Vec& hi) {
  const double depth = b.layers * dx;
  const double far = b.from[0] + (b.side == WallSide::right ? depth : -depth);
  lo = b.from;
  hi = b.to;
  lo[0] = std::min(b.from[0], far);
  hi[0] = std::max(b.from[0], far);
}

// What to change when layers (a number of particles, a thickness that
// scales with dx) reach out of a domain given in metres: the corners that
// would hold every wall's, buffer's and the seabed's layers at this spacing.
std::string room_hint(const CaseConfig& c) {
  Vec need_lo = c.domain_min, need_hi = c.domain_max, lo, hi;
  auto hold = [&](const Vec& a, const Vec& b) {
    for (int d = 0; d < kDimension; ++d)
      if (!c.periodic[d]) need_lo[d] = std::min(need_lo[d], a[d]), need_hi[d] = std::max(need_hi[d], b[d]);
  };
  for (const WallRegion& w : c.walls) wall_box(w, c.spacing, lo, hi), hold(lo, hi);
  for (const OpenBoundarySettings* b : {&c.inflow, &c.outflow})
    if (b->enabled) buffer_box(*b, c.spacing, lo, hi), hold(lo, hi);
  for (const PlaneVec& p : c.seabed.enabled ? c.seabed.points : std::vector<PlaneVec>{})
    hold(from_plane(p) - from_plane(0.0, c.seabed.layers * c.spacing), from_plane(p));
  if (kDimension == 3 && c.seabed.enabled) {
    const auto [a, b] = std::minmax_element(c.seabed.map.heights.begin(), c.seabed.map.heights.end());
    lo = c.domain_min, hi = c.domain_max;
    lo[kUp] = *a - c.seabed.layers * c.spacing;
    hi[kUp] = *b;
    hold(lo, hi);
  }
  return "; at particles.spacing = " + std::to_string(c.spacing) + " m the layers need a domain of at least " +
         pair(need_lo) + "-" + pair(need_hi) + " (domain.min, domain.max)";
}

// The face is axis-aligned, the layers fill the kernel support and the
// wall's particles lie in the domain.
void validate_wall(const Section& s, const WallRegion& w, const CaseConfig& c) {
  require_layers_cover_support(s, w.layers, c);
  const int across = wall_across(w.side);
  std::string along;
  bool larger = true;
  for (int d = 0; d < kDimension; ++d)
    if (d != across) {
      along += std::string(along.empty() ? "" : " and ") + axis_name(d);
      larger = larger && w.to[d] > w.from[d];
    }
  if (w.from[across] != w.to[across] || !larger)
    s.fail("to", std::string("a '") + option_name(kWallSides, w.side) + "' wall runs along " + along +
                     ": expected 'to' with the same " + axis_name(across) + " as 'from' and a larger " + along +
                     ", got from " + pair(w.from) + " to " + pair(w.to));
  Vec lo, hi;
  wall_box(w, c.spacing, lo, hi);
  for (int d = 0; d < kDimension; ++d) {
    if (c.periodic[d]) continue;
    if (lo[d] < c.domain_min[d] - 1e-12 || hi[d] > c.domain_max[d] + 1e-12)
      s.fail_here("the wall's " + std::to_string(w.layers) + " layers span " + pair(lo) + "-" + pair(hi) +
                  ", outside the domain " + domain_text(c) + room_hint(c));
  }
}

// The seabed does not cross itself, is a profile (x increasing) and lies,
// with its layers, in the domain. A polyline with x increasing cannot cross
// itself, so the all-pairs crossing test runs only on one that turns back
// (to name the crossing) and only up to kCrossingTestPoints: a profile of
// 10^5 points is checked in linear time.
constexpr std::size_t kCrossingTestPoints = 5000;

// A 3D seabed's height map lies under the domain (a survey may reach beyond
// it: the bed is cut at the domain's sides), and every node under the domain
// lies, with its layers, in the domain's height.
void validate_height_map(const Section& s, const CaseConfig& c) {
  const HeightMap& m = c.seabed.map;
  require_layers_cover_support(s, c.seabed.layers, c);
  if (m.x0 >= c.domain_max[0] || m.x1() <= c.domain_min[0] || m.y0 >= c.domain_max[1] || m.y1() <= c.domain_min[1])
    s.fail("file", "the height map's nodes span x " + std::to_string(m.x0) + " to " + std::to_string(m.x1()) +
                       ", y " + std::to_string(m.y0) + " to " + std::to_string(m.y1()) +
                       " m, outside the domain " + domain_text(c) + ": expected a map under it");
  const double thick = c.seabed.layers * c.spacing;
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i < m.nx; ++i) {
      const double x = m.x0 + i * m.step_x, y = m.y0 + j * m.step_y, z = m.at(i, j);
      if (x < c.domain_min[0] - m.step_x || x > c.domain_max[0] + m.step_x || y < c.domain_min[1] - m.step_y ||
          y > c.domain_max[1] + m.step_y)
        continue;  // a node beyond the domain's cells
      if (z - thick < c.domain_min[kUp] - 1e-12 || z > c.domain_max[kUp])
        s.fail("file", "the height map's node (" + std::to_string(x) + ", " + std::to_string(y) + ") at z = " +
                           std::to_string(z) + " m with its " + std::to_string(c.seabed.layers) +
                           " layers leaves the domain " + domain_text(c) + room_hint(c));
    }
}

void validate_seabed(const Section& s, const CaseConfig& c) {
  if (kDimension == 3) {
    validate_height_map(s, c);
    return;
  }
  const std::vector<PlaneVec>& pts = c.seabed.points;
  std::size_t turn = 0;
  for (std::size_t i = 1; i < pts.size() && turn == 0; ++i)
    if (!(pts[i][0] > pts[i - 1][0])) turn = i;
  if (turn > 0 && pts.size() <= kCrossingTestPoints) {
    const auto crossing = first_self_crossing(pts, false);
    if (crossing.first >= 0)
      s.fail("file", "the seabed crosses itself: its segments " + std::to_string(crossing.first) + " and " +
                         std::to_string(crossing.second) + " (from point i to i+1) cross");
  }
  if (turn > 0)
    s.fail("file", "the seabed turns back at point " + std::to_string(turn) + " " + pair(pts[turn]) +
                       ": expected x increasing (a bathymetry profile)");
  require_layers_cover_support(s, c.seabed.layers, c);
  const double thick = c.seabed.layers * c.spacing;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!inside(pts[i], plane_of(c.domain_min), plane_of(c.domain_max)) || pts[i][1] - thick < c.domain_min[kUp] - 1e-12)
      s.fail("file", "the seabed's point " + std::to_string(i) + " " + pair(pts[i]) + " with its " +
                         std::to_string(c.seabed.layers) + " layers leaves the domain " + domain_text(c) +
                         room_hint(c));
}

// Two boxes share a volume (touching faces do not count, within round-off).
bool boxes_overlap(const Vec& alo, const Vec& ahi, const Vec& blo, const Vec& bhi, double tolerance) {
  for (int d = 0; d < kDimension; ++d)
    if (!(alo[d] < bhi[d] - tolerance && blo[d] < ahi[d] - tolerance)) return false;
  return true;
}

// A 3D body (sphere, box, cylinder) is at least a spacing across, lies in the
// domain, and its bounding box overlaps no wall's layers and no body before it.
void validate_body_3d(const Section& s, std::size_t index, const CaseConfig& c) {
  const Obstacle& o = c.obstacles[index];
  const std::string spacing = "the spacing dx = " + std::to_string(c.spacing) + " m";
  const double cell = c.spacing * c.spacing * c.spacing;
  if (o.shape == ObstacleShape::stl && surface_volume(o.surface) < cell)
    s.fail("file", "the surface encloses " + std::to_string(surface_volume(o.surface)) +
                       " m^3, below dx^3: expected a body of at least one particle (in m)");
  const bool round = o.shape == ObstacleShape::sphere || o.shape == ObstacleShape::cylinder;
  if (round && o.diameter < c.spacing)
    s.fail("diameter", "expected at least " + spacing + ", got " + std::to_string(o.diameter));
  if (o.shape == ObstacleShape::cylinder && o.length < c.spacing)
    s.fail("length", "expected at least " + spacing + ", got " + std::to_string(o.length));
  if (o.shape == ObstacleShape::box && !((o.max - o.min).array() >= c.spacing * (1 - 1e-9)).all())
    s.fail("max", "expected max >= min + dx along each axis (" + spacing + "), got " + pair(o.min) + "-" + pair(o.max));
  Vec lo, hi;
  body_bounds(o, lo, hi);
  if (!inside(lo, c.domain_min, c.domain_max) || !inside(hi, c.domain_min, c.domain_max))
    s.fail_here("the obstacle spans " + pair(lo) + "-" + pair(hi) + ", outside the domain " + domain_text(c));
  const double tolerance = 1e-9 * c.spacing;
  for (std::size_t w = 0; w < c.walls.size(); ++w) {
    Vec wlo, whi;
    wall_box(c.walls[w], c.spacing, wlo, whi);
    if (boxes_overlap(lo, hi, wlo, whi, tolerance))
      s.fail_here("the obstacle's box " + pair(lo) + "-" + pair(hi) + " overlaps the layers of geometry.walls." +
                  std::to_string(w) + " (" + pair(wlo) + "-" + pair(whi) + ")");
  }
  if (c.seabed.enabled) {
    // The bed's highest point under the body's footprint (its corners and the map's nodes within it).
    const HeightMap& m = c.seabed.map;
    double top = -std::numeric_limits<double>::infinity();
    for (int corner = 0; corner < 4; ++corner) {
      Vec r = lo;
      r[0] = corner & 1 ? hi[0] : lo[0];
      r[1] = corner & 2 ? hi[1] : lo[1];
      top = std::max(top, seabed_height(c.seabed, r));
    }
    for (int j = 0; j < m.ny; ++j)
      for (int i = 0; i < m.nx; ++i) {
        const double x = m.x0 + i * m.step_x, y = m.y0 + j * m.step_y;
        if (x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1]) top = std::max(top, m.at(i, j));
      }
    if (lo[kUp] < top - tolerance)
      s.fail_here("the obstacle's box " + pair(lo) + "-" + pair(hi) + " reaches below geometry.seabed (up to z = " +
                  std::to_string(top) + " m under it); expected a body in the water above it");
  }
  for (std::size_t k = 0; k < index; ++k) {
    if (c.obstacles[k].name == o.name) s.fail("name", "the name '" + o.name + "' is taken by geometry.obstacles." +
                                                          std::to_string(k) + "; expected a name of its own");
    Vec klo, khi;
    body_bounds(c.obstacles[k], klo, khi);
    if (boxes_overlap(lo, hi, klo, khi, tolerance))
      s.fail_here("the obstacle's box overlaps that of geometry.obstacles." + std::to_string(k) + " ('" +
                  c.obstacles[k].name + "')");
  }
}

// An obstacle has a shape (a polygon of 3 corners or more, not crossing
// itself), lies in the domain and overlaps no wall and no obstacle before it.
void validate_obstacle(const Section& s, std::size_t index, const CaseConfig& c) {
  const Obstacle& o = c.obstacles[index];
  if (kDimension == 3) {
    validate_body_3d(s, index, c);
    return;
  }
  if (o.shape == ObstacleShape::polygon) {
    if (o.vertices.size() < 3)
      s.fail("vertices", "expected at least 3 corners, got " + std::to_string(o.vertices.size()));
    const auto crossing = first_self_crossing(o.vertices, true);
    if (crossing.first >= 0)
      s.fail("vertices", "the polygon crosses itself: its edges " + std::to_string(crossing.first) + " and " +
                             std::to_string(crossing.second) + " (from corner i to i+1) cross");
    if (std::abs(polygon_area(o.vertices)) < c.spacing * c.spacing)
      s.fail("vertices", "the polygon's area is below dx^2: expected a body of at least one particle");
  } else if (o.diameter < c.spacing) {
    s.fail("diameter", "expected at least the spacing dx = " + std::to_string(c.spacing) + " m, got " +
                           std::to_string(o.diameter));
  }
  PlaneVec lo, hi;
  obstacle_box(o, lo, hi);
  const PlaneVec dlo = plane_of(c.domain_min), dhi = plane_of(c.domain_max);
  if (!inside(lo, dlo, dhi) || !inside(hi, dlo, dhi))
    s.fail_here("the obstacle spans " + pair(lo) + "-" + pair(hi) + ", outside the domain " + domain_text(c));
  const std::vector<PlaneVec> outline = obstacle_outline(o);
  for (std::size_t w = 0; w < c.walls.size(); ++w) {
    Vec wlo, whi;
    wall_box(c.walls[w], c.spacing, wlo, whi);
    if (polygons_overlap(outline, rectangle(plane_of(wlo), plane_of(whi))))
      s.fail_here("the obstacle overlaps the layers of geometry.walls." + std::to_string(w) + " (" + pair(wlo) +
                  "-" + pair(whi) + ")");
  }
  if (c.seabed.enabled) {
    // The seabed and what lies below it, down to the domain's floor.
    std::vector<PlaneVec> bed = c.seabed.points;
    bed.push_back(PlaneVec(bed.back()[0], c.domain_min[kUp]));
    bed.push_back(PlaneVec(bed.front()[0], c.domain_min[kUp]));
    if (polygons_overlap(outline, bed))
      s.fail_here("the obstacle overlaps geometry.seabed (it reaches below the seabed's line); expected a body in "
                  "the water above it");
  }
  for (std::size_t k = 0; k < index; ++k) {
    if (c.obstacles[k].name == o.name) s.fail("name", "the name '" + o.name + "' is taken by geometry.obstacles." +
                                                          std::to_string(k) + "; expected a name of its own");
    if (polygons_overlap(outline, obstacle_outline(c.obstacles[k])))
      s.fail_here("the obstacle overlaps geometry.obstacles." + std::to_string(k) + " ('" + c.obstacles[k].name + "')");
  }
}

// An open face is a vertical segment on an axis that is not periodic; its
// buffer lies in the domain, covers the kernel support and holds no fluid block.
void validate_open_boundary(const Section& s, const OpenBoundarySettings& b, const CaseConfig& c) {
  const bool across = kDimension == 2 || b.to[1] > b.from[1];  // 3D: a rectangle across the lateral y too
  if (b.from[0] != b.to[0] || !(b.to[kUp] > b.from[kUp]) || !across)
    s.fail("to", std::string("an open face is vertical: expected 'to' with the same x as 'from' and a larger ") +
                     (kDimension == 3 ? "y and z (the rectangle's opposite corner)" : "y") + ", got from " +
                     pair(b.from) + " to " + pair(b.to));
  if (c.periodic[0]) s.fail_here("an open boundary on x needs domain.periodic false along x");
  require_layers_cover_support(s, b.layers, c);
  Vec lo, hi;
  buffer_box(b, c.spacing, lo, hi);
  if (!inside(lo, c.domain_min, c.domain_max) || !inside(hi, c.domain_min, c.domain_max))
    s.fail_here("the buffer's " + std::to_string(b.layers) + " columns span " + pair(lo) + "-" + pair(hi) +
                ", outside the domain " + domain_text(c) + room_hint(c));
  for (std::size_t i = 0; i < c.fluid_blocks.size(); ++i) {
    const FluidBlock& f = c.fluid_blocks[i];
    bool overlap = true;
    for (int d = 0; d < kDimension; ++d) overlap = overlap && f.min[d] < hi[d] - 1e-12 && f.max[d] > lo[d] + 1e-12;
    if (overlap)
      s.fail_here("the buffer " + pair(lo) + "-" + pair(hi) + " overlaps geometry.fluid." + std::to_string(i) +
                  "; expected the fluid on the other side of the face");
  }
}

// The inflow's profile is defined along its whole face and within the expected speeds.
void validate_inflow(const Section& s, const CaseConfig& c) {
  const OpenBoundarySettings& b = c.inflow;
  if (b.profile == InflowProfile::table &&
      (b.table.front()[0] > b.from[kUp] + 1e-12 || b.table.back()[0] < b.to[kUp] - 1e-12))
    s.fail("table_file", "the table's y from " + std::to_string(b.table.front()[0]) + " to " +
                             std::to_string(b.table.back()[0]) + " m does not cover the face from " +
                             std::to_string(b.from[kUp]) + " to " + std::to_string(b.to[kUp]) + " m");
  if (kDimension == 2 && b.profile == InflowProfile::duct)
    s.fail("profile", "the duct profile varies across a 3D face; expected uniform, parabolic, table or log_law in 2D");
  // The face sampled at 1001 heights (3D: times 201 lateral points).
  double fastest = 0.0, slowest = 0.0;
  const int lateral = kDimension == 3 ? 200 : 0;
  for (int m = 0; m <= lateral; ++m)
    for (int k = 0; k <= 1000; ++k) {
      Vec r = b.from;
      r[kUp] = b.from[kUp] + (b.to[kUp] - b.from[kUp]) * k / 1000.0;
      if (lateral > 0) r[1] = b.from[1] + (b.to[1] - b.from[1]) * m / std::max(lateral, 1);
      const double u = inflow_speed_at(b, r);
      fastest = std::max(fastest, std::abs(u));
      slowest = std::min(slowest, u * (b.side == WallSide::left ? 1.0 : -1.0));
    }
  if (slowest < 0.0) s.fail("profile", "the profile points out of the domain somewhere; expected u >= 0 into it");
  if (fastest > c.reference_speed * (1 + 1e-9))
    s.fail("profile", "the inflow reaches " + std::to_string(fastest) +
                          " m/s, above fluid.reference_speed = " + std::to_string(c.reference_speed) +
                          " m/s (the speed of sound and the time step are set from it)");
}

}  // namespace

void validate_geometry(const Section& geometry, const CaseConfig& c) {
  const std::vector<Section> blocks = geometry.list("fluid"), walls = geometry.list("walls");
  for (std::size_t i = 0; i < blocks.size(); ++i) validate_fluid_block(blocks[i], i, c);
  for (std::size_t i = 0; i < walls.size(); ++i) validate_wall(walls[i], c.walls[i], c);
  if (c.seabed.enabled) validate_seabed(geometry.section("seabed"), c);
  const std::vector<Section> obstacles = geometry.list("obstacles");
  for (std::size_t i = 0; i < obstacles.size(); ++i) validate_obstacle(obstacles[i], i, c);
}

// Open boundaries leave out what they were not made for.
void validate_open_boundaries(const Section& root, const CaseConfig& c) {
  const Section geometry = root.section("geometry");
  if (c.inflow.enabled) {
    validate_open_boundary(geometry.section("inflow"), c.inflow, c);
    validate_inflow(geometry.section("inflow"), c);
  }
  if (c.outflow.enabled) validate_open_boundary(geometry.section("outflow"), c.outflow, c);
  for (const auto& [key, b] : {std::pair<const char*, const OpenBoundarySettings*>{"inflow", &c.inflow},
                               {"outflow", &c.outflow}}) {
    if (!b->bed.enabled) continue;
    // The face's width at a quarter of dx: the map under all of it or under none.
    const int n = std::max(1, static_cast<int>(std::ceil(4.0 * (b->to[1] - b->from[1]) / c.spacing)));
    int unmapped = 0;
    for (int k = 0; k <= n; ++k) {
      Vec r = b->from;
      r[1] += (b->to[1] - b->from[1]) * k / n;
      unmapped += std::isnan(bed_under_face(*b, r)) ? 1 : 0;
    }
    if (unmapped > 0 && unmapped <= n)
      geometry.section(key).fail_here("the face is over the seabed's height map in part only: expected the map under "
                                      "the whole face's width, or under none of it");
  }
  if (c.outflow.non_reflecting && !c.inflow.enabled)
    geometry.section("outflow").fail("non_reflecting", "needs geometry.inflow (its mean speed is the outflow's reference)");
  if (c.inflow.enabled && !c.inflow.non_reflecting && geometry.section("inflow").has("relaxation_time"))
    geometry.section("inflow").fail("relaxation_time", "is read with non_reflecting: true alone");
  if (!c.inflow.enabled && !c.outflow.enabled) return;
  const Section numerics = root.section("numerics");
  if (c.repulsion.enabled)
    numerics.section("wall_repulsion").fail("enabled", "is not available with open boundaries (buffer particles are "
                                                       "not walls)");
  if (!c.growth.collapses.empty())
    root.section("growth").fail("collapse", "the break-down is not available with open boundaries");
}

}  // namespace coralsph::case_file
