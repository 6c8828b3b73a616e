// Step 4 of the break-down (coral/collapse.hpp): the released rubble falls,
// slides and rolls along what it touches, and comes to rest.
#include "coralsph/coral/collapse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "member_grid.hpp"

namespace coralsph {

using collapse_detail::make_member_grid;
using collapse_detail::MemberGrid;

namespace {

// What one falling particle sees in one settling step: the solid grid (with
// the water around the rubble), the contact distances, its start position.
struct RubbleNeighbourhood {
  const ParticleSet& p;
  const MemberGrid& grid;
  double spacing, contact, fluid_contact;
  std::size_t i;
  Vec start;

  // Never closer than the contact distance, or than it already was; d is
  // r - r_j for the image of j next to r (the grid's), so that start - r_j
  // is d + start - r.
  double target(std::size_t j, const Vec& r, const Vec& d) const {
    return std::min(is_fluid(p.kind[j]) ? fluid_contact : contact, Vec(d + start - r).norm());
  }
  // Water in the open is pushed ahead by the rubble's pressure; water that
  // lies against a resting solid (seabed, standing colony, landed rubble)
  // would be crushed: it holds the rubble like a solid (pore water).
  bool obstacle(std::size_t j) const {
    if (j == i) return false;
    if (!is_fluid(p.kind[j])) return true;
    bool trapped = false;
    grid.for_each_near(p.position, p.position[j], [&](std::size_t k, const Vec& d) {
      if (!trapped && k != i && !is_fluid(p.kind[k]) && !is_falling(p, k) && d.norm() < 1.25 * spacing)
        trapped = true;
    });
    return trapped;
  }
  // True when r comes closer to an obstacle than allowed.
  bool overlaps(const Vec& r, std::size_t ignore = SIZE_MAX) const {
    bool found = false;
    grid.for_each_near(p.position, r, [&](std::size_t j, const Vec& d) {
      if (!found && j != ignore && d.norm() < target(j, r, d) * (1.0 - 1e-10) && obstacle(j)) found = true;
    });
    return found;
  }
};

// Moves r out of the obstacles (radial projections, six sweeps) and takes
// the approach speed out of v: inelastic, and rubble does not bounce up.
void resolve_contacts(const RubbleNeighbourhood& n, Vec& r, Vec& v) {
  for (int sweep = 0; sweep < 6; ++sweep) {
    n.grid.for_each_near(n.p.position, r, [&](std::size_t j, const Vec& d) {
      const double dist = d.norm(), want = n.target(j, r, d);
      if (dist >= want || !n.obstacle(j)) return;
      const Vec normal = dist > 0.0 ? Vec(d / dist) : from_plane(0.0, 1.0);
      r += (want - dist) * normal;
      const double vn = v.dot(normal);
      if (vn < 0.0) v -= vn * normal;
      v[kUp] = std::min(v[kUp], 0.0);
    });
  }
}

// Resting obstacles touching r (within 1 %: the projections converge only so
// far), and whether those below its centre hold it from below on every side:
// in 2D one on its left and one on its right; in 3D the centre's vertical
// passes through the polygon of their horizontal offsets (no gap of half a
// turn or more between their directions around it).
struct Supports {
  std::size_t contacts = 0;
  std::size_t below = SIZE_MAX;  // a contact below the centre
  Vec below_d = Vec::Zero();     // r - r_below
  bool left = false, right = false;
  std::vector<double> below_directions;  // 3D: the angles of the contacts' horizontal offsets r - r_j, rad
  bool held_from_below() const {
    if (kDimension == 2) return left && right;
    if (below_directions.size() < 3) return false;
    std::vector<double> a = below_directions;
    std::sort(a.begin(), a.end());
    double gap = a.front() + 2.0 * kPi - a.back();
    for (std::size_t k = 1; k < a.size(); ++k) gap = std::max(gap, a[k] - a[k - 1]);
    return gap < kPi - 1e-9;
  }
};
Supports find_supports(const RubbleNeighbourhood& n, const Vec& r) {
  Supports s;
  n.grid.for_each_near(n.p.position, r, [&](std::size_t j, const Vec& d) {
    if (j == n.i || is_falling(n.p, j) || !n.obstacle(j)) return;
    if (d.norm() > n.target(j, r, d) * 1.01) return;
    ++s.contacts;
    if (d[kUp] > 0.0) {
      s.below = j;
      s.below_d = d;
      if (d[0] > 0.0) s.left = true;
      if (d[0] < 0.0) s.right = true;
      if (kDimension == 3 && (d[0] != 0.0 || d[1] != 0.0)) s.below_directions.push_back(std::atan2(d[1], d[0]));
    }
  });
  return s;
}

// Balanced on top of a single particle: tips it over (rotates it about that
// particle by 0.02 rad away from the vertical, in the vertical plane through
// its offset, x in 2D; exactly on top, along x by id parity, in 3D along +/-x
// or +/-y by the id's last two bits) and gives it
// the speed of one step of fall along the circle. False when it is not
// balanced there or the tipped place is taken.
bool tip_over(const RubbleNeighbourhood& n, const Supports& s, double fall_per_step, Vec& r, Vec& v) {
  const std::size_t below = s.below;
  const Vec d = s.below_d;
  Vec along = Vec::Zero(), up = Vec::Zero();  // the tipping plane's horizontal and vertical unit vectors
  up[kUp] = 1.0;
  along[0] = 1.0;
  double across = d[0];  // the offset's horizontal part along `along`
  if constexpr (kDimension == 3) {
    across = std::hypot(d[0], d[1]);
    if (across > 0.0) along = Vec(d[0] / across, d[1] / across, 0.0);
    else if (n.p.id[n.i] / 2 % 2) along = Vec(0.0, 1.0, 0.0);  // exactly on top: along x or y by id, +/- by parity
  }
  const double angle = std::atan2(across, d[kUp]);
  if (std::abs(angle) >= 0.01) return false;
  const double sign = across != 0.0 ? (across > 0.0 ? 1.0 : -1.0) : (n.p.id[n.i] % 2 ? 1.0 : -1.0);
  const double a = angle + sign * 0.02, radius = d.norm();
  const Vec out = std::sin(a) * along + std::cos(a) * up, tangent = std::cos(a) * along - std::sin(a) * up;
  const Vec tipped = r - d + radius * out;
  if (tipped[kUp] > n.start[kUp] || n.overlaps(tipped, below)) return false;
  r = tipped;
  v = sign * fall_per_step * tangent;
  return true;
}

// The solid grid for a settling step, with the water around the falling
// rubble (its bounding box grown by two contact distances; the whole axis
// where that box wraps a periodic boundary).
MemberGrid rubble_grid(const ParticleSet& p, const std::vector<std::size_t>& falling, const Domain& domain,
                       double spacing, double contact) {
  Vec lo = Vec::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i : falling) {
    lo = lo.cwiseMin(p.position[i]);
    hi = hi.cwiseMax(p.position[i]);
  }
  lo -= Vec::Constant(2.0 * contact);
  hi += Vec::Constant(2.0 * contact);
  for (int k = 0; k < kDimension; ++k)
    if (domain.periodic[k] && (lo[k] < domain.min[k] || hi[k] > domain.max[k])) {
      lo[k] = -std::numeric_limits<double>::infinity();
      hi[k] = std::numeric_limits<double>::infinity();
    }
  // The grid holds start-of-step positions, and nothing moves more than
  // fall_speed dt (at most a tenth of the contact): it sees everything within
  // 1.2 contacts of a point (contacts are tested up to 1.01 of the contact
  // distance), and every resting solid within the 1.25 dx of the pore-water
  // test around a water particle (which does not move in a settling step).
  return make_member_grid(p, domain, std::max(1.2 * contact, 1.25 * spacing), lo, hi);
}

}  // namespace

SettleStepResult settle_step(ParticleSet& p, const Domain& domain, double spacing, const CollapseSettings& params,
                             double dt) {
  SettleStepResult result;
  std::vector<std::size_t> falling;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_falling(p, i)) falling.push_back(i);
  if (falling.empty()) return result;
  // Lowest first, so that what lands this step already holds what falls onto it.
  std::sort(falling.begin(), falling.end(), [&](std::size_t a, std::size_t b) {
    return p.position[a][kUp] != p.position[b][kUp] ? p.position[a][kUp] < p.position[b][kUp] : p.id[a] < p.id[b];
  });
  const double contact = params.contact_ratio * spacing;
  if (params.fall_speed * dt > 0.1 * contact)
    throw std::invalid_argument("collapse: fall_speed * dt exceeds a tenth of the contact distance");
  const MemberGrid grid = rubble_grid(p, falling, domain, spacing, contact);
  const double g = params.reduced_gravity();
  const double fluid_contact = std::min(params.pore_water_ratio * spacing, contact);

  for (std::size_t i : falling) {
    const RubbleNeighbourhood n{p, grid, spacing, contact, fluid_contact, i, p.position[i]};
    Vec v = p.velocity[i] + from_plane(0.0, -g * dt);
    if (v.norm() > params.fall_speed) v *= params.fall_speed / v.norm();
    Vec r = n.start + dt * v;
    resolve_contacts(n, r, v);
    // Where the projections do not resolve every contact, or would lift it, it stays.
    const bool blocked = r[kUp] > n.start[kUp] || n.overlaps(r);
    if (blocked) r = n.start;
    const Supports s = find_supports(n, r);
    bool rest = s.held_from_below();
    if (!rest && (blocked || v.norm() == 0.0)) {
      // Jammed where it touches something, unless it is only balanced on top of one particle.
      rest = s.contacts > 0;
      if (s.contacts == 1 && s.below != SIZE_MAX && tip_over(n, s, g * dt, r, v)) rest = false;
      if (s.contacts == 0) v = from_plane(0.0, -g * dt);  // stopped by nothing: fall again
    }
    // Creeping in contact (riding on pore water that slowly gives way, or
    // slowing down on a gentle slope): slower than 5 % of the fall speed and
    // not speeding up counts as at rest.
    const double creep = 0.05 * params.fall_speed, speed_before = p.velocity[i].norm();
    if (!rest && s.contacts > 0 && speed_before < creep && v.norm() <= speed_before) rest = true;
    // A domain without a floor wall: rest on its lower edge.
    if (r[kUp] < domain.min[kUp] + 0.5 * contact) {
      r[kUp] = std::min(n.start[kUp], domain.min[kUp] + 0.5 * contact);
      rest = true;
    }
    p.position[i] = r;
    if (rest) v.setZero();
    ++(rest ? result.came_to_rest : result.falling);
    p.velocity[i] = v;
    p.velocity_previous[i] = v;
  }
  return result;
}

}  // namespace coralsph
