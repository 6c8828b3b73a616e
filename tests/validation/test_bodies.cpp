// Bodies in the flow (geometry.obstacles): built where the case puts them,
// and the force of the fluid on them (fluid/forces_on_bodies.hpp) is Archimedes'
// buoyancy in a tank at rest under gravity.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "coralsph/fluid/forces_on_bodies.hpp"
#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/app/run.hpp"
#include "coralsph/core/shapes.hpp"
#include "coralsph/fluid/solver.hpp"
#include "coralsph/setup/solver_setup.hpp"
#include "test_helpers.hpp"

using namespace coralsph;

namespace {
const char* kTank = "tests/data/buoyancy_tank.yaml";

// The particles of the case in the hydrostatic state of the closed tank:
// p = rho0 g (H - y) and the density from the inverse of Eq. 6, for fluid and
// boundary particles alike (the column then starts at rest, as in a tank
// long settled).
ParticleSet hydrostatic_tank(const CaseConfig& c, double lid_y) {
  ParticleSet p = build_particles(c);
  const double g = -c.fluid.body_force[1];
  const double b = tait_pressure_constant(c.fluid.reference_density, c.fluid.sound_speed);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double pressure = c.fluid.reference_density * g * (lid_y - p.position[i][1]);
    p.density[i] = p.density_previous[i] = tait_density(pressure, c.fluid.reference_density, b);
  }
  return p;
}

}  // namespace

TEST_CASE("Obstacles are filled with fixed boundary particles and the fluid leaves their place", "[bodies]") {
  const CaseConfig c = load_case(coralsph_test::source_path(kTank));
  const ParticleSet p = build_particles(c);
  REQUIRE(estimate_particle_count(c) == p.size());
  const std::vector<BodyIds> bodies = obstacle_ids(c);
  REQUIRE(bodies.size() == 2);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Obstacle& o = c.obstacles[b];
    const double area = o.shape == ObstacleShape::circle ? M_PI * 0.25 * o.diameter * o.diameter : 0.05 * 0.05;
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const bool in_body = p.id[i] >= bodies[b].first && p.id[i] < bodies[b].end;
      if (!in_body) continue;
      ++n;
      CHECK(p.kind[i] == Kind::wall);
      CHECK(p.velocity[i].norm() == 0.0);
      // A body's particle knows its way to the surface (the linear ghost
      // velocity reads it): a circle's radial, a polygon's to its outline.
      const Vec out = p.position[i] - o.centre;
      if (o.shape != ObstacleShape::circle) {
        CHECK(p.wall_face[i] == body_face(o, p.position[i]));
        CHECK(p.wall_face[i].norm() > 0.0);
        CHECK_FALSE(inside_obstacle(o, p.position[i] + 1.01 * p.wall_face[i]));
      } else if (out.norm() == 0.0) {
        CHECK(p.wall_face[i] == Vec::Zero());
      } else {
        CHECK(std::abs((out + p.wall_face[i]).norm() - 0.5 * o.diameter) < 1e-12);
        CHECK(p.wall_face[i].dot(out) > 0.0);
      }
    }
    // One particle of volume dx^2 per dx^2 of the body: its mass is that of the water it displaces.
    INFO(o.name << ": " << n << " particles, area / dx^2 = " << area / (c.spacing * c.spacing));
    CHECK(n == bodies[b].end - bodies[b].first);
    CHECK(std::abs(n * c.spacing * c.spacing / area - 1.0) < 0.002);  // measured: disc 0.086 %, block 0
  }
  // No fluid particle inside a body, and the fluid fills the tank less the bodies.
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i])) continue;
    ++fluid;
    for (const Obstacle& o : c.obstacles) CHECK_FALSE(inside_obstacle(o, p.position[i]));
  }
  const double body_area = M_PI * 0.03 * 0.03 + 0.05 * 0.05;
  CHECK(std::abs(fluid * c.spacing * c.spacing / (0.3 * 0.2 - body_area) - 1.0) < 0.001);  // measured 0.050 %
}

TEST_CASE("The fluid's force on a body at rest in a tank under gravity is its buoyancy rho g A", "[bodies][validation]") {
  const CaseConfig c = load_case(coralsph_test::source_path(kTank));
  SolverState s = make_solver(make_solver_settings(c), hydrostatic_tank(c, 0.2));
  const std::vector<BodyIds> bodies = obstacle_ids(c);
  const double g = 9.81;
  const double areas[2] = {M_PI * 0.03 * 0.03, 0.05 * 0.05};
  // The force sampled every 1 ms over 0.3 s (about 30 acoustic crossings of
  // the tank, whose pressure waves it carries, +-11 % in one sample): its
  // mean against rho g A. Measured, disc / block: F_y -0.066 % / -0.305 %,
  // |F_x| 0.012 % / 0.41 % and the viscous part 0.117 % / 0.130 % of rho g A;
  // each bounded at about twice its own.
  const double fy_limit[2] = {0.0015, 0.0065}, fx_limit[2] = {0.0003, 0.0085}, viscous_limit[2] = {0.0025, 0.0027};
  BodyForce mean[2];
  double spread[2] = {0.0, 0.0};
  constexpr int kSamples = 300;
  for (int k = 1; k <= kSamples; ++k) {
    REQUIRE_FALSE(advance_to(s, 0.001 * k).failed);
    const std::vector<BodyForce> f = last_step_body_forces(s, bodies);
    for (int b = 0; b < 2; ++b) {
      mean[b].pressure += f[b].pressure / kSamples;
      mean[b].viscous += f[b].viscous / kSamples;
      spread[b] = std::max(spread[b], std::abs(f[b].total()[1] / (c.fluid.reference_density * g * areas[b]) - 1.0));
    }
  }
  for (int b = 0; b < 2; ++b) {
    const double buoyancy = c.fluid.reference_density * g * areas[b];  // N/m, upward
    const Vec f = mean[b].total();
    INFO(bodies[b].name << ": mean F = (" << f[0] << ", " << f[1] << ") N/m, pressure part (" << mean[b].pressure[0]
                        << ", " << mean[b].pressure[1] << "), viscous (" << mean[b].viscous[0] << ", "
                        << mean[b].viscous[1] << "), rho g A = " << buoyancy << " N/m; largest sample deviation "
                        << 100 * spread[b] << " %");
    CHECK(std::abs(f[1] / buoyancy - 1.0) < fy_limit[b]);
    CHECK(std::abs(f[0]) < fx_limit[b] * buoyancy);
    // At rest the viscous part is small against the pressure part.
    CHECK(mean[b].viscous.norm() < viscous_limit[b] * buoyancy);
  }

}

namespace {
int run_tank(const std::filesystem::path& dir, const std::string& end, const std::string& restart = "") {
  return coralsph_test::run_quietly(kTank, dir, {{"time.end", end}}, restart);
}
}  // namespace

TEST_CASE("forces.csv has a row per body every forces_every, and a restart continues it exactly", "[bodies][restart]") {
  namespace fs = std::filesystem;
  const fs::path straight = coralsph_test::fresh_dir("forces_straight"), split = coralsph_test::fresh_dir("forces_split");
  REQUIRE(run_tank(straight, "0.1") == exit_ok);
  const std::string table = coralsph_test::file_text(straight / "forces.csv");
  std::istringstream lines(table);
  std::string line;
  std::getline(lines, line);
  CHECK(line == "time,body,Fx,Fy,Fx_pressure,Fy_pressure,Fx_viscous,Fy_viscous");
  int rows = 0;
  double last_time = -1.0;
  while (std::getline(lines, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    const std::string body = line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1);
    CHECK(body == (rows % 2 == 0 ? "disc" : "block"));
    if (rows % 2 == 0) {
      CHECK(t > last_time);
      last_time = t;
    }
    ++rows;
  }
  CHECK(rows == 2 * 10);  // t = 0, 0.01, ..., 0.09 (0.1 is the end of the last step)
  // Stopped at 0.05 s and continued: the same rows, byte for byte.
  REQUIRE(run_tank(split, "0.05") == exit_ok);
  REQUIRE(run_tank(split, "0.1", "latest") == exit_ok);
  CHECK(coralsph_test::file_text(split / "forces.csv") == table);
  CHECK(coralsph_test::first_snapshot_difference(snapshot_files(straight.string()).back(),
                                                 snapshot_files(split.string()).back()) == "");
  fs::remove_all(straight);
  fs::remove_all(split);
}

namespace {
// The tank case with one text replaced, and the error it gives ("" if none).
std::string tank_error(const std::string& from, const std::string& to) {
  return coralsph_test::edited_case_error(kTank, from, to);
}
const std::string kDisc = "{name: disc, shape: circle, centre: [0.08, 0.1], diameter: 0.06}";
}  // namespace

TEST_CASE("Bad obstacles are refused with the key that is wrong", "[bodies][config]") {
  using Catch::Matchers::Contains;
  CHECK_THAT(tank_error(kDisc, "{name: disc, shape: circle, centre: [0.02, 0.1], diameter: 0.06}"),
             Contains("geometry.obstacles.0") && Contains("overlaps the layers of geometry.walls.2"));
  CHECK_THAT(tank_error(kDisc, "{name: disc, shape: circle, centre: [0.31, 0.1], diameter: 0.06}"),
             Contains("geometry.obstacles.0") && Contains("outside the domain"));
  CHECK_THAT(tank_error(kDisc, "{name: disc, shape: circle, centre: [0.19, 0.1], diameter: 0.06}"),
             Contains("geometry.obstacles.1") && Contains("overlaps geometry.obstacles.0 ('disc')"));
  CHECK_THAT(tank_error("[0.22, 0.075], [0.22, 0.125]", "[0.22, 0.125], [0.22, 0.075]"),
             Contains("geometry.obstacles.1.vertices") && Contains("crosses itself"));
  CHECK_THAT(tank_error("[[0.17, 0.075], [0.22, 0.075], [0.22, 0.125], [0.17, 0.125]]", "[[0.17, 0.075], [0.22, 0.075]]"),
             Contains("geometry.obstacles.1.vertices") && Contains("at least 3 corners"));
  CHECK_THAT(tank_error(", diameter: 0.06}", "}"), Contains("geometry.obstacles.0.diameter") && Contains("needs"));
  CHECK_THAT(tank_error("shape: polygon,", "shape: polygon, centre: [0.2, 0.1],"),
             Contains("geometry.obstacles.1.centre") && Contains("takes no centre"));
  CHECK_THAT(tank_error("diameter: 0.06", "diameter: -0.06"),
             Contains("geometry.obstacles.0.diameter") && Contains("expected a number > 0"));
  CHECK_THAT(tank_error("name: block", "name: disc"), Contains("geometry.obstacles.1.name") && Contains("taken"));
  CHECK_THAT(tank_error("name: block", "name: 'a,b'"), Contains("geometry.obstacles.1.name") && Contains("commas"));
  CHECK_THAT(tank_error("shape: circle", "shape: square"),
             Contains("geometry.obstacles.0.shape") && Contains("circle|polygon"));
  CHECK_THAT(tank_error("  forces_every: 0.01", "  forces_every: 0.01\n  force_reference_speed: 0.2"),
             Contains("output.force_reference_length") && Contains("both"));
  const std::string obstacles = coralsph_test::file_text(coralsph_test::source_path(kTank));
  const auto from = obstacles.find("  obstacles:"), to = obstacles.find("fluid:\n  density");
  CHECK_THAT(tank_error(obstacles.substr(from, to - from), ""),
             Contains("output.forces_every") && Contains("expected geometry.obstacles"));
  // A body resting on the seabed touches the wall's face but does not overlap its layers.
  CHECK(tank_error("[[0.17, 0.075], [0.22, 0.075], [0.22, 0.125], [0.17, 0.125]]",
                   "[[0.17, 0.0], [0.22, 0.0], [0.22, 0.05], [0.17, 0.05]]") == "");
}

namespace {
// The least distance from q to the outline, from points every 1e-5 m along its edges.
double sampled_outline_distance(const std::vector<PlaneVec>& polygon, const PlaneVec& q) {
  double best = 1e300;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const PlaneVec a = polygon[k], b = polygon[(k + 1) % polygon.size()];
    const int n = static_cast<int>((b - a).norm() / 1e-5) + 1;
    for (int s = 0; s <= n; ++s) best = std::min(best, (a + (b - a) * (static_cast<double>(s) / n) - q).norm());
  }
  return best;
}
}  // namespace

TEST_CASE("A body particle's way to the surface reaches the nearest point of a polygon's outline or a box's face",
          "[bodies]") {
  // A concave L (counter-clockwise) and a box, filled on a lattice of 5 mm.
  Obstacle l;
  l.shape = ObstacleShape::polygon;
  l.vertices = {{0.0, 0.0}, {0.1, 0.0}, {0.1, 0.04}, {0.04, 0.04}, {0.04, 0.1}, {0.0, 0.1}};
  Obstacle box;
  box.shape = ObstacleShape::box;
  box.min = Vec(0.0, 0.0);
  box.max = Vec(0.1, 0.06);
  int points = 0;
  for (double x = 0.0025; x < 0.1; x += 0.005)
    for (double y = 0.0025; y < 0.1; y += 0.005) {
      const Vec p(x, y);
      if (inside_body(l, p)) {
        const Vec face = body_face(l, p);
        const double sampled = sampled_outline_distance(l.vertices, p);
        CHECK(face.norm() <= sampled + 1e-12);
        CHECK(face.norm() >= sampled - 1e-5);
        // p + face lies on the outline: a hair beyond it is outside, a hair short inside.
        CHECK_FALSE(inside_body(l, p + 1.01 * face));
        CHECK(inside_body(l, p + 0.99 * face));
        ++points;
      }
      if (inside_body(box, p)) {
        const Vec face = body_face(box, p);
        const double depth = std::min({x, 0.1 - x, y, 0.06 - y});
        CHECK(face.norm() == Approx(depth).margin(1e-15));
        CHECK((face.array() == 0.0).count() == 1);  // along one axis
        CHECK_FALSE(inside_body(box, p + 1.01 * face));
      }
    }
  CHECK(points == 256);  // the L holds 64 % of the 400 sites
}
