#include "coralsph/boundaries.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace coralsph {

namespace {
// Lattice points start + (i + 1/2) dx strictly below end (with a tolerance
// against round-off, so a 1 mm block at dx = 0.05 mm holds exactly 20).
// Saturates at 1e15, far above any memory, so that an absurd region gives a
// count the memory guard refuses instead of an integer overflow.
std::int64_t lattice_count(double start, double end, double dx) {
  const double n = std::floor((end - start) / dx + 1e-6);
  if (!(n > 0.0)) return 0;
  return static_cast<std::int64_t>(std::min(n, 1e15));
}

// A fluid block's lattice: nx x ny points min + (i + 1/2, j + 1/2) dx.
struct BlockLattice {
  std::int64_t nx = 0, ny = 0;
};
BlockLattice block_lattice(const FluidBlock& b, double dx) {
  return {lattice_count(b.min[0], b.max[0], dx), lattice_count(b.min[1], b.max[1], dx)};
}

// A wall's lattice: `layers` rows of n points start + (i + 1/2) dx along the
// face, row k at face -/+ (k + 1/2) dx across it.
struct WallLattice {
  int along = 0, across = 1;
  double sign = -1.0;  // -1: the layers lie below / left of the face
  double start = 0.0;  // m, along the face
  std::int64_t n = 0;  // points per layer
};
WallLattice wall_lattice(const WallRegion& w, double dx) {
  WallLattice l;
  const bool horizontal = w.side == WallSide::below || w.side == WallSide::above;
  l.along = horizontal ? 0 : 1;
  l.across = horizontal ? 1 : 0;
  l.sign = (w.side == WallSide::below || w.side == WallSide::left) ? -1.0 : 1.0;
  const double ext = w.extend_ends ? w.layers * dx : 0.0;
  l.start = w.from[l.along] - ext;
  l.n = lattice_count(l.start, w.to[l.along] + ext, dx);
  return l;
}
}  // namespace

Domain make_domain(const CaseConfig& c) {
  Domain d;
  d.min = c.domain_min;
  d.max = c.domain_max;
  d.periodic = c.periodic;
  return d;
}

std::uint64_t estimate_particle_count(const CaseConfig& c) {
  // In double: exact up to 2^53 particles, far beyond any memory; saturates above 2^64.
  double n = 0.0;
  for (const FluidBlock& b : c.fluid_blocks) {
    const BlockLattice l = block_lattice(b, c.spacing);
    n += static_cast<double>(l.nx) * static_cast<double>(l.ny);
  }
  for (const WallRegion& w : c.walls) n += static_cast<double>(w.layers) * static_cast<double>(wall_lattice(w, c.spacing).n);
  return n < 1.8e19 ? static_cast<std::uint64_t>(n) : std::numeric_limits<std::uint64_t>::max();
}

ParticleSet build_particles(const CaseConfig& c) {
  ParticleSet p;
  const double dx = c.spacing;
  // Seeded jitter of the fluid lattice (ensembles): the same seed gives the same
  // run on any machine (mt19937 is specified; the mapping to [-1, 1) is ours).
  std::mt19937 rng(c.seed);
  auto jitter = [&]() { return c.jitter * dx * (2.0 * (rng() / 4294967296.0) - 1.0); };
  const double mass = c.density * std::pow(dx, kDimension);
  for (const FluidBlock& b : c.fluid_blocks) {
    const BlockLattice l = block_lattice(b, dx);
    for (std::int64_t j = 0; j < l.ny; ++j) {
      for (std::int64_t i = 0; i < l.nx; ++i) {
        Vec r(b.min[0] + (i + 0.5) * dx, b.min[1] + (j + 0.5) * dx);
        if (c.jitter > 0.0) r += Vec(jitter(), jitter());
        Vec v = b.velocity;
        v[0] += b.velocity_gradient[0] * (r[1] - b.min[1]);
        v[1] += b.velocity_gradient[1] * (r[0] - b.min[0]);
        p.push_back(r, v, c.density, mass, Kind::fluid);
      }
    }
  }
  for (const WallRegion& w : c.walls) {
    const WallLattice l = wall_lattice(w, dx);
    const Kind kind = w.velocity.squaredNorm() > 0.0 ? Kind::moving_wall : Kind::wall;
    for (int k = 0; k < w.layers; ++k) {
      for (std::int64_t i = 0; i < l.n; ++i) {
        Vec r;
        r[l.along] = l.start + (i + 0.5) * dx;
        r[l.across] = w.from[l.across] + l.sign * (k + 0.5) * dx;
        p.push_back(r, w.velocity, c.density, mass, kind);
      }
    }
  }
  wrap_periodic(p.position, make_domain(c));
  return p;
}

}  // namespace coralsph
