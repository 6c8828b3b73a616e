// The warning when the fluid outruns fluid.reference_speed, the speed the
// sound speed was set for (Mach 1 / sound_speed_factor).
#include "coralsph/app/run.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

using namespace coralsph;

TEST_CASE("A run whose fluid outruns fluid.reference_speed says so in run.log, once", "[run][mach]") {
  namespace fs = std::filesystem;
  const std::string poiseuille = "cases/poiseuille.yaml";
  auto warnings = [](const fs::path& dir) {
    const std::string log = coralsph_test::file_text(dir / "run.log");
    std::size_t n = 0;
    for (std::size_t at = log.find("WARNING: flow at"); at != std::string::npos; at = log.find("WARNING: flow at", at + 1))
      ++n;
    return std::make_pair(n, log);
  };
  // The centreline speed reaches 1.05e-5 m/s by t = 0.3 s: past a reference speed of 3e-6 m/s.
  const fs::path fast = coralsph_test::fresh_dir("mach_fast");
  REQUIRE(coralsph_test::run_quietly(poiseuille, fast,
                                     {{"fluid.reference_speed", "3e-6"}, {"fluid.sound_speed", "1.25e-4"},
                                      {"time.end", "0.3"}}) == exit_ok);
  const auto [n, log] = warnings(fast);
  CHECK(n == 1);
  CHECK(log.find("fluid.reference_speed 3e-06 m/s") != std::string::npos);
  // The case as shipped stays below its reference speed (the steady centreline speed).
  const fs::path shipped = coralsph_test::fresh_dir("mach_shipped");
  REQUIRE(coralsph_test::run_quietly(poiseuille, shipped, {{"time.end", "0.3"}}) == exit_ok);
  CHECK(warnings(shipped).first == 0);
  fs::remove_all(fast);
  fs::remove_all(shipped);
}
