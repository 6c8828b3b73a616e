// The geometry check on the built particles (setup/geometry_check.hpp), the
// index limits (setup/memory_estimate.hpp), whole table rows
// (output/output_dir.hpp) and the resume command (app/run.hpp).
#include <catch2/catch.hpp>

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "coralsph/app/run.hpp"
#include "coralsph/output/output_dir.hpp"
#include "coralsph/output/snapshots.hpp"
#include "coralsph/setup/geometry_check.hpp"
#include "coralsph/setup/memory_estimate.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "test_helpers.hpp"

using namespace coralsph;
namespace fs = std::filesystem;
using coralsph_test::source_path;

namespace {

// The geometry check's refusal of a case file with overrides ("" when it passes).
std::string geometry_error(const std::string& case_file, const std::vector<Override>& overrides) {
  const CaseConfig c = load_case(source_path(case_file), overrides);
  std::vector<ParticleRegion> regions;
  const ParticleSet p = build_particles(c, regions);
  try {
    check_geometry(c, p, regions);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("Every shipped case and test case passes the geometry check", "[geometry]") {
  std::vector<fs::path> files;
  for (const char* folder : {"cases", "tests/data"})
    for (const auto& e : fs::directory_iterator(source_path(folder)))
      // The 3D cases: tests/solver_3d/test_cases_3d.cpp.
      if (e.path().extension() == ".yaml" && declared_dimensions(e.path().string(), {}) == kDimension)
        files.push_back(e.path());
  REQUIRE(files.size() >= 10);
  for (const fs::path& f : files) {
    INFO(f.string());
    const CaseConfig c = load_case(f.string());
    if (estimate_particle_count(c) > 2000000) continue;  // the large cavities: too slow for a unit test
    std::vector<ParticleRegion> regions;
    const ParticleSet p = build_particles(c, regions);
    // Every particle has a region.
    std::size_t covered = 0;
    for (const ParticleRegion& r : regions) covered += r.end - r.first;
    CHECK(covered == p.size());
    CHECK_NOTHROW(check_geometry(c, p, regions));
  }
}

TEST_CASE("The regions name every part of the build in build order", "[geometry]") {
  const CaseConfig c = load_case(source_path("cases/cylinder_re20.yaml"));
  std::vector<ParticleRegion> regions;
  const ParticleSet p = build_particles(c, regions);
  std::vector<std::string> keys;
  for (const ParticleRegion& r : regions) keys.push_back(r.key);
  CHECK(keys == std::vector<std::string>{"geometry.fluid.0", "geometry.walls.0", "geometry.walls.1",
                                         "geometry.obstacles.0 (cylinder)", "geometry.inflow", "geometry.outflow"});
  CHECK(regions.back().end == p.size());
  CHECK(p.kind[regions[4].first] == Kind::inflow_buffer);
  CHECK(p.kind[regions[5].first] == Kind::outflow_buffer);
}

TEST_CASE("Two coincident obstacles are refused, naming both", "[geometry]") {
  const std::string e = geometry_error(
      "cases/cylinder_re20.yaml",
      {{"geometry.obstacles", "[{name: a, shape: circle, centre: [0.2, 0.2], diameter: 0.1}, "
                              "{name: b, shape: circle, centre: [0.2, 0.2], diameter: 0.1}]"}});
  INFO(e);
  CHECK(contains(e, "cylinder_re20.yaml: geometry.obstacles.1 (b): overlaps geometry.obstacles.0 (a)"));
}

TEST_CASE("Two obstacles closer than the kernel support are refused", "[geometry]") {
  // 0.1 m apart at the centres: a gap of one spacing between the surfaces.
  const std::string e = geometry_error(
      "cases/cylinder_re20.yaml",
      {{"geometry.obstacles", "[{name: a, shape: circle, centre: [0.2, 0.2], diameter: 0.1}, "
                              "{name: b, shape: circle, centre: [0.305, 0.2], diameter: 0.1}]"}});
  INFO(e);
  CHECK(contains(e, "geometry.obstacles.1 (b): lies within the kernel support"));
  CHECK(contains(e, "of geometry.obstacles.0 (a)"));
}

TEST_CASE("An obstacle in a buffer zone is refused", "[geometry]") {
  const std::string e = geometry_error("cases/cylinder_re20.yaml", {{"geometry.obstacles.0.centre", "[0.03, 0.2]"}});
  INFO(e);
  CHECK(contains(e, "geometry.inflow"));
  CHECK(contains(e, "geometry.obstacles.0 (cylinder)"));
}

TEST_CASE("An outflow zone on the inflow's side is refused", "[geometry]") {
  const std::string e = geometry_error("cases/cylinder_re20.yaml", {{"geometry.outflow.side", "left"},
                                                                    {"geometry.outflow.from", "[0.0, 0.0]"},
                                                                    {"geometry.outflow.to", "[0.0, 0.41]"}});
  INFO(e);
  CHECK(contains(e, "geometry.outflow: overlaps geometry.inflow"));
}

TEST_CASE("An inflow segment reaching into a wall is refused", "[geometry]") {
  const std::string e = geometry_error("cases/cylinder_re20.yaml", {{"geometry.inflow.from", "[0.0, -0.01]"}});
  INFO(e);
  CHECK(contains(e, "geometry.inflow: overlaps geometry.walls.0"));
}

TEST_CASE("An inflow that carries no fluid in is refused, naming the key", "[geometry]") {
  std::string e = geometry_error("cases/cylinder_re20.yaml", {{"geometry.inflow.speed", "0"}});
  INFO(e);
  CHECK(contains(e, "cylinder_re20.yaml: geometry.inflow.speed: the inflow carries no fluid into the domain"));
  // The log law's speed is 0 below the roughness length: z0 above the segment's 2.5 m.
  e = geometry_error("cases/coral_current.yaml", {{"geometry.inflow.roughness_length", "3.0"}});
  CHECK(contains(e, "coral_current.yaml: geometry.inflow.roughness_length: the roughness length 3 m is not below"));
  e = geometry_error("cases/coral_current.yaml", {{"geometry.inflow.roughness_length", "2.5"}});
  CHECK(contains(e, "geometry.inflow.roughness_length"));
}

TEST_CASE("A seabed spike through the moving top and a seabed into a buffer are refused", "[geometry]") {
  const fs::path dir = coralsph_test::fresh_dir("geometry_seabed");
  fs::create_directories(dir);
  {
    std::ofstream spike(dir / "spike.csv");
    spike << "x,z\n-0.15,0.0\n1.5,0.0\n1.9,2.55\n2.1,2.55\n2.5,0.0\n4.15,0.0\n";
    std::ofstream step(dir / "step.csv");  // rises into the inflow's buffer at its left end
    step << "x,z\n-0.15,0.3\n0.1,0.3\n0.2,0.0\n4.15,0.0\n";
  }
  std::string e = geometry_error("cases/coral_current.yaml", {{"geometry.seabed.file", (dir / "spike.csv").string()}});
  INFO(e);
  CHECK(contains(e, "geometry.walls.0"));
  CHECK(contains(e, "geometry.seabed"));
  e = geometry_error("cases/coral_current.yaml", {{"geometry.seabed.file", (dir / "step.csv").string()}});
  CHECK(contains(e, "overlaps geometry.seabed"));
  fs::remove_all(dir);
}

TEST_CASE("Fluid with nothing on one side (a free surface) is refused, jittered fluid is not", "[geometry]") {
  std::string e = geometry_error("cases/cavity_re100.yaml", {{"geometry.walls", "[]"}});
  INFO(e);
  CHECK(contains(e, "cavity_re100.yaml: geometry.fluid.0: "));
  CHECK(contains(e, "a free surface"));
  e = geometry_error("cases/coral_quick.yaml", {{"domain.periodic", "[false, false]"}});
  CHECK(contains(e, "geometry.fluid.0: "));
  CHECK(contains(e, "on its -x side: a free surface"));
  for (const char* c : {"cases/cylinder_re20.yaml", "cases/coral_quick.yaml", "cases/cavity_re100.yaml"}) {
    INFO(c);
    CHECK(geometry_error(c, {{"particles.jitter", "0.25"}}).empty());
  }
}

TEST_CASE("find_geometry_issues on a hand-built set: overlap, clearance and periodic images", "[geometry]") {
  ParticleSet p;
  const double dx = 0.01;
  p.push_back(Vec(0.005, 0.5), Vec::Zero(), 1000, 0.1, Kind::wall);   // region 0: a body at the left end
  p.push_back(Vec(0.995, 0.5), Vec::Zero(), 1000, 0.1, Kind::wall);   // region 1: a body at the right end
  p.push_back(Vec(0.5, 0.5), Vec::Zero(), 1000, 0.1, Kind::fluid);    // region 2: fluid
  p.push_back(Vec(0.503, 0.5), Vec::Zero(), 1000, 0.1, Kind::fluid);  // region 2: 0.3 dx from the one before
  std::vector<ParticleRegion> regions = {{"body a", RegionRole::body, 0, 1},
                                         {"body b", RegionRole::body, 1, 2},
                                         {"water", RegionRole::fluid, 2, 4}};
  Domain d;
  d.min = Vec(0, 0);
  d.max = Vec(1, 1);
  GeometryCheckSettings s;
  s.spacing = dx;
  s.clearance = 2.6 * dx;
  // Four particles have free surfaces everywhere: those issues aside.
  auto found = [&]() {
    std::vector<GeometryIssue> kept;
    for (const GeometryIssue& i : find_geometry_issues(p, regions, d, s))
      if (!contains(i.message, "a free surface")) kept.push_back(i);
    return kept;
  };
  std::vector<GeometryIssue> issues = found();
  REQUIRE(issues.size() == 1);  // not periodic: the bodies are 0.99 m apart
  CHECK(issues[0].key == "water");
  CHECK(contains(issues[0].message, "its particles overlap each other"));
  d.periodic[0] = true;  // now 0.01 m apart across the boundary
  issues = found();
  REQUIRE(issues.size() == 2);
  CHECK(issues[1].key == "body b");
  CHECK(contains(issues[1].message, "within the kernel support"));
  CHECK(contains(issues[1].message, "of body a"));
}

TEST_CASE("Particle counts beyond the 32-bit index are refused, whatever the memory", "[geometry][memory]") {
  const CaseConfig c = load_case(source_path("cases/coral_B.yaml"));
  MemoryEstimate e = estimate_memory(c);
  CHECK(index_limit_refusal(c, e).empty());
  e.particles = kMaxParticles + 1;
  CHECK(contains(index_limit_refusal(c, e), "coral_B.yaml: particles.spacing: the case would have 4294967295 particles"));
  e = estimate_memory(load_case(source_path("cases/coral_B.yaml"), {{"particles.spacing", "6e-5"}}));
  CHECK(e.particles > kMaxParticles);
  e = estimate_memory(c);
  e.cells = kMaxGridCells + 1;
  CHECK(contains(index_limit_refusal(c, e), ": domain: the neighbour grid"));
}

TEST_CASE("A table row is written whole or not at all", "[io][tables]") {
  const fs::path dir = coralsph_test::fresh_dir("table_rows");
  fs::create_directories(dir);
  const std::string path = (dir / "forces.csv").string();
  std::ofstream out = open_csv_table(path, false, "time,Fx");
  append_table_rows(out, path, "0,1\n");
  const auto before = fs::file_size(path);
  // A file size limit just above the table: the next row's write fails part way (EFBIG, as a full disk).
  const auto previous_signal = std::signal(SIGXFSZ, SIG_IGN);
  rlimit saved{};
  REQUIRE(getrlimit(RLIMIT_FSIZE, &saved) == 0);
  rlimit small = saved;
  small.rlim_cur = before + 5;
  REQUIRE(setrlimit(RLIMIT_FSIZE, &small) == 0);
  bool threw = false;
  try {
    append_table_rows(out, path, "0.5,123456789.123456789\n");
  } catch (const IoError&) {
    threw = true;
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous_signal);
  CHECK(threw);
  CHECK(fs::file_size(path) == before);
  CHECK(coralsph_test::file_text(path) == "time,Fx\n0,1\n");
  fs::remove_all(dir);
}

TEST_CASE("The resume command carries the overrides and the threads, quoted for the shell", "[restart]") {
  RunOptions o;
  o.case_path = "cases/my case.yaml";
  o.overrides = {{"time.end", "0.2"}, {"geometry.walls.1.velocity", "[1e-5, 0]"}, {"name", "it's"}};
  o.threads = 3;
  CHECK(resume_command(o, "out/run") ==
        "coralsph 'cases/my case.yaml' --output out/run --set time.end=0.2 --set 'geometry.walls.1.velocity=[1e-5, "
        "0]' --set 'name=it'\\''s' --threads 3 --restart latest");
}

TEST_CASE("A step clipped to time.end leaves the longer run's path only between output times", "[restart]") {
  CHECK_FALSE(end_step_leaves_path(0.15, 0.2));
  CHECK_FALSE(end_step_leaves_path(0.15, 0.15));
  CHECK_FALSE(end_step_leaves_path(0.15000000000000002, 0.15));  // the same output time, summed
  CHECK(end_step_leaves_path(0.15, 0.13));
}
