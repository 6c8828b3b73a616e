// Lid-driven cavity at Re = 100 against Ghia, Ghia & Shin (1982), Table I and II.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "coralsph/config.hpp"
#include "coralsph/solver.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
// (coordinate, value) pairs of one Ghia column, wall rows left out.
std::vector<std::pair<double, double>> ghia(const std::string& file, const std::string& column) {
  std::ifstream in(coralsph_test::source_path("tests/data/" + file));
  std::string line;
  std::vector<std::string> header;
  std::vector<std::pair<double, double>> out;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (header.empty()) {
      header = cells;
      continue;
    }
    const std::size_t k = std::find(header.begin(), header.end(), column) - header.begin();
    REQUIRE(k < header.size());
    const double x = std::stod(cells[0]);
    if (x > 0.0 && x < 1.0) out.emplace_back(x, std::stod(cells[k]));
  }
  REQUIRE(out.size() == 15);
  return out;
}

// Normalised (Shepard) kernel interpolation of the fluid velocity at a point.
Vec interpolate_velocity(const ParticleSet& p, const WendlandKernel& k, const Vec& at) {
  Vec sum = Vec::Zero();
  double weight = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i])) continue;
    const double w = k.value((p.position[i] - at).norm()) * p.mass[i] / p.density[i];
    sum += w * p.velocity[i];
    weight += w;
  }
  return sum / weight;
}
}  // namespace

TEST_CASE("Lid-driven cavity at Re = 100 matches Ghia et al. within 0.05 of the lid speed", "[validation][cavity]") {
  SolverState s = make_solver(load_case(coralsph_test::source_path("cases/cavity_re100.yaml")));
  const std::size_t n0 = s.particles.size();
  REQUIRE_FALSE(advance_to(s, 12.0).failed);  // a particle leaving the cavity fails the step
  const double ke12 = fluid_kinetic_energy(s.particles);
  REQUIRE_FALSE(advance_to(s, 15.0).failed);
  const double ke15 = fluid_kinetic_energy(s.particles);
  CHECK(s.particles.size() == n0);
  INFO("kinetic energy " << ke12 << " -> " << ke15 << " J/m");
  CHECK(std::abs(ke15 - ke12) < 0.03 * ke15);  // steady
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const Vec r = s.particles.position[i];
    if (is_fluid(s.particles.kind[i])) REQUIRE((r.minCoeff() > 0.0 && r.maxCoeff() < 1.0));
  }
  double worst_u = 0.0, worst_v = 0.0;
  for (const auto& [y, u] : ghia("ghia1982_u_vertical_centreline.csv", "u_Re100"))
    worst_u = std::max(worst_u, std::abs(interpolate_velocity(s.particles, s.settings.kernel, Vec(0.5, y))[0] - u));
  for (const auto& [x, v] : ghia("ghia1982_v_horizontal_centreline.csv", "v_Re100"))
    worst_v = std::max(worst_v, std::abs(interpolate_velocity(s.particles, s.settings.kernel, Vec(x, 0.5))[1] - v));
  INFO("max deviation: u on x = 0.5: " << worst_u << ", v on y = 0.5: " << worst_v);
  CHECK(worst_u < 0.05);
  CHECK(worst_v < 0.05);
}
