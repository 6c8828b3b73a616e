#pragma once
// Hand-built particle sets on a lattice for the solver alone (core/ and
// fluid/, no case file), the same code in 2D and 3D: the tests of the 3D
// solver (tests/solver_3d/) and their 2D references build them. Axis kUp is
// the vertical; every other axis is periodic.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "coralsph/core/neighbours.hpp"
#include "coralsph/core/particles.hpp"
#include "coralsph/fluid/interactions.hpp"
#include "coralsph/fluid/solver.hpp"

// In the dimension's inline namespace (core/vec.hpp), as the solver: the
// 3D tests link a 2D reference built from the same helpers.
namespace coralsph_test {
inline namespace CORALSPH_DIM_NAMESPACE {

// Sorts the particles by cell and returns the grid that goes with them.
// The grid of p sorted by cell (p reordered), its cells numbered with
// slab_axis outermost (CellGrid::slab).
inline coralsph::CellGrid sorted_grid(coralsph::ParticleSet& p, const coralsph::Domain& d, double support,
                                      int slab_axis = coralsph::kSlabAxis) {
  coralsph::CellGrid g = coralsph::make_cell_grid(d, support);
  g.slab = slab_axis;
  coralsph::wrap_periodic(p.position, d);
  coralsph::sort_by_cell(p.position, p.id, g);
  coralsph::ParticleSet scratch;
  coralsph::permute(p, g.order, scratch);
  return g;
}

// A vector of uniform components in [-scale, scale], drawn axis by axis.
inline coralsph::Vec random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  coralsph::Vec v;
  for (int d = 0; d < coralsph::kDimension; ++d) v[d] = scale * u(rng);
  return v;
}

// Calls f(site) for every site of an n[0] x ... lattice, axis 0 fastest:
// site[d] in [0, n[d]).
template <class F>
void for_each_site(const std::array<int, coralsph::kDimension>& n, F&& f) {
  std::array<int, coralsph::kDimension> s{};
  for (int d = 0; d < coralsph::kDimension; ++d)
    if (n[d] <= 0) return;
  while (true) {
    f(static_cast<const std::array<int, coralsph::kDimension>&>(s));
    int d = 0;
    while (d < coralsph::kDimension && ++s[d] >= n[d]) s[d] = 0, ++d;
    if (d == coralsph::kDimension) return;
  }
}

// A channel between two walls of three layers: fluid rows [0, rows) along
// kUp, `width` sites along every other (periodic) axis, spacing dx; the lower
// wall's face at height 0, the upper's at rows dx, the upper moving at
// lid_speed along x. Water (rho0 = 1000) with Morris viscosity mu; h = 1.3 dx by default
// and the solver's default numerics (the case files' defaults: dynamic
// boundary particles, shifting, density smoothing, mixed precision, skin 0.2 h).
struct Channel {
  int rows = 20, width = 20;
  int lateral = 0;           // 3D: sites along the lateral y (0: width)
  double dx = 5e-5;          // m
  double smoothing_ratio = 1.3;  // h / dx
  double lid_speed = 0.0;    // m/s
  double mu = 1e-3;          // Pa s
  double sound_speed = 1.25e-3;  // m/s
  double gravity = 0.0;      // m/s^2, along -kUp
  bool linear_start = false;    // start from the steady linear profile u = lid_speed y / H
  bool hydrostatic_start = false;  // start from the hydrostatic density under gravity (top pressure 0)
  bool extrapolated_walls = false; // numerics.wall_pressure: extrapolated
  bool linear_ghost = false;       // numerics.wall_velocity: linear
};

// The sites along periodic axis d.
inline int channel_sites(const Channel& c, int d) { return d == 0 || c.lateral <= 0 ? c.width : c.lateral; }

// The height of the top face, m.
inline double channel_height(const Channel& c) { return c.rows * c.dx; }

// The channel's hydrostatic pressure at height y (0 at the top face), Pa.
inline double channel_hydrostatic_pressure(const Channel& c, double y) {
  return 1000.0 * c.gravity * (channel_height(c) - y);
}

inline coralsph::SolverSettings channel_settings(const Channel& c) {
  using namespace coralsph;
  SolverSettings s;
  s.kernel = make_wendland_kernel(c.smoothing_ratio * c.dx);
  s.fluid.reference_density = 1000.0;
  s.fluid.dynamic_viscosity = c.mu;
  s.fluid.sound_speed = c.sound_speed;
  s.fluid.body_force = Vec::Zero();
  s.fluid.body_force[kUp] = -c.gravity;
  s.neighbour_skin = 0.2 * s.kernel.smoothing_length;
  s.boundary_model.extrapolate_pressure = c.extrapolated_walls;
  s.boundary_model.linear_ghost_velocity = c.linear_ghost;
  const double margin = 4 * c.dx;
  for (int d = 0; d < kDimension; ++d) {
    s.domain.min[d] = d == kUp ? -margin : 0.0;
    s.domain.max[d] = d == kUp ? channel_height(c) + margin : channel_sites(c, d) * c.dx;
    s.domain.periodic[d] = d != kUp;
  }
  return s;
}

// The channel's particles: the fluid first, then the lower wall, then the upper.
inline coralsph::ParticleSet channel_particles(const Channel& c) {
  using namespace coralsph;
  const double rho0 = 1000.0, mass = rho0 * std::pow(c.dx, kDimension), height = channel_height(c);
  const double b = tait_pressure_constant(rho0, c.sound_speed);
  std::array<int, kDimension> n;
  for (int d = 0; d < kDimension; ++d) n[d] = channel_sites(c, d);
  ParticleSet p;
  auto layer = [&](int rows, auto place) {
    n[kUp] = rows;
    for_each_site(n, [&](const std::array<int, kDimension>& s) {
      Vec r;
      for (int d = 0; d < kDimension; ++d) r[d] = (s[d] + 0.5) * c.dx;
      place(r, s[kUp]);
    });
  };
  layer(c.rows, [&](Vec r, int) {
    Vec v = Vec::Zero();
    if (c.linear_start) v[0] = c.lid_speed * r[kUp] / height;
    const double rho = c.hydrostatic_start ? tait_density(channel_hydrostatic_pressure(c, r[kUp]), rho0, b) : rho0;
    p.push_back(r, v, rho, mass, Kind::fluid);
  });
  for (int side = 0; side < 2; ++side) {
    layer(3, [&](Vec r, int k) {
      r[kUp] = side == 0 ? -(k + 0.5) * c.dx : height + (k + 0.5) * c.dx;
      Vec v = Vec::Zero();
      if (side == 1) v[0] = c.lid_speed;
      const double y = r[kUp];
      const double rho = c.hydrostatic_start ? tait_density(channel_hydrostatic_pressure(c, y), rho0, b) : rho0;
      const std::size_t i = p.size();
      p.push_back(r, v, rho, mass, side == 1 && c.lid_speed != 0.0 ? Kind::moving_wall : Kind::wall);
      // The way to the wall's face: its inward normal times the depth (ParticleSet::wall_face).
      p.wall_face[i] = Vec::Zero();
      p.wall_face[i][kUp] = side == 0 ? (k + 0.5) * c.dx : -(k + 0.5) * c.dx;
    });
  }
  return p;
}

inline coralsph::SolverState channel_solver(const Channel& c) {
  return coralsph::make_solver(channel_settings(c), channel_particles(c));
}

// The fluid's mean u_x in each row (height (row + 0.5) dx), m/s.
inline std::vector<double> row_mean_speed(const coralsph::ParticleSet& p, const Channel& c) {
  std::vector<double> sum(c.rows, 0.0), count(c.rows, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!coralsph::is_fluid(p.kind[i])) continue;
    const int row = static_cast<int>(std::floor(p.position[i][coralsph::kUp] / c.dx));
    if (row < 0 || row >= c.rows) continue;
    sum[row] += p.velocity[i][0];
    count[row] += 1.0;
  }
  for (int k = 0; k < c.rows; ++k) sum[k] = count[k] > 0 ? sum[k] / count[k] : 0.0;
  return sum;
}

// The paper's Couette flow (Table 3, cases/couette.yaml): plates 1 mm apart,
// 20 particles across, the top plate at 1.25e-5 m/s, nu = 1e-6 m^2/s,
// c = 100 V0; 20 sites along x, `lateral` along the lateral y in 3D.
inline Channel couette_channel(int lateral) {
  Channel c;
  c.lateral = lateral;
  c.lid_speed = 1.25e-5;
  return c;
}

// The largest difference between two rate sets (the mixed-precision loop
// against the double one), each over the largest exact value of its field:
// d rho/dt, dv/dt, grad C and (with the transport velocity) a_b.
struct RateDifferences {
  double density = 0.0, acceleration = 0.0, gradient = 0.0, background = 0.0;
};
inline RateDifferences rate_differences(const coralsph::InteractionRates& exact,
                                        const coralsph::InteractionRates& mixed, bool transport) {
  double scale[4] = {}, error[4] = {};
  auto take = [&](int k, double value, double difference) {
    scale[k] = std::max(scale[k], value);
    error[k] = std::max(error[k], difference);
  };
  for (std::size_t i = 0; i < exact.density_rate.size(); ++i) {
    take(0, std::abs(exact.density_rate[i]), std::abs(mixed.density_rate[i] - exact.density_rate[i]));
    take(1, exact.acceleration[i].norm(), (mixed.acceleration[i] - exact.acceleration[i]).norm());
    take(2, exact.concentration_gradient[i].norm(),
         (mixed.concentration_gradient[i] - exact.concentration_gradient[i]).norm());
    if (transport)
      take(3, exact.background_acceleration[i].norm(),
           (mixed.background_acceleration[i] - exact.background_acceleration[i]).norm());
  }
  return {error[0] / scale[0], error[1] / scale[1], error[2] / scale[2], transport ? error[3] / scale[3] : 0.0};
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph_test
