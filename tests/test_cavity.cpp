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
  REQUIRE_FALSE(advance_to(s, 9.0).failed);  // a particle leaving the cavity fails the step
  const double ke9 = fluid_kinetic_energy(s.particles);
  REQUIRE_FALSE(advance_to(s, 12.0).failed);
  const double ke12 = fluid_kinetic_energy(s.particles);
  CHECK(s.particles.size() == n0);
  INFO("kinetic energy " << ke9 << " -> " << ke12 << " J/m");
  CHECK(std::abs(ke12 - ke9) < 0.03 * ke12);  // steady
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const Vec r = s.particles.position[i];
    if (is_fluid(s.particles.kind[i])) REQUIRE((r.minCoeff() > 0.0 && r.maxCoeff() < 1.0));
  }
  // Ghia's solution is steady; the particles carry noise of a few per cent of
  // the lid speed at any instant, so the profiles are averaged over the last
  // 3 s (13 samples) before they are compared.
  const auto u_ref = ghia("ghia1982_u_vertical_centreline.csv", "u_Re100");
  const auto v_ref = ghia("ghia1982_v_horizontal_centreline.csv", "v_Re100");
  std::vector<double> u_mean(u_ref.size(), 0.0), v_mean(v_ref.size(), 0.0);
  const int samples = 13;
  for (int k = 0; k < samples; ++k) {
    if (k > 0) REQUIRE_FALSE(advance_to(s, 12.0 + 0.25 * k).failed);
    for (std::size_t m = 0; m < u_ref.size(); ++m)
      u_mean[m] += interpolate_velocity(s.particles, s.settings.kernel, Vec(0.5, u_ref[m].first))[0] / samples;
    for (std::size_t m = 0; m < v_ref.size(); ++m)
      v_mean[m] += interpolate_velocity(s.particles, s.settings.kernel, Vec(v_ref[m].first, 0.5))[1] / samples;
  }
  double worst_u = 0.0, worst_v = 0.0;
  for (std::size_t m = 0; m < u_ref.size(); ++m) worst_u = std::max(worst_u, std::abs(u_mean[m] - u_ref[m].second));
  for (std::size_t m = 0; m < v_ref.size(); ++m) worst_v = std::max(worst_v, std::abs(v_mean[m] - v_ref[m].second));
  INFO("max deviation: u on x = 0.5: " << worst_u << ", v on y = 0.5: " << worst_v);
  CHECK(worst_u < 0.05);
  CHECK(worst_v < 0.05);
}
