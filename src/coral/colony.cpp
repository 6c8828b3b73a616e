#include "coralsph/coral/colony.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace coralsph {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double squared_distance(const Vec& a, const Vec& b) { return (a - b).squaredNorm(); }
}  // namespace

ColonyMetrics colony_metrics(const ParticleSet& p, double initial_reserves, double spacing) {
  ColonyMetrics m;
  double reserves_sum = 0.0;
  bool all_live_infinite = true;
  Vec lo = Vec::Constant(std::numeric_limits<double>::infinity());
  Vec hi = Vec::Constant(-std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_coral(p.kind[i])) continue;
    ++m.coral;
    lo = lo.cwiseMin(p.position[i]);
    hi = hi.cwiseMax(p.position[i]);
    if (p.kind[i] == Kind::live_coral) {
      ++m.live;
      reserves_sum += p.energetic_reserves[i];
      if (!std::isinf(p.energetic_reserves[i]) || p.energetic_reserves[i] < 0.0) all_live_infinite = false;
    } else {
      ++m.dead;
    }
  }
  m.live_ratio = m.coral > 0 ? static_cast<double>(m.live) / static_cast<double>(m.coral) : kNaN;
  if (m.live > 0) {
    m.mean_reserves_live = reserves_sum / static_cast<double>(m.live);
    const bool infinite_er0 = std::isinf(initial_reserves) && initial_reserves > 0.0;
    m.relative_reserves =
        (infinite_er0 && all_live_infinite) ? 1.0 : m.mean_reserves_live / initial_reserves;
  } else {
    m.mean_reserves_live = kNaN;
    m.relative_reserves = kNaN;
  }
  if (m.coral > 0) {
    // The width: the larger of the horizontal extents (x alone in 2D; x or the lateral y in 3D).
    double width = hi[0] - lo[0];
    for (int d = 1; d < kUp; ++d) width = std::max(width, hi[d] - lo[d]);
    m.colony_width = width + spacing;
    m.colony_height = hi[kUp] - lo[kUp] + spacing;
  }
  return m;
}

// ---------------------------------------------------------------------------

std::size_t nearest_wall_particle(const ParticleSet& p, const Vec& point) {
  std::size_t best = p.size();
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::wall) continue;
    const double d2 = squared_distance(p.position[i], point);
    if (best == p.size() || d2 < best_d2 || (d2 == best_d2 && p.id[i] < p.id[best])) {
      best = i;
      best_d2 = d2;
    }
  }
  if (best == p.size()) throw std::invalid_argument("growth: no wall particle to place the coral seed on");
  return best;
}

std::size_t place_seed(ParticleSet& p, const Vec& seed_point, double initial_reserves) {
  const std::size_t s = nearest_wall_particle(p, seed_point);
  p.kind[s] = Kind::live_coral;
  p.energetic_reserves[s] = initial_reserves;
  p.velocity[s] = Vec::Zero();
  p.velocity_previous[s] = Vec::Zero();
  p.speed_sum[s] = 0.0;
  return s;
}

bool seed_on_seabed(const ParticleSet& p, const Vec& seed_point, double spacing, double neighbour_radius_ratio) {
  bool any_wall = false;
  for (std::size_t i = 0; i < p.size() && !any_wall; ++i) any_wall = p.kind[i] == Kind::wall;
  if (!any_wall) return false;
  const double radius = neighbour_radius_ratio * spacing;
  const double radius2 = radius * radius;
  const std::size_t s = nearest_wall_particle(p, seed_point);
  if (!(squared_distance(p.position[s], seed_point) < radius2)) return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i]) && squared_distance(p.position[i], p.position[s]) < radius2) return true;
  }
  return false;
}

}  // namespace coralsph
