// The layers above the solver in 3D (coralsph_core_3d): every shipped case
// that declares dimensions: 3 is counted exactly before it is built (the
// memory guard's estimate), passes the geometry check with every particle in
// a region, and places its seeds; a 3D wall on each face of a box. The 2D
// cases are the 2D tests' (tests/unit/test_memory.cpp, test_geometry_check.cpp).
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "coralsph/config/case_config.hpp"
#include "coralsph/setup/geometry_check.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/setup/solver_setup.hpp"

using namespace coralsph;
namespace fs = std::filesystem;

namespace {
std::vector<std::string> cases_3d() {
  std::vector<std::string> out;
  for (const char* folder : {"cases", "tests/data"})
    for (const auto& e : fs::directory_iterator(std::string(CORALSPH_SOURCE_DIR) + "/" + folder))
      if (e.path().extension() == ".yaml" && declared_dimensions(e.path().string(), {}) == 3)
        out.push_back(e.path().string());
  return out;
}
}  // namespace

TEST_CASE("Every 3D case is counted exactly, passes the geometry check and places its seeds", "[case3d]") {
  const std::vector<std::string> files = cases_3d();
  REQUIRE(files.size() >= 3);  // coral_quick_3d, couette_3d, coral_tiny_3d
  for (const std::string& f : files) {
    INFO(f);
    const CaseConfig c = load_case(f);
    REQUIRE(c.dimensions == 3);
    std::vector<ParticleRegion> regions;
    ParticleSet p = build_particles(c, regions);
    CHECK(estimate_particle_count(c) == p.size());
    std::size_t covered = 0;
    for (const ParticleRegion& r : regions) covered += r.end - r.first;
    CHECK(covered == p.size());
    CHECK_NOTHROW(check_geometry(c, p, regions));
    if (c.growth.enabled) {
      place_colony_seeds(p, c);
      std::size_t coral = 0;
      for (std::size_t i = 0; i < p.size(); ++i) coral += is_coral(p.kind[i]) ? 1 : 0;
      CHECK(coral >= 2);  // the seed and the fluid straight above it
    }
  }
}

TEST_CASE("A 3D box closed by walls on all six faces holds its fluid and its wall faces", "[case3d]") {
  std::string yaml = R"(name: box
dimensions: 3
particles: {spacing: 0.1}
domain: {min: [-0.3, -0.3, -0.3], max: [1.3, 1.3, 1.3]}
geometry:
  fluid: [{min: [0, 0, 0], max: [1, 1, 1]}]
  walls:
    - {side: below, from: [0, 0, 0], to: [1, 1, 0], extend_ends: true}
    - {side: above, from: [0, 0, 1], to: [1, 1, 1], extend_ends: true, velocity: [0.1, 0, 0]}
    - {side: left, from: [0, 0, 0], to: [0, 1, 1]}
    - {side: right, from: [1, 0, 0], to: [1, 1, 1]}
    - {side: front, from: [0, 0, 0], to: [1, 0, 1]}
    - {side: back, from: [0, 1, 0], to: [1, 1, 1]}
fluid: {viscosity: 1, reference_speed: 0.1}
time: {end: 1}
output: {every: 1}
)";
  const CaseConfig c = parse_case(yaml, "box.yaml");
  std::vector<ParticleRegion> regions;
  const ParticleSet p = build_particles(c, regions);
  // 10^3 fluid; the floor and the lid 16 x 16 x 3 each (extended by 3 layers), the sides 10 x 10 x 3 each.
  CHECK(p.size() == 1000 + 2 * 16 * 16 * 3 + 4 * 10 * 10 * 3);
  CHECK(estimate_particle_count(c) == p.size());
  CHECK_NOTHROW(check_geometry(c, p, regions));
  // A front wall's first layer lies half a spacing in front of its face, at y = -0.05.
  const ParticleRegion& front = regions[5];
  REQUIRE(front.key == "geometry.walls.4");
  CHECK(p.position[front.first][1] == Approx(-0.05));
  CHECK(p.wall_face[front.first][1] == Approx(0.05));
}
