#include "coralsph/setup/geometry_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include "coralsph/fluid/open_boundaries.hpp"

namespace coralsph {

namespace {

constexpr std::uint32_t kNoRegion = std::numeric_limits<std::uint32_t>::max();

// The closest pair of particles found between two regions (a < b, or a == b).
struct ClosestPair {
  double distance = std::numeric_limits<double>::infinity();
  std::size_t i = 0, j = 0;  // particle indices: i in region a, j in region b
  std::size_t pairs = 0;     // pairs below the limit
};

// Bodies, buffers and the seabed keep the kernel support apart, except the
// seabed beneath a buffer (it bounds the buffer as a wall does).
bool needs_clearance(RegionRole a, RegionRole b) {
  auto kept_clear = [](RegionRole r) {
    return r == RegionRole::body || r == RegionRole::buffer || r == RegionRole::seabed;
  };
  if (!kept_clear(a) || !kept_clear(b)) return false;
  if ((a == RegionRole::seabed && b == RegionRole::buffer) || (a == RegionRole::buffer && b == RegionRole::seabed))
    return false;
  return true;
}

std::string point_text(const Vec& r) {
  std::ostringstream s;
  s << "(";
  for (int d = 0; d < kDimension; ++d) s << (d ? ", " : "") << r[d];
  s << ")";
  return s.str();
}

using PairMap = std::map<std::pair<std::uint32_t, std::uint32_t>, ClosestPair>;

// Regions stacked many times over make every candidate a pair found: the
// search stops after kMaxPairs of them (the message then says "at least").
constexpr std::size_t kMaxPairs = 100000;

// What one pass over the pairs found.
struct PairScan {
  PairMap overlaps, too_close;  // per pair of regions (first <= second)
  // Per particle, the sides (-x, +x, -y, +y, ...: bit 2a, 2a + 1) on which a
  // particle lies within the kernel support, more than half a spacing off along that axis.
  std::vector<std::uint8_t> sides;
  std::size_t found = 0;
};

PairScan scan_pairs(const ParticleSet& p, const std::vector<std::uint32_t>& region_of,
                    const std::vector<ParticleRegion>& regions, const Domain& domain,
                    const GeometryCheckSettings& settings) {
  const std::size_t n = p.size();
  const double overlap = settings.min_distance_ratio * settings.spacing;
  const double reach = std::max(overlap, settings.clearance);
  const double side_offset = 0.5 * settings.spacing, support = settings.clearance;
  auto role = [&](std::uint32_t k) { return k == kNoRegion ? RegionRole::wall : regions[k].role; };
  CellGrid grid = make_cell_grid(domain, reach, 1);
  std::vector<std::uint32_t> members(n);
  for (std::size_t i = 0; i < n; ++i) members[i] = static_cast<std::uint32_t>(i);
  const std::vector<std::uint32_t> sorted = sort_members_by_cell(p.position, p.id, members, grid);
  PairScan scan;
  scan.sides.assign(n, 0);
  for (std::size_t i = 0; i < n && scan.found < kMaxPairs; ++i) {
    const std::uint32_t ri = region_of[i];
    for_each_member_near(grid, sorted, p.position, p.position[i], [&](std::size_t j, const Vec& d) {
      if (j <= i) return;  // each pair once (and not a particle with its own periodic image)
      const double r = d.norm();
      if (r >= reach) return;
      if (r < support)
        for (int a = 0; a < kDimension; ++a) {  // d = r_i - r_j
          const int toward = d[a] < -side_offset ? 1 : (d[a] > side_offset ? 0 : -1);
          if (toward < 0) continue;
          scan.sides[i] |= static_cast<std::uint8_t>(1u << (2 * a + toward));
          scan.sides[j] |= static_cast<std::uint8_t>(1u << (2 * a + 1 - toward));
        }
      const std::uint32_t rj = region_of[j];
      // Jittered fluid particles may come closer by their displacement.
      const int jittered = (p.kind[i] == Kind::fluid) + (p.kind[j] == Kind::fluid);
      const bool overlapping = r < std::max(overlap - jittered * settings.fluid_jitter, 0.1 * overlap);
      if (!overlapping && (ri == rj || !needs_clearance(role(ri), role(rj)))) return;
      ClosestPair& c = (overlapping ? scan.overlaps : scan.too_close)[std::minmax(ri, rj)];
      ++c.pairs;
      ++scan.found;
      if (r < c.distance) {
        c.distance = r;
        c.i = ri <= rj ? i : j;
        c.j = ri <= rj ? j : i;
      }
    });
  }
  for (const auto& o : scan.overlaps) scan.too_close.erase(o.first);  // one issue per pair of regions
  return scan;
}

// One issue per pair of regions, the closest first: the region built later is
// refused, naming the one it meets.
void report_pairs(const PairMap& found, bool overlapping, bool stopped, const ParticleSet& p,
                  const std::function<std::string(std::uint32_t)>& name, const GeometryCheckSettings& settings,
                  std::vector<GeometryIssue>& out) {
  std::vector<std::pair<std::pair<std::uint32_t, std::uint32_t>, ClosestPair>> list(found.begin(), found.end());
  std::stable_sort(list.begin(), list.end(),
                   [](const auto& a, const auto& b) { return a.second.distance < b.second.distance; });
  const char* at_least = stopped ? "at least " : "";
  const double overlap = settings.min_distance_ratio * settings.spacing;
  for (const auto& [regions_ab, c] : list) {
    const auto [other, refused] = regions_ab;
    const std::string where = point_text(p.position[c.j]) + " and " + point_text(p.position[c.i]);
    std::ostringstream m;
    if (overlapping) {
      if (other == refused)
        m << "its particles overlap each other: " << at_least << c.pairs << " pair(s) closer than "
          << settings.min_distance_ratio << " dx = " << overlap << " m";
      else
        m << "overlaps " << name(other) << ": " << at_least << c.pairs << " pair(s) of particles closer than "
          << settings.min_distance_ratio << " dx = " << overlap << " m";
      m << ", the closest " << c.distance << " m apart at " << where << ": expected regions that do not overlap";
    } else {
      m << "lies within the kernel support (2h = " << settings.clearance << " m) of " << name(other) << ": "
        << at_least << c.pairs << " pair(s) of particles closer, the closest " << c.distance << " m apart at "
        << where << ": expected bodies, buffer zones and the seabed at least 2h apart";
    }
    out.push_back({name(refused), m.str()});
  }
}

// Fluid with nothing on one side within the kernel support: a free surface
// (a missing wall, buffer zone or periodic axis), which the model of
// internal flows does not hold. One issue per fluid region.
void report_free_surfaces(const PairScan& scan, const ParticleSet& p, const std::vector<std::uint32_t>& region_of,
                          const std::function<std::string(std::uint32_t)>& name, double support,
                          std::vector<GeometryIssue>& out) {
  const std::uint8_t all_sides = static_cast<std::uint8_t>((1u << (2 * kDimension)) - 1);
  std::map<std::uint32_t, std::pair<std::size_t, std::size_t>> open;  // region -> (count, first particle)
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::fluid || scan.sides[i] == all_sides) continue;
    ++open.try_emplace(region_of[i], 0, i).first->second.first;
  }
  const char* side_names[] = {"-x", "+x", "-y", "+y", "-z", "+z"};
  for (const auto& [region, o] : open) {
    const std::size_t i = o.second;
    int side = 0;
    while (scan.sides[i] & (1u << side)) ++side;
    std::ostringstream m;
    m << o.first << " fluid particle(s) have no particle within the kernel support (2h = " << support
      << " m) on one side, the first at " << point_text(p.position[i]) << " on its " << side_names[side]
      << " side: a free surface, which this model of internal flows does not hold: expected a wall, a buffer zone "
         "or a periodic axis there";
    out.push_back({name(region), m.str()});
  }
}

}  // namespace

std::vector<GeometryIssue> find_geometry_issues(const ParticleSet& p, const std::vector<ParticleRegion>& regions,
                                                const Domain& domain, const GeometryCheckSettings& settings) {
  const std::size_t n = p.size();
  std::vector<GeometryIssue> out;
  if (n == 0) return out;
  std::vector<std::uint32_t> region_of(n, kNoRegion);
  for (std::size_t k = 0; k < regions.size(); ++k)
    for (std::size_t i = regions[k].first; i < std::min(regions[k].end, n); ++i)
      region_of[i] = static_cast<std::uint32_t>(k);
  const std::function<std::string(std::uint32_t)> name = [&](std::uint32_t k) {
    return k == kNoRegion ? std::string("(particles of no region)") : regions[k].key;
  };
  const PairScan scan = scan_pairs(p, region_of, regions, domain, settings);
  const bool stopped = scan.found >= kMaxPairs;
  report_pairs(scan.overlaps, true, stopped, p, name, settings, out);
  report_pairs(scan.too_close, false, stopped, p, name, settings, out);
  if (!stopped && settings.clearance > 0.0) report_free_surfaces(scan, p, region_of, name, settings.clearance, out);
  return out;
}

std::vector<GeometryIssue> find_inflow_issues(const CaseConfig& c, const ParticleSet& p) {
  std::vector<GeometryIssue> out;
  const OpenBoundarySettings& b = c.inflow;
  if (!b.enabled) return out;
  const double inward = b.side == WallSide::left ? 1.0 : -1.0;
  std::size_t buffer = 0;
  double fastest = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::inflow_buffer) continue;
    ++buffer;
    const double u = inward * inflow_speed_at(b, p.position[i]);
    if (std::isnan(u)) continue;
    fastest = std::max(fastest, u);
  }
  const double height = b.to[kUp] - b.from[kUp];
  std::ostringstream m;
  if (buffer == 0) {
    m << "the segment from " << point_text(b.from) << " to " << point_text(b.to) << " holds no buffer particle at dx = "
      << c.spacing << " m: expected a segment at least one spacing long";
    out.push_back({"geometry.inflow.to", m.str()});
    return out;
  }
  if (fastest > 0.0) return out;
  switch (b.profile) {
    case InflowProfile::uniform:
    case InflowProfile::parabolic:
    case InflowProfile::duct:
      m << "the inflow carries no fluid into the domain (speed " << b.speed
        << " m/s): expected a speed > 0 (into the domain)";
      out.push_back({"geometry.inflow.speed", m.str()});
      break;
    case InflowProfile::log_law:
      if (b.roughness_length >= height)
        m << "the roughness length " << b.roughness_length << " m is not below the segment's height " << height
          << " m, so the log law's speed is 0 on the whole segment: expected a roughness length < " << height << " m";
      else
        m << "the log law's speed is 0 at every buffer particle (roughness length " << b.roughness_length
          << " m; the highest particle is " << (height - 0.5 * c.spacing)
          << " m above the segment's lower end): expected a roughness length below that";
      out.push_back({"geometry.inflow.roughness_length", m.str()});
      break;
    case InflowProfile::table:
      m << "the table's speed is not > 0 (into the domain) anywhere on the segment (at most " << fastest
        << " m/s): expected a speed > 0 somewhere";
      out.push_back({"geometry.inflow.table_file", m.str()});
      break;
  }
  return out;
}

void check_geometry(const CaseConfig& c, const ParticleSet& p, const std::vector<ParticleRegion>& regions) {
  GeometryCheckSettings s;
  s.spacing = c.spacing;
  s.clearance = 2.0 * c.smoothing_length();
  s.fluid_jitter = c.jitter * c.spacing * std::sqrt(static_cast<double>(kDimension));
  std::vector<GeometryIssue> issues = find_geometry_issues(p, regions, make_domain(c), s);
  const std::vector<GeometryIssue> inflow = find_inflow_issues(c, p);
  issues.insert(issues.end(), inflow.begin(), inflow.end());
  if (issues.empty()) return;
  std::string message = c.source_path + ": " + issues.front().key + ": " + issues.front().message;
  if (issues.size() > 1)
    message += " (and " + std::to_string(issues.size() - 1) + " more geometry problem" +
               (issues.size() > 2 ? "s" : "") + ", the next: " + issues[1].key + ")";
  throw CaseError(message);
}

}  // namespace coralsph
