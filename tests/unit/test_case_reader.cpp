// The case reader's strict input rules: duplicate keys, null values, the CSV
// tables (format, size, speed), the step-count limit, the output intervals
// and --set of a whole list item.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "coralsph/config/case_config.hpp"
#include "test_helpers.hpp"

using namespace coralsph;
using Catch::Matchers::Contains;

namespace {

std::string couette() { return coralsph_test::file_text(coralsph_test::source_path("cases/couette.yaml")); }

// The text with the first `from` replaced by `to` (REQUIREd to be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

// The error of a case text read as `file` ("" when accepted).
std::string error_of(const std::string& text, const std::vector<Override>& overrides = {},
                     const std::string& file = "case.yaml") {
  try {
    parse_case(text, file, overrides);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

// The seabed tank with its seabed read from `csv_path` (absolute).
std::string tank_with_seabed(const std::string& csv_path) {
  const std::string tank = coralsph_test::file_text(coralsph_test::source_path("tests/data/seabed_tank.yaml"));
  return replaced(tank, "file: seabed_mound.csv", "file: " + csv_path);
}

// The error of the seabed tank over a seabed file holding `csv` ("" when accepted).
std::string seabed_csv_error(const std::string& csv) {
  const std::filesystem::path dir = coralsph_test::fresh_dir("csv");
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bed.csv").string();
  {
    std::ofstream out(path, std::ios::binary);
    out << csv;
  }
  const std::string e = error_of(tank_with_seabed(path));
  std::filesystem::remove_all(dir);
  return e;
}

}  // namespace

TEST_CASE("A key given twice in one section is refused at its second line", "[config][strict]") {
  const std::string text = replaced(couette(), "time:\n", "time:\n  end: 9.0\n");
  const std::string e = error_of(text);
  INFO(e);
  CHECK_THAT(e, Contains("case.yaml:") && Contains("time.end") && Contains("appears twice"));
  // The line is the second key's, the first's is named.
  const auto line_of = [&](const std::string& what) {
    return std::count(text.begin(), text.begin() + static_cast<long>(text.find(what)), '\n') + 1;
  };
  const long first = static_cast<long>(line_of("\n  end:")) + 1;
  CHECK_THAT(e, Contains("case.yaml:" + std::to_string(first + 1) + ":") &&
                    Contains("first at line " + std::to_string(first)));
  // In a flow mapping and in a list item as well.
  CHECK_THAT(error_of(couette() + "food: {enabled: false, enabled: true}\n"),
             Contains("food.enabled") && Contains("appears twice"));
  // And in a --set value.
  CHECK_THAT(error_of(couette(), {{"food", "{enabled: false, enabled: true}"}}),
             Contains("food.enabled (from --set)") && Contains("appears twice"));
}

TEST_CASE("A key given without a value is refused, naming the default", "[config][strict]") {
  CHECK_THAT(error_of(couette() + "food:\n  enabled: ~\n"),
             Contains("food.enabled") && Contains("a value is required; omit the key for the default false"));
  CHECK_THAT(error_of(couette() + "food:\n"), Contains("food") && Contains("a value is required"));
  CHECK_THAT(error_of(couette(), {{"food.enabled", ""}}),
             Contains("food.enabled (from --set)") && Contains("a value is required"));
  CHECK_THAT(error_of(couette(), {{"time.end", "~"}}), Contains("time.end") && Contains("a value is required"));
}

TEST_CASE("The CSV tables are strict: header, two decimal columns, a regular file", "[config][strict][csv]") {
  CHECK(seabed_csv_error("x,z\n0,0.03\n0.3,0.03\n") == "");
  CHECK(seabed_csv_error("x, z\r\n0, 0.03\r\n\r\n0.3 ,3e-2\r\n") == "");
  // Each defect with its line and column.
  CHECK_THAT(seabed_csv_error("x,z\n0,0.03\n0.3,0.0m\n"), Contains("bed.csv:3:5:") && Contains("'0.0m'"));
  CHECK_THAT(seabed_csv_error("x,z\n0,0x1p-5\n0.3,0.03\n"), Contains("bed.csv:2:3:") && Contains("'0x1p-5'"));
  CHECK_THAT(seabed_csv_error("x,z\n0,nan\n0.3,0.03\n"), Contains("bed.csv:2:3:") && Contains("'nan'"));
  CHECK_THAT(seabed_csv_error("x,z\n0,inf\n0.3,0.03\n"), Contains("bed.csv:2:3:") && Contains("'inf'"));
  CHECK_THAT(seabed_csv_error("x,z\n0,0.03,1\n0.3,0.03\n"), Contains("bed.csv:2:8:") && Contains("got 3"));
  CHECK_THAT(seabed_csv_error("x,z\n0,0.03\n0.3\n"), Contains("bed.csv:3:") && Contains("got 1"));
  CHECK_THAT(seabed_csv_error("0,0.03\n0.1,0.03\n0.3,0.03\n"), Contains("bed.csv:1:1:") && Contains("header line"));
  CHECK_THAT(seabed_csv_error(""), Contains("geometry.seabed.file") && Contains("empty"));
  CHECK_THAT(seabed_csv_error("x,z\n0,1e999\n0.3,0.03\n"), Contains("bed.csv:2:3:") && Contains("out of range"));
  // Not a regular file: refused at once, not read (a device would be read forever).
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_THAT(error_of(tank_with_seabed("/dev/zero")), Contains("geometry.seabed.file") && Contains("regular file"));
  CHECK_THAT(error_of(tank_with_seabed(std::filesystem::temp_directory_path().string())),
             Contains("regular file"));
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 1.0);
}

TEST_CASE("A seabed of 100 000 points is read and checked in linear time", "[config][strict][csv]") {
  const std::filesystem::path dir = coralsph_test::fresh_dir("bigbed");
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bed.csv").string();
  {
    std::ofstream out(path);
    out << "x,z\n";
    out.precision(17);
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
      const double x = 0.3 * i / (n - 1);
      out << x << "," << 0.03 + 0.01 * std::sin(60.0 * x) << "\n";
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = error_of(tank_with_seabed(path));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::filesystem::remove_all(dir);
  INFO(e << " in " << seconds << " s");
  CHECK(e == "");
  // Measured: about 0.1 s; the all-pairs crossing test took a minute.
  CHECK(seconds < 5.0);
}

TEST_CASE("A key that drives the time step so low that the run needs over 1e12 steps is refused",
          "[config][strict]") {
  const std::string file = coralsph_test::source_path("cases/coral_food.yaml");
  const std::string food = coralsph_test::file_text(file);
  CHECK(error_of(food, {}, file) == "");
  // A growth run: time.end is a cap, its flow phases set the time it needs.
  for (const char* d : {"1e30", "1e300"})
    CHECK_THAT(error_of(food, {{"food.diffusivity", d}}, file),
               Contains("food.diffusivity (from --set)") && Contains("the diffusive limit") &&
                   Contains("above the limit of 1e+12 steps"));
  // A flow run: time.end.
  CHECK_THAT(error_of(couette(), {{"fluid.viscosity", "1e30"}}),
             Contains("fluid.viscosity (from --set)") && Contains("to reach time.end"));
  CHECK_THAT(error_of(couette(), {{"time.fixed_dt", "1e-20"}}), Contains("time.fixed_dt (from --set)"));
  CHECK_THAT(error_of(couette(), {{"time.end", "1e12"}}), Contains("time.end (from --set)") && Contains("the viscous limit") &&
                 Contains("a shorter run or a coarser particles.spacing"));
  CHECK_THAT(error_of(couette(), {{"fluid.sound_speed", "1e12"}}), Contains("fluid.sound_speed (from --set)") &&
                                                                       Contains("the acoustic limit"));
}

TEST_CASE("Output intervals are checked against the run", "[config][strict]") {
  const std::string cyl = coralsph_test::file_text(coralsph_test::source_path("cases/cylinder_re20.yaml"));
  const std::string file = coralsph_test::source_path("cases/cylinder_re20.yaml");
  CHECK_THAT(error_of(cyl, {{"output.forces_every", "1e10"}}, file),
             Contains("output.forces_every (from --set)") && Contains("expected at most time.end"));
  CHECK_THAT(error_of(couette(), {{"output.energy_every", "1e10"}}),
             Contains("output.energy_every (from --set)") && Contains("expected at most time.end"));
  CHECK_THAT(error_of(couette(), {{"output.every", "1e-30"}}), Contains("output.every (from --set)") &&
                                                                     Contains("above the limit of 1e+12 steps"));
}

TEST_CASE("A whole list item is replaced by --set, validated like the file", "[config][strict]") {
  const CaseConfig c =
      parse_case(couette(), "case.yaml", {{"geometry.walls.0", "{side: below, from: [0, 0], to: [1e-3, 0]}"}});
  REQUIRE(!c.walls.empty());
  CHECK(c.walls[0].side == WallSide::below);
  CHECK(c.walls[0].to[0] == 1e-3);
  CHECK_THAT(error_of(couette(), {{"geometry.walls.0", "{side: below, from: [0, 0], too: [1, 0]}"}}),
             Contains("geometry.walls.0.too (from --set)") && Contains("unknown key"));
  CHECK_THAT(error_of(couette(), {{"geometry.walls.9", "{side: below, from: [0, 0], to: [1, 0]}"}}),
             Contains("list index 9 does not exist"));
}

TEST_CASE("Layers that leave the domain at a coarser spacing name the domain that holds them", "[config][strict]") {
  // Layers are counts of particles: at twice the spacing they are twice as
  // thick, and a domain given in metres must make room for them.
  const std::string file = coralsph_test::source_path("cases/cylinder_re20.yaml");
  const std::string cyl = coralsph_test::file_text(file);
  CHECK_THAT(error_of(cyl, {{"particles.spacing", "0.01"}}, file),
             Contains("geometry.walls.0") && Contains("need a domain of at least [-0.04, -0.04]-[2.24, 0.45]"));
  CHECK(error_of(cyl, {{"particles.spacing", "0.01"}, {"domain.min", "[-0.04, -0.04]"}, {"domain.max", "[2.24, 0.45]"}},
                 file) == "");
}

TEST_CASE("Fluid blocks that share area are refused before any particle is built", "[config][strict]") {
  // Two copies of one block would fill each lattice site twice.
  const std::string one = couette();
  const auto at = one.find("  fluid:\n");
  REQUIRE(at != std::string::npos);
  const auto item = one.find("    - ", at);
  const std::string block = one.substr(item, one.find('\n', item) - item);
  const std::string twice = replaced(one, block, block + "\n" + block);
  const std::string e = error_of(twice);
  CHECK_THAT(e, Contains("geometry.fluid.1") && Contains("overlaps geometry.fluid.0"));
}

TEST_CASE("A case name must make one output path component", "[config][strict]") {
  CHECK_THAT(error_of(couette(), {{"name", std::string(300, 'a')}}), Contains("name") && Contains("1 to 200 characters"));
  CHECK_THAT(error_of(couette(), {{"name", "\"a/b\""}}), Contains("without '/'"));
  CHECK_THAT(error_of(couette(), {{"name", "\"\""}}), Contains("name") && Contains("non-empty"));
  CHECK(error_of(couette(), {{"name", "couette_fine"}}).empty());
}
