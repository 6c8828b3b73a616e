// Validation: the checks that relate keys to one another, once every key has
// been read. Each refuses the key it names, at its line.
#include "case_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "coralsph/core/shapes.hpp"
#include "coralsph/fluid/open_boundaries.hpp"

namespace coralsph::case_file {

std::string domain_text(const CaseConfig& c) { return pair(c.domain_min) + "-" + pair(c.domain_max); }

bool all_above(const Vec& b, const Vec& a) {
  for (int d = 0; d < kDimension; ++d)
    if (!(b[d] > a[d])) return false;
  return true;
}

namespace {

void validate_domain(const Section& root, const CaseConfig& c) {
  const Section domain = root.section("domain");
  if (!all_above(c.domain_max, c.domain_min))
    domain.fail("max", "expected a corner above and to the right of domain.min " + pair(c.domain_min) + ", got " +
                           pair(c.domain_max));
  const double h = c.smoothing_length();
  for (int d = 0; d < kDimension; ++d) {
    const double len = c.domain_max[d] - c.domain_min[d];
    if (c.periodic[d] && len < 3.0 * 2.0 * h * (1.0 - 1e-9))
      domain.fail("periodic", std::string("a periodic length along ") + axis_name(d) +
                                  " must be at least 3 kernel supports (6h = " + std::to_string(6 * h) + " m), got " +
                                  std::to_string(len) + " m");
    if (len / c.spacing > 1e5)
      root.section("particles")
          .fail("spacing", "more than 1e5 particles along one axis of the domain; expected a coarser spacing");
  }
}

// forces.csv needs a body; its coefficients a reference speed and length, both.
void validate_output(const Section& output, const CaseConfig& c) {
  if (c.forces_every > 0.0 && c.obstacles.empty())
    output.fail("forces_every", "forces.csv holds the force on each obstacle: expected geometry.obstacles");
  if ((c.force_reference_speed > 0.0) != (c.force_reference_length > 0.0))
    output.fail_in_section(c.force_reference_speed > 0.0 ? "force_reference_length" : "force_reference_speed",
                           "the coefficients need both output.force_reference_speed and "
                           "output.force_reference_length");
}

// The speed of sound and the wall speeds against the expected maximum speed.
void validate_speeds(const Section& root, const CaseConfig& c) {
  const Section fluid = root.section("fluid");
  if (fluid.given("sound_speed")) {
    if (fluid.has("sound_speed_factor"))
      fluid.fail("sound_speed_factor", "give either fluid.sound_speed or fluid.sound_speed_factor, not both");
    if (c.fluid.sound_speed < 10.0 * c.reference_speed * (1 - 1e-12))
      fluid.fail("sound_speed", "expected at least 10 x fluid.reference_speed = " +
                                    std::to_string(10 * c.reference_speed) + " m/s (weak compressibility), got " +
                                    std::to_string(c.fluid.sound_speed));
  }
  // growth.driving_factors scale the walls between growth steps; the sound
  // speed must hold for the strongest of them (Mach 0.1 at reference_speed).
  double strongest = 1.0;
  if (c.growth.enabled)
    for (double f : c.growth.driving_factors) strongest = std::max(strongest, std::abs(f));
  for (const WallRegion& w : c.walls) {
    const double fastest = strongest * w.velocity.norm();
    if (fastest <= c.reference_speed * (1 + 1e-9)) continue;
    const std::string driven = strongest > 1.0 ? " when growth.driving_factors scale it by " + std::to_string(strongest)
                                               : std::string();
    fluid.fail_in_section("reference_speed", "a wall moves at " + std::to_string(fastest) + " m/s" + driven +
                                                 ", faster than the expected maximum speed; expected reference_speed "
                                                 ">= " + std::to_string(fastest) + " m/s");
  }
}

void validate_numerics(const Section& numerics, const CaseConfig& c) {
  if (c.fluid.background_pressure > 0.0 && c.boundary_model.extrapolate_pressure)
    numerics.fail("wall_pressure", "fluid.background_pressure needs numerics.wall_pressure: dynamic");
  if (c.transport_velocity && !c.boundary_model.extrapolate_pressure)
    numerics.section("transport_velocity")
        .fail("enabled", "needs numerics.wall_pressure: extrapolated (with dynamic boundary particles the transport "
                         "velocity feeds energy into the flow; docs/numerics.md)");
}

// A growth radius (/ dx) within the kernel support 2h.
void validate_radius(const Section& growth, const std::string& key, double ratio, double tolerance,
                     const std::string& what, const CaseConfig& c) {
  const double h = c.smoothing_length();
  if (ratio * c.spacing > 2.0 * h * tolerance)
    growth.fail(key, what + " must not exceed the kernel support 2h = " + std::to_string(2 * h / c.spacing) + " dx");
}

void validate_collapse(const Section& s, const CollapseSettings& k, const CollapseSettings* before, const CaseConfig& c) {
  const GrowthSettings& g = c.growth;
  if (g.enabled && k.after_step >= g.steps)
    s.fail("after_step", "expected a growth step before the last one (growth.steps = " + std::to_string(g.steps) +
                             "), got " + std::to_string(k.after_step));
  if (before != nullptr && k.after_step <= before->after_step)
    s.fail("after_step", "expected the break-down steps in increasing order, got " + std::to_string(k.after_step) +
                             " after " + std::to_string(before->after_step));
  if (k.fall_speed > c.reference_speed * (1 + 1e-9))
    s.fail("fall_speed", "expected at most fluid.reference_speed = " + std::to_string(c.reference_speed) +
                             " m/s (the time step and the speed of sound are set for that), got " +
                             std::to_string(k.fall_speed));
  if (k.contact_ratio > g.rules.neighbour_radius_ratio)
    s.fail("contact_ratio", "expected at most growth.neighbour_radius_ratio = " +
                                std::to_string(g.rules.neighbour_radius_ratio) + " (the bond length), got " +
                                std::to_string(k.contact_ratio));
}

void validate_growth(const Section& growth, const CaseConfig& c) {
  const GrowthSettings& g = c.growth;
  const auto [band_min, band_max] = g.rules.optimal_speed_band;
  if (!(band_max > band_min))
    growth.fail("optimal_speed_band",
                "expected [min, max] with max > min in m/s, got " + pair(PlaneVec(band_min, band_max)));
  validate_radius(growth, "neighbour_radius_ratio", g.rules.neighbour_radius_ratio, 1.0, "the growth cut-off", c);
  validate_radius(growth, "reserve_radius_ratio", g.rules.reserve_radius_ratio, 1.0 + 1e-12, "the reserve radius", c);
  for (std::size_t i = 0; i < g.seed_points.size(); ++i)
    if (!inside(g.seed_points[i], c.domain_min, c.domain_max))
      growth.reader().fail(growth.at("seed_points"), growth.path("seed_points") + "." + std::to_string(i),
                           "the seed point " + pair(g.seed_points[i]) + " is outside the domain " + domain_text(c));
  if (g.enabled && g.seed_points.empty())
    growth.fail_in_section("seed_points", "growth is enabled: expected at least one seed point on the seabed");
  if (g.enabled && g.steps < 1) growth.fail_in_section("steps", "growth is enabled: expected at least 1 growth step");
  if (g.max_steps < g.min_steps)
    growth.section("steady_state")
        .fail("max_steps", "expected max_steps >= min_steps (" + std::to_string(g.min_steps) + ")");
  const bool moving_walls = std::any_of(c.walls.begin(), c.walls.end(), [](const WallRegion& w) { return w.velocity.norm() > 0.0; });
  for (std::size_t i = 0; i < g.driving_factors.size(); ++i)
    if (g.driving_factors[i] == 0.0)
      growth.reader().fail(growth.at("driving_factors"), growth.path("driving_factors") + "." + std::to_string(i),
                           "expected a non-zero factor in [-100, 100] (a still current never reaches a steady "
                           "state to grow in), got 0");
  if (g.enabled && driving_varies(g) && !moving_walls)
    growth.fail("driving_factors", "expected [1] in a case without moving walls (geometry.walls[].velocity): the "
                                   "factors scale the moving walls' velocity");
  const std::vector<Section> collapses = growth.list("collapse");
  for (std::size_t i = 0; i < collapses.size(); ++i)
    validate_collapse(collapses[i], g.collapses[i], i > 0 ? &g.collapses[i - 1] : nullptr, c);
}

void validate_food(const Section& food, const CaseConfig& c) {
  const std::vector<Section> zones = food.list("relaxation_zones");
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const Box& z = c.food.relaxation_zones[i];
    if (!all_above(z.max, z.min))
      zones[i].fail("max", std::string("expected max > min on ") + (kDimension == 2 ? "both" : "every") + " axes, got min " + pair(z.min) + ", max " + pair(z.max));
    if (!inside(z.min, c.domain_min, c.domain_max) || !inside(z.max, c.domain_min, c.domain_max))
      zones[i].fail("min", "expected a box inside the domain " + domain_text(c) + ", got " + pair(z.min) + "-" +
                               pair(z.max));
  }
}

}  // namespace

// In the order the keys are read, so that of several faults the first is named.
void validate(const Section& root, const CaseConfig& c) {
  validate_dimension_features(root, c);
  validate_domain(root, c);
  validate_geometry(root.section("geometry"), c);
  validate_speeds(root, c);
  validate_numerics(root.section("numerics"), c);
  validate_growth(root.section("growth"), c);
  validate_open_boundaries(root, c);
  validate_output(root.section("output"), c);
  validate_food(root.section("food"), c);
  validate_intervals(root, c);
  validate_step_count(root, c);
}

}  // namespace coralsph::case_file
