// Steps 1-3 of the break-down (coral/collapse.hpp): load paths, breaking,
// release; step 4, the settling, is collapse_settle.cpp.
#include "coralsph/coral/collapse.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <limits>
#include <stdexcept>

#include "member_grid.hpp"

namespace coralsph {

using collapse_detail::make_member_grid;
using collapse_detail::MemberGrid;
using collapse_detail::solid_kind;

namespace {

// Coral indices in id order.
std::vector<std::size_t> coral_by_id(const ParticleSet& p) {
  std::vector<std::size_t> coral;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_coral(p.kind[i])) coral.push_back(i);
  std::sort(coral.begin(), coral.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  return coral;
}

// The bonded graph of the coral and which coral is grounded (touches a fixed
// wall particle or belongs to the seabed). Neighbour lists in id order.
struct Framework {
  std::vector<std::size_t> coral;                    // particle indices, id order
  std::vector<std::vector<std::uint32_t>> bonds;     // positions in `coral`
  std::vector<std::uint8_t> grounded, anchored;
};

Framework make_framework(const ParticleSet& p, const std::vector<std::uint8_t>& anchored, const Domain& domain,
                         double spacing, const CollapseSettings& params) {
  Framework f;
  f.coral = coral_by_id(p);
  const double bond = params.bond_ratio * spacing;
  const MemberGrid grid = make_member_grid(p, domain, bond);
  std::vector<std::uint32_t> slot(p.size(), UINT32_MAX);
  for (std::size_t a = 0; a < f.coral.size(); ++a) slot[f.coral[a]] = static_cast<std::uint32_t>(a);
  f.bonds.resize(f.coral.size());
  f.grounded.assign(f.coral.size(), 0);
  f.anchored.assign(f.coral.size(), 0);
  for (std::size_t a = 0; a < f.coral.size(); ++a) {
    const std::size_t i = f.coral[a];
    f.anchored[a] = !anchored.empty() && anchored[i];
    if (f.anchored[a]) f.grounded[a] = 1;
    grid.for_each_near(p.position, p.position[i], [&](std::size_t j, const Vec& d) {
      if (j == i || d.norm() >= bond) return;
      if (p.kind[j] == Kind::wall) f.grounded[a] = 1;
      else if (is_coral(p.kind[j])) f.bonds[a].push_back(slot[j]);
    });
    std::sort(f.bonds[a].begin(), f.bonds[a].end());
  }
  return f;
}

// Shortest-path load tree from the grounded coral, skipping broken coral;
// load[a] = coral whose path runs through a (itself included), 0 if unreached.
std::vector<double> path_loads(const Framework& f, const std::vector<std::uint8_t>& broken) {
  const std::size_t n = f.coral.size();
  std::vector<std::uint32_t> parent(n, UINT32_MAX), order;
  std::vector<std::uint8_t> reached(n, 0);
  order.reserve(n);
  for (std::size_t a = 0; a < n; ++a)
    if (f.grounded[a] && !broken[a]) {
      reached[a] = 1;
      order.push_back(static_cast<std::uint32_t>(a));
    }
  for (std::size_t head = 0; head < order.size(); ++head) {
    const std::uint32_t a = order[head];
    for (std::uint32_t b : f.bonds[a])
      if (!reached[b] && !broken[b]) {
        reached[b] = 1;
        parent[b] = a;
        order.push_back(b);
      }
  }
  std::vector<double> load(n, 0.0);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    load[*it] += 1.0;
    if (parent[*it] != UINT32_MAX) load[parent[*it]] += load[*it];
  }
  return load;
}

double capacity(Kind k, const CollapseSettings& params) {
  return k == Kind::live_coral ? params.live_load_capacity : params.load_capacity;
}

}  // namespace

void check_collapse_settings(const CollapseSettings& c) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(c.gravity)) throw std::invalid_argument("collapse: gravity must be positive and finite");
  if (!(std::isfinite(c.density_ratio) && c.density_ratio > 1.0))
    throw std::invalid_argument("collapse: density_ratio must be > 1 (coral sinks)");
  if (!positive(c.fall_speed)) throw std::invalid_argument("collapse: fall_speed must be positive and finite");
  if (!(c.load_capacity > 0.0) || !(c.live_load_capacity > 0.0))
    throw std::invalid_argument("collapse: load capacities must be positive");
  if (!positive(c.bond_ratio) || !positive(c.contact_ratio) || c.contact_ratio > c.bond_ratio)
    throw std::invalid_argument("collapse: expected 0 < contact_ratio <= bond_ratio");
}

std::vector<double> framework_loads(const ParticleSet& p, const std::vector<std::uint8_t>& anchored,
                                    const Domain& domain, double spacing, const CollapseSettings& params) {
  check_collapse_settings(params);
  const Framework f = make_framework(p, anchored, domain, spacing, params);
  const std::vector<double> load = path_loads(f, std::vector<std::uint8_t>(f.coral.size(), 0));
  std::vector<double> out(p.size(), 0.0);
  for (std::size_t a = 0; a < f.coral.size(); ++a) out[f.coral[a]] = load[a];
  return out;
}

CollapseRelease release_unsupported_framework(ParticleSet& p, const std::vector<std::uint8_t>& anchored,
                                              const Domain& domain, double spacing,
                                              const CollapseSettings& params, double dt) {
  check_collapse_settings(params);
  const Framework f = make_framework(p, anchored, domain, spacing, params);
  const std::size_t n = f.coral.size();
  std::vector<std::uint8_t> broken(n, 0);
  CollapseRelease r;
  r.coral = n;
  std::vector<double> load = path_loads(f, broken);
  for (std::size_t iteration = 0; iteration < n; ++iteration) {
    // The most overloaded-by-load particle breaks first: the base of a trunk before its branches.
    std::size_t worst = n;
    for (std::size_t a = 0; a < n; ++a) {
      const std::size_t i = f.coral[a];
      if (f.anchored[a] || broken[a] || !(load[a] > capacity(p.kind[i], params))) continue;
      if (worst == n || load[a] > load[worst]) worst = a;
    }
    if (worst == n) break;
    broken[worst] = 1;
    ++r.broken;
    load = path_loads(f, broken);
  }
  const double v0 = std::min(params.reduced_gravity() * dt, params.fall_speed);
  for (std::size_t a = 0; a < n; ++a) {
    if (f.anchored[a] || (load[a] > 0.0 && !broken[a])) continue;
    const std::size_t i = f.coral[a];
    p.velocity[i] = from_plane(0.0, -v0);
    p.velocity_previous[i] = p.velocity[i];
    ++r.released;
  }
  return r;
}

std::size_t count_falling(const ParticleSet& p) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) n += is_falling(p, i) ? 1 : 0;
  return n;
}

std::size_t stop_falling(ParticleSet& p) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_falling(p, i)) {
      p.velocity[i].setZero();
      p.velocity_previous[i].setZero();
      ++n;
    }
  return n;
}

}  // namespace coralsph
