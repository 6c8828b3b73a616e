#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/config/case_config.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
std::string couette_text() {
  std::ifstream in(coralsph_test::source_path("cases/couette.yaml"));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces the first occurrence of what with with in the Couette case.
std::string edited(const std::string& what, const std::string& with) {
  std::string t = couette_text();
  const auto at = t.find(what);
  REQUIRE(at != std::string::npos);
  return t.replace(at, what.size(), with);
}

// The error message for a case text, or "" if it was accepted.
std::string error_of(const std::string& text, const std::vector<Override>& overrides = {}) {
  try {
    parse_case(text, "case.yaml", overrides);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

void require_error(const std::string& message, std::initializer_list<const char*> parts) {
  INFO("message: " << message);
  REQUIRE_FALSE(message.empty());
  CHECK(message.find("case.yaml") != std::string::npos);
  for (const char* p : parts) CHECK(message.find(p) != std::string::npos);
}
}  // namespace

TEST_CASE("The shipped validation cases are valid and build the expected particles", "[config]") {
  const CaseConfig c = load_case(coralsph_test::source_path("cases/poiseuille.yaml"));
  CHECK(c.spacing == 5e-5);
  CHECK(c.smoothing_length() == Approx(6.5e-5));
  CHECK(c.fluid.sound_speed == 1.25e-3);
  const ParticleSet p = build_particles(c);
  std::size_t fluid = 0, wall = 0;
  for (Kind k : p.kind) (k == Kind::fluid ? fluid : wall)++;
  CHECK(fluid == 20 * 20);
  CHECK(wall == 2 * 3 * 20);
  // Each wall particle knows the way to its face: the inward normal times its depth.
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i])) {
      CHECK(p.wall_face[i] == Vec::Zero());
      continue;
    }
    const double y = p.position[i][1], face = y < 0.0 ? 0.0 : 1e-3;  // the channel's walls at y = 0 and L
    INFO("wall particle at y = " << y);
    CHECK(p.wall_face[i][0] == 0.0);
    CHECK(p.wall_face[i][1] == Approx(face - y).epsilon(1e-12));
  }
  // Resolution follows the spacing alone.
  const CaseConfig fine = load_case(coralsph_test::source_path("cases/poiseuille.yaml"),
                                    {{"particles.spacing", "2e-5"}});
  const ParticleSet q = build_particles(fine);
  CHECK(q.size() == 50 * 50 + 2 * 3 * 50);
}

TEST_CASE("numerics.slab_axis names the neighbour grid's outermost axis, longest the domain's", "[config]") {
  const std::string cylinder = coralsph_test::source_path("cases/cylinder_re20.yaml");  // 2.26 m x 0.47 m
  CHECK(load_case(cylinder).numerics.slab_axis == 1);
  CHECK(load_case(cylinder, {{"numerics.slab_axis", "longest"}}).numerics.slab_axis == 0);
  CHECK(load_case(cylinder, {{"numerics.slab_axis", "x"}}).numerics.slab_axis == 0);
  CHECK(load_case(cylinder, {{"numerics.slab_axis", "y"}}).numerics.slab_axis == 1);
  // A square domain: the later axis of equals, the vertical.
  CHECK(load_case(coralsph_test::source_path("cases/cavity_re100.yaml"), {{"numerics.slab_axis", "longest"}})
            .numerics.slab_axis == 1);
}

TEST_CASE("Every class of bad input is refused with the file, the key and what was expected", "[config]") {
  SECTION("malformed YAML names the line") {
    require_error(error_of("name: x\nparticles: {spacing: [1, 2\n"), {"malformed YAML", "case.yaml:"});
  }
  SECTION("empty file") { require_error(error_of(""), {"empty"}); }
  SECTION("not a map") { require_error(error_of("- 1\n- 2\n"), {"map"}); }
  SECTION("unknown key (a typo)") {
    require_error(error_of(edited("smoothing_ratio:", "smoothing_ration:")),
                  {"particles.smoothing_ration", "unknown key", "smoothing_ratio"});
  }
  SECTION("unknown key inside a list item") {
    require_error(error_of(edited("layers: 3}", "layer: 3}")), {"geometry.walls.0.layer", "unknown key"});
  }
  SECTION("a value inside a list item names the item and is checked against the list's schema entry") {
    require_error(error_of(edited("layers: 3, velocity", "layers: 13, velocity")),
                  {"case.yaml:18: geometry.walls.1.layers", "expected a number in [1, 12]", "'13'"});
    require_error(error_of(couette_text(), {{"growth.collapse", "[{after_step: 1}, {after_step: 2, rounds: 1.5}]"}}),
                  {"growth.collapse.1.rounds (from --set)", "expected an integer in [0, 1000]"});
  }
  SECTION("missing required key") {
    require_error(error_of(edited("  viscosity: 1.0e-3\n", "")), {"fluid.viscosity", "missing required"});
  }
  SECTION("wrong type") {
    require_error(error_of(edited("end: 1.0", "end: soon")), {"time.end", "expected a number", "soon"});
    require_error(error_of(edited("periodic: [true, false]", "periodic: [true, maybe]")),
                  {"domain.periodic", "true or false"});
    require_error(error_of(edited("min: [0.0, -0.0005]", "min: 0.0")), {"domain.min", "[x, y]"});
  }
  SECTION("non-physical values") {
    require_error(error_of(edited("spacing: 5.0e-5", "spacing: 0")), {"particles.spacing", "> 0"});
    require_error(error_of(edited("spacing: 5.0e-5", "spacing: -1e-5")), {"particles.spacing", "> 0"});
    require_error(error_of(edited("smoothing_ratio: 1.3", "smoothing_ratio: 7")), {"particles.smoothing_ratio"});
    require_error(error_of(edited("viscosity: 1.0e-3", "viscosity: -1.0e-3")), {"fluid.viscosity", ">= 0"});
    require_error(error_of(edited("sound_speed: 1.25e-3", "sound_speed: 1.0e-4")),
                  {"fluid.sound_speed", "at least 10 x"});
    require_error(error_of(edited("end: 1.0", "end: .nan")), {"time.end", "NaN"});
  }
  SECTION("regions outside the domain") {
    require_error(error_of(edited("max: [0.001, 0.001]}", "max: [0.001, 0.002]}")),
                  {"geometry.fluid.0", "outside the domain"});
    require_error(error_of(edited("layers: 3}", "layers: 12}")), {"geometry.walls.0", "outside the domain"});
  }
  SECTION("wall or seabed layers that do not fill the kernel support") {
    // Three layers hold 2h = 2.6 dx at the default h = 1.3 dx, not 3.6 dx at 1.8 dx.
    require_error(error_of(couette_text(), {{"particles.smoothing_ratio", "1.8"}}),
                  {"geometry.walls.0.layers", "kernel support", "at least 4 layers", "got 3"});
    CHECK(error_of(couette_text(), {{"particles.smoothing_ratio", "1.5"}}).empty());
    std::string seabed_error;
    try {
      load_case(coralsph_test::source_path("tests/data/seabed_tank.yaml"), {{"geometry.seabed.layers", "2"}});
    } catch (const CaseError& e) {
      seabed_error = e.what();
    }
    INFO("message: " << seabed_error);
    CHECK(seabed_error.find("seabed_tank.yaml") != std::string::npos);
    CHECK(seabed_error.find("geometry.seabed.layers") != std::string::npos);
    CHECK(seabed_error.find("kernel support") != std::string::npos);
  }
  SECTION("a wall face that is not axis-aligned") {
    require_error(error_of(edited("to: [0.001, 0.0]", "to: [0.001, 0.0001]")), {"geometry.walls.0.to"});
  }
  SECTION("the transport velocity without the extrapolated wall pressure") {
    require_error(error_of(couette_text(), {{"numerics.transport_velocity.enabled", "true"}}),
                  {"numerics.transport_velocity.enabled", "numerics.wall_pressure: extrapolated"});
    require_error(error_of(couette_text(), {{"numerics.wall_pressure", "ghost"}}),
                  {"numerics.wall_pressure", "dynamic|extrapolated", "ghost"});
    require_error(error_of(couette_text(), {{"numerics.wall_velocity", "quadratic"}}),
                  {"numerics.wall_velocity", "mirror|linear", "quadratic"});
    require_error(error_of(couette_text(), {{"numerics.rubble_pressure", "sand"}}),
                  {"numerics.rubble_pressure", "water|dynamic", "sand"});
    require_error(error_of(couette_text(), {{"numerics.slab_axis", "z"}}),
                  {"numerics.slab_axis", "z is an axis of a 3D case"});
    require_error(error_of(couette_text(), {{"numerics.slab_axis", "w"}}),
                  {"numerics.slab_axis", "vertical|longest|x|y|z", "w"});
    CHECK(error_of(couette_text(), {{"numerics.wall_pressure", "extrapolated"},
                                    {"numerics.transport_velocity.enabled", "true"}}) == "");
  }
  SECTION("the growth model's open choices") {
    require_error(error_of(couette_text(), {{"growth.local_speed", "median"}}),
                  {"growth.local_speed", "mean|kernel", "median"});
    require_error(error_of(couette_text(), {{"growth.death", "never"}}), {"growth.death", "at_zero|below_zero"});
    require_error(error_of(couette_text(), {{"growth.local_speed_solids", "one"}}),
                  {"growth.local_speed_solids", "exclude|zero"});
    require_error(error_of(couette_text(), {{"growth.reserve_update", "first"}}),
                  {"growth.reserve_update", "start_of_step|after_growth"});
    // Couette: h = 1.3 dx, so the reserve radius may reach 2.6 dx and no further.
    require_error(error_of(couette_text(), {{"growth.reserve_radius_ratio", "2.7"}}),
                  {"growth.reserve_radius_ratio", "kernel support"});
    require_error(error_of(couette_text(), {{"growth.reserve_radius_ratio", "0"}}), {"growth.reserve_radius_ratio"});
    const CaseConfig c = parse_case(couette_text(), "case.yaml",
                                    {{"growth.reserve_radius_ratio", "2.6"}, {"growth.local_speed", "kernel"},
                                     {"growth.local_speed_solids", "zero"}, {"growth.death", "below_zero"},
                                     {"growth.reserve_update", "after_growth"}});
    CHECK(c.growth.rules.reserve_radius_ratio == 2.6);
    // Left out, the reserve radius is the kernel support 2h / dx.
    CHECK(parse_case(couette_text(), "case.yaml").growth.rules.reserve_radius_ratio == 2.6);
    CHECK(parse_case(couette_text(), "case.yaml", {{"particles.smoothing_ratio", "1.0"}})
              .growth.rules.reserve_radius_ratio == 2.0);
    CHECK(c.growth.rules.local_speed == LocalSpeed::kernel);
    CHECK(c.growth.rules.solid_neighbours == SolidNeighbours::zero);
    CHECK(c.growth.rules.death == DeathTest::below_zero);
    CHECK(c.growth.rules.reserve_update == ReserveUpdate::after_growth);
  }
  SECTION("--set with an unknown path or a bad value") {
    require_error(error_of(couette_text(), {{"time.ends", "2"}}), {"time.ends", "unknown key"});
    require_error(error_of(couette_text(), {{"time.end", "-2"}}), {"time.end", "> 0"});
    require_error(error_of(couette_text(), {{"geometry.walls.7.layers", "2"}}), {"index 7"});
    CHECK_THROWS_AS(parse_override("time.end"), CaseError);
  }
}

TEST_CASE("Overrides (--set) are typed, validated and recorded in the case text", "[config]") {
  const CaseConfig c = parse_case(couette_text(), "case.yaml",
                                  {{"time.end", "0.2"}, {"geometry.walls.1.velocity", "[2.0e-5, 0]"},
                                   {"fluid.reference_speed", "2.0e-5"}, {"numerics.shifting.coefficient", "0"}});
  CHECK(c.end_time == 0.2);
  CHECK(c.walls[1].velocity[0] == 2e-5);
  CHECK(c.numerics.shifting_coefficient == 0.0);
  CHECK(c.case_text.find("end: 0.2") != std::string::npos);
  // The recorded text is itself a valid case that gives the same config.
  const CaseConfig again = parse_case(c.case_text, "again.yaml");
  CHECK(again.end_time == 0.2);
  CHECK(again.walls[1].velocity[0] == 2e-5);
}

TEST_CASE("Every schema key is documented with a unit or a type", "[config]") {
  const std::string md = schema_markdown();
  for (const KeySpec& k : case_schema()) {
    CHECK(md.find(std::string("`") + k.path + "`") != std::string::npos);
    CHECK(std::string(k.description).size() > 3);
  }
  // docs/case_reference.md's reference table is `coralsph keys` pasted in: every row of it.
  const std::string reference = coralsph_test::file_text(coralsph_test::source_path("docs/case_reference.md"));
  REQUIRE(!reference.empty());
  std::istringstream rows(md);
  for (std::string row; std::getline(rows, row);) {
    INFO("regenerate the table in docs/case_reference.md with `coralsph keys`; missing or stale row: " << row);
    CHECK(reference.find(row) != std::string::npos);
  }
}

// ---------------------------------------------------------------------------
// Defaults live in the schema alone: the parsed value of every key left out
// is the schema's default_text, and the struct member defaults agree with it.
namespace {
std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}
std::string flag(bool b) { return b ? "true" : "false"; }
std::string pair_text(const Vec& v) { return "[" + num(v[0]) + ", " + num(v[1]) + "]"; }
std::string band_text(double a, double b) { return "[" + num(a) + ", " + num(b) + "]"; }
std::string flags(const std::array<bool, 2>& b) { return "[" + flag(b[0]) + ", " + flag(b[1]) + "]"; }
std::string points(const std::vector<Vec>& list) {
  std::string s = "[";
  for (const Vec& p : list) s += (s.size() > 1 ? ", " : "") + pair_text(p);
  return s + "]";
}

const KeySpec& schema_key(const std::string& path) {
  for (const KeySpec& k : case_schema())
    if (path == k.path) return k;
  FAIL("not a schema key: " << path);
  throw std::logic_error(path);
}

// The schema's default of a key, in the form the tables below give.
std::string schema_default(const KeySpec& k) {
  const YAML::Node n = YAML::Load(k.default_text);
  auto vec = [](const YAML::Node& e) { return Vec(e[0].as<double>(), e[1].as<double>()); };
  switch (k.type) {
    case KeyType::number:
    case KeyType::integer: return num(n.as<double>());
    case KeyType::boolean: return flag(n.as<bool>());
    case KeyType::vector: return pair_text(vec(n));
    case KeyType::pair: return band_text(n[0].as<double>(), n[1].as<double>());
    case KeyType::bools: return flags({n[0].as<bool>(), n[1].as<bool>()});
    case KeyType::vector_list: {
      std::vector<Vec> list;
      for (const YAML::Node& e : n) list.push_back(vec(e));
      return points(list);
    }
    case KeyType::number_list: {
      std::string list;
      for (const YAML::Node& e : n) list += (list.empty() ? "" : ",") + num(e.as<double>());
      return list;
    }
    case KeyType::string:
    case KeyType::choice: return n.as<std::string>();
    case KeyType::section: break;
  }
  return "(section)";
}

bool has_default(const KeySpec& k) {
  return k.type != KeyType::section && k.default_text != nullptr && k.default_text[0] != 0;
}

// Schema key -> the struct member that holds it.
template <class S>
using Fields = std::vector<std::pair<std::string, std::function<std::string(const S&)>>>;

const Fields<CaseConfig> case_fields = {
    {"particles.smoothing_ratio", [](const CaseConfig& c) { return num(c.smoothing_ratio); }},
    {"particles.jitter", [](const CaseConfig& c) { return num(c.jitter); }},
    {"particles.seed", [](const CaseConfig& c) { return num(c.seed); }},
    {"dimensions", [](const CaseConfig& c) { return num(c.dimensions); }},
    {"domain.periodic", [](const CaseConfig& c) { return flags(c.periodic); }},
    {"fluid.density", [](const CaseConfig& c) { return num(c.fluid.reference_density); }},
    {"fluid.body_force", [](const CaseConfig& c) { return pair_text(c.fluid.body_force); }},
    {"fluid.background_pressure", [](const CaseConfig& c) { return num(c.fluid.background_pressure); }},
    {"numerics.neighbour_skin", [](const CaseConfig& c) { return num(c.neighbour_skin_ratio); }},
    {"numerics.viscous_renormalisation",
     [](const CaseConfig& c) { return flag(c.fluid.renormalise_viscous_operator); }},
    {"numerics.wall_pressure",
     [](const CaseConfig& c) {
       return std::string(c.boundary_model.extrapolate_pressure ? "extrapolated" : "dynamic");
     }},
    {"numerics.wall_velocity",
     [](const CaseConfig& c) { return std::string(c.boundary_model.linear_ghost_velocity ? "linear" : "mirror"); }},
    {"numerics.rubble_pressure",
     [](const CaseConfig& c) {
       return std::string(c.boundary_model.extrapolate_falling_rubble ? "water" : "dynamic");
     }},
    {"numerics.transport_velocity.enabled", [](const CaseConfig& c) { return flag(c.transport_velocity); }},
    {"numerics.transport_velocity.background_pressure_ratio",
     [](const CaseConfig& c) { return num(c.background_pressure_ratio); }},
    {"numerics.wall_repulsion.enabled", [](const CaseConfig& c) { return flag(c.repulsion.enabled); }},
    {"output.progress_every", [](const CaseConfig& c) { return num(c.progress_every); }},
};

const Fields<FluidBlock> block_fields = {
    {"geometry.fluid[].velocity", [](const FluidBlock& b) { return pair_text(b.velocity); }},
    {"geometry.fluid[].velocity_gradient", [](const FluidBlock& b) { return pair_text(b.velocity_gradient); }},
};

const Fields<WallRegion> wall_fields = {
    {"geometry.walls[].layers", [](const WallRegion& w) { return num(w.layers); }},
    {"geometry.walls[].velocity", [](const WallRegion& w) { return pair_text(w.velocity); }},
    {"geometry.walls[].extend_ends", [](const WallRegion& w) { return flag(w.extend_ends); }},
};

const Fields<GrowthSettings> growth_fields = {
    {"growth.enabled", [](const GrowthSettings& g) { return flag(g.enabled); }},
    {"growth.steps", [](const GrowthSettings& g) { return num(g.steps); }},
    {"growth.seed_points", [](const GrowthSettings& g) { return points(g.seed_points); }},
    {"growth.seed_height", [](const GrowthSettings& g) { return num(g.seed_height); }},
    {"growth.steady_state.check_every", [](const GrowthSettings& g) { return num(g.check_every); }},
    {"growth.steady_state.tolerance", [](const GrowthSettings& g) { return num(g.tolerance); }},
    {"growth.steady_state.margin", [](const GrowthSettings& g) { return num(g.steady_margin); }},
    {"growth.steady_state.required_checks", [](const GrowthSettings& g) { return num(g.required_checks); }},
    {"growth.steady_state.min_steps", [](const GrowthSettings& g) { return num(g.min_steps); }},
    {"growth.steady_state.max_steps", [](const GrowthSettings& g) { return num(g.max_steps); }},
    {"growth.steady_state.spin_up_steps", [](const GrowthSettings& g) { return num(g.spin_up_steps); }},
    {"growth.averaging_steps", [](const GrowthSettings& g) { return num(g.averaging_steps); }},
    {"growth.speed_window",
     [](const GrowthSettings& g) {
       return std::string(g.speed_window == SpeedWindowSpan::whole_interval ? "whole_interval" : "steady");
     }},
    {"growth.extension_rate", [](const GrowthSettings& g) { return num(g.extension_rate); }},
    {"growth.driving_factors",
     [](const GrowthSettings& g) {
       std::string list;
       for (double f : g.driving_factors) list += (list.empty() ? "" : ",") + num(f);
       return list;
     }},
};

const Fields<GrowthRules> growth_rule_fields = {
    {"growth.theta", [](const GrowthRules& g) { return num(g.theta); }},
    {"growth.energy_demand", [](const GrowthRules& g) { return num(g.energy_demand); }},
    {"growth.initial_reserves", [](const GrowthRules& g) { return num(g.initial_reserves); }},
    {"growth.optimal_speed_band", [](const GrowthRules& g) { return band_text(g.optimal_speed_band.first, g.optimal_speed_band.second); }},
    {"growth.neighbour_radius_ratio", [](const GrowthRules& g) { return num(g.neighbour_radius_ratio); }},
    // growth.reserve_radius_ratio has no fixed default (2h / dx): "the growth model's open choices" checks it.
    {"growth.local_speed",
     [](const GrowthRules& g) { return std::string(g.local_speed == LocalSpeed::kernel ? "kernel" : "mean"); }},
    {"growth.local_speed_solids",
     [](const GrowthRules& g) {
       return std::string(g.solid_neighbours == SolidNeighbours::zero ? "zero" : "exclude");
     }},
    {"growth.death",
     [](const GrowthRules& g) { return std::string(g.death == DeathTest::below_zero ? "below_zero" : "at_zero"); }},
    {"growth.reserve_update",
     [](const GrowthRules& g) {
       return std::string(g.reserve_update == ReserveUpdate::after_growth ? "after_growth" : "start_of_step");
     }},
    {"growth.reserve_speed",
     [](const GrowthRules& g) { return std::string(g.reserve_speed == ReserveSpeed::settled ? "settled" : "window_fluid"); }},
    {"growth.conversions_per_coral",
     [](const GrowthRules& g) { return std::string(g.conversions_per_coral == 0 ? "unlimited" : "one"); }},
};

const Fields<CollapseSettings> collapse_fields = {
    {"growth.collapse[].gravity", [](const CollapseSettings& k) { return num(k.gravity); }},
    {"growth.collapse[].density_ratio", [](const CollapseSettings& k) { return num(k.density_ratio); }},
    {"growth.collapse[].fall_speed", [](const CollapseSettings& k) { return num(k.fall_speed); }},
    {"growth.collapse[].load_capacity", [](const CollapseSettings& k) { return num(k.load_capacity); }},
    {"growth.collapse[].live_load_capacity", [](const CollapseSettings& k) { return num(k.live_load_capacity); }},
    {"growth.collapse[].contact_ratio", [](const CollapseSettings& k) { return num(k.contact_ratio); }},
    {"growth.collapse[].pore_water_ratio", [](const CollapseSettings& k) { return num(k.pore_water_ratio); }},
    {"growth.collapse[].max_steps", [](const CollapseSettings& k) { return num(k.max_steps); }},
    {"growth.collapse[].rounds", [](const CollapseSettings& k) { return num(k.rounds); }},
    {"growth.collapse[].recovery_steps", [](const CollapseSettings& k) { return num(k.recovery_steps); }},
    // The bond length is the growth cut-off.
    {"growth.neighbour_radius_ratio", [](const CollapseSettings& k) { return num(k.bond_ratio); }},
};

// The food part of the growth rules (coral/growth.hpp), which the growth loop
// fills from FoodSettings every window.
const Fields<FoodLimit> food_limit_fields = {
    {"food.enabled", [](const FoodLimit& f) { return flag(f.enabled); }},
    {"food.growth_threshold", [](const FoodLimit& f) { return num(f.growth_threshold); }},
};

const Fields<OpenBoundarySettings> open_boundary_fields = {
    {"geometry.inflow.layers", [](const OpenBoundarySettings& b) { return num(b.layers); }},
    {"geometry.outflow.layers", [](const OpenBoundarySettings& b) { return num(b.layers); }},
    {"geometry.outflow.non_reflecting", [](const OpenBoundarySettings& b) { return flag(b.non_reflecting); }},
};

const Fields<Seabed> seabed_fields = {
    {"geometry.seabed.layers", [](const Seabed& s) { return num(s.layers); }},
};

const Fields<FoodSettings> food_fields = {
    {"food.enabled", [](const FoodSettings& f) { return flag(f.enabled); }},
    // food.diffusivity has no fixed default (the fluid's nu): "food.diffusivity defaults" checks it.
    {"food.relaxation_time", [](const FoodSettings& f) { return num(f.relaxation_time); }},
    {"food.uptake_rate", [](const FoodSettings& f) { return num(f.uptake_rate); }},
    {"food.growth_threshold", [](const FoodSettings& f) { return num(f.growth_threshold); }},
};

// The solver's numerics (fluid/solver.hpp), held by CaseConfig and SolverSettings alike.
const Fields<SolverNumerics> numerics_fields = {
    {"numerics.euler_every", [](const SolverNumerics& n) { return num(n.euler_every); }},
    {"numerics.rebalance_above", [](const SolverNumerics& n) { return num(n.rebalance_above); }},
    {"numerics.slab_axis",
     [](const SolverNumerics& n) { return std::string(n.slab_axis == kSlabAxis ? "vertical" : "another axis"); }},
    {"numerics.density_smoothing.coefficient", [](const SolverNumerics& n) { return num(n.smoothing_coefficient); }},
    {"numerics.density_smoothing.period", [](const SolverNumerics& n) { return num(n.smoothing_period); }},
    {"numerics.density_diffusion.coefficient", [](const SolverNumerics& n) { return num(n.density_diffusion); }},
    {"numerics.bulk_viscosity.coefficient", [](const SolverNumerics& n) { return num(n.bulk_viscosity_coefficient); }},
    {"numerics.shifting.coefficient", [](const SolverNumerics& n) { return num(n.shifting_coefficient); }},
    {"numerics.pair_precision",
     [](const SolverNumerics& n) { return std::string(n.mixed_precision_pairs ? "mixed" : "double"); }},
};

// What make_solver_settings gives the solver of the case keys.
const Fields<SolverSettings> solver_fields = {
    {"fluid.density", [](const SolverSettings& s) { return num(s.fluid.reference_density); }},
    {"fluid.body_force", [](const SolverSettings& s) { return pair_text(s.fluid.body_force); }},
    {"numerics.viscous_renormalisation",
     [](const SolverSettings& s) { return flag(s.fluid.renormalise_viscous_operator); }},
    {"numerics.wall_pressure",
     [](const SolverSettings& s) {
       return std::string(s.boundary_model.extrapolate_pressure ? "extrapolated" : "dynamic");
     }},
    {"numerics.wall_velocity",
     [](const SolverSettings& s) { return std::string(s.boundary_model.linear_ghost_velocity ? "linear" : "mirror"); }},
    {"numerics.rubble_pressure",
     [](const SolverSettings& s) {
       return std::string(s.boundary_model.extrapolate_falling_rubble ? "water" : "dynamic");
     }},
    {"numerics.wall_repulsion.enabled", [](const SolverSettings& s) { return flag(s.repulsion.enabled); }},
};

// Keys the config keeps only through what they set: true when the parsed case
// holds what the default d gives.
const std::vector<std::pair<std::string, std::function<bool(const CaseConfig&, double)>>> derived_fields = {
    {"fluid.sound_speed_factor",
     [](const CaseConfig& c, double d) { return c.fluid.sound_speed == d * c.reference_speed; }},
    {"numerics.wall_repulsion.gravity",
     [](const CaseConfig& c, double d) { return c.repulsion.strength == 120.0 * c.spacing * d; }},
    {"numerics.wall_repulsion.cutoff_ratio",
     [](const CaseConfig& c, double d) { return c.repulsion.cutoff == c.spacing * d; }},
};

// Checks every field of the table on s; counts the keys it covered.
template <class S>
void check_fields(const Fields<S>& fields, const S& s, std::set<std::string>& covered) {
  for (const auto& [key, get] : fields) {
    INFO("key " << key);
    const KeySpec& k = schema_key(key);
    REQUIRE(has_default(k));
    CHECK(get(s) == schema_default(k));
    covered.insert(key);
  }
}

// Only the required keys, a wall and a collapse step with nothing but theirs.
std::string minimal_case(bool lists) {
  std::string t =
      "name: minimal\n"
      "particles: {spacing: 0.125}\n"
      "domain: {min: [0, 0], max: [2, 2]}\n"
      "geometry:\n"
      "  fluid: [{min: [0, 0.5], max: [2, 2]}]\n";
  if (lists) t += "  walls: [{side: below, from: [0, 0.5], to: [2, 0.5]}]\ngrowth: {collapse: [{after_step: 1}]}\n";
  return t + "fluid: {viscosity: 1.0e-3, reference_speed: 1}\ntime: {end: 1}\noutput: {every: 0.5}\n";
}
}  // namespace

TEST_CASE("A key left out takes the schema's default, for every key that has one", "[config][defaults]") {
  const CaseConfig c = parse_case(minimal_case(true), "minimal.yaml");
  REQUIRE(c.walls.size() == 1);
  REQUIRE(c.growth.collapses.size() == 1);
  std::set<std::string> covered;
  check_fields(case_fields, c, covered);
  check_fields(block_fields, c.fluid_blocks.at(0), covered);
  check_fields(wall_fields, c.walls.at(0), covered);
  check_fields(growth_fields, c.growth, covered);
  check_fields(growth_rule_fields, c.growth.rules, covered);
  check_fields(collapse_fields, c.growth.collapses.at(0), covered);
  check_fields(food_fields, c.food, covered);
  for (const auto& [key, holds] : derived_fields) {
    INFO("key " << key);
    CHECK(holds(c, YAML::Load(schema_key(key).default_text).as<double>()));
    covered.insert(key);
  }
  std::set<std::string> solver_covered;
  check_fields(numerics_fields, c.numerics, covered);
  check_fields(solver_fields, make_solver_settings(c), solver_covered);
  check_fields(numerics_fields, make_solver_settings(c).numerics, solver_covered);
  // The lists that default to [] are empty when left out.
  const CaseConfig bare = parse_case(minimal_case(false), "minimal.yaml");
  CHECK(bare.walls.empty());
  CHECK(bare.growth.collapses.empty());
  CHECK(bare.food.relaxation_zones.empty());
  covered.insert("geometry.walls");
  covered.insert("growth.collapse");
  CHECK(bare.obstacles.empty());
  covered.insert("geometry.obstacles");
  CHECK(std::string(schema_key("geometry.obstacles").default_text) == "[]");
  covered.insert("food.relaxation_zones");
  CHECK(std::string(schema_key("food.relaxation_zones").default_text) == "[]");
  CHECK(std::string(schema_key("geometry.walls").default_text) == "[]");
  CHECK(std::string(schema_key("growth.collapse").default_text) == "[]");
  // The open boundaries' keys with defaults, on faces given with only their required keys.
  std::string open_text = minimal_case(false);
  const std::string block = "  fluid: [{min: [0, 0.5], max: [2, 2]}]\n";
  REQUIRE(open_text.find(block) != std::string::npos);
  open_text.replace(open_text.find(block), block.size(),
                    "  fluid: [{min: [0.5, 0.5], max: [1.5, 2]}]\n"
                    "  inflow: {side: left, from: [0.5, 0.5], to: [0.5, 2], profile: uniform, speed: 1}\n"
                    "  outflow: {side: right, from: [1.5, 0.5], to: [1.5, 2]}\n");
  const CaseConfig open = parse_case(open_text, "open.yaml");
  REQUIRE(open.inflow.enabled);
  REQUIRE(open.outflow.enabled);
  for (const auto& [key, layers] : {std::pair{"geometry.inflow.layers", open.inflow.layers},
                                    std::pair{"geometry.outflow.layers", open.outflow.layers}}) {
    CHECK(num(layers) == schema_default(schema_key(key)));
    covered.insert(key);
  }
  CHECK(num(OpenBoundarySettings{}.layers) == schema_default(schema_key("geometry.inflow.layers")));
  CHECK(flag(open.outflow.non_reflecting) == schema_key("geometry.outflow.non_reflecting").default_text);
  CHECK(flag(OpenBoundarySettings{}.non_reflecting) == schema_key("geometry.outflow.non_reflecting").default_text);
  covered.insert("geometry.outflow.non_reflecting");
  CHECK(flag(open.inflow.non_reflecting) == schema_key("geometry.inflow.non_reflecting").default_text);
  covered.insert("geometry.inflow.non_reflecting");
  CHECK(num(open.inflow.relaxation_time) == schema_default(schema_key("geometry.inflow.relaxation_time")));
  CHECK(num(OpenBoundarySettings{}.relaxation_time) == schema_default(schema_key("geometry.inflow.relaxation_time")));
  covered.insert("geometry.inflow.relaxation_time");
  // The seabed's layers, on a seabed given with its file alone.
  const CaseConfig bed = load_case(coralsph_test::source_path("tests/data/seabed_tank.yaml"));
  REQUIRE(bed.seabed.enabled);
  CHECK(num(bed.seabed.layers) == schema_default(schema_key("geometry.seabed.layers")));
  CHECK(num(Seabed{}.layers) == schema_default(schema_key("geometry.seabed.layers")));
  covered.insert("geometry.seabed.layers");
  // Every key with a default is covered: a new key needs its row in a table above.
  for (const KeySpec& k : case_schema()) {
    if (!has_default(k)) continue;
    INFO("schema key with a default that no table above checks: " << k.path);
    CHECK(covered.count(k.path) == 1);
  }
}

TEST_CASE("The struct member defaults agree with the schema's defaults", "[config][defaults]") {
  // A default-constructed settings struct, of the config or of a subsystem,
  // must not carry a second, different default: the schema is the one place
  // a default is set, and code that builds a struct by hand (tests, the bench)
  // must get the same model as a case that leaves the key out.
  std::set<std::string> covered, expected;
  auto expect = [&](const auto& fields) {
    for (const auto& field : fields) expected.insert(field.first);
  };
  check_fields(case_fields, CaseConfig{}, covered);
  check_fields(block_fields, FluidBlock{}, covered);
  check_fields(wall_fields, WallRegion{}, covered);
  check_fields(seabed_fields, Seabed{}, covered);
  check_fields(open_boundary_fields, OpenBoundarySettings{}, covered);
  check_fields(growth_fields, GrowthSettings{}, covered);
  check_fields(growth_rule_fields, GrowthRules{}, covered);
  check_fields(collapse_fields, CollapseSettings{}, covered);
  check_fields(food_fields, FoodSettings{}, covered);
  check_fields(food_limit_fields, FoodLimit{}, covered);
  check_fields(growth_fields, CaseConfig{}.growth, covered);
  check_fields(growth_rule_fields, CaseConfig{}.growth.rules, covered);
  check_fields(food_fields, CaseConfig{}.food, covered);
  check_fields(open_boundary_fields, CaseConfig{}.inflow, covered);
  check_fields(seabed_fields, CaseConfig{}.seabed, covered);
  check_fields(solver_fields, SolverSettings{}, covered);
  check_fields(numerics_fields, SolverNumerics{}, covered);
  check_fields(numerics_fields, SolverSettings{}.numerics, covered);
  check_fields(numerics_fields, CaseConfig{}.numerics, covered);
  expect(case_fields);
  expect(block_fields);
  expect(wall_fields);
  expect(seabed_fields);
  expect(open_boundary_fields);
  expect(growth_fields);
  expect(growth_rule_fields);
  expect(collapse_fields);
  expect(food_fields);
  expect(food_limit_fields);
  expect(solver_fields);
  expect(numerics_fields);
  CHECK(covered == expected);
}

TEST_CASE("food.diffusivity defaults to the fluid's kinematic viscosity", "[config][food]") {
  const CaseConfig c = parse_case(minimal_case(false), "minimal.yaml");
  CHECK_FALSE(c.food.enabled);
  CHECK(c.food.diffusivity == c.fluid.dynamic_viscosity / c.fluid.reference_density);
  const CaseConfig given = parse_case(minimal_case(false), "minimal.yaml", {{"food.diffusivity", "2.5e-3"}});
  CHECK(given.food.diffusivity == 2.5e-3);
}

TEST_CASE("Bad food keys and energy demand are refused with the key and the expected value", "[config][food]") {
  const std::string t = minimal_case(false);
  require_error(error_of(t, {{"growth.energy_demand", "0"}}), {"growth.energy_demand", "(0, 100]"});
  require_error(error_of(t, {{"growth.energy_demand", "-1"}}), {"growth.energy_demand"});
  require_error(error_of(t, {{"food.diffusivity", "-1e-3"}}), {"food.diffusivity"});
  require_error(error_of(t, {{"food.uptake_rate", "-1"}}), {"food.uptake_rate"});
  require_error(error_of(t, {{"food.growth_threshold", "1.5"}}), {"food.growth_threshold", "[0, 1]"});
  require_error(error_of(t, {{"food.relaxation_time", "0"}}), {"food.relaxation_time"});
  require_error(error_of(t, {{"food.enabled", "maybe"}}), {"food.enabled"});
  require_error(error_of(t, {{"food.relaxation_zones", "[{min: [0, 0.5], max: [0.2, 0.4]}]"}}),
                {"food.relaxation_zones.0.max", "max > min"});
  require_error(error_of(t, {{"food.relaxation_zones", "[{min: [0, 0.5], max: [3, 1]}]"}}),
                {"food.relaxation_zones.0.min", "inside the domain"});
  require_error(error_of(t, {{"food.relaxation_zones", "[{min: [0, 0.5]}]"}}), {"food.relaxation_zones.0", "max"});
  CHECK(error_of(t, {{"food.relaxation_zones", "[{min: [0, 0.5], max: [0.2, 2]}]"}, {"food.enabled", "true"}}) == "");
}
