#include "coralsph/fluid/food_transport.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "coralsph/core/deterministic_sum.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

void integrate_food(ParticleSet& p, const std::vector<double>& food_rate, double dt) {
  if (food_rate.empty()) return;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (is_fluid(p.kind[i])) p.food[i] += dt * food_rate[i];
}

namespace {
bool inside_box(const Vec& r, const Box& b) {
  bool inside = true;
  for (int d = 0; d < kDimension; ++d) inside = inside && r[d] >= b.min[d] && r[d] <= b.max[d];
  return inside;
}
}  // namespace

void relax_food(ParticleSet& p, const std::vector<Box>& zones, double relaxation_time, double dt) {
  if (zones.empty()) return;
  if (!(relaxation_time > 0.0))
    throw std::invalid_argument("food: the relaxation time must be positive, got " + std::to_string(relaxation_time));
  const double decay = std::exp(-dt / relaxation_time);
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_fluid(p.kind[i])) continue;
    for (const Box& z : zones)
      if (inside_box(p.position[i], z)) {
        p.food[i] = 1.0 + (p.food[i] - 1.0) * decay;
        break;
      }
  }
}

double fluid_food(const ParticleSet& p, double reference_density) {
  return deterministic_sum(p.size(), [&](std::size_t i) {
    return is_fluid(p.kind[i]) ? p.mass[i] * p.food[i] / reference_density : 0.0;
  });
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
