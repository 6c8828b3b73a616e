// Bodies in a 3D flow (geometry.obstacles: sphere, box, cylinder): built
// where the case puts them with the mass of the water they displace, and
// the fluid's force on each at rest under gravity is Archimedes' rho g V.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "coralsph/config/case_config.hpp"
#include "coralsph/core/shapes.hpp"
#include "coralsph/fluid/forces_on_bodies.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/setup/solver_setup.hpp"

using namespace coralsph;

namespace {
const std::string kTank = std::string(CORALSPH_SOURCE_DIR) + "/tests/data/buoyancy_tank_3d.yaml";
constexpr double kLid = 0.2;  // m, the tank's lid

// The tank in the hydrostatic state: p = rho0 g (H - z), the density from
// the inverse of Eq. 6, for fluid and boundary particles alike.
ParticleSet hydrostatic_tank(const CaseConfig& c) {
  ParticleSet p = build_particles(c);
  const double g = -c.fluid.body_force[kUp];
  const double b = tait_pressure_constant(c.fluid.reference_density, c.fluid.sound_speed);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double pressure = c.fluid.reference_density * g * (kLid - p.position[i][kUp]);
    p.density[i] = p.density_previous[i] = tait_density(pressure, c.fluid.reference_density, b);
  }
  return p;
}

// Runs the solver to `to` (s) and returns each body's force averaged over
// the steps after `from`, as the solver takes them; samples: their count.
std::vector<Vec> mean_body_forces(SolverState& s, const std::vector<BodyIds>& bodies, double from, double to,
                                  int& samples) {
  std::vector<Vec> sum(bodies.size(), Vec::Zero());
  samples = 0;
  while (s.time < to) {
    REQUIRE_FALSE(advance_step(s, 1.0).failed);
    if (s.time < from) continue;
    ++samples;
    const std::vector<BodyForce> f = last_step_body_forces(s, bodies);
    for (std::size_t b = 0; b < bodies.size(); ++b) sum[b] += f[b].total();
  }
  for (Vec& f : sum) f /= std::max(samples, 1);
  return sum;
}
}  // namespace

TEST_CASE("3D bodies are filled with fixed boundary particles of their volume, and the fluid leaves their place",
          "[case3d][bodies]") {
  const CaseConfig c = load_case(kTank);
  const ParticleSet p = build_particles(c);
  REQUIRE(estimate_particle_count(c) == p.size());
  const std::vector<BodyIds> bodies = obstacle_ids(c);
  REQUIRE(bodies.size() == 3);
  const double cell = std::pow(c.spacing, 3);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Obstacle& o = c.obstacles[b];
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.id[i] < bodies[b].first || p.id[i] >= bodies[b].end) continue;
      ++n;
      CHECK(p.kind[i] == Kind::wall);
      CHECK(inside_body(o, p.position[i]));
      // A body's particle knows its way to the surface (the sphere's
      // radius, the cylinder's across its axis, a box's to its nearest face).
      Vec out = p.position[i] - o.centre;
      if (o.shape == ObstacleShape::cylinder) out[o.axis] = 0.0;
      if (o.shape == ObstacleShape::box) {
        CHECK(p.wall_face[i] == body_face(o, p.position[i]));
        CHECK_FALSE(inside_body(o, p.position[i] + 1.01 * p.wall_face[i]));
      } else if (out.norm() == 0.0) {
        CHECK(p.wall_face[i] == Vec::Zero());
      } else {
        CHECK(std::abs((out + p.wall_face[i]).norm() - 0.5 * o.diameter) < 1e-12);
        CHECK(p.wall_face[i].dot(out) > 0.0);
      }
    }
    // One particle of volume dx^3 per dx^3 of the body (the sphere's shells
    // and the cylinder's rings by their volume): the mass of the water it
    // displaces. Measured: sphere 0.037 %, box 0, cylinder 0.95 % (rings of
    // 16, 9 and 3 for 28.3 dx^2 of a 6 dx circle).
    INFO(bodies[b].name << ": " << n << " particles, V / dx^3 = " << body_size(o) / cell);
    CHECK(n == bodies[b].end - bodies[b].first);
    CHECK(std::abs(n * cell / body_size(o) - 1.0) < 0.012);
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_fluid(p.kind[i]))
      for (const Obstacle& o : c.obstacles) REQUIRE_FALSE(inside_body(o, p.position[i]));
}

TEST_CASE("The fluid's force on 3D bodies at rest in a tank under gravity is their buoyancy rho g V",
          "[case3d][bodies][validation]") {
  const CaseConfig c = load_case(kTank);
  SolverState s = make_solver(make_solver_settings(c), hydrostatic_tank(c));
  const std::vector<BodyIds> bodies = obstacle_ids(c);
  const double g = 9.81;
  // The force after every step over 0.1-0.25 s (the steps as the solver
  // takes them: landing on sample times a few steps apart shortens every few
  // steps and sets this tank ringing), its mean against rho g V: a CI-sized
  // window that still holds the start's waves (the later forces, 1-8 s,
  // are in docs/input_output.md). The sphere's and the cylinder's holes in
  // the fluid's lattice are larger than they are (the staircase: 280 points
  // for 268 dx^3, 32 a cross-section for 28.3 dx^2). Measured: box -1.1 %,
  // sphere +2.0 %, cylinder +8.0 %; |F_x, F_y| below 0.4 %.
  const double hole_excess[3] = {280.0 / 268.083 - 1.0, 0.0, 32.0 / 28.274 - 1.0};
  const double below = 0.02;  // the column's gradient error at h = 1.3 dx, with room
  int samples = 0;
  const std::vector<Vec> mean = mean_body_forces(s, bodies, 0.1, 0.25, samples);
  REQUIRE(samples > 800);
  for (int b = 0; b < 3; ++b) {
    const double buoyancy = c.fluid.reference_density * g * body_size(c.obstacles[b]);  // N, upward
    const Vec& f = mean[b];
    INFO(bodies[b].name << ": mean F = (" << f[0] << ", " << f[1] << ", " << f[2] << ") N, rho g V = " << buoyancy
                        << " N: F_z / (rho g V) - 1 = " << 100 * (f[2] / buoyancy - 1.0) << " %, |F_x, F_y| "
                        << 100 * std::hypot(f[0], f[1]) / buoyancy << " %");
    CHECK(f[2] / buoyancy - 1.0 > -below);
    CHECK(f[2] / buoyancy - 1.0 < hole_excess[b] + 0.005);
    CHECK(std::hypot(f[0], f[1]) < 0.01 * buoyancy);
  }
}

TEST_CASE("A 3D box at rest under gravity feels rho g V within 0.5 % once settled with delta-SPH and the extrapolated wall",
          "[case3d][bodies][validation]") {
  // The tank as a run starts it (the density rho0 everywhere), with the
  // density diffusion and the wall pressure extrapolated from the fluid
  // (Adami et al. 2012, Eq. 27): the start's waves have died out by 1 s
  // (docs/input_output.md). The box lies on the fluid's lattice, its volume
  // its particles' (216 dx^3), and stays within 0.4 % from 1 s to 8 s; the
  // sphere passes through its volume here (its hole in the lattice is 4.5 %
  // larger than it is, and the fluid overfills it later); the cylinder's
  // hole is 13 % larger, and the fluid is still filling it.
  // Measured over 1-1.5 s: box -0.27 %, sphere -0.20 %, cylinder +1.46 %.
  const CaseConfig c = load_case(kTank, {{"numerics.density_diffusion.coefficient", "0.1"},
                                         {"numerics.wall_pressure", "extrapolated"}});
  SolverState s = make_solver(make_solver_settings(c), build_particles(c));
  const std::vector<BodyIds> bodies = obstacle_ids(c);
  int samples = 0;
  const std::vector<Vec> mean = mean_body_forces(s, bodies, 1.0, 1.5, samples);
  REQUIRE(samples > 2000);
  const double low[3] = {-0.005, -0.005, 0.0}, high[3] = {0.005, 0.005, 0.025};  // sphere, box, cylinder
  for (int b = 0; b < 3; ++b) {
    const double excess = mean[b][kUp] / (c.fluid.reference_density * 9.81 * body_size(c.obstacles[b])) - 1.0;
    INFO(bodies[b].name << ": F_z / (rho g V) - 1 = " << 100 * excess << " %");
    CHECK(excess > low[b]);
    CHECK(excess < high[b]);
  }
}

TEST_CASE("3D bodies from STL surfaces: a box's is the box shape's, a ball's holds the lattice points of its volume",
          "[case3d][bodies]") {
  // tests/data/block.stl (ASCII, 12 triangles) is the tank's box; ball.stl
  // (binary, an icosphere of 1 280 triangles, radius 40 mm) its sphere.
  const CaseConfig box = load_case(kTank);
  const CaseConfig stl = load_case(kTank, {{"geometry.obstacles", "[{name: ball, shape: stl, file: ball.stl}, "
                                                                 "{name: block, shape: stl, file: block.stl}]"}});
  REQUIRE(stl.obstacles.size() == 2);
  CHECK(obstacle_points(stl.obstacles[1], stl) == obstacle_points(box.obstacles[1], box));
  CHECK(surface_volume(stl.obstacles[1].surface) == Approx(0.06 * 0.06 * 0.06).epsilon(1e-6));
  // The icosphere is inscribed in the sphere: 0.86 % less volume.
  const double ball = surface_volume(stl.obstacles[0].surface), sphere = body_size(box.obstacles[0]);
  CHECK(ball / sphere - 1.0 == Approx(-0.0086).margin(0.0005));
  // Its lattice points lie in the sphere; their count is the volume's within
  // the lattice staircase (measured 280 points for 265.8 dx^3, +5.4 %; the
  // sphere's hole: 280 for 268.1).
  const std::vector<Vec> points = obstacle_points(stl.obstacles[0], stl);
  const double cell = std::pow(stl.spacing, 3);
  INFO(points.size() << " lattice points for " << ball / cell << " dx^3");
  CHECK(std::abs(points.size() * cell / ball - 1.0) < 0.06);
  for (const Vec& p : points) CHECK(inside_body(box.obstacles[0], p));
  const ParticleSet p = build_particles(stl);
  CHECK(estimate_particle_count(stl) == p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_fluid(p.kind[i]))
      for (const Obstacle& o : stl.obstacles) REQUIRE_FALSE(inside_body(o, p.position[i]));
}

TEST_CASE("A 3D body particle's way to the surface reaches its nearest point: a box's face, an STL box's, an STL ball's",
          "[case3d][bodies]") {
  const CaseConfig box = load_case(kTank);
  const CaseConfig stl = load_case(kTank, {{"geometry.obstacles", "[{name: ball, shape: stl, file: ball.stl}, "
                                                                 "{name: block, shape: stl, file: block.stl}]"}});
  // The STL box (12 triangles) gives each lattice point the box shape's way, to round-off.
  const Obstacle &block = box.obstacles[1], &stl_block = stl.obstacles[1];
  const std::vector<Vec> block_points = obstacle_points(block, box);
  REQUIRE(block_points.size() == 216);
  for (const Vec& p : block_points) {
    const Vec face = body_face(block, p);
    const double depth = std::min((p - block.min).minCoeff(), (block.max - p).minCoeff());
    CHECK(face.norm() == Approx(depth).margin(1e-15));
    CHECK(body_face(stl_block, p).norm() == Approx(depth).margin(1e-12));
    CHECK_FALSE(inside_body(block, p + 1.01 * face));
  }
  // The icosphere (radius 40 mm, inscribed in the sphere): the way points
  // outward from the centre, and its length is the depth below the sphere
  // less the icosphere's sag (its 1 280 triangles lie up to 0.18 mm inside
  // the sphere at these points; 0.2 mm allowed, a spacing is 10 mm), never
  // more than the way to any corner.
  const Obstacle& ball = stl.obstacles[0];
  const Vec centre = box.obstacles[0].centre;
  const double radius = 0.04;
  for (const Vec& p : obstacle_points(ball, stl)) {
    const Vec face = body_face(ball, p), out = p - centre;
    const double depth = radius - out.norm();
    CHECK(face.norm() <= depth + 1e-12);
    CHECK(face.norm() >= depth - 2e-4);
    if (out.norm() > 0.5 * stl.spacing) CHECK(face.dot(out) > 0.99 * face.norm() * out.norm());
    for (const Vec& corner : ball.surface) REQUIRE(face.norm() <= (p - corner).norm() + 1e-12);
  }
}
