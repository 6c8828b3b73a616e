#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "coralsph/boundaries.hpp"
#include "coralsph/config.hpp"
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
  CHECK(c.sound_speed == 1.25e-3);
  const ParticleSet p = build_particles(c);
  std::size_t fluid = 0, wall = 0;
  for (Kind k : p.kind) (k == Kind::fluid ? fluid : wall)++;
  CHECK(fluid == 20 * 20);
  CHECK(wall == 2 * 3 * 20);
  // Resolution follows the spacing alone.
  const CaseConfig fine = load_case(coralsph_test::source_path("cases/poiseuille.yaml"),
                                    {{"particles.spacing", "2e-5"}});
  const ParticleSet q = build_particles(fine);
  CHECK(q.size() == 50 * 50 + 2 * 3 * 50);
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
  SECTION("a wall face that is not axis-aligned") {
    require_error(error_of(edited("to: [0.001, 0.0]", "to: [0.001, 0.0001]")), {"geometry.walls.0.to"});
  }
  SECTION("the transport velocity without the extrapolated wall pressure") {
    require_error(error_of(couette_text(), {{"numerics.transport_velocity.enabled", "true"}}),
                  {"numerics.transport_velocity.enabled", "numerics.wall_pressure: extrapolated"});
    require_error(error_of(couette_text(), {{"numerics.wall_pressure", "ghost"}}),
                  {"numerics.wall_pressure", "dynamic|extrapolated", "ghost"});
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
    CHECK(c.growth.reserve_radius_ratio == 2.6);
    CHECK(c.growth.local_speed == LocalSpeed::kernel);
    CHECK(c.growth.solid_neighbours == SolidNeighbours::zero);
    CHECK(c.growth.death == DeathTest::below_zero);
    CHECK(c.growth.reserve_update == ReserveUpdate::after_growth);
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
  CHECK(c.shifting_coefficient == 0.0);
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
