#include "coralsph/boundaries.hpp"

#include <cmath>
#include <random>

namespace coralsph {

namespace {
// Lattice points start + (i + 1/2) dx strictly below end (with a tolerance
// against round-off, so a 1 mm block at dx = 0.05 mm holds exactly 20).
int lattice_count(double start, double end, double dx) {
  return static_cast<int>(std::floor((end - start) / dx + 1e-6));
}
}  // namespace

Domain make_domain(const CaseConfig& c) {
  Domain d;
  d.min = c.domain_min;
  d.max = c.domain_max;
  d.periodic = c.periodic;
  return d;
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
    const int nx = lattice_count(b.min[0], b.max[0], dx);
    const int ny = lattice_count(b.min[1], b.max[1], dx);
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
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
    const bool horizontal = w.side == WallSide::below || w.side == WallSide::above;
    const int along = horizontal ? 0 : 1, across = horizontal ? 1 : 0;
    const double sign = (w.side == WallSide::below || w.side == WallSide::left) ? -1.0 : 1.0;
    const double ext = w.extend_ends ? w.layers * dx : 0.0;
    const double start = w.from[along] - ext;
    const int n = lattice_count(start, w.to[along] + ext, dx);
    const Kind kind = w.velocity.squaredNorm() > 0.0 ? Kind::moving_wall : Kind::wall;
    for (int k = 0; k < w.layers; ++k) {
      for (int i = 0; i < n; ++i) {
        Vec r;
        r[along] = start + (i + 0.5) * dx;
        r[across] = w.from[across] + sign * (k + 0.5) * dx;
        p.push_back(r, w.velocity, c.density, mass, kind);
      }
    }
  }
  wrap_periodic(p.position, make_domain(c));
  return p;
}

}  // namespace coralsph
