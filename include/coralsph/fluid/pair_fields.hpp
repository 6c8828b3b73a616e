#pragma once
// The packed per-particle fields that the pair loop reads
// (src/fluid/pair_fields.cpp; the loop: fluid/interactions.hpp).
#include <array>
#include <cstdint>
#include <vector>

#include "coralsph/core/particles.hpp"
#include "coralsph/core/vec.hpp"
#include "coralsph/fluid/equations/transport_velocity.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// The hot per-particle fields of the pair loop, packed contiguously in cell
// order (structure of arrays) with the per-particle quotients precomputed, so
// that the pair loop does one division per pair.
struct PairFields {
  std::array<std::vector<double>, kDimension> r;  // position, m, per axis
  std::array<std::vector<double>, kDimension> v;  // velocity, m/s (continuity)
  std::array<std::vector<double>, kDimension> w;  // velocity seen by the viscous term, m/s
  std::vector<double> mass;          // kg
  std::vector<double> volume;        // m / rho, m^D
  std::vector<double> p_over_rho2;   // p / rho^2
  // Filled only with the transport velocity (pack_transport_fields):
  std::array<std::vector<double>, kDimension> dv;  // dv = transport velocity - velocity, m/s
  std::vector<double> food, density;    // C and rho (filled only with food: pack_food_fields)
  std::vector<std::uint8_t> boundary;  // kFluidPair, kWallPair (walls, bodies, coral) or kBufferPair
  // The boundary particles' continuity rate dρ/dt (Eq. 3, over their fluid
  // neighbours), kg/m^3/s, where boundary_fields summed it in its walk (the
  // dynamic boundary particles); empty: the pair loop sums it.
  std::vector<double> wall_density_rate;
  // The neighbour fields of the mixed-precision pair loop in single precision,
  // one row per particle, 32 bytes in 2D, 40 in 3D (filled only with
  // single_precision_rows). v: the velocity continuity sees
  // (pack_transport_fields puts the transport velocity there).
  struct SingleRow {
    float v[kDimension], w[kDimension], mass, volume, p_rho2;
    float inv_rho2;  // 1 / rho^2, for the transport velocity's a_b (filled only with it)
  };
  std::vector<SingleRow> single;
  // The transport velocity's, with the single rows: v and dv / rho (16
  // bytes in 2D: with 1 / rho^2 in the single row the neighbour is 48 bytes).
  struct SingleTransportRow {
    float v[kDimension], q[kDimension];
  };
  std::vector<SingleTransportRow> single_transport;
  // The delta-SPH term's, with the single rows (pack_diffusion_fields): rho -
  // rho0, kg/m^3, and the volume m / rho of a fluid particle, zero for any
  // other (the term sums over fluid neighbours), m^D.
  struct SingleDiffusionRow {
    float drho, fluid_volume;
  };
  std::vector<SingleDiffusionRow> single_diffusion;
  std::size_t size() const { return mass.size(); }
  void resize(std::size_t n);
  void resize_transport(std::size_t n);  // the transport velocity's fields
  // Particle i's position, velocity and dv as vectors.
  Vec position(std::size_t i) const { return component_vec(r, i); }
  Vec velocity(std::size_t i) const { return component_vec(v, i); }
  Vec transport_correction(std::size_t i) const { return component_vec(dv, i); }
  // Particle i's transport row, from its v, dv and 1 / rho.
  TransportRow transport_row(std::size_t i) const {
    return coralsph::transport_row(velocity(i), transport_correction(i), volume[i] / mass[i]);
  }
  // Sets particle i's dv (and its single-precision rows, where the
  // mixed-precision loop has them).
  void set_transport_correction(std::size_t i, const Vec& correction) {
    for (int d = 0; d < kDimension; ++d) dv[d][i] = correction[d];
    if (single_transport.empty()) return;
    set_single_transport_fields(velocity(i), transport_row(i), single[i], single_transport[i]);
  }
  // The transport velocity's fields of a particle's single-precision rows,
  // from its velocity and transport row t: continuity follows v~.
  static void set_single_transport_fields(const Vec& velocity, const TransportRow& t, SingleRow& row,
                                          SingleTransportRow& transport_fields) {
    for (int d = 0; d < kDimension; ++d) {
      row.v[d] = static_cast<float>(t.t[d]);
      transport_fields.v[d] = static_cast<float>(velocity[d]);
      transport_fields.q[d] = static_cast<float>(t.q[d]);
    }
    row.inv_rho2 = static_cast<float>(t.inv_rho2);
  }

 private:
  static Vec component_vec(const std::array<std::vector<double>, kDimension>& c, std::size_t i) {
    Vec out;
    for (int d = 0; d < kDimension; ++d) out[d] = c[d][i];
    return out;
  }
};

// dv = dt a_b of the last step for a fluid particle, zero for any other
// (pack_pair_fields, pack_transport_fields).
inline Vec transport_correction_of(const Vec& background_acceleration, double dt, bool fluid) {
  return fluid ? Vec(dt * background_acceleration) : Vec::Zero();
}
// PairFields::boundary: non-zero for every particle that is not fluid.
constexpr std::uint8_t kFluidPair = 0, kWallPair = 1, kBufferPair = 2;

// Fills out from the particles: level is the velocity the viscous term sees
// for fluid particles (v^n or v^{n-1}, boundary_fields), viscous_velocity
// the wall particles' (boundary_fields). Returns max_speed(particles): this
// pass reads every velocity anyway, and a pass of its own streams them again.
// With single_precision_rows it fills the mixed-precision loop's rows too
// (mixed_precision_loop, fluid/interactions.hpp, says when the loop runs).
// With background_acceleration (the transport velocity's a_b of the last
// step) it packs the transport fields too, as pack_transport_fields(*
// background_acceleration, dt) would, in the same pass.
double pack_pair_fields(const ParticleSet& particles, const std::vector<Vec>& level,
                        const std::vector<Vec>& viscous_velocity, PairFields& out,
                        bool single_precision_rows = false,
                        const std::vector<Vec>* background_acceleration = nullptr, double dt = 0.0);
// The food's fields of the pair loop (food and density), after pack_pair_fields.
void pack_food_fields(const ParticleSet& particles, PairFields& out);
// The delta-SPH term's single rows of the mixed-precision loop
// (fluid/equations/density_diffusion.hpp), after pack_pair_fields.
void pack_diffusion_fields(const ParticleSet& particles, double reference_density, PairFields& out);

// Transport-velocity formulation (Adami, Hu & Adams 2013, J. Comput. Phys.
// 241): particles move with v + dv, dv = dt a_b, where a_b is the symmetric
// pressure term of Eq. 4 for a uniform background pressure p_b. It keeps the
// particles evenly spaced without the momentum equation feeling p_b (which
// damps the flow like a viscosity; docs/numerics.md). The pair loop
// (compute_interactions) sums a_b with the other pair terms, and the next
// step moves with it: dv^n = dt^{n-1} a_b^{n-1}, a correction one step old,
// instead of a neighbour pass of its own (docs/numerics.md: the cost and the
// results). Fills fields.dv = dt background_acceleration (zero for
// boundary particles), the transport velocity, dv / rho and 1 / rho^2.
// Pair term: fluid/equations/transport_velocity.hpp.
void pack_transport_fields(const std::vector<Vec>& background_acceleration, double dt, PairFields& fields);

// Max |v| over all particles (fluid, moving walls, buffers), m/s.
double max_speed(const ParticleSet& particles);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
