// The memory guard: the particle estimate is the built count, exactly, and a
// case too large for the machine is refused before anything is allocated.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>

#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/coral/growth_loop.hpp"
#include "coralsph/setup/memory_estimate.hpp"
#include "coralsph/app/run.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

using namespace coralsph;
namespace fs = std::filesystem;

namespace {
void require_exact_estimate(const std::string& file, const std::vector<Override>& overrides = {}) {
  const CaseConfig c = load_case(coralsph_test::source_path(file), overrides);
  ParticleSet p = build_particles(c);
  if (c.growth.enabled) place_colony_seeds(p, c);
  INFO(file << " at dx = " << c.spacing);
  REQUIRE(estimate_particle_count(c) == p.size());
}
}  // namespace

TEST_CASE("the particle estimate equals the built count of every shipped case", "[memory]") {
  for (const char* folder : {"cases", "tests/data"})
    for (const auto& e : fs::directory_iterator(coralsph_test::source_path(folder)))
      // The 3D cases: tests/solver_3d/test_cases_3d.cpp.
      if (e.path().extension() == ".yaml" && declared_dimensions(e.path().string(), {}) == kDimension)
        require_exact_estimate(fs::relative(e.path(), CORALSPH_SOURCE_DIR).string());
}

TEST_CASE("the particle estimate is exact at other spacings too", "[memory]") {
  // Spacings that do not divide the regions, and walls with extended ends.
  for (const char* dx : {"2e-5", "3.3e-5", "1e-4", "7.7e-5"})
    require_exact_estimate("cases/poiseuille.yaml", {{"particles.spacing", dx}});
  for (const char* dx : {"0.004545", "0.007", "0.0333"})
    require_exact_estimate("cases/cavity_re100.yaml", {{"particles.spacing", dx}});
  require_exact_estimate("cases/couette.yaml", {{"particles.spacing", "3e-5"}});
  require_exact_estimate("cases/coral_quick.yaml", {{"particles.spacing", "0.03"}});
}

TEST_CASE("the memory estimate of a 1e9-particle case comes at once", "[memory]") {
  const auto t0 = std::chrono::steady_clock::now();
  const CaseConfig c = load_case(coralsph_test::source_path("cases/coral_B.yaml"), {{"particles.spacing", "1.5e-4"}});
  const MemoryEstimate e = estimate_memory(c);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // 40 000 x 30 000 fluid + 2 walls x 3 layers x 40 000 (the 6 m x 4.5 m channel).
  REQUIRE(e.particles == 40000ull * 30000 + 6 * 40000ull);
  REQUIRE(e.bytes >= kBytesPerParticle * 1.2e9);
  REQUIRE(seconds < 1.0);
  const std::string why = memory_refusal(c, e, 16e9);
  REQUIRE_THAT(why, Catch::Contains("--ignore-memory-limit") && Catch::Contains("1200240000 particles") &&
                        Catch::Contains("14.9 GiB available"));
  REQUIRE(memory_refusal(c, e, 2.0 * e.bytes).empty());
  // A run's root builds the whole set; each of the others holds a slab and its halo (2 / 3 of the set at most).
  CHECK(run_memory_bytes(e, 3) == Approx(e.bytes * (1.0 + 2.0 * 2.0 / 3.0)));
  CHECK(run_memory_bytes(e, 64) == Approx(e.bytes * (1.0 + 63.0 * 2.0 / 64.0)));
  const std::string shared = memory_refusal(c, e, 2.0 * e.bytes, 3);
  CHECK(shared.find("in the root of the 3 processes on this machine") != std::string::npos);
  CHECK(memory_refusal(c, e, 2.4 * e.bytes, 3).empty());
}

TEST_CASE("a run too large for the memory is refused with exit code 2 before any output", "[memory]") {
  const fs::path dir = coralsph_test::fresh_dir("memory_refused");
  fs::remove_all(dir);
  RunOptions o;
  o.case_path = coralsph_test::source_path("cases/coral_B.yaml");
  o.overrides = {{"particles.spacing", "1.5e-4"}};  // 1.2e9 particles, about 0.7 TB
  o.output_dir = dir.string();
  o.quiet = true;
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(run_case(o) == exit_bad_input);
  REQUIRE(check_case(o) == exit_bad_input);
  REQUIRE(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 1.0);
  REQUIRE_FALSE(fs::exists(dir));
}

TEST_CASE("MemAvailable is read from /proc/meminfo's text", "[memory]") {
  REQUIRE(meminfo_available_bytes("MemTotal:       24683548 kB\nMemFree:        23430860 kB\n"
                                  "MemAvailable:   23792736 kB\nBuffers: 1 kB\n") == 23792736.0 * 1024);
  REQUIRE(meminfo_available_bytes("MemTotal: 1 kB\n") < 0);
  REQUIRE(meminfo_available_bytes("") < 0);
  REQUIRE(available_memory_bytes() > 0);
  REQUIRE(bytes_text(512.0 * 1024 * 1024) == "512 MiB");
  REQUIRE(bytes_text(3.5 * 1024 * 1024 * 1024) == "3.5 GiB");
}
