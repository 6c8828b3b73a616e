// Reading: one function a section, each key named once; each checks its own
// values (type, range, choice) and nothing that relates one key to another.
#include "case_reader.hpp"

#include "coralsph/core/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace coralsph::case_file {

namespace {

// An optional number without a default: 0 when left out.
double or_zero(double v) { return std::isnan(v) ? 0.0 : v; }

void read_particles(const Section& s, CaseConfig& c) {
  c.spacing = s.number("spacing");
  c.smoothing_ratio = s.number("smoothing_ratio");
  c.jitter = s.number("jitter");
  c.seed = static_cast<std::uint32_t>(s.number("seed"));
}

void read_domain(const Section& s, CaseConfig& c) {
  c.domain_min = s.vector("min");
  c.domain_max = s.vector("max");
  c.periodic = s.bools("periodic");
}

FluidBlock read_fluid_block(const Section& s) {
  FluidBlock b;
  b.min = s.vector("min");
  b.max = s.vector("max");
  b.velocity = s.vector("velocity");
  b.velocity_gradient = s.vector("velocity_gradient");
  return b;
}

WallRegion read_wall(const Section& s) {
  WallRegion w;
  w.side = s.choice("side", kWallSides);
  w.from = s.vector("from");
  w.to = s.vector("to");
  w.layers = s.integer("layers");
  w.velocity = s.vector("velocity");
  w.extend_ends = s.boolean("extend_ends");
  return w;
}

const Options<ObstacleShape> kObstacleShapes = {{"circle", ObstacleShape::circle},
                                                {"polygon", ObstacleShape::polygon},
                                                {"sphere", ObstacleShape::sphere},
                                                {"box", ObstacleShape::box},
                                                {"cylinder", ObstacleShape::cylinder},
                                                {"stl", ObstacleShape::stl}};
const Options<int> kAxes = {{"x", 0}, {"y", 1}, {"z", 2}};

// The keys each shape needs; it takes no other of kShapeKeys.
constexpr const char* kShapeKeys[] = {"centre", "diameter", "vertices", "min", "max", "axis", "length", "file"};
std::vector<std::string> shape_keys(ObstacleShape shape) {
  switch (shape) {
    case ObstacleShape::circle:
    case ObstacleShape::sphere: return {"centre", "diameter"};
    case ObstacleShape::polygon: return {"vertices"};
    case ObstacleShape::box: return {"min", "max"};
    case ObstacleShape::cylinder: return {"centre", "diameter", "axis", "length"};
    case ObstacleShape::stl: return {"file"};
  }
  return {};
}

// Each shape with the keys it needs (and not the others' keys); circle and
// polygon are bodies of the vertical plane (2D), sphere, box and cylinder 3D.
Obstacle read_obstacle(const Section& s, const std::string& case_path) {
  Obstacle o;
  o.name = s.text("name");
  if (o.name.find_first_of(",\n\"") != std::string::npos)
    s.fail("name", "expected a name without commas or quotes (it is a column of forces.csv), got '" + o.name + "'");
  o.shape = s.choice("shape", kObstacleShapes);
  const std::string shape = s.text("shape");
  const bool plane = o.shape == ObstacleShape::circle || o.shape == ObstacleShape::polygon;
  if (kDimension == 3 && plane)
    s.fail("shape", "a " + shape + " obstacle is 2D only (a body of the vertical plane); a 3D case takes a sphere, "
                    "a box, a cylinder or an stl surface");
  if (kDimension == 2 && !plane)
    s.fail("shape", "a " + shape + " obstacle is 3D only (dimensions: 3); a 2D case takes a circle or a polygon");
  const std::vector<std::string> needed = shape_keys(o.shape);
  for (const char* key : kShapeKeys) {
    const bool need = std::find(needed.begin(), needed.end(), key) != needed.end();
    if (need && !s.given(key)) s.fail_in_section(key, "a " + shape + " obstacle needs " + key);
    if (!need && s.has(key)) s.fail(key, "a " + shape + " obstacle takes no " + key);
  }
  if (s.given("centre")) o.centre = s.vector("centre");
  if (s.given("diameter")) o.diameter = s.number("diameter");
  if (s.given("min")) o.min = s.vector("min");
  if (s.given("max")) o.max = s.vector("max");
  if (s.given("axis")) o.axis = s.choice("axis", kAxes);
  if (s.given("length")) o.length = s.number("length");
  if (o.shape == ObstacleShape::polygon)
    for (const Vec& v : s.vector_list("vertices")) o.vertices.push_back(plane_of(v));
  if (o.shape == ObstacleShape::stl) {
    o.surface = read_stl_surface(s, "file", case_path);
    o.min = o.max = o.surface.front();
    for (const Vec& v : o.surface) {
      o.min = o.min.cwiseMin(v);
      o.max = o.max.cwiseMax(v);
    }
  }
  return o;
}

const Options<WallSide> kBufferSides = {{"left", WallSide::left}, {"right", WallSide::right}};
const Options<InflowProfile> kProfiles = {{"uniform", InflowProfile::uniform},
                                          {"parabolic", InflowProfile::parabolic},
                                          {"table", InflowProfile::table},
                                          {"log_law", InflowProfile::log_law},
                                          {"duct", InflowProfile::duct}};

// An inflow (with its profile) or an outflow; enabled when the section is given.
OpenBoundarySettings read_open_boundary(const Section& parent, const std::string& key, const std::string& case_path) {
  OpenBoundarySettings b;
  b.enabled = parent.given(key);
  if (!b.enabled) return b;
  const Section s = parent.section(key);
  b.side = s.choice("side", kBufferSides);
  b.from = s.vector("from");
  b.to = s.vector("to");
  b.layers = s.integer("layers");
  if (key != "inflow") {
    b.non_reflecting = s.boolean("non_reflecting");
    return b;
  }
  b.profile = s.choice("profile", kProfiles);
  b.ramp_time = or_zero(s.number("ramp_time"));
  b.non_reflecting = s.boolean("non_reflecting");
  b.relaxation_time = s.number("relaxation_time");
  const bool uses_speed = b.profile == InflowProfile::uniform || b.profile == InflowProfile::parabolic ||
                          b.profile == InflowProfile::duct;
  const bool log_law = b.profile == InflowProfile::log_law;
  const std::pair<const char*, bool> needed[] = {{"speed", uses_speed},
                                                 {"table_file", b.profile == InflowProfile::table},
                                                 {"friction_velocity", log_law},
                                                 {"roughness_length", log_law}};
  const std::string profile = s.text("profile");
  for (const auto& [name, need] : needed) {
    if (need && !s.given(name)) s.fail_in_section(name, "the " + profile + " profile needs " + name);
    if (!need && s.has(name)) s.fail(name, "the " + profile + " profile takes no " + name);
  }
  if (uses_speed) b.speed = s.number("speed");
  if (log_law) {
    b.friction_velocity = s.number("friction_velocity");
    b.roughness_length = s.number("roughness_length");
  }
  if (b.profile == InflowProfile::table) b.table = read_pair_table(s, "table_file", case_path, "y (m), u (m/s)", true);
  return b;
}

void read_geometry(const Section& s, CaseConfig& c) {
  const std::vector<Section> blocks = s.list("fluid");
  if (blocks.empty()) s.fail_in_section("fluid", "expected at least one fluid block");
  for (const Section& b : blocks) c.fluid_blocks.push_back(read_fluid_block(b));
  for (const Section& w : s.list("walls")) c.walls.push_back(read_wall(w));
  for (const Section& o : s.list("obstacles")) c.obstacles.push_back(read_obstacle(o, c.source_path));
  if (s.given("seabed")) {
    const Section bed = s.section("seabed");
    c.seabed.enabled = true;
    if (kDimension == 3) c.seabed.map = read_height_map(bed, "file", c.source_path);
    else c.seabed.points = read_pair_table(bed, "file", c.source_path, "x (m), z (m)", false);
    c.seabed.layers = bed.integer("layers");
  }
  c.inflow = read_open_boundary(s, "inflow", c.source_path);
  c.outflow = read_open_boundary(s, "outflow", c.source_path);
  if (kDimension == 3 && c.seabed.enabled)
    for (OpenBoundarySettings* b : {&c.inflow, &c.outflow})
      if (b->enabled) b->bed = seabed_strip(c.seabed, b->from[0]);
  if (s.given("initial_flow")) {
    const std::filesystem::path path =
        std::filesystem::path(c.source_path).parent_path() / s.text("initial_flow");
    if (!std::filesystem::is_regular_file(path))
      s.fail("initial_flow", "expected a snapshot file, cannot open " + path.string());
    c.initial_flow = path.string();
  }
}

void read_fluid(const Section& s, CaseConfig& c) {
  c.fluid.reference_density = s.number("density");
  c.fluid.dynamic_viscosity = s.number("viscosity");
  c.fluid.body_force = s.vector("body_force");
  c.reference_speed = s.number("reference_speed");
  const double given = s.number("sound_speed");
  const double factor = s.number("sound_speed_factor");
  c.fluid.sound_speed = std::isnan(given) ? factor * c.reference_speed : given;
  c.fluid.background_pressure = s.number("background_pressure");
}

// numerics.slab_axis as an axis (the domain read before it): longest is
// the domain's longest axis, the later one of equals.
int read_slab_axis(const Section& s, const CaseConfig& c) {
  const int axis = s.choice<int>("slab_axis", {{"vertical", kDimension - 1}, {"longest", -1}, {"x", 0}, {"y", 1},
                                              {"z", 2}});
  if (axis >= kDimension) s.fail("slab_axis", "z is an axis of a 3D case (dimensions: 3); this case has x and y");
  if (axis >= 0) return axis;
  const Vec length = c.domain_max - c.domain_min;
  int longest = 0;
  for (int d = 1; d < kDimension; ++d)
    if (length[d] >= length[longest]) longest = d;
  return longest;
}

void read_numerics(const Section& s, CaseConfig& c) {
  c.numerics.euler_every = s.integer("euler_every");
  c.numerics.rebalance_above = s.number("rebalance_above");
  c.numerics.slab_axis = read_slab_axis(s, c);
  const Section smoothing = s.section("density_smoothing");
  c.numerics.smoothing_coefficient = smoothing.number("coefficient");
  c.numerics.smoothing_period = smoothing.integer("period");
  c.numerics.density_diffusion = s.section("density_diffusion").number("coefficient");
  c.numerics.bulk_viscosity_coefficient = s.section("bulk_viscosity").number("coefficient");
  c.numerics.shifting_coefficient = s.section("shifting").number("coefficient");
  c.fluid.renormalise_viscous_operator = s.boolean("viscous_renormalisation");
  c.neighbour_skin_ratio = s.number("neighbour_skin");
  c.boundary_model.extrapolate_pressure = s.choice<bool>("wall_pressure", {{"dynamic", false}, {"extrapolated", true}});
  c.boundary_model.linear_ghost_velocity = s.choice<bool>("wall_velocity", {{"mirror", false}, {"linear", true}});
  c.boundary_model.extrapolate_falling_rubble =
      s.choice<bool>("rubble_pressure", {{"water", true}, {"dynamic", false}});
  c.numerics.mixed_precision_pairs = s.choice<bool>("pair_precision", {{"mixed", true}, {"double", false}});
  const Section transport = s.section("transport_velocity");
  c.transport_velocity = transport.boolean("enabled");
  c.background_pressure_ratio = transport.number("background_pressure_ratio");
  const Section repulsion = s.section("wall_repulsion");
  c.repulsion.enabled = repulsion.boolean("enabled");
  const double gravity = repulsion.number("gravity");
  const double strength = repulsion.number("strength");
  c.repulsion.strength = std::isnan(strength) ? 120.0 * c.spacing * gravity : strength;  // paper, after Eq. 18
  c.repulsion.cutoff = c.spacing * repulsion.number("cutoff_ratio");
}

void read_time(const Section& s, CaseConfig& c) {
  c.end_time = s.number("end");
  c.numerics.fixed_dt = or_zero(s.number("fixed_dt"));
  c.numerics.dt_floor = or_zero(s.number("dt_floor"));
}

void read_steady_state(const Section& s, GrowthSettings& g) {
  g.check_every = s.integer("check_every");
  g.tolerance = s.number("tolerance");
  g.steady_margin = s.number("margin");
  g.required_checks = s.integer("required_checks");
  g.min_steps = s.integer("min_steps");
  g.spin_up_steps = s.integer("spin_up_steps");
  g.max_steps = s.integer("max_steps");
}

// bond_ratio: the growth cut-off, the bond length of the framework.
CollapseSettings read_collapse(const Section& s, double bond_ratio) {
  CollapseSettings k;
  k.after_step = s.integer("after_step");
  k.gravity = s.number("gravity");
  k.density_ratio = s.number("density_ratio");
  k.fall_speed = s.number("fall_speed");
  k.load_capacity = s.number("load_capacity");
  k.live_load_capacity = s.number("live_load_capacity");
  k.bond_ratio = bond_ratio;
  k.contact_ratio = s.number("contact_ratio");
  k.pore_water_ratio = s.number("pore_water_ratio");
  k.max_steps = s.integer("max_steps");
  k.recovery_steps = s.integer("recovery_steps");
  k.rounds = s.integer("rounds");
  return k;
}

// The rules of one growth step (Algorithm 1 lines 7-23, Eq. 11-13).
void read_growth_rules(const Section& s, GrowthRules& r) {
  r.theta = s.number("theta");
  r.energy_demand = s.number("energy_demand");
  r.initial_reserves = s.number("initial_reserves");
  const PlaneVec band = s.pair("optimal_speed_band");
  r.optimal_speed_band = {band[0], band[1]};
  r.neighbour_radius_ratio = s.number("neighbour_radius_ratio");
  r.reserve_radius_ratio = s.number("reserve_radius_ratio");
  r.local_speed = s.choice<LocalSpeed>("local_speed", {{"mean", LocalSpeed::mean}, {"kernel", LocalSpeed::kernel}});
  r.solid_neighbours = s.choice<SolidNeighbours>(
      "local_speed_solids", {{"exclude", SolidNeighbours::exclude}, {"zero", SolidNeighbours::zero}});
  r.death = s.choice<DeathTest>("death", {{"at_zero", DeathTest::at_zero}, {"below_zero", DeathTest::below_zero}});
  r.reserve_update = s.choice<ReserveUpdate>("reserve_update", {{"start_of_step", ReserveUpdate::start_of_step},
                                                                {"after_growth", ReserveUpdate::after_growth}});
  r.reserve_speed = s.choice<ReserveSpeed>("reserve_speed", {{"window_fluid", ReserveSpeed::window_fluid},
                                                              {"settled", ReserveSpeed::settled}});
  r.conversions_per_coral = s.choice<int>("conversions_per_coral", {{"unlimited", 0}, {"one", 1}});
}

void read_growth(const Section& s, GrowthSettings& g) {
  g.enabled = s.boolean("enabled");
  g.steps = s.integer("steps");
  read_growth_rules(s, g.rules);
  g.seed_points = s.vector_list("seed_points");
  g.seed_height = s.number("seed_height");
  read_steady_state(s.section("steady_state"), g);
  g.averaging_steps = s.integer("averaging_steps");
  g.speed_window = s.choice<SpeedWindowSpan>(
      "speed_window", {{"steady", SpeedWindowSpan::steady}, {"whole_interval", SpeedWindowSpan::whole_interval}});
  g.extension_rate = s.number("extension_rate");
  g.driving_factors = s.number_list("driving_factors");
  for (const Section& k : s.list("collapse")) g.collapses.push_back(read_collapse(k, g.rules.neighbour_radius_ratio));
}

void read_food(const Section& s, CaseConfig& c) {
  FoodSettings& f = c.food;
  f.enabled = s.boolean("enabled");
  const double diffusivity = s.number("diffusivity");
  // Left out: the fluid's kinematic viscosity (the coral cases' eddy viscosity: Schmidt number 1).
  f.diffusivity = std::isnan(diffusivity) ? c.fluid.dynamic_viscosity / c.fluid.reference_density : diffusivity;
  for (const Section& z : s.list("relaxation_zones")) f.relaxation_zones.push_back({z.vector("min"), z.vector("max")});
  f.relaxation_time = s.number("relaxation_time");
  f.uptake_rate = s.number("uptake_rate");
  f.growth_threshold = s.number("growth_threshold");
}

void read_output(const Section& s, CaseConfig& c) {
  c.output_every = s.number("every");
  c.progress_every = s.number("progress_every");
  c.forces_every = or_zero(s.number("forces_every"));
  c.energy_every = or_zero(s.number("energy_every"));
  c.force_reference_speed = or_zero(s.number("force_reference_speed"));
  c.force_reference_length = or_zero(s.number("force_reference_length"));
}

}  // namespace

void read_case(const Section& root, CaseConfig& c) {
  c.name = root.text("name");
  // The name is the default output directory's last part: one path component
  // that every filesystem takes.
  const bool control = std::any_of(c.name.begin(), c.name.end(), [](char ch) { return static_cast<unsigned char>(ch) < 0x20; });
  if (c.name.empty() || c.name.size() > 200 || control || c.name.find('/') != std::string::npos || c.name == "." ||
      c.name == "..")
    root.fail("name", "expected a name of 1 to 200 characters without '/' or control characters, got '" +
                          c.name.substr(0, 60) + (c.name.size() > 60 ? "...'" : "'"));
  check_dimensions(root, c);
  read_particles(root.section("particles"), c);
  read_domain(root.section("domain"), c);
  read_geometry(root.section("geometry"), c);
  read_fluid(root.section("fluid"), c);
  read_numerics(root.section("numerics"), c);
  read_time(root.section("time"), c);
  read_growth(root.section("growth"), c.growth);
  // The reserve radius left out: the particle's neighbour list (Algorithm 1
  // line 2), the kernel support 2h (docs/growth_study.md).
  GrowthRules& rules = c.growth.rules;
  if (std::isnan(rules.reserve_radius_ratio)) rules.reserve_radius_ratio = 2.0 * c.smoothing_ratio;
  read_food(root.section("food"), c);
  read_output(root.section("output"), c);
}

}  // namespace coralsph::case_file
