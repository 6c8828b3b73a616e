#include "coralsph/fluid/open_boundaries.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "coralsph/fluid/equations/equation_of_state.hpp"
#include "coralsph/core/shapes.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

namespace {
// The log law's u at the height z above the bed: u*/kappa ln(z / z0), 0 below z0.
double log_law_speed(const OpenBoundarySettings& b, double z) {
  return z > b.roughness_length ? b.friction_velocity / kVonKarman * std::log(z / b.roughness_length) : 0.0;
}
}  // namespace

double inflow_profile_speed(const OpenBoundarySettings& b, double y) {
  const double y0 = b.from[kUp], y1 = b.to[kUp];
  const double sign = b.side == WallSide::left ? 1.0 : -1.0;  // into the domain
  double u = 0.0;
  switch (b.profile) {
    case InflowProfile::uniform: u = b.speed; break;
    case InflowProfile::parabolic:
    case InflowProfile::duct: u = 4.0 * b.speed * (y - y0) * (y1 - y) / ((y1 - y0) * (y1 - y0)); break;
    case InflowProfile::log_law: u = log_law_speed(b, y - y0); break;  // above the bed at the segment's lower end
    case InflowProfile::table: {
      const std::vector<PlaneVec>& t = b.table;
      if (y <= t.front()[0]) u = t.front()[1];
      else if (y >= t.back()[0]) u = t.back()[1];
      else u = interpolate_rows(t, y);
      break;
    }
  }
  return sign * u;
}

double inflow_speed_at(const OpenBoundarySettings& b, const Vec& r) {
  const double bed = b.profile == InflowProfile::log_law ? bed_under_face(b, r) : std::nan("");
  if (!std::isnan(bed)) return (b.side == WallSide::left ? 1.0 : -1.0) * log_law_speed(b, r[kUp] - bed);
  const double u = inflow_profile_speed(b, r[kUp]);
  if (kDimension == 2 || b.profile != InflowProfile::duct) return u;
  const double y0 = b.from[1], y1 = b.to[1];
  return u * 4.0 * (r[1] - y0) * (y1 - r[1]) / ((y1 - y0) * (y1 - y0));
}

double inflow_ramp(const OpenBoundarySettings& b, double t) {
  return t < b.ramp_time ? 0.5 * (1.0 - std::cos(kPi * t / b.ramp_time)) : 1.0;
}

namespace {
OpenFace make_face(const OpenBoundarySettings& b, double dx) {
  OpenFace f;
  f.enabled = b.enabled;
  f.x = b.from[0];
  f.outward = b.side == WallSide::right ? 1.0 : -1.0;
  f.up_min = b.from[kUp];
  f.up_max = b.to[kUp];
  f.depth = b.layers * dx;
  return f;
}
}  // namespace

OpenBoundaries make_open_boundaries(const OpenBoundarySettings& inflow, const OpenBoundarySettings& outflow,
                                    double dx) {
  OpenBoundaries o;
  o.inflow_config = inflow;
  o.non_reflecting_outflow = outflow.enabled && outflow.non_reflecting;
  o.non_reflecting_inflow = inflow.enabled && inflow.non_reflecting;
  if (o.non_reflecting_inflow) o.inflow_face_speed = inflow_volume_flux(inflow, dx) / open_face_area(inflow);
  // The inflow's flux as a mean speed through the outflow's face (of another height, perhaps).
  if (o.non_reflecting_outflow)
    o.inflow_mean_speed = inflow_volume_flux(inflow, dx) / open_face_area(outflow);
  o.inflow = make_face(inflow, dx);
  o.outflow = make_face(outflow, dx);
  return o;
}

int buffer_rows(const OpenBoundarySettings& b, double dx) {
  return static_cast<int>(std::floor((b.to[kUp] - b.from[kUp]) / dx + 1e-6));
}

double buffer_row_y(const OpenBoundarySettings& b, int row, double dx) { return b.from[kUp] + (row + 0.5) * dx; }

int buffer_lateral_rows(const OpenBoundarySettings& b, double dx) {
  return kDimension == 3 ? static_cast<int>(std::floor((b.to[1] - b.from[1]) / dx + 1e-6)) : 1;
}

Vec buffer_point(const OpenBoundarySettings& b, int k, int m, int j, double dx) {
  Vec r = Vec::Zero();
  r[0] = b.from[0] + (b.side == WallSide::right ? 1.0 : -1.0) * (k + 0.5) * dx;
  if constexpr (kDimension == 3) r[1] = b.from[1] + (m + 0.5) * dx;
  r[kUp] = buffer_row_y(b, j, dx);
  return r;
}

double bed_under_face(const OpenBoundarySettings& b, const Vec& r) {
  if (kDimension == 2 || !b.bed.enabled) return std::nan("");
  Vec on_face = r;
  on_face[0] = b.from[0];
  return seabed_height(b.bed, on_face);
}

bool below_bed_under_face(const OpenBoundarySettings& b, const Vec& r) {
  return r[kUp] < bed_under_face(b, r);  // false for NaN
}

std::vector<Vec> buffer_points(const OpenBoundarySettings& b, double dx) {
  std::vector<Vec> out;
  const int rows = buffer_rows(b, dx), lateral = buffer_lateral_rows(b, dx);
  for (int k = 0; k < b.layers; ++k)
    for (int m = 0; m < lateral; ++m)
      for (int j = 0; j < rows; ++j) {
        const Vec r = buffer_point(b, k, m, j, dx);
        if (!below_bed_under_face(b, r)) out.push_back(r);
      }
  return out;
}

double inflow_volume_flux(const OpenBoundarySettings& b, double dx) {
  double sum = 0.0;
  for (int m = 0; m < buffer_lateral_rows(b, dx); ++m)
    for (int j = 0; j < buffer_rows(b, dx); ++j) {
      const Vec r = buffer_point(b, 0, m, j, dx);
      if (!below_bed_under_face(b, r)) sum += std::abs(inflow_speed_at(b, r));
    }
  return sum * std::pow(dx, kDimension - 1);
}

double open_face_area(const OpenBoundarySettings& b) {
  const double height = b.to[kUp] - b.from[kUp];
  return kDimension == 3 ? height * (b.to[1] - b.from[1]) : height;
}

void add_buffer_particles(const OpenBoundarySettings& inflow, const OpenBoundarySettings& outflow, double dx,
                          double density, ParticleSet& p) {
  const double mass = density * std::pow(dx, kDimension);
  for (int which = 0; which < 2; ++which) {
    const OpenBoundarySettings& b = which == 0 ? inflow : outflow;
    if (!b.enabled) continue;
    const Kind kind = which == 0 ? Kind::inflow_buffer : Kind::outflow_buffer;
    for (const Vec& r : buffer_points(b, dx)) {
      Vec v = Vec::Zero();
      if (which == 0) v[0] = inflow_ramp(b, 0.0) * inflow_speed_at(b, r);
      p.push_back(r, v, density, mass, kind);
    }
  }
}

namespace {
// Calls f(cell) for every cell of the box lo..hi (inclusive) in the grid's cell order.
template <class F>
void for_each_cell_in_box(const CellGrid& grid, const Cell& lo, const Cell& hi, F&& f) {
  const std::array<int, kDimension> axis = grid.axis_order();
  Cell c = lo;
  while (true) {
    f(static_cast<const Cell&>(c));
    int l = 0;
    while (l < kDimension && ++c[axis[l]] > hi[axis[l]]) c[axis[l]] = lo[axis[l]], ++l;
    if (l == kDimension) return;
  }
}

// Shepard averages of the fluid's density and velocity around point.
struct FluidAverage {
  double weight = 0.0, density = 0.0;
  Vec velocity = Vec::Zero();
};

FluidAverage fluid_average(const ParticleSet& p, const CellGrid& grid, const WendlandKernel& kernel,
                           const Vec& point) {
  const double support2 = kernel.support_radius() * kernel.support_radius();
  FluidAverage a;
  for_each_neighbour_range(grid, cell_of_point(grid, point), [&](std::uint32_t b, std::uint32_t e, const Vec& s) {
    for (std::uint32_t j = b; j < e; ++j) {
      if (!is_fluid(p.kind[j])) continue;
      const Vec d = (point - s) - p.position[j];
      const double r2 = d.squaredNorm();
      if (r2 >= support2) continue;
      const double w = kernel.value(std::sqrt(r2));
      a.weight += w;
      a.density += w * p.density[j];
      a.velocity += w * p.velocity[j];
    }
  });
  return a;
}
}  // namespace

namespace {
// The mean of value(i) over the fluid particles i within width of face.
template <class Value>
double face_strip_mean(const ParticleSet& p, const CellGrid& grid, const OpenFace& face, double width,
                       const Communicator& comm, Value&& value) {
  // Only the cells that cover the strip, in cell order and on one thread, so
  // that the sum is the same on any number of threads; of a decomposed run's
  // grid only its owned layers, whose terms joined in rank order are one
  // process's order (the slab axis is the outermost of the cell order).
  // The strip widened by the grid's slack: a particle may be that far from its cell.
  const double x_near = face.x - face.outward * width, slack = grid.slack;
  Vec corner_lo = grid.origin, corner_hi = grid.origin;
  corner_lo[0] = std::min(face.x, x_near) - slack;
  corner_lo[kUp] = face.up_min - slack;
  corner_hi[0] = std::max(face.x, x_near) + slack;
  corner_hi[kUp] = face.up_max + slack;
  Cell lo = cell_of_point(grid, corner_lo), hi = cell_of_point(grid, corner_hi);
  if constexpr (kDimension == 3) {  // the strip spans the lateral axis
    lo[1] = 0;
    hi[1] = grid.cells[1] - 1;
  }
  const int slab = grid.slab_axis();
  if (grid.decomposed()) {
    lo[slab] = std::max(lo[slab], grid.owned_begin);
    hi[slab] = std::min(hi[slab], grid.owned_layer_end() - 1);
  }
  std::vector<double> term;
  if (lo[slab] <= hi[slab])
    for_each_cell_in_box(grid, lo, hi, [&](const Cell& cell) {
      const int c = grid.cell_index(cell);
      for (std::uint32_t i = grid.cell_start[c]; i < grid.cell_start[c + 1]; ++i) {
        const Vec& r = p.position[i];
        if (!is_fluid(p.kind[i]) || r[kUp] < face.up_min || r[kUp] > face.up_max) continue;
        const double inside = -face.outward * (r[0] - face.x);
        if (inside < 0.0 || inside >= width) continue;
        term.push_back(value(i));
      }
    });
  const std::vector<double> all = all_doubles(comm, term);
  double sum = 0.0;
  for (double t : all) sum += t;
  return all.empty() ? 0.0 : sum / static_cast<double>(all.size());
}

}  // namespace

double outflow_face_speed(const ParticleSet& p, const CellGrid& grid, const OpenFace& face, double width,
                          const Communicator& comm) {
  return face_strip_mean(p, grid, face, width, comm, [&](std::size_t i) { return face.outward * p.velocity[i][0]; });
}

double inflow_face_pressure(const ParticleSet& p, const CellGrid& grid, const OpenFace& face, double width,
                            const Communicator& comm) {
  return face_strip_mean(p, grid, face, width, comm, [&](std::size_t i) { return p.pressure[i]; });
}

namespace {
// A non-reflecting inflow's scale of its profile: 1 - w / U_face, w the
// speed of the plane wave leaving upstream (update_buffer_fields).
double inflow_wave_scale(double face_pressure, double mean_pressure, double mean_speed, const FluidProperties& fluid) {
  if (!(mean_speed > 0.0)) return 1.0;
  const double wave_speed = (face_pressure - mean_pressure) / (fluid.reference_density * fluid.sound_speed);
  return std::max(1.0 - wave_speed / mean_speed, 0.0);
}
}  // namespace

double update_buffer_fields(ParticleSet& p, const CellGrid& grid, const WendlandKernel& kernel,
                            const FluidProperties& fluid, const OpenBoundaries& o, double time,
                            double inflow_mean_pressure, const Communicator& comm) {
  const std::size_t n = p.size();
  const double ramp = inflow_ramp(o.inflow_config, time);
  // The outflow's density: rho0 (p = p_b), or with non_reflecting the
  // pressure of an outgoing plane wave, p_b + rho0 c (u_face - U_in): the
  // characteristic p - rho0 c u that would come back in is held at its
  // undisturbed value, so a plane sound wave leaves instead of standing
  // between the inlet and the outlet (docs/open_boundaries.md §3).
  double outflow_density = fluid.reference_density;
  if (o.non_reflecting_outflow) {
    const double u_face = outflow_face_speed(p, grid, o.outflow, kernel.support_radius(), comm);
    const double wave = fluid.reference_density * fluid.sound_speed * (u_face - ramp * o.inflow_mean_speed);
    outflow_density = tait_density(wave, fluid.reference_density, fluid.tait_pressure_constant());
  }
  // A non-reflecting inflow: the face's mean speed less that of a plane
  // wave leaving upstream, (p_face - p_mean) / (rho0 c), so that the
  // characteristic that comes in holds its mean: the profile scaled by
  // 1 - that speed / the profile's mean (never below 0). Scaled, not added:
  // beside a wall the profile's speed is near 0, and an added speed ran
  // backwards there (the cylinder's buffer particles left at start-up).
  double face_pressure = 0.0, inflow_scale = 1.0;
  if (o.non_reflecting_inflow) {
    face_pressure = inflow_face_pressure(p, grid, o.inflow, kernel.support_radius(), comm);
    inflow_scale = inflow_wave_scale(face_pressure, inflow_mean_pressure, ramp * o.inflow_face_speed, fluid);
  }
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    const Kind k = p.kind[i];
    if (!is_buffer(k)) continue;
    const OpenFace& f = k == Kind::inflow_buffer ? o.inflow : o.outflow;
    Vec mirror = p.position[i];
    mirror[0] = 2.0 * f.x - mirror[0];
    const FluidAverage a = fluid_average(p, grid, kernel, mirror);
    if (k == Kind::inflow_buffer) {
      // Imposed velocity; pressure of zero gradient across the face.
      p.velocity[i] = Vec::Zero();
      p.velocity[i][0] = ramp * inflow_speed_at(o.inflow_config, p.position[i]);
      p.velocity[i][0] *= inflow_scale;  // 1 with the profile imposed
      if (a.weight > 0.0) p.density[i] = a.density / a.weight;
    } else {
      // Velocity of zero gradient, along x only: the flow leaves through the
      // vertical face. With the fluid's vertical velocity too, a buffer
      // particle beside a wall could drift into its layers (buffer particles
      // feel no wall), come back into the domain there as fluid and be pressed
      // out through the wall (coral_current's outflow corner). The do-nothing
      // pressure p = p_b (rho = rho0).
      if (a.weight > 0.0) {
        p.velocity[i] = Vec::Zero();
        p.velocity[i][0] = a.velocity[0] / a.weight;
      }
      p.density[i] = outflow_density;
    }
    p.velocity_previous[i] = p.velocity[i];
    p.density_previous[i] = p.density[i];
    p.pressure[i] = fluid.pressure(p.density[i]);
  }
  return face_pressure;
}

void clamp_transport_near_inflow(PairFields& f, const OpenBoundaries& o, double width) {
  if (!o.inflow.enabled) return;
  const OpenFace& face = o.inflow;
  const std::size_t n = f.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (f.boundary[i] || -face.outward * (f.r[0][i] - face.x) >= width) continue;
    if (-face.outward * f.dv[0][i] < 0.0) {  // only the part against the inflow
      Vec dv = f.transport_correction(i);
      dv[0] = 0.0;
      f.set_transport_correction(i, dv);
    }
  }
}

void find_crossings(ParticleSet& p, const OpenBoundaries& o, double time, std::size_t begin, std::size_t end,
                    CrossingScratch& c) {
  const double ramp = inflow_ramp(o.inflow_config, time);
  c.keep.clear();
  c.entered.clear();
  c.mass_in.clear();
  c.mass_out.clear();
  c.removed = c.reflected = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool tally = i >= begin && i < end;
    const Vec& r = p.position[i];
    Kind& k = p.kind[i];
    if (k == Kind::inflow_buffer && !o.inflow.beyond(r)) {
      k = Kind::fluid;
      if (tally) c.mass_in.push_back(p.mass[i]), c.entered.push_back(static_cast<std::uint32_t>(i));
    } else if (k == Kind::fluid && o.inflow.enabled && o.inflow.beyond(r)) {
      // Pushed back behind the inflow face, which admits no outflow (u >= 0
      // into the domain, validated): mirrored back in with the imposed speed.
      p.position[i][0] = 2.0 * o.inflow.x - r[0];
      p.velocity[i][0] = ramp * inflow_speed_at(o.inflow_config, r);
      if (tally) ++c.reflected;
    } else if (k == Kind::fluid && o.outflow.enabled && o.outflow.beyond(r)) {
      k = Kind::outflow_buffer;
      if (tally) c.mass_out.push_back(p.mass[i]);
    } else if (k == Kind::outflow_buffer && !o.outflow.beyond(r)) {
      k = Kind::fluid;
      if (tally) c.mass_out.push_back(-p.mass[i]);
    }
    if (!tally) continue;
    if (k == Kind::outflow_buffer && o.outflow.past_buffer(r)) ++c.removed;
    else c.keep.push_back(static_cast<std::uint32_t>(i));
  }
}

void replace_crossed(ParticleSet& p, const OpenBoundaries& o, std::uint64_t first_id, CrossingScratch& c,
                     ParticleSet& compaction) {
  // A new buffer particle behind each one that entered: the column stays full.
  for (std::uint32_t i : c.entered) {
    Vec r = p.position[i];
    r[0] += o.inflow.outward * o.inflow.depth;
    const std::size_t j = p.size();
    p.push_back(r, p.velocity[i], p.density[i], p.mass[i], Kind::inflow_buffer);
    p.id[j] = first_id++;
    // The water upstream moved as the one it follows: the same window sums
    // (in_growth_window), so that it enters with a mean over the whole window.
    p.speed_sum[j] = p.speed_sum[i];
    p.food_sum[j] = p.food_sum[i];
    c.keep.push_back(static_cast<std::uint32_t>(j));
  }
  if (c.keep.size() != p.size()) permute(p, c.keep, compaction);
}

bool cross_open_faces(ParticleSet& p, const OpenBoundaries& o, double time, OpenFlux& flux, CrossingScratch& c,
                      ParticleSet& compaction) {
  const std::size_t n = p.size();
  find_crossings(p, o, time, 0, n, c);
  for (double m : c.mass_in) flux.mass_in += m;
  for (double m : c.mass_out) flux.mass_out += m;
  flux.removed += c.removed;
  flux.reflected += c.reflected;
  const bool changed = c.keep.size() != n || !c.entered.empty();
  replace_crossed(p, o, flux.next_id, c, compaction);
  flux.next_id += c.entered.size();
  return changed;
}

namespace {
// One rank's tallies as they travel: counts, then the mass increments.
enum CrossingHeader { kMassIn, kMassOut, kEntered, kRemoved, kReflected, kKept, kHeader };
}  // namespace

bool cross_open_faces(ParticleSet& p, const OpenBoundaries& o, double time, OpenFlux& flux, CrossingScratch& c,
                      ParticleSet& compaction, SlabDecomposition& d, const CellGrid& grid) {
  const auto [begin, end] = grid.owned_particles(p.size());
  // Every particle, halo copies included, crosses as its owner does (the
  // decision is the particle's own); the owners tally.
  find_crossings(p, o, time, begin, end, c);
  const std::size_t kept = c.keep.size();
  std::vector<double> mine{static_cast<double>(c.mass_in.size()), static_cast<double>(c.mass_out.size()),
                           static_cast<double>(c.entered.size()), static_cast<double>(c.removed),
                           static_cast<double>(c.reflected), static_cast<double>(kept)};
  mine.insert(mine.end(), c.mass_in.begin(), c.mass_in.end());
  mine.insert(mine.end(), c.mass_out.begin(), c.mass_out.end());
  const std::vector<double> all = all_doubles(d.comm, mine);
  // The ranks' owned particles in rank order are one process's order: the
  // masses summed and the new ids given in it.
  std::uint64_t entered = 0, first_id = flux.next_id;
  int marked_rank = -1, fallback_rank = -1;  // the first rank with a kept particle, else with a new one
  bool changed = false;
  const double* r = all.data();
  for (int q = 0; q < d.comm.size; ++q) {
    const double* header = r;
    r += kHeader;
    for (std::size_t k = 0; k < static_cast<std::size_t>(header[kMassIn]); ++k) flux.mass_in += *r++;
    for (std::size_t k = 0; k < static_cast<std::size_t>(header[kMassOut]); ++k) flux.mass_out += *r++;
    if (q == d.comm.rank) first_id = flux.next_id + entered;
    entered += static_cast<std::uint64_t>(header[kEntered]);
    flux.removed += static_cast<std::uint64_t>(header[kRemoved]);
    flux.reflected += static_cast<std::uint64_t>(header[kReflected]);
    changed = changed || header[kRemoved] > 0 || header[kEntered] > 0;
    if (marked_rank < 0 && header[kKept] > 0) marked_rank = q;
    if (fallback_rank < 0 && header[kKept] + header[kEntered] > 0) fallback_rank = q;
  }
  flux.next_id += entered;
  // Nothing added or removed anywhere: the set and its halo stand as they are.
  if (!changed) return false;
  // The rank keeps its own particles that stay, then the new ones; the halo
  // is rebuilt at the next sort, which the marker below asks for.
  replace_crossed(p, o, first_id, c, compaction);
  d.owned_only = true;
  d.owned_kept = kept;
  // One process marks its first particle (solver.cpp): the first kept one, on the lowest rank that has one.
  if ((marked_rank >= 0 ? marked_rank : fallback_rank) == d.comm.rank && p.size() > 0)
    p.grid_position[0] = Vec::Constant(std::numeric_limits<double>::quiet_NaN());
  return true;
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
