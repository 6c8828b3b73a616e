#include "coralsph/setup/particle_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "coralsph/fluid/open_boundaries.hpp"
#include "coralsph/core/shapes.hpp"

namespace coralsph {

namespace {
// Lattice points start + (i + 1/2) dx strictly below end (with a tolerance
// against round-off, so a 1 mm block at dx = 0.05 mm holds exactly 20).
// Saturates at 1e15, far above any memory, so that an absurd region gives a
// count the memory guard refuses instead of an integer overflow.
std::int64_t lattice_count(double start, double end, double dx) {
  const double n = std::floor((end - start) / dx + 1e-6);
  if (!(n > 0.0)) return 0;
  return static_cast<std::int64_t>(std::min(n, 1e15));
}

// A lattice index, one count an axis.
using Index = std::array<std::int64_t, kDimension>;

// f(index) for every index below n, axis 0 fastest (in 2D: rows of x, from
// the bottom up; in 3D: those rows along y, then up).
template <class F>
void for_each_index(const Index& n, F f) {
  for (int d = 0; d < kDimension; ++d)
    if (n[d] <= 0) return;
  Index i{};
  for (;;) {
    f(i);
    int d = 0;
    while (d < kDimension && ++i[d] == n[d]) i[d++] = 0;
    if (d == kDimension) return;
  }
}

double product(const Index& n) {
  double p = 1.0;
  for (int d = 0; d < kDimension; ++d) p *= static_cast<double>(n[d]);
  return p;
}

// A fluid block's lattice: n[0] x n[1] (x n[2]) points min + (i + 1/2) dx.
struct BlockLattice {
  Index n{};
};
BlockLattice block_lattice(const FluidBlock& b, double dx) {
  BlockLattice l;
  for (int d = 0; d < kDimension; ++d) l.n[d] = lattice_count(b.min[d], b.max[d], dx);
  return l;
}

// A wall's lattice: `layers` rows of points start + (i + 1/2) dx along the
// face (one axis in 2D, two in 3D), row k at face -/+ (k + 1/2) dx across it.
struct WallLattice {
  int across = kUp;
  double sign = -1.0;  // -1: the layers lie below / left / in front of the face
  Vec start = Vec::Zero();  // m, along the face (its across component unused)
  Index n{};                // points per layer along each axis (1 across)
};
WallLattice wall_lattice(const WallRegion& w, double dx) {
  WallLattice l;
  l.across = wall_across(w.side);
  l.sign = wall_sign(w.side);
  const double ext = w.extend_ends ? w.layers * dx : 0.0;
  for (int d = 0; d < kDimension; ++d) {
    if (d == l.across) {
      l.n[d] = 1;
      continue;
    }
    l.start[d] = w.from[d] - ext;
    l.n[d] = lattice_count(l.start[d], w.to[d] + ext, dx);
  }
  return l;
}
// The lattice point i of a fluid block (before any jitter).
Vec block_point(const FluidBlock& b, const Index& i, double dx) {
  Vec r;
  for (int d = 0; d < kDimension; ++d) r[d] = b.min[d] + (i[d] + 0.5) * dx;
  return r;
}

bool inside_any_obstacle(const CaseConfig& c, const Vec& r) {
  for (const Obstacle& o : c.obstacles)
    if (inside_body(o, r)) return true;
  return false;
}

// The displacement of a jittered fluid particle, one draw an axis (2D: the
// order of the draws as the two-argument constructor makes them).
template <int D, class F>
Eigen::Matrix<double, D, 1> jitter_vector(F& jitter) {
  if constexpr (D == 2) {
    return Eigen::Matrix<double, D, 1>(jitter(), jitter());
  } else {
    Eigen::Matrix<double, D, 1> v;
    for (int d = 0; d < D; ++d) v[d] = jitter();
    return v;
  }
}

// The block's lattice points that an obstacle covers (they are left out of the
// fluid), counted over the obstacle's box only.
std::int64_t covered_points(const FluidBlock& b, const Obstacle& o, double dx) {
  const BlockLattice l = block_lattice(b, dx);
  Vec lo, hi;
  body_bounds(o, lo, hi);
  Index first{}, n{};
  for (int d = 0; d < kDimension; ++d) {
    first[d] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor((lo[d] - b.min[d]) / dx - 0.5)));
    const std::int64_t end = std::min(l.n[d], static_cast<std::int64_t>(std::ceil((hi[d] - b.min[d]) / dx)) + 1);
    n[d] = std::max<std::int64_t>(0, end - first[d]);
  }
  std::int64_t count = 0;
  for_each_index(n, [&](const Index& i) {
    Index k;
    for (int d = 0; d < kDimension; ++d) k[d] = first[d] + i[d];
    count += inside_body(o, block_point(b, k, dx)) ? 1 : 0;
  });
  return count;
}

// A lattice point within this fraction of dx of the bed is above it, for the
// fluid and the seabed alike: the fluid's lattice (from its block's corner)
// and the seabed's (from the domain's) may differ by round-off at a point
// that lies on the bed, and must not both take it.
constexpr double kBedTie = 1e-9;

// The fluid block's points of column `column` below the seabed (up < z(x),
// 3D: z(x, y)): the lowest ones, counted from the bed height so that the
// build and the estimate agree exactly. The columns: x first, then y in 3D.
std::int64_t points_below_bed(const FluidBlock& b, const Seabed& bed, const BlockLattice& l, std::int64_t column,
                              double dx) {
  Vec r = b.min;
  r[0] += (column % l.n[0] + 0.5) * dx;
  if constexpr (kDimension == 3) r[1] += (column / l.n[0] + 0.5) * dx;
  const double z = seabed_height(bed, r);
  if (std::isnan(z)) return 0;
  const double n = std::ceil((z - kBedTie * dx - b.min[kUp]) / dx - 0.5);
  return n <= 0.0 ? 0 : std::min<std::int64_t>(l.n[kUp], static_cast<std::int64_t>(n));
}

// The block's columns (x, and y in 3D): the points below the bed are counted per column.
std::int64_t block_columns(const BlockLattice& l) { return kDimension == 3 ? l.n[0] * l.n[1] : l.n[0]; }

std::int64_t block_points_below_bed(const FluidBlock& b, const Seabed& bed, double dx) {
  if (!bed.enabled) return 0;
  const BlockLattice l = block_lattice(b, dx);
  std::int64_t n = 0;
  for (std::int64_t i = 0; i < block_columns(l); ++i) n += points_below_bed(b, bed, l, i, dx);
  return n;
}

// The seabed's particles: the domain's lattice points below the bed within
// layers * dx of it along its normal (the same thickness on a slope as on
// the flat). 2D: the distance to the profile; 3D: the depth below the height
// map over the slope factor sqrt(1 + |grad z|^2), the normal's for a bed
// that is a plane across the kernel's reach.
std::vector<Vec> seabed_points(const CaseConfig& c) {
  std::vector<Vec> out;
  const Seabed& bed = c.seabed;
  if (!bed.enabled) return out;
  const double dx = c.spacing, thick = bed.layers * dx;
  double zmin = 0.0, zmax = 0.0;
  Vec lo = c.domain_min, hi = c.domain_max;  // the bed's horizontal extent
  if constexpr (kDimension == 2) {
    zmin = zmax = bed.points.front()[1];
    for (const PlaneVec& q : bed.points) zmin = std::min(zmin, q[1]), zmax = std::max(zmax, q[1]);
    lo[0] = bed.points.front()[0];
    hi[0] = bed.points.back()[0];
  } else {
    const auto [a, b] = std::minmax_element(bed.map.heights.begin(), bed.map.heights.end());
    zmin = *a;
    zmax = *b;
    // The map cut at the domain's sides (a survey may reach beyond them).
    lo[0] = std::max(bed.map.x0, c.domain_min[0]), hi[0] = std::min(bed.map.x1(), c.domain_max[0]);
    lo[1] = std::max(bed.map.y0, c.domain_min[1]), hi[1] = std::min(bed.map.y1(), c.domain_max[1]);
  }
  lo[kUp] = zmin - thick * (kDimension == 3 ? 4.0 : 1.0);  // 3D: room for slopes up to 75 degrees
  hi[kUp] = zmax;
  Index first{}, n{};
  for (int d = 0; d < kDimension; ++d) {
    first[d] = static_cast<std::int64_t>(std::floor((lo[d] - c.domain_min[d]) / dx - 0.5));
    const auto last = static_cast<std::int64_t>(std::ceil((hi[d] - c.domain_min[d]) / dx));
    n[d] = std::max<std::int64_t>(0, last - first[d] + 1);
  }
  // Up outermost, then y, then x: the 2D order (rows from the bottom up, each along x).
  Index order_n{};
  order_n[0] = n[0];
  if constexpr (kDimension == 3) order_n[1] = n[1];
  order_n[kUp] = n[kUp];
  for_each_index(order_n, [&](const Index& k) {
    Vec offset;  // in lattice spacings
    for (int d = 0; d < kDimension; ++d) offset[d] = static_cast<double>(first[d] + k[d]) + 0.5;
    const Vec r = c.domain_min + offset * dx;
    const double z = seabed_height(bed, r);
    if (std::isnan(z) || !(r[kUp] < z - kBedTie * dx)) return;
    if (kDimension == 3 && ((r - c.domain_min).minCoeff() < 0.0 || (c.domain_max - r).minCoeff() < 0.0)) return;
    const bool within = kDimension == 2
                            ? distance_to_polyline(bed.points, plane_of(r)) <= thick * (1 + 1e-9)
                            : z - r[kUp] <= thick * seabed_slope_factor(bed, r) * (1 + 1e-9);
    if (within) out.push_back(r);
  });
  return out;
}

// A circle: rings at R - (k + 1/2) dx of round(2 pi r / dx) particles, each
// ring turned by half a spacing against the one outside it, so that the
// body's surface is smooth (a lattice staircase would make the benchmark's
// drag depend on where the circle falls on the lattice).
std::vector<Vec> circle_points(const Obstacle& o, double dx) {
  std::vector<Vec> out;
  const double radius = 0.5 * o.diameter;
  for (int k = 0; radius - (k + 0.5) * dx > 0.0; ++k) {
    const double r = radius - (k + 0.5) * dx;
    const int n = std::max(1, static_cast<int>(std::lround(2.0 * kPi * r / dx)));
    for (int m = 0; m < n; ++m) {
      const double a = 2.0 * kPi * (m + 0.5 * (k % 2)) / n;
      out.push_back(from_plane(n == 1 ? plane_of(o.centre) : PlaneVec(plane_of(o.centre) + r * PlaneVec(std::cos(a), std::sin(a)))));
    }
  }
  return out;
}

// A sphere (3D): shells at R - (k + 1/2) dx, as many particles as dx^3
// goes into the shell's volume between R - k dx and R - (k + 1) dx (so that
// the body's particles have the mass of the water it displaces), spread over
// the shell by the golden-angle spiral and each shell turned against the one
// outside it: a smooth surface, as the circle's rings.
std::vector<Vec> sphere_points(const Obstacle& o, double dx) {
  std::vector<Vec> out;
  const double radius = 0.5 * o.diameter, golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; radius - (k + 0.5) * dx > 0.0; ++k) {
    const double outer = radius - k * dx, inner = std::max(0.0, radius - (k + 1) * dx);
    const double volume = 4.0 / 3.0 * kPi * (outer * outer * outer - inner * inner * inner);
    const int n = std::max(1, static_cast<int>(std::lround(volume / (dx * dx * dx))));
    const double r = radius - (k + 0.5) * dx;
    if (n == 1) {
      out.push_back(o.centre);
      continue;
    }
    for (int m = 0; m < n; ++m) {
      const double up = 1.0 - 2.0 * (m + 0.5) / n, across = std::sqrt(1.0 - up * up);
      const double a = golden * (m + 0.5 * k);
      Vec d = Vec::Zero();  // 3D only (validation refuses a sphere in 2D)
      d[0] = across * std::cos(a);
      d[kUp] = up;
      if (kDimension == 3) d[1] = across * std::sin(a);
      out.push_back(o.centre + r * d);
    }
  }
  return out;
}

// A cylinder (3D): the circle's rings in the plane across its axis, one set
// of rings on each lattice plane (domain.min + (i + 1/2) dx) along the axis
// within its length.
std::vector<Vec> cylinder_points(const Obstacle& o, const CaseConfig& c) {
  std::vector<Vec> out;
  const double dx = c.spacing, radius = 0.5 * o.diameter;
  const int u = o.axis == 0 ? 1 : 0, w = o.axis == 2 ? 1 : 2;  // the axes of the cross-section
  const double start = c.domain_min[o.axis];
  const auto i0 = static_cast<std::int64_t>(std::floor((o.centre[o.axis] - 0.5 * o.length - start) / dx - 0.5));
  const auto i1 = static_cast<std::int64_t>(std::ceil((o.centre[o.axis] + 0.5 * o.length - start) / dx));
  for (std::int64_t i = i0; i <= i1; ++i) {
    const double along = start + (i + 0.5) * dx;
    if (!(std::abs(along - o.centre[o.axis]) < 0.5 * o.length)) continue;
    for (int k = 0; radius - (k + 0.5) * dx > 0.0; ++k) {
      const double r = radius - (k + 0.5) * dx;
      const int n = std::max(1, static_cast<int>(std::lround(2.0 * kPi * r / dx)));
      for (int m = 0; m < n; ++m) {
        const double a = 2.0 * kPi * (m + 0.5 * (k % 2)) / n;
        Vec p = o.centre;
        p[o.axis] = along;
        if (n > 1) {
          p[u] += r * std::cos(a);
          p[w] += r * std::sin(a);
        }
        out.push_back(p);
      }
    }
  }
  return out;
}

// A polygon (2D), a box or a closed surface (3D): the points of the domain's lattice
// (domain.min + (i + 1/2) dx) inside it, axis 0 fastest.
std::vector<Vec> lattice_points_inside(const Obstacle& o, const CaseConfig& c) {
  const double dx = c.spacing;
  Vec lo, hi;
  body_bounds(o, lo, hi);
  Index first{}, n{};
  for (int d = 0; d < kDimension; ++d) {
    first[d] = static_cast<std::int64_t>(std::floor((lo[d] - c.domain_min[d]) / dx - 0.5));
    n[d] = static_cast<std::int64_t>(std::ceil((hi[d] - c.domain_min[d]) / dx)) - first[d] + 1;
  }
  std::vector<Vec> out;
  for_each_index(n, [&](const Index& i) {
    Vec r;
    for (int d = 0; d < kDimension; ++d) r[d] = c.domain_min[d] + ((first[d] + i[d]) + 0.5) * dx;
    if (inside_body(o, r)) out.push_back(r);
  });
  return out;
}
}  // namespace

std::vector<Vec> obstacle_points(const Obstacle& o, const CaseConfig& c) {
  switch (o.shape) {
    case ObstacleShape::circle: return circle_points(o, c.spacing);
    case ObstacleShape::sphere: return sphere_points(o, c.spacing);
    case ObstacleShape::cylinder: return cylinder_points(o, c);
    case ObstacleShape::polygon:
    case ObstacleShape::box:
    case ObstacleShape::stl: return lattice_points_inside(o, c);
  }
  return {};
}

namespace {
// How many particles build_particles makes of each part, in its order (fluid,
// walls, seabed, obstacles, buffers), so that the ids of a part follow from
// those before it. In double: exact up to 2^53 particles, far beyond any memory.
struct BuildCounts {
  double fluid = 0.0, walls = 0.0, seabed = 0.0, buffers = 0.0;
  std::vector<double> obstacles;
  double before_obstacles() const { return fluid + walls + seabed; }
  double total() const {
    double n = before_obstacles() + buffers;
    for (double o : obstacles) n += o;
    return n;
  }
};

BuildCounts build_counts(const CaseConfig& c) {
  BuildCounts n;
  for (const FluidBlock& b : c.fluid_blocks) {
    const BlockLattice l = block_lattice(b, c.spacing);
    n.fluid += product(l.n);
    for (const Obstacle& o : c.obstacles) n.fluid -= static_cast<double>(covered_points(b, o, c.spacing));
    n.fluid -= static_cast<double>(block_points_below_bed(b, c.seabed, c.spacing));
  }
  for (const WallRegion& w : c.walls)
    n.walls += static_cast<double>(w.layers) * product(wall_lattice(w, c.spacing).n);
  n.seabed = static_cast<double>(seabed_points(c).size());
  for (const Obstacle& o : c.obstacles) n.obstacles.push_back(static_cast<double>(obstacle_points(o, c).size()));
  for (const OpenBoundarySettings* b : {&c.inflow, &c.outflow})
    if (b->enabled) n.buffers += static_cast<double>(buffer_points(*b, c.spacing).size());
  return n;
}
}  // namespace

std::vector<BodyIds> obstacle_ids(const CaseConfig& c) {
  const BuildCounts n = build_counts(c);
  auto next = static_cast<std::uint64_t>(n.before_obstacles());
  std::vector<BodyIds> out;
  for (std::size_t k = 0; k < c.obstacles.size(); ++k) {
    const auto count = static_cast<std::uint64_t>(n.obstacles[k]);
    out.push_back({c.obstacles[k].name, next, next + count});
    next += count;
  }
  return out;
}

Domain make_domain(const CaseConfig& c) {
  Domain d;
  d.min = c.domain_min;
  d.max = c.domain_max;
  d.periodic = c.periodic;
  return d;
}

std::uint64_t estimate_particle_count(const CaseConfig& c) {
  const double n = build_counts(c).total();  // saturates above 2^64
  return n < 1.8e19 ? static_cast<std::uint64_t>(n) : std::numeric_limits<std::uint64_t>::max();
}

ParticleSet build_particles(const CaseConfig& c) {
  std::vector<ParticleRegion> regions;
  return build_particles(c, regions);
}

namespace {
// A fluid particle's initial velocity: the block's, plus its linear profile
// (2D: u_x += g0 (y - min_y), u_y += g1 (x - min_x); 3D: u_x += g0 (z - min_z),
// u_y += g1 (z - min_z), u_z += g2 (x - min_x)).
Vec initial_velocity(const FluidBlock& b, const Vec& r) {
  Vec v = b.velocity;
  for (int d = 0; d < kUp; ++d) v[d] += b.velocity_gradient[d] * (r[kUp] - b.min[kUp]);
  v[kUp] += b.velocity_gradient[kUp] * (r[0] - b.min[0]);
  return v;
}

// A wall's layers of particles (its lattice, wall_lattice).
void add_wall_particles(const WallRegion& w, double dx, double density, double mass, ParticleSet& p) {
  const WallLattice l = wall_lattice(w, dx);
  const Kind kind = w.velocity.squaredNorm() > 0.0 ? Kind::moving_wall : Kind::wall;
  for (int k = 0; k < w.layers; ++k) {
    for_each_index(l.n, [&](const Index& i) {
      Vec r;
      bool beside = true;
      for (int d = 0; d < kDimension; ++d) {
        if (d == l.across) continue;
        r[d] = l.start[d] + (i[d] + 0.5) * dx;
        beside = beside && r[d] > w.from[d] && r[d] < w.to[d];
      }
      r[l.across] = w.from[l.across] + l.sign * (k + 0.5) * dx;
      p.push_back(r, w.velocity, density, mass, kind);
      // Beside the face (from < to along it: validate_wall), not beyond its
      // ends (extend_ends): there the nearest face is another wall's.
      if (beside) p.wall_face.back()[l.across] = -l.sign * (k + 0.5) * dx;
    });
  }
}
}  // namespace

ParticleSet build_particles(const CaseConfig& c, std::vector<ParticleRegion>& regions) {
  ParticleSet p;
  regions.clear();
  auto region = [&](std::string key, RegionRole role, std::size_t first, std::size_t end = SIZE_MAX) {
    end = std::min(end, p.size());
    if (end > first) regions.push_back({std::move(key), role, first, end});
  };
  const double dx = c.spacing;
  // Seeded jitter of the fluid lattice (ensembles): the same seed gives the same
  // run on any machine (mt19937 is specified; the mapping to [-1, 1) is ours).
  std::mt19937 rng(c.seed);
  auto jitter = [&]() { return c.jitter * dx * (2.0 * (rng() / 4294967296.0) - 1.0); };
  const double mass = c.fluid.reference_density * std::pow(dx, kDimension);
  for (std::size_t n = 0; n < c.fluid_blocks.size(); ++n) {
    const FluidBlock& b = c.fluid_blocks[n];
    const std::size_t first = p.size();
    const BlockLattice l = block_lattice(b, dx);
    // The fluid's place is above the seabed: the points below it per column.
    std::vector<std::int64_t> below(c.seabed.enabled ? block_columns(l) : 0);
    for (std::size_t i = 0; i < below.size(); ++i) below[i] = points_below_bed(b, c.seabed, l, i, dx);
    for_each_index(l.n, [&](const Index& i) {
      if (!below.empty() && i[kUp] < below[kDimension == 3 ? i[0] + l.n[0] * i[1] : i[0]]) return;
      Vec r = block_point(b, i, dx);
      if (!c.obstacles.empty() && inside_any_obstacle(c, r)) return;  // the body's particles take its place
      if (c.jitter > 0.0) r += jitter_vector<kDimension>(jitter);
      p.push_back(r, initial_velocity(b, r), c.fluid.reference_density, mass, Kind::fluid);
    });
    region("geometry.fluid." + std::to_string(n), RegionRole::fluid, first);
  }
  for (std::size_t n = 0; n < c.walls.size(); ++n) {
    const WallRegion& w = c.walls[n];
    const std::size_t first = p.size();
    add_wall_particles(w, dx, c.fluid.reference_density, mass, p);
    region("geometry.walls." + std::to_string(n), RegionRole::wall, first);
  }
  std::size_t first = p.size();
  for (const Vec& r : seabed_points(c)) p.push_back(r, Vec::Zero(), c.fluid.reference_density, mass, Kind::wall);
  region("geometry.seabed", RegionRole::seabed, first);
  // Bodies in the flow: fixed dynamic boundary particles like the walls.
  for (std::size_t n = 0; n < c.obstacles.size(); ++n) {
    const Obstacle& o = c.obstacles[n];
    first = p.size();
    for (const Vec& r : obstacle_points(o, c)) {
      p.push_back(r, Vec::Zero(), c.fluid.reference_density, mass, Kind::wall);
      p.wall_face.back() = body_face(o, r);  // its way to the surface
    }
    region("geometry.obstacles." + std::to_string(n) + " (" + o.name + ")", RegionRole::body, first);
  }
  first = p.size();
  add_buffer_particles(c.inflow, c.outflow, c.spacing, c.fluid.reference_density, p);
  std::size_t split = first;  // inflow first, then outflow (add_buffer_particles' order)
  while (split < p.size() && p.kind[split] == Kind::inflow_buffer) ++split;
  region("geometry.inflow", RegionRole::buffer, first, split);
  region("geometry.outflow", RegionRole::buffer, split);
  wrap_periodic(p.position, make_domain(c));
  return p;
}

}  // namespace coralsph
