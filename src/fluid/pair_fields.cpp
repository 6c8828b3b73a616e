#include "coralsph/fluid/pair_fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

void PairFields::resize(std::size_t n) {
  for (int d = 0; d < kDimension; ++d)
    for (auto* c : {&r[d], &v[d], &w[d]}) c->resize(n);
  for (auto* c : {&mass, &volume, &p_over_rho2}) c->resize(n);
  boundary.resize(n);
}

void PairFields::resize_transport(std::size_t n) {
  for (int d = 0; d < kDimension; ++d) dv[d].resize(n);
  if (single.size() == n) single_transport.resize(n);  // the mixed-precision loop's rows
  else single_transport.clear();
}

namespace {
// A particle's single-precision row of the mixed pair loop (inv_rho2 unused there).
__attribute__((always_inline)) inline PairFields::SingleRow single_row(const Vec& moving, const Vec& w, double mass,
                                                                        double volume, double p_rho2) {
  PairFields::SingleRow row;
  for (int d = 0; d < kDimension; ++d) {
    row.v[d] = static_cast<float>(moving[d]);
    row.w[d] = static_cast<float>(w[d]);
  }
  row.mass = static_cast<float>(mass);
  row.volume = static_cast<float>(volume);
  row.p_rho2 = static_cast<float>(p_rho2);
  row.inv_rho2 = 0.0f;
  return row;
}
}  // namespace

// Continuity sees how particles really move: boundary particles keep their
// positions, so their kinematic velocity (v) is zero even on a moving
// wall (a belt: its surface slides but does not move). The prescribed wall
// velocity acts through the viscous term (viscous_velocity). Otherwise the
// ends of a cavity lid pump density without bound into their end particles.
// An open boundary's buffer particles move with the velocity their face
// gives them (imposed at an inflow, extrapolated at an outflow), and the
// viscous term sees that same velocity: they have no ghost velocity.
double pack_pair_fields(const ParticleSet& p, const std::vector<Vec>& level, const std::vector<Vec>& viscous_velocity,
                        PairFields& f, bool single_precision_rows, const std::vector<Vec>* background_acceleration,
                        double dt) {
  const std::size_t n = p.size();
  f.resize(n);
  if (single_precision_rows) f.single.resize(n);
  else f.single.clear();
  const bool transport = background_acceleration != nullptr;
  if (transport) f.resize_transport(n);
  // Every field written once, from locals: the stores through f's vectors
  // (one of them of bytes, which may alias anything) kept the compiler from
  // holding the values in registers, and this pass is bound by its stores.
  double *r[kDimension], *vel[kDimension], *wv[kDimension], *dvs[kDimension];
  for (int d = 0; d < kDimension; ++d) {
    r[d] = f.r[d].data();
    vel[d] = f.v[d].data();
    wv[d] = f.w[d].data();
    dvs[d] = transport ? f.dv[d].data() : nullptr;
  }
  double *mass = f.mass.data(), *volume = f.volume.data(), *p_rho2 = f.p_over_rho2.data();
  std::uint8_t* boundary = f.boundary.data();
  PairFields::SingleRow* single = single_precision_rows ? f.single.data() : nullptr;
  PairFields::SingleTransportRow* single_transport = transport && single ? f.single_transport.data() : nullptr;
  double max_speed2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_speed2)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec v = p.velocity[i];
    max_speed2 = std::max(max_speed2, v.squaredNorm());
    const bool fluid = is_fluid(p.kind[i]);
    const bool buffer = is_buffer(p.kind[i]);
    const Vec moving = fluid || buffer ? v : Vec::Zero();
    const Vec w = buffer ? v : (fluid ? level[i] : viscous_velocity[i]);
    for (int d = 0; d < kDimension; ++d) {
      r[d][i] = p.position[i][d];
      vel[d][i] = moving[d];
      wv[d][i] = w[d];
    }
    const double inv_rho = 1.0 / p.density[i];
    const double m = p.mass[i], vol = m * inv_rho, p_r2 = p.pressure[i] * inv_rho * inv_rho;
    mass[i] = m;
    volume[i] = vol;
    p_rho2[i] = p_r2;
    boundary[i] = fluid ? kFluidPair : (buffer ? kBufferPair : kWallPair);
    const Vec dv = transport ? transport_correction_of((*background_acceleration)[i], dt, fluid) : Vec::Zero();
    if (transport)
      for (int d = 0; d < kDimension; ++d) dvs[d][i] = dv[d];
    if (!single) continue;
    PairFields::SingleRow row = single_row(moving, w, m, vol, p_r2);
    if (single_transport)  // built in the local row: the stored one is written once
      PairFields::set_single_transport_fields(moving, transport_row(moving, dv, vol / m), row, single_transport[i]);
    single[i] = row;
  }
  return std::sqrt(max_speed2);
}

void pack_transport_fields(const std::vector<Vec>& background_acceleration, double dt, PairFields& f) {
  const std::size_t n = f.size();
  f.resize_transport(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    f.set_transport_correction(i, transport_correction_of(background_acceleration[i], dt, !f.boundary[i]));
}

void pack_food_fields(const ParticleSet& p, PairFields& f) {
  const std::size_t n = p.size();
  f.food.resize(n);
  f.density.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    f.food[i] = p.food[i];
    f.density[i] = p.density[i];
  }
}

void pack_diffusion_fields(const ParticleSet& p, double reference_density, PairFields& f) {
  const std::size_t n = p.size();
  f.single_diffusion.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double rho = p.density[i];
    f.single_diffusion[i] = {static_cast<float>(rho - reference_density),
                             is_fluid(p.kind[i]) ? static_cast<float>(p.mass[i] / rho) : 0.0f};
  }
}

double max_speed(const ParticleSet& p) {
  double m2 = 0.0;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(max : m2)
  for (std::size_t i = 0; i < n; ++i) m2 = std::max(m2, p.velocity[i].squaredNorm());
  return std::sqrt(m2);
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
