#pragma once
// Internal to the pair loop (src/fluid/interactions.cpp, pair_loop_double.cpp,
// pair_loop_lanes.cpp): the packed fields as plain arrays, the loop's
// constants, and the inline per-pair and per-particle steps that both loops
// share, in one header so that each loop's translation unit inlines them.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "coralsph/fluid/equations/density_diffusion.hpp"
#include "coralsph/fluid/interactions.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {
namespace detail {

// The packed fields of the pair loop as plain arrays (r, v, w, dv per axis).
struct PairArrays {
  const double *r[kDimension], *v[kDimension], *w[kDimension], *mass, *volume, *p_rho2;
  const double* dv[kDimension];    // filled only with the transport velocity
  const double *food, *density;    // filled only with food
  const std::uint8_t* boundary;
  const PairFields::SingleRow* single;  // filled only for the mixed-precision loop
  const PairFields::SingleTransportRow* single_transport;  // the same, with the transport velocity
  const double* wall_density_rate = nullptr;  // PairFields::wall_density_rate where it is filled
  const PairFields::SingleDiffusionRow* single_diffusion = nullptr;  // filled only with the lanes' delta-SPH term
};

// Component k of particle i's entry of the per-axis arrays c.
inline Components components_of(const double* const (&c)[kDimension], std::size_t i) {
  Components out;
  for (int k = 0; k < kDimension; ++k) out[k] = c[k][i];
  return out;
}
inline Vec vec_of(const double* const (&c)[kDimension], std::size_t i) {
  Vec out;
  for (int k = 0; k < kDimension; ++k) out[k] = c[k][i];
  return out;
}

// PairFields::transport_row on the arrays.
inline TransportRow transport_row(const PairArrays& a, std::size_t i) {
  return coralsph::transport_row(vec_of(a.v, i), vec_of(a.dv, i), a.volume[i] / a.mass[i]);
}

// The constants of the pair loop.
struct PairConstants {
  WendlandKernel kernel;
  double support2;     // (2h)^2
  double two_mu;       // 2 mu (Morris)
  double eta2;         // Morris's eta^2
  double r02;          // r0^2 of Eq. 18
  double lj_strength;  // D of Eq. 18
  bool repel;          // Eq. 18 on
  bool renormalise;    // renormalised Morris operator
  Components f;        // body force
  double food_d;       // D of the food's diffusion (times the lattice factor), m^2/s
  double background_pressure;  // p_b of the transport velocity, Pa
  double diffusion_scale = 0.0;  // delta h c of the delta-SPH term, m^2/s (0: not in this loop)
  Components hydrostatic{};      // rho0 F / c^2 (hydrostatic_density_gradient), kg/m^4
};

// r_ij = base - r_j (base: r_i minus the range's periodic shift) and |r_ij|^2.
inline double pair_offset(const PairArrays& a, const Components& base, std::uint32_t j, Components& d) {
  for (int k = 0; k < kDimension; ++k) d[k] = base[k] - a.r[k][j];
  double r2 = d[0] * d[0];
  for (int k = 1; k < kDimension; ++k) r2 += d[k] * d[k];
  return r2;
}

// r_i minus a range's periodic shift.
inline Components shifted(const Components& ri, const Vec& shift) {
  Components out;
  for (int k = 0; k < kDimension; ++k) out[k] = ri[k] - shift[k];
  return out;
}

// Calls f(j, r_ij, |r_ij|^2) for particle i's fluid neighbours j within the
// support, in the grid's order, in double.
template <class F>
inline void for_each_fluid_pair(const PairArrays& a, const PairConstants& c, const CellGrid& grid, std::size_t i,
                                F&& f) {
  const Components ri = components_of(a.r, i);
  for_each_neighbour_range(grid, cell_of_point(grid, ri), [&](std::uint32_t b, std::uint32_t e, const Vec& s) {
    const Components base = shifted(ri, s);
    for (std::uint32_t j = b; j < e; ++j) {
      Components d;
      const double r2 = pair_offset(a, base, j, d);
      if (r2 >= c.support2 || a.boundary[j]) continue;  // a boundary particle's self pair is a boundary pair too
      f(j, d, r2);
    }
  });
}

// Continuity of a dynamic boundary particle (Crespo et al. 2007), summed over
// its fluid neighbours as in DualSPHysics: boundary-boundary pairs would let a
// moving lid shear the density of the fixed wall beneath its ends.
inline double boundary_density_rate(const PairArrays& a, const PairConstants& c, const CellGrid& grid,
                                    std::size_t i) {
  const Components vi = components_of(a.v, i);
  double drho = 0.0;
  for_each_fluid_pair(a, c, grid, i, [&](std::uint32_t j, const Components& d, double r2) {
    const double fw = c.kernel.gradient_factor(r2);
    Components u;
    for (int k = 0; k < kDimension; ++k) u[k] = vi[k] - a.v[k][j];
    drho += continuity_term(a.mass[j] * fw, u, d);  // Eq. 3
  });
  return drho;
}

// A fluid particle i as its pair terms see it.
struct FluidParticle {
  Components r;
  TransportMotion motion;  // its row zero without the transport velocity
  double inv_rho;          // 1 / rho
  double p_rho2;           // p / rho^2
  Components w;            // viscous velocity
  double food;             // C (0 without food)
};

template <bool kTransport, bool kFood>
inline FluidParticle fluid_particle(const PairArrays& a, std::size_t i) {
  FluidParticle p;
  p.r = components_of(a.r, i);
  p.motion.v = components_of(a.v, i);
  p.motion.row = kTransport ? transport_row(a, i) : TransportRow{};
  p.inv_rho = a.volume[i] / a.mass[i];
  p.p_rho2 = a.p_rho2[i];
  p.w = components_of(a.w, i);
  p.food = kFood ? a.food[i] : 0.0;
  return p;
}

// The sums over the neighbours of one fluid particle.
struct FluidSums {
  double drho = 0.0;    // Eq. 3
  Components a{};       // pressure (Eq. 4), transport term, wall repulsion (Eq. 18)
  Components gc{};      // grad C, Eq. 10
  MorrisSum morris;     // Morris viscous sum
  double dfood = 0.0;   // dC/dt, fluid/equations/food_diffusion.hpp
  Components m{};       // the transport terms' moment sum_j m_j F_ij r_ij
  Components b{};       // the neighbours' part of a_b / -p_b (the next step's)
};

// Every pair term of fluid particle i and neighbour j within the support, in
// a fixed order: the sums' rounding, and so the results' last bits, follow it.
template <bool kTransport, bool kFood>
inline void add_fluid_pair(const PairArrays& a, const PairConstants& c, const FluidParticle& pi, std::uint32_t j,
                           const Components& d, double r2, FluidSums& s) {
  const double fw = c.kernel.gradient_factor(r2);
  const double m_fw = a.mass[j] * fw;
  if (kTransport) {
    const TransportMotion mj{components_of(a.v, j), transport_row(a, j)};
    s.drho += transport_continuity_term(m_fw, pi.motion, mj, d);
    add_transport_moment(m_fw, d, s.m);
    add_transport_momentum_neighbour(m_fw, mj, d, s.a);
    // Eq. 4's pressure term for p_b: zero on a uniform arrangement, pointing
    // away from where particles crowd.
    add_background_pressure_neighbour(m_fw, mj.row.inv_rho2, d, s.b);
  } else {
    Components u;
    for (int k = 0; k < kDimension; ++k) u[k] = pi.motion.v[k] - a.v[k][j];
    s.drho += continuity_term(m_fw, u, d);  // Eq. 3
  }
  add_pressure_term(pi.p_rho2, a.p_rho2[j], m_fw, d, s.a);  // Eq. 4
  const double v_fw = a.volume[j] * fw;
  add_concentration_gradient(v_fw, d, s.gc);  // Eq. 10
  const double morris = morris_factor(v_fw, r2, c.eta2);  // one division, shared with the food
  Components u;
  for (int k = 0; k < kDimension; ++k) u[k] = pi.w[k] - a.w[k][j];
  add_morris_pair(morris, r2, u, s.morris);
  if (kFood) {
    // Fluid-fluid pairs only: no food flux through walls and coral.
    const double term = food_diffusion_term(c.food_d, morris, a.density[j], pi.inv_rho, pi.food, a.food[j]);
    s.dfood += a.boundary[j] ? 0.0 : term;
  }
}

// Eq. 18 for a fluid particle at base (shifted by the range's periodic
// image) and the boundary particles of the range [b, e).
inline void add_wall_repulsion_range(const PairArrays& a, const PairConstants& c, const Components& base,
                                     std::uint32_t b, std::uint32_t e, Components& acc) {
  for (std::uint32_t j = b; j < e; ++j) {
    if (!a.boundary[j]) continue;
    Components d;
    const double r2 = pair_offset(a, base, j, d);
    if (r2 >= c.r02) continue;
    add_wall_repulsion(c.lj_strength, c.r02, r2, d, acc);
  }
}

// Fluid particle i's per-particle terms on its neighbour sums s (i's own
// transport term, the viscous scale and body force, a_b) and its rates;
// returns |dv/dt|^2. The one tail of both pair loops; inlined by force (load_lanes).
template <bool kTransport, bool kFood>
__attribute__((always_inline)) inline double store_fluid_rates(const PairConstants& c, std::size_t i,
                                const TransportMotion& own, double inv_rho, FluidSums& s, InteractionRates& rates) {
  if (kTransport) add_transport_momentum_own(own, s.m, s.a);
  const double viscous_scale = morris_scale(s.morris, c.two_mu, inv_rho, c.renormalise);
  add_viscous_and_body_force(s.morris, viscous_scale, c.f, s.a);
  rates.density_rate[i] = s.drho;
  Vec acc, gc;
  for (int k = 0; k < kDimension; ++k) {
    acc[k] = s.a[k];
    gc[k] = s.gc[k];
  }
  rates.acceleration[i] = acc;
  if (!rates.concentration_gradient.empty()) rates.concentration_gradient[i] = gc;
  if (kTransport) {
    rates.background_acceleration[i] =
        background_acceleration_of(c.background_pressure, own.row.inv_rho2, s.m, s.b);
  }
  if (kFood) rates.food_rate[i] = s.dfood;
  return dot(s.a, s.a);
}

// The rates of fluid particle i; returns |dv/dt|^2.
template <bool kTransport, bool kFood>
inline double fluid_rates(const PairArrays& a, const PairConstants& c, const CellGrid& grid, std::size_t i,
                          InteractionRates& rates) {
  const FluidParticle pi = fluid_particle<kTransport, kFood>(a, i);
  FluidSums s;
  for_each_neighbour_range(grid, cell_of_point(grid, pi.r), [&](std::uint32_t b, std::uint32_t e, const Vec& sh) {
    const Components base = shifted(pi.r, sh);
    for (std::uint32_t j = b; j < e; ++j) {
      Components d;
      const double r2 = pair_offset(a, base, j, d);
      if (r2 >= c.support2) continue;  // the self pair adds nothing: every term carries r_ij
      add_fluid_pair<kTransport, kFood>(a, c, pi, j, d, r2, s);
    }
    if (c.repel) add_wall_repulsion_range(a, c, base, b, e, s.a);
  });
  return store_fluid_rates<kTransport, kFood>(c, i, pi.motion, pi.inv_rho, s, rates);
}

// The rates of boundary particle i: continuity alone (dynamic boundary
// particles), or nothing.
template <bool kTransport, bool kFood>
inline void boundary_rates(const PairArrays& a, const PairConstants& c, const CellGrid& grid, std::size_t i,
                           bool boundary_continuity, InteractionRates& rates) {
  rates.acceleration[i].setZero();
  if (!rates.concentration_gradient.empty()) rates.concentration_gradient[i].setZero();
  if (kTransport) {
    rates.background_acceleration[i].setZero();
  }
  if (kFood) rates.food_rate[i] = 0.0;
  // Extrapolated walls take their density from the fluid's pressure, and
  // buffer particles from their face (update_buffer_fields): no continuity.
  const bool continuity = boundary_continuity && a.boundary[i] == kWallPair;
  if (!continuity) rates.density_rate[i] = 0.0;
  else rates.density_rate[i] = a.wall_density_rate ? a.wall_density_rate[i] : boundary_density_rate(a, c, grid, i);
}

// The delta-SPH rate of fluid particle i in double (density_diffusion_rate's
// sum on the packed fields, rho = m / V: the lanes' fallback), kg/m^3/s.
inline double density_diffusion_rate_of(const PairArrays& a, const PairConstants& c, const CellGrid& grid,
                                        std::size_t i) {
  const double rho_i = a.mass[i] / a.volume[i];
  double sum = 0.0;
  for_each_fluid_pair(a, c, grid, i, [&](std::uint32_t j, const Components& d, double r2) {
    const double v_fw = a.volume[j] * c.kernel.gradient_factor(r2);
    sum += density_diffusion_term(v_fw, rho_i, a.mass[j] / a.volume[j], -dot(c.hydrostatic, d));
  });
  return c.diffusion_scale * sum;
}

// The double loop over every particle (src/fluid/pair_loop_double.cpp): the
// rates of particles [0, n); returns max |dv/dt|^2 over the fluid.
template <bool kTransport, bool kFood>
double double_pair_loop(const PairArrays& a, const PairConstants& c, const CellGrid& grid, std::size_t n,
                        bool boundary_continuity, InteractionRates& rates);

// The mixed-precision loop over lane groups (src/fluid/pair_loop_lanes.cpp):
// the rates of particles [0, n), each fluid particle in double where its
// group's block does not fit the grid; returns max |dv/dt|^2 over the fluid.
// Needs the single-precision rows (mixed_precision_loop).
template <bool kTransport, bool kFood>
double lane_pair_loop(const PairArrays& a, const PairConstants& c, const CellGrid& grid, std::size_t n,
                      bool boundary_continuity, bool gradient, InteractionRates& rates);

}  // namespace detail
}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
