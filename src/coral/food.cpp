#include "coralsph/coral/food.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "coralsph/core/deterministic_sum.hpp"

namespace coralsph {

double captured_food(const ParticleSet& p) {
  return deterministic_sum(p.size(), [&](std::size_t i) { return is_coral(p.kind[i]) ? p.food_captured[i] : 0.0; });
}

namespace {
// One live coral particle a and one fluid particle b within its cut-off, with
// b's loss rate coefficient on a's account, k dx rho0 / (m_b N_a), 1/s.
struct UptakePair {
  std::uint32_t coral, fluid;
  double rate;
};

// The pairs of every live coral particle, in particle order. A decomposed
// run's halo coral may have fluid beyond the window: its N_a is its owner's
// (slabs: refreshed from them before the rates).
std::vector<UptakePair> uptake_pairs(const ParticleSet& p, const CellGrid& grid, const FoodUptake& u,
                                     SlabDecomposition* slabs) {
  std::vector<UptakePair> pairs;
  std::vector<double> fluid_count(p.size(), 0.0);  // N_a
  const double radius2 = u.radius * u.radius;
  const double coral_rate = u.uptake_rate * u.spacing * u.reference_density;  // k dx rho0, kg/(m s)
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.kind[a] != Kind::live_coral) continue;
    for_each_neighbour(grid, p.position, a, radius2, [&](std::uint32_t b, const Vec&, double) {
      if (!is_fluid(p.kind[b])) return;
      pairs.push_back({static_cast<std::uint32_t>(a), b, 0.0});
      fluid_count[a] += 1.0;
    });
  }
  if (slabs) refresh_halo(*slabs, fluid_count);
  for (UptakePair& q : pairs) q.rate = coral_rate / (p.mass[q.fluid] * fluid_count[q.coral]);
  return pairs;
}
}  // namespace

double take_up_food(ParticleSet& p, const CellGrid& grid, const FoodUptake& u, double dt, SlabDecomposition* slabs) {
  if (!(u.uptake_rate > 0.0)) return 0.0;
  const bool decomposed = slabs && slabs->active();
  const std::vector<UptakePair> pairs = uptake_pairs(p, grid, u, decomposed ? slabs : nullptr);
  std::vector<double> lambda(p.size(), 0.0), lost(p.size(), 0.0);  // 1/s; m^2
  std::vector<std::uint8_t> done(p.size(), 0);
  for (const UptakePair& q : pairs) lambda[q.fluid] += q.rate;
  if (decomposed) refresh_halo(*slabs, lambda);  // a halo particle's coral may lie beyond the window
  double taken = 0.0;
  for (const UptakePair& q : pairs) {
    const std::uint32_t b = q.fluid;
    if (done[b]) continue;
    done[b] = 1;
    const double food_after = p.food[b] * std::exp(-lambda[b] * dt);
    lost[b] = (p.food[b] - food_after) * p.mass[b] / u.reference_density;
    p.food[b] = food_after;
    taken += lost[b];
  }
  for (const UptakePair& q : pairs) p.food_captured[q.coral] += lost[q.fluid] * (q.rate / lambda[q.fluid]);
  if (decomposed) refresh_halo(*slabs, p.food, p.food_captured);
  return taken;
}

void accumulate_food(ParticleSet& p, double dt) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (in_growth_window(p.kind[i])) p.food_sum[i] += p.food[i] * dt;
}

void finish_food_average(ParticleSet& p, double window_duration) {
  finish_fluid_window_average(p, &ParticleSet::food_sum, &ParticleSet::mean_food, window_duration, "food");
}

void start_food_window(ParticleSet& p) {
  for (double& c : p.food_captured) c = 0.0;
}

}  // namespace coralsph
