#pragma once
// Hand-built particle sets for the break-down tests in 2D and 3D
// (tests/unit/test_collapse.cpp, tests/case_3d/test_collapse_3d.cpp).
#include <catch2/catch.hpp>
#include <algorithm>
#include <limits>

#include "coralsph/coral/collapse.hpp"

namespace coralsph_test {

inline std::size_t add_coral(coralsph::ParticleSet& p, const coralsph::Vec& r,
                             coralsph::Kind k = coralsph::Kind::dead_coral, double reserves = 0.0) {
  p.push_back(r, coralsph::Vec::Zero(), 1000.0, 1.0, k);
  p.energetic_reserves.back() = reserves;
  return p.size() - 1;
}

inline void number_ids(coralsph::ParticleSet& p) {
  for (std::size_t i = 0; i < p.size(); ++i) p.id[i] = i;
}

// The highest coral particle's height (kUp), m.
inline double coral_top(const coralsph::ParticleSet& p) {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (coralsph::is_coral(p.kind[i])) top = std::max(top, p.position[i][coralsph::kUp]);
  return top;
}

// Runs the settling until nothing falls; returns the steps, checking every
// step that the top never rises and no coral goes below the seabed's face
// (height 0).
inline std::size_t settle(coralsph::ParticleSet& p, const coralsph::Domain& d, double spacing,
                          const coralsph::CollapseSettings& params, double dt, std::size_t max_steps) {
  double top = coral_top(p);
  for (std::size_t step = 1; step <= max_steps; ++step) {
    const coralsph::SettleStepResult r = coralsph::settle_step(p, d, spacing, params, dt);
    const double now = coral_top(p);
    REQUIRE(now <= top);
    top = now;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (coralsph::is_coral(p.kind[i])) REQUIRE(p.position[i][coralsph::kUp] > 0.0);
    if (r.falling == 0) return step;
  }
  return max_steps + 1;
}

}  // namespace coralsph_test
