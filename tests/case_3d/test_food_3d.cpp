// Food diffusion in 3D (fluid/equations/food_diffusion.hpp, the cubic
// lattice's factor): a Gaussian profile along x in a periodic box of fluid
// at rest spreads as sigma^2 = sigma0^2 + 2 D t, and the food is conserved,
// as the 2D test (tests/validation/test_food.cpp) on its square lattice.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <string>

#include "coralsph/config/case_config.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/solver_setup.hpp"

using namespace coralsph;

namespace {
constexpr double kDx = 0.01, kLength = 1.6, kD = 1e-4;  // m, m, m^2/s

// 160 x 8 x 8 particles, periodic on every axis, food on.
const char* kBox = R"(name: food_box_3d
dimensions: 3
particles: {spacing: 0.01}
domain: {min: [0, 0, 0], max: [1.6, 0.08, 0.08], periodic: [true, true, true]}
geometry: {fluid: [{min: [0, 0, 0], max: [1.6, 0.08, 0.08]}]}
fluid: {density: 1000, viscosity: 1.0e-3, reference_speed: 0.02}
numerics: {density_smoothing: {coefficient: 0}, shifting: {coefficient: 0}}
food: {enabled: true, diffusivity: 1.0e-4}
time: {end: 100, fixed_dt: 0.1}
output: {every: 100}
)";

// The mass-weighted variance of x about centre (the nearest periodic image) and the food sum m C.
void moments(const ParticleSet& p, double centre, double& food, double& variance) {
  double sx = 0, sxx = 0;
  food = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double x = p.position[i][0] - centre;
    x -= kLength * std::round(x / kLength);
    const double w = p.mass[i] * p.food[i];
    food += w;
    sx += w * x;
    sxx += w * x * x;
  }
  variance = sxx / food - (sx / food) * (sx / food);
}
}  // namespace

TEST_CASE("3D food: a Gaussian spreads as sigma^2 = sigma0^2 + 2 D t and the food is conserved", "[case3d][food]") {
  SolverState s = make_solver(parse_case(kBox, "food_box_3d.yaml"));
  REQUIRE(s.particles.size() == 160 * 8 * 8);
  const double x0 = 0.8, sigma0 = 10 * kDx;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const double x = s.particles.position[i][0] - x0;
    s.particles.food[i] = std::exp(-x * x / (2 * sigma0 * sigma0));
  }
  double food0, var0, food1, var1;
  moments(s.particles, x0, food0, var0);
  const double t = 50.0 * kDx * kDx / kD;  // 2 D t = sigma0^2
  REQUIRE_FALSE(advance_to(s, t).failed);
  moments(s.particles, x0, food1, var1);
  const double spread = var1 - var0;
  INFO("sigma^2 growth " << spread << " m^2, 2 D t = " << 2 * kD * t << ", relative error "
                          << (spread - 2 * kD * t) / (2 * kD * t));
  // Measured: the variance grows by 2 D t to 1.3e-7 of it (2D: 1.3e-7).
  CHECK(std::abs(spread - 2 * kD * t) < 3e-7 * 2 * kD * t);
  CHECK(food1 == Approx(food0).epsilon(1e-13));
}
