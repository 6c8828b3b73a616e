#pragma once
// The particle set: structure of arrays, one entry per particle.
#include <cstdint>
#include <vector>

#include "coralsph/vec.hpp"

namespace coralsph {

// Stored as uint8 in snapshots (docs/model.md §5b).
enum class Kind : std::uint8_t { fluid = 0, wall = 1, moving_wall = 2, live_coral = 3, dead_coral = 4 };

inline bool is_fluid(Kind k) { return k == Kind::fluid; }
inline bool is_coral(Kind k) { return k == Kind::live_coral || k == Kind::dead_coral; }

struct ParticleSet {
  // Hot fields, read in every pair loop.
  std::vector<Vec> position;      // m
  std::vector<Vec> velocity;      // m/s (prescribed for walls)
  std::vector<double> density;    // kg/m^3
  std::vector<double> pressure;   // Pa
  std::vector<double> mass;       // kg (per unit depth in 2D)
  std::vector<Kind> kind;
  // Cold fields.
  std::vector<std::uint64_t> id;            // stable across the run
  std::vector<double> energetic_reserves;   // growth model units (Eq. 11-13)
  std::vector<double> mean_speed;           // m/s, averaged over the growth window
  std::vector<double> speed_sum;            // running sum of |v| dt for the window, m
  // m/s: the local fluid speed that decided each coral particle's reserve
  // update at the last growth step (Algorithm 1 line 17); NaN elsewhere.
  std::vector<double> local_speed;
  // Verlet scheme's previous step (n-1) state, needed for a restart.
  std::vector<Vec> velocity_previous;
  std::vector<double> density_previous;

  std::size_t size() const { return position.size(); }
  void resize(std::size_t n);
  void push_back(const Vec& r, const Vec& v, double rho, double m, Kind k);
};

// Reorders every field so that new[i] = old[order[i]]; scratch is reused storage.
void permute(ParticleSet& particles, const std::vector<std::uint32_t>& order, ParticleSet& scratch);

// Index of each particle in id order (ids are 0..N-1): result[id] = current index.
std::vector<std::uint32_t> index_by_id(const ParticleSet& particles);

}  // namespace coralsph
