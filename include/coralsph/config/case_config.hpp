#pragma once
// The case file: one schema (every key, its unit, default and range), the
// validated CaseConfig it produces, and the --set overrides. The validator,
// `coralsph check`, `coralsph keys` and docs/case_reference.md all come from
// case_schema().
#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "coralsph/coral/growth_loop.hpp"
#include "coralsph/core/geometry.hpp"
#include "coralsph/core/vec.hpp"
#include "coralsph/fluid/food_transport.hpp"
#include "coralsph/fluid/equations/wall_boundary_fields.hpp"
#include "coralsph/fluid/equations/wall_repulsion.hpp"
#include "coralsph/fluid/fluid_properties.hpp"
#include "coralsph/fluid/open_boundaries.hpp"
#include "coralsph/fluid/solver.hpp"

namespace coralsph {

// A refused case: the message names the file (and line), the key and what was expected.
struct CaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// vector, bools and vector_list hold kDimension components ([x, y] in 2D,
// [x, y, z] in 3D); pair is two numbers in any dimension ([min, max]).
enum class KeyType { number, integer, boolean, string, vector, bools, section, choice, vector_list, number_list, pair };

struct KeySpec {
  const char* path;         // dotted; list items as "geometry.fluid[].min"
  KeyType type;
  const char* unit;         // "" when dimensionless
  const char* default_text; // nullptr: required; "" : optional without default
  double min;               // allowed range for numbers (inclusive unless min_open)
  double max;
  bool min_open;
  const char* description;
  const char* choices;      // for KeyType::choice, "a|b|c"
  bool allow_infinity = false;  // YAML .inf accepted (ER0 of case A)
};

const std::vector<KeySpec>& case_schema();
// The schema as a Markdown table (for docs/case_reference.md and `coralsph keys`).
std::string schema_markdown();

// The member defaults below are the schema's (case_schema(), the one place a
// default is set); tests/unit/test_config.cpp checks that they agree, for
// CaseConfig and for the settings of every subsystem it holds.
struct CaseConfig {
  std::string source_path;  // the case file
  std::string case_text;    // the full case after overrides (YAML)
  std::string name;
  int dimensions = 2;  // the case's `dimensions`: the build that runs it (this one's kDimension)

  double spacing = 0.0;          // dx, m
  double smoothing_ratio = 1.3;  // h / dx
  double jitter = 0.0;           // initial fluid displacement, fraction of dx
  std::uint32_t seed = 0;        // of the jitter
  double smoothing_length() const { return smoothing_ratio * spacing; }
  double neighbour_skin() const { return neighbour_skin_ratio * smoothing_length(); }  // m

  Vec domain_min = Vec::Zero(), domain_max = Vec::Zero();  // m
  std::array<bool, kDimension> periodic{};

  std::vector<FluidBlock> fluid_blocks;
  std::vector<WallRegion> walls;
  std::vector<Obstacle> obstacles;
  Seabed seabed;
  OpenBoundarySettings inflow, outflow;  // fluid/open_boundaries.hpp
  std::string initial_flow;  // a snapshot whose flow is the initial state (resolved path); "" = the blocks'

  // fluid.*: rho0, mu, F, c (resolved from the factor if not given), p_b;
  // numerics.viscous_renormalisation (fluid/fluid_properties.hpp).
  FluidProperties fluid;
  double reference_speed = 0.0;     // expected maximum speed, m/s

  // numerics.euler_every, density_smoothing, shifting, pair_precision; time.fixed_dt, time.dt_floor.
  SolverNumerics numerics;  // fluid/solver.hpp
  double neighbour_skin_ratio = 0.2;    // skin of the neighbour grid / h
  // numerics.wall_pressure and numerics.wall_velocity (fluid/equations/wall_boundary_fields.hpp).
  BoundaryModel boundary_model;
  bool transport_velocity = false;          // Adami et al. 2013
  double background_pressure_ratio = 1.0;   // p_b / (rho0 c^2)
  WallRepulsion repulsion;  // numerics.wall_repulsion, Eq. 18 (fluid/equations/wall_repulsion.hpp)

  double end_time = 0.0;   // s

  GrowthSettings growth;  // growth.* (coral/growth_loop.hpp)
  FoodSettings food;  // food.* (docs/food.md)

  double output_every = 0.0;     // s of simulated time
  double progress_every = 2.0;   // s of wall time
  double forces_every = 0.0;     // s of simulated time between rows of forces.csv; 0 = none
  double energy_every = 0.0;     // s of simulated time between rows of energy.csv; 0 = none
  double force_reference_speed = 0.0;   // U of c_D = 2 F_x / (rho U^2 L), m/s; 0 = no coefficients
  double force_reference_length = 0.0;  // L, m
};

struct Override {
  std::string path;   // dotted, list indices as numbers: geometry.fluid.0.max
  std::string value;  // YAML text
};

// The `dimensions` a case file declares (with the overrides applied; 2 when
// it says nothing), without reading the rest: the 2D program runs a 3D case
// with the 3D one (src/app/main.cpp). Any fault in the file is left to
// load_case and gives kDimension.
int declared_dimensions(const std::string& path, const std::vector<Override>& overrides);

// Parses "KEY=VALUE" from the command line.
Override parse_override(const std::string& text);

// Reads, applies overrides and validates. Throws CaseError.
CaseConfig load_case(const std::string& path, const std::vector<Override>& overrides = {});
CaseConfig parse_case(const std::string& yaml_text, const std::string& source_name,
                      const std::vector<Override>& overrides = {});

}  // namespace coralsph
