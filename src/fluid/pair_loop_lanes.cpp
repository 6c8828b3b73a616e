// The mixed-precision pair loop: its hot lane loop and the lane helpers in
// one translation unit, so that they inline into it.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "coralsph/fluid/detail/pair_terms.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {
namespace detail {
namespace {

// The mixed-precision pair loop (compute_interactions) of the paper's scheme
// and of the transport velocity: kLanes fluid particles at once, consecutive
// in one row of cells (2D) or in the rows of a tile (3D: LaneGroup), each
// neighbour j against all of them in single precision (the group is the
// vector, j is broadcast: no gathers), positions relative to the group's
// first particle. The union of the group's blocks, cut to the cells within
// the support of the group's box (LaneBlock), holds about 4.5 times a
// lane's neighbours as candidates in 2D (5.4 in 3D), a price the vectors
// more than pay back; the lane count suits the CPU's vector width
// (kPairLanes; the timings in docs/performance.md).
constexpr int kLanes = kPairLanes;
constexpr std::size_t kLaneBytes = sizeof(float) * kLanes;  // one vector's alignment

// A lane group: at most kLanes particles in runs of consecutive ones, one
// run in 2D (within one row of cells), in 3D one in each row of a tile of
// 2 x 2 rows (along the numbering's middle and outermost axes, y and z by
// default) over the same cells along its row axis: a compact group,
// whose union of blocks holds 1.6 times fewer candidates than a run of the
// same particles along one row (the lanes evaluate every candidate).
constexpr int kLaneRuns = kDimension == 3 ? 4 : 1;
struct LaneGroup {
  std::uint32_t begin[kLaneRuns], end[kLaneRuns];
  template <class F>
  void for_each_particle(F&& f) const {
    for (int k = 0; k < kLaneRuns; ++k)
      for (std::uint32_t i = begin[k]; i < end[k]; ++i) f(i);
  }
};

// The groups as InteractionRates::lane_groups stores them: 2 kLaneRuns
// numbers each (its reused storage: no allocation in the time loop).
constexpr std::size_t kGroupWords = 2 * kLaneRuns;
void push_group(const LaneGroup& g, std::vector<std::uint32_t>& out) {
  for (int k = 0; k < kLaneRuns; ++k) {
    out.push_back(g.begin[k]);
    out.push_back(g.end[k]);
  }
}
LaneGroup group_at(const std::vector<std::uint32_t>& groups, std::size_t index) {
  LaneGroup g;
  const std::uint32_t* w = groups.data() + index * kGroupWords;
  for (int k = 0; k < kLaneRuns; ++k) {
    g.begin[k] = w[2 * k];
    g.end[k] = w[2 * k + 1];
  }
  return g;
}

// The group's particles as the lanes hold them; an unused lane (no particle,
// or a boundary particle) sits far away, beyond every candidate's support.
// v: the velocity continuity sees (the transport velocity with it).
struct LaneParticles {
  alignas(kLaneBytes) float r[kDimension][kLanes];  // m, relative to the group's origin
  alignas(kLaneBytes) float v[kDimension][kLanes];
  alignas(kLaneBytes) float w[kDimension][kLanes];
  alignas(kLaneBytes) float p_rho2[kLanes];
  alignas(kLaneBytes) float drho[kLanes];  // rho - rho0, with the delta-SPH term
};

// The constants of the lanes' pair terms (PairConstants in float).
struct LaneConstants {
  float support2, half_inv_h, grad_factor, eta2;
  float hydrostatic[kDimension];  // PairConstants::hydrostatic, with the delta-SPH term
};

// Neighbour j as the lanes see it: its position relative to the group's
// origin (the origin minus the range's periodic shift), its single row, and
// with the transport velocity its transport row, with the delta-SPH term
// its diffusion row.
struct LaneNeighbour {
  float r[kDimension];
  PairFields::SingleRow row;
  PairFields::SingleTransportRow transport;
  PairFields::SingleDiffusionRow diffusion;
};

template <bool kTransport, bool kDiffusion>
inline LaneNeighbour lane_neighbour(const PairArrays& a, std::uint32_t j, const Components& origin) {
  LaneNeighbour n;
  for (int d = 0; d < kDimension; ++d) n.r[d] = static_cast<float>(a.r[d][j] - origin[d]);
  n.row = a.single[j];
  if (kTransport) n.transport = a.single_transport[j];
  if (kDiffusion) n.diffusion = a.single_diffusion[j];
  return n;
}

// The sums of a lane, one row of the group's sums each: drho, the
// acceleration, grad C, the Morris sum and its moment, and the transport
// velocity's M and neighbours' part of a_b (zero without it); 12 in 2D, 17 in 3D.
constexpr int kSumDrho = 0, kSumA = 1, kSumGc = kSumA + kDimension, kSumMorris = kSumGc + kDimension;
constexpr int kSumLap = kSumMorris + kDimension, kSumTm = kSumLap + 1, kSumTb = kSumTm + kDimension;
constexpr int kLaneSums = kSumTb + kDimension;
// The delta-SPH sum: the transport velocity's first row without it (a
// row that costs nothing more), one more row with it.
template <bool kTransport>
constexpr int kSumDiffusionOf = kTransport ? kLaneSums : kSumTm;
template <bool kTransport, bool kDiffusion>
constexpr int kLaneSumsOf = kLaneSums + (kTransport && kDiffusion ? 1 : 0);

// One lane's particle: position (relative to the group's origin), velocity,
// viscous velocity and p / rho^2, as plain floats.
struct LaneParticle {
  float r[kDimension], v[kDimension], w[kDimension], p_rho2, drho;
};

// One lane's pair terms with neighbour n: add_fluid_pair's in float, with
// zero weight beyond the support (no branch), on the lane's sums s (kSum*).
// Plain floats in and out (the lane loop copies them from and to the
// group's rows): GCC vectorises the lane loop only so.
template <bool kTransport, bool kGradient, bool kDiffusion>
__attribute__((always_inline)) inline void add_lane_pair(const LaneParticle& pi, const LaneNeighbour& n,
                                                         const LaneConstants& k,
                                                         float (&s)[kLaneSumsOf<kTransport, kDiffusion>]) {
  float d[kDimension];
  for (int q = 0; q < kDimension; ++q) d[q] = pi.r[q] - n.r[q];
  float r2 = d[0] * d[0];
  for (int q = 1; q < kDimension; ++q) r2 += d[q] * d[q];
  const float ratio = r2 / (r2 + k.eta2);  // Morris's factor: beside the square root, not after it
  const float t = 1.0f - std::sqrt(r2) * k.half_inv_h;
  const float fw = ((r2 < k.support2 ? k.grad_factor : 0.0f) * t) * (t * t);  // core/kernel.hpp
  const float m_fw = n.row.mass * fw, v_fw = n.row.volume * fw;
  float u = (pi.v[0] - n.row.v[0]) * d[0];
  for (int q = 1; q < kDimension; ++q) u += (pi.v[q] - n.row.v[q]) * d[q];
  s[kSumDrho] += m_fw * u;  // Eq. 3 (with v~ for the transport velocity)
  if (kTransport) {
    for (int q = 0; q < kDimension; ++q) s[kSumTm + q] += m_fw * d[q];  // add_transport_moment
    float qd = n.transport.q[0] * d[0];
    for (int q = 1; q < kDimension; ++q) qd += n.transport.q[q] * d[q];
    const float w = m_fw * qd;  // add_transport_momentum_neighbour
    for (int q = 0; q < kDimension; ++q) s[kSumA + q] += w * n.transport.v[q];
    const float b = m_fw * n.row.inv_rho2;  // add_background_pressure_neighbour
    for (int q = 0; q < kDimension; ++q) s[kSumTb + q] += b * d[q];
  }
  if (kTransport) {
    // Eq. 4 without i's own p_i / rho_i^2, which multiplies the moment M
    // (fluid_group_rates adds it): one operation less a pair.
    const float pressure = n.row.p_rho2 * m_fw;
    for (int q = 0; q < kDimension; ++q) s[kSumA + q] -= pressure * d[q];
  } else {
    const float pressure = -(pi.p_rho2 + n.row.p_rho2) * m_fw;  // Eq. 4
    for (int q = 0; q < kDimension; ++q) s[kSumA + q] += pressure * d[q];
  }
  if (kGradient) {
    for (int q = 0; q < kDimension; ++q) s[kSumGc + q] += v_fw * d[q];  // Eq. 10
  }
  const float morris = v_fw * ratio;
  for (int q = 0; q < kDimension; ++q) s[kSumMorris + q] += morris * (pi.w[q] - n.row.w[q]);
  s[kSumLap] += morris * r2;
  if (kDiffusion) {  // density_diffusion_term without its factor -2 delta h c (fluid_group_rates)
    float hydrostatic = k.hydrostatic[0] * d[0];
    for (int q = 1; q < kDimension; ++q) hydrostatic += k.hydrostatic[q] * d[q];
    s[kSumDiffusionOf<kTransport>] += (n.diffusion.drho - pi.drho + hydrostatic) * (n.diffusion.fluid_volume * fw);
  }
}

// One pass of the lane loop: every lane's pair terms with n0 (and n1 with
// kTwo). Each lane's particle and sums are copied into plain local floats:
// through the structs GCC does not vectorise the loop.
template <bool kTransport, bool kGradient, bool kDiffusion, bool kTwo>
__attribute__((always_inline)) inline void add_lane_neighbours(const LaneParticles& p, const LaneNeighbour& n0, const LaneNeighbour& n1,
                                const LaneConstants& k, float (&sums)[kLaneSumsOf<kTransport, kDiffusion>][kLanes]) {
  constexpr int kSums = kLaneSumsOf<kTransport, kDiffusion>;
#pragma omp simd
  for (int l = 0; l < kLanes; ++l) {
    LaneParticle pi;
    for (int q = 0; q < kDimension; ++q) {
      pi.r[q] = p.r[q][l];
      pi.v[q] = p.v[q][l];
      pi.w[q] = p.w[q][l];
    }
    pi.p_rho2 = p.p_rho2[l];
    pi.drho = kDiffusion ? p.drho[l] : 0.0f;
    // Unrolled before the lane loop is vectorised: 17 sums in 3D are more
    // than GCC unrolls by itself, and it then vectorises these copies instead.
    float s[kSums];
#pragma GCC unroll 32
    for (int q = 0; q < kSums; ++q) s[q] = sums[q][l];
    add_lane_pair<kTransport, kGradient, kDiffusion>(pi, n0, k, s);
    if (kTwo) add_lane_pair<kTransport, kGradient, kDiffusion>(pi, n1, k, s);
#pragma GCC unroll 32
    for (int q = 0; q < kSums; ++q) sums[q][l] = s[q];
  }
}

// Adds the lanes' terms with the candidates [b, e) of one cell row to the
// lanes' sums (float).
template <bool kTransport, bool kGradient, bool kDiffusion>
inline void add_lane_row(const PairArrays& a, const LaneParticles& p, const LaneConstants& constants,
                         std::uint32_t b, std::uint32_t e, const Components& origin,
                         float (&sums)[kLaneSumsOf<kTransport, kDiffusion>][kLanes]) {
  const LaneConstants k = constants;
  std::uint32_t j = b;
  for (; j + 1 < e; j += 2) {  // two neighbours a pass: two independent chains for the scheduler
    const LaneNeighbour n0 = lane_neighbour<kTransport, kDiffusion>(a, j, origin);
    const LaneNeighbour n1 = lane_neighbour<kTransport, kDiffusion>(a, j + 1, origin);
    add_lane_neighbours<kTransport, kGradient, kDiffusion, true>(p, n0, n1, k, sums);
  }
  if (j < e) {
    const LaneNeighbour n0 = lane_neighbour<kTransport, kDiffusion>(a, j, origin);
    add_lane_neighbours<kTransport, kGradient, kDiffusion, false>(p, n0, n0, k, sums);
  }
}

// The cells around a group's fluid lanes: the block of their current cells
// (lo..hi), cut to those that may hold a particle within the support of
// their box (reach, BlockReach). The whole block holds 1.48 times the cut
// one's candidates in 3D, 1.11 times in 2D (coralsph_bench, 40 000
// particles). A candidate beyond the support adds +0 or -0 to every lane's
// sums, which leaves a sum that began at +0 as it is: leaving it out
// changes no bit. The margin covers the float rounding of r2.
struct LaneBlock {
  Cell lo, hi;  // hi[0] < 0: no fluid lane
  BlockReach reach;
};

// Fills the lanes with the group's count particles index[] (LaneParticles,
// relative to r0; their rho - rho0 with the delta-SPH term) and returns their block.
// Inlined by force, as store_fluid_rates: with the walks of the other cell
// numberings beside the default's, GCC leaves both out of line.
template <bool kDiffusion>
__attribute__((always_inline)) inline LaneBlock load_lanes(const PairArrays& a, const PairConstants& c,
                                                           const CellGrid& grid, const std::uint32_t (&index)[kLanes],
                                                           int count, const Components& r0, LaneParticles& p) {
  // An unused lane 10^4 supports away: beyond every candidate, with its
  // kernel terms finite in float (1 - r / 2h about -10^4).
  const float far = static_cast<float>(2e4 * c.kernel.smoothing_length);
  LaneBlock block;
  for (int d = 0; d < kDimension; ++d) {
    block.lo[d] = grid.cells[d];
    block.hi[d] = -1;
  }
  block.reach.lo = Vec::Constant(1e300);
  block.reach.hi = Vec::Constant(-1e300);
  block.reach.radius2 = c.support2 * 1.0001;
  for (int l = 0; l < kLanes; ++l) {
    const std::size_t i = l < count ? index[l] : index[0];
    const bool used = l < count && !a.boundary[i];
    for (int d = 0; d < kDimension; ++d) {
      p.r[d][l] = used ? static_cast<float>(a.r[d][i] - r0[d]) : far;
      p.v[d][l] = used ? a.single[i].v[d] : 0.0f;
      p.w[d][l] = used ? a.single[i].w[d] : 0.0f;
    }
    p.p_rho2[l] = used ? a.single[i].p_rho2 : 0.0f;
    if (kDiffusion) p.drho[l] = used ? a.single_diffusion[i].drho : 0.0f;
    if (!used) continue;
    const Components ri = components_of(a.r, i);
    const Cell cell = cell_of_point(grid, ri);  // the block around each lane's current cell
    for (int d = 0; d < kDimension; ++d) {
      block.lo[d] = std::min(block.lo[d], cell[d]);
      block.hi[d] = std::max(block.hi[d], cell[d]);
      block.reach.lo[d] = std::min(block.reach.lo[d], ri[d]);
      block.reach.hi[d] = std::max(block.reach.hi[d], ri[d]);
    }
  }
  return block;
}

// The rates of the fluid particles of group g in mixed precision. Returns false, writing nothing, where the
// group's block does not fit the grid (a short periodic axis). The sums over
// the block in float (per-row sums in double cost speed and gain no accuracy
// that shows: docs/numerics.md), the per-particle terms in double.
template <bool kTransport, bool kGradient, bool kDiffusion>
inline bool fluid_group_rates(const PairArrays& a, const PairConstants& c, const CellGrid& grid, const LaneGroup& g,
                              InteractionRates& rates, double& max_acc2) {
  LaneParticles p;
  std::uint32_t index[kLanes];  // lane l holds particle index[l], l < count
  int count = 0;
  g.for_each_particle([&](std::uint32_t i) { index[count++] = i; });
  const Components r0 = components_of(a.r, index[0]);
  const LaneBlock block = load_lanes<kDiffusion>(a, c, grid, index, count, r0, p);
  if (block.hi[0] < 0) return true;  // no fluid in the group
  LaneConstants k{static_cast<float>(c.support2), static_cast<float>(c.kernel.half_inv_h),
                  static_cast<float>(c.kernel.grad_factor), static_cast<float>(c.eta2), {}};
  if (kDiffusion)
    for (int d = 0; d < kDimension; ++d) k.hydrostatic[d] = static_cast<float>(c.hydrostatic[d]);
  alignas(kLaneBytes) float sums[kLaneSumsOf<kTransport, kDiffusion>][kLanes] = {};
  if (!block_fits(grid, block.lo, block.hi)) return false;
  const auto add_row = [&](std::uint32_t b, std::uint32_t e, const Vec& s) {
    add_lane_row<kTransport, kGradient, kDiffusion>(a, p, k, b, e, shifted(r0, s), sums);
  };
  for_each_block_range_near(grid, block.lo, block.hi, block.reach, add_row);
  for (int l = 0; l < count; ++l) {
    const std::size_t i = index[l];
    if (a.boundary[i]) continue;
    FluidSums f;
    f.drho = sums[kSumDrho][l];
    for (int d = 0; d < kDimension; ++d) {
      f.a[d] = sums[kSumA + d][l];
      f.gc[d] = sums[kSumGc + d][l];
      f.morris.sum[d] = sums[kSumMorris + d][l];
      f.m[d] = sums[kSumTm + d][l];
      f.b[d] = sums[kSumTb + d][l];
    }
    f.morris.laplacian_moment = sums[kSumLap][l];
    if (kTransport) {  // i's own part of Eq. 4: -p_i / rho_i^2 M (add_lane_pair)
      for (int d = 0; d < kDimension; ++d) f.a[d] -= a.p_rho2[i] * f.m[d];
    }
    if (kDiffusion) rates.density_diffusion_rate[i] = -2.0 * c.diffusion_scale * sums[kSumDiffusionOf<kTransport>][l];
    const TransportMotion own{components_of(a.v, i), kTransport ? transport_row(a, i) : TransportRow{}};
    max_acc2 = std::max(max_acc2, store_fluid_rates<kTransport, false>(c, i, own, a.volume[i] / a.mass[i], f, rates));
  }
  return true;
}

// Appends the groups of kLanes consecutive particles of [b, e) (the last one shorter).
void add_run_groups(std::uint32_t b, std::uint32_t e, std::vector<std::uint32_t>& groups) {
  for (std::uint32_t s = b; s < e; s += kLanes) {
    LaneGroup g{};
    g.begin[0] = s;
    g.end[0] = std::min<std::uint32_t>(s + kLanes, e);
    push_group(g, groups);
  }
}

// The 3D groups of the tile of rows (y0, y0 + 1) x (z0, z0 + 1), y and z
// the numbering's middle and outermost axes (x, y, z by default): the cells
// along the row axis taken in order, as many as hold at most kLanes
// particles in the tile's rows together; a column of cells that alone holds
// more is split into runs of each row.
void add_tile_groups(const CellGrid& grid, int y0, int z0, std::vector<std::uint32_t>& groups) {
  const int ny = grid.cells[grid.axis_order()[1]];
  int rows[4], count = 0;
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      if (y0 + dy < ny && z0 + dz < grid.owned_layer_end())
        rows[count++] = (z0 + dz - grid.window_begin) * ny + y0 + dy;
  const int nx = grid.cells[grid.row_axis()];
  const auto start = [&](int row, int x) { return grid.cell_start[static_cast<std::size_t>(row) * nx + x]; };
  for (int x = 0; x < nx;) {
    std::uint32_t total = 0;
    int xe = x;
    for (; xe < nx; ++xe) {
      std::uint32_t column = 0;
      for (int r = 0; r < count; ++r) column += start(rows[r], xe + 1) - start(rows[r], xe);
      if (total + column > static_cast<std::uint32_t>(kLanes)) break;
      total += column;
    }
    if (xe == x) {  // one crowded column: its rows' runs
      for (int r = 0; r < count; ++r) add_run_groups(start(rows[r], x), start(rows[r], x + 1), groups);
      ++x;
      continue;
    }
    if (total > 0) {
      LaneGroup g{};
      for (int r = 0; r < count; ++r) {
        g.begin[r] = start(rows[r], x);
        g.end[r] = start(rows[r], xe);
      }
      push_group(g, groups);
    }
    x = xe;
  }
}

// The lane groups of a sorted grid's owned layers (LaneGroup): in 2D runs of at most
// kLanes consecutive particles within one row of cells, in 3D the tiles'
// groups. A function of the grid alone, so the sums do not depend on the
// thread count, nor on the ranks of a decomposed run, whose slabs begin at
// a layer where a process's rows (2D) and tiles (3D, even layers) begin.
// Stored as push_group does.
void make_lane_groups(const CellGrid& grid, std::vector<std::uint32_t>& groups) {
  groups.clear();
  const std::size_t nx = static_cast<std::size_t>(grid.cells[grid.row_axis()]);
  if constexpr (kDimension == 2) {
    for (int layer = grid.owned_begin; layer < grid.owned_layer_end(); ++layer) {
      const std::size_t row = static_cast<std::size_t>(layer - grid.window_begin);
      add_run_groups(grid.cell_start[row * nx], grid.cell_start[row * nx + nx], groups);
    }
  } else {
    for (int z0 = grid.owned_begin; z0 < grid.owned_layer_end(); z0 += 2)
      for (int y0 = 0; y0 < grid.cells[grid.axis_order()[1]]; y0 += 2) add_tile_groups(grid, y0, z0, groups);
  }
}
}  // namespace

template <bool kTransport, bool kFood>
double lane_pair_loop(const PairArrays& a, const PairConstants& c, const CellGrid& grid, std::size_t n,
                      bool boundary_continuity, bool gradient, InteractionRates& rates) {
  double max_acc2 = 0.0;
  (void)n;  // the groups cover every particle of the sorted grid
  std::vector<std::uint32_t>& groups = rates.lane_groups;
  make_lane_groups(grid, groups);
  const std::size_t count = groups.size() / kGroupWords;
  const bool diffusion = c.diffusion_scale > 0.0;
  const auto group_rates = [&](const LaneGroup& g, double& acc2) {
    if (diffusion)
      return gradient ? fluid_group_rates<kTransport, true, true>(a, c, grid, g, rates, acc2)
                      : fluid_group_rates<kTransport, false, true>(a, c, grid, g, rates, acc2);
    return gradient ? fluid_group_rates<kTransport, true, false>(a, c, grid, g, rates, acc2)
                    : fluid_group_rates<kTransport, false, false>(a, c, grid, g, rates, acc2);
  };
#pragma omp parallel for schedule(dynamic, 64) reduction(max : max_acc2)
  for (std::size_t k = 0; k < count; ++k) {
    const LaneGroup g = group_at(groups, k);
    // A group whose block would wrap a short periodic axis onto itself: in double, particle by particle.
    const bool lanes_done = group_rates(g, max_acc2);
    g.for_each_particle([&](std::uint32_t i) {
      if (a.boundary[i]) {
        boundary_rates<kTransport, kFood>(a, c, grid, i, boundary_continuity, rates);
      } else if (!lanes_done) {
        max_acc2 = std::max(max_acc2, fluid_rates<kTransport, kFood>(a, c, grid, i, rates));
        if (diffusion) rates.density_diffusion_rate[i] = density_diffusion_rate_of(a, c, grid, i);
      }
    });
  }
  return max_acc2;
}

template double lane_pair_loop<false, false>(const PairArrays&, const PairConstants&, const CellGrid&,
                                             std::size_t, bool, bool, InteractionRates&);
template double lane_pair_loop<false, true>(const PairArrays&, const PairConstants&, const CellGrid&,
                                            std::size_t, bool, bool, InteractionRates&);
template double lane_pair_loop<true, false>(const PairArrays&, const PairConstants&, const CellGrid&,
                                            std::size_t, bool, bool, InteractionRates&);
template double lane_pair_loop<true, true>(const PairArrays&, const PairConstants&, const CellGrid&,
                                           std::size_t, bool, bool, InteractionRates&);

}  // namespace detail
}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
