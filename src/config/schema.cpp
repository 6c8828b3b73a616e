// The case schema: every key once, with its type, unit, default and range
// (the only place a default is set), one table a part of the case, and the
// schema as the Markdown table of `coralsph keys` and docs/case_reference.md.
#include "coralsph/config/case_config.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace coralsph {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// What differs between the 2D and the 3D schema: the zero vector, the
// periodic axes, the wall sides and the texts that name the axes.
constexpr bool k3D = kDimension == 3;
constexpr const char* kZero = k3D ? "[0, 0, 0]" : "[0, 0]";

// The schema rows of name, particles, domain and the closed geometry (fluid
// blocks and walls): what is simulated, one row a key.
std::vector<KeySpec> input_keys() {
  using K = KeyType;
  return {
    {"name", K::string, "", nullptr, 0, 0, false, "Case name; the default output directory is out/<name>/", nullptr},
    {"dimensions", K::integer, "", "2", 2, 3, false,
     "2 or 3: a 3D case's vector keys take three numbers [x, y, z] (z up, y across the flow); coralsph runs it "
     "with coralsph-3d", nullptr},
    {"particles", K::section, "", nullptr, 0, 0, false, "Particle lattice", nullptr},
    {"particles.spacing", K::number, "m", nullptr, 0, kInf, true, "Initial particle spacing dx", nullptr},
    {"particles.smoothing_ratio", K::number, "", "1.3", 1.0, 2.5, false, "Smoothing length h / dx", nullptr},
    {"particles.jitter", K::number, "", "0", 0, 0.25, false,
     "Random displacement of the initial fluid positions, fraction of dx (ensembles)", nullptr},
    {"particles.seed", K::integer, "", "0", 0, 4294967295.0, false, "Seed of the jitter's random numbers", nullptr},
    {"domain", K::section, "", nullptr, 0, 0, false, "Bounding box of the simulation", nullptr},
    {"domain.min", K::vector, "m", nullptr, -kInf, kInf, false, "Lower-left corner", nullptr},
    {"domain.max", K::vector, "m", nullptr, -kInf, kInf, false, "Upper-right corner", nullptr},
    {"domain.periodic", K::bools, "", k3D ? "[false, false, false]" : "[false, false]", 0, 0, false,
     k3D ? "Periodic along x, y and z; a periodic length must hold at least 3 cells of 2h"
         : "Periodic along x and y; a periodic length must hold at least 3 cells of 2h", nullptr},
    {"geometry", K::section, "", nullptr, 0, 0, false, "Regions filled on the lattice of spacing dx", nullptr},
    {"geometry.fluid", K::section, "", nullptr, 0, 0, false, "List of fluid blocks (at least one)", nullptr},
    {"geometry.fluid[].min", K::vector, "m", nullptr, -kInf, kInf, false, "Block lower-left corner", nullptr},
    {"geometry.fluid[].max", K::vector, "m", nullptr, -kInf, kInf, false, "Block upper-right corner", nullptr},
    {"geometry.fluid[].velocity", K::vector, "m/s", kZero, -kInf, kInf, false,
     "Initial velocity at the block's lower-left corner", nullptr},
    {"geometry.fluid[].velocity_gradient", K::vector, "1/s", kZero, -kInf, kInf, false,
     k3D ? "Linear initial profile: u_x += g[0] (z - min_z), u_y += g[1] (z - min_z), u_z += g[2] (x - min_x)"
         : "Linear initial profile: u_x += g[0] (y - min_y), u_y += g[1] (x - min_x)", nullptr},
    {"geometry.initial_flow", K::string, "", "", 0, 0, false,
     "A snapshot of a run of this geometry, at any resolution, whose velocity and density, interpolated, are the "
     "fluid's initial state instead of the blocks' (grid sequencing); relative to the case file", nullptr},
    {"geometry.walls", K::section, "", "[]", 0, 0, false, "List of walls of dynamic boundary particles", nullptr},
    {"geometry.walls[].side", K::choice, "", nullptr, 0, 0, false,
     k3D ? "Side of the face on which the layers lie: below/above across z, left/right across x, front/back across y"
         : "Side of the face on which the layers lie", k3D ? "below|above|left|right|front|back" : "below|above|left|right"},
    {"geometry.walls[].from", K::vector, "m", nullptr, -kInf, kInf, false,
     k3D ? "A corner of the wall's face, a rectangle in the face's plane" : "Start of the wall's face", nullptr},
    {"geometry.walls[].to", K::vector, "m", nullptr, -kInf, kInf, false,
     k3D ? "The opposite corner, larger along the face (same z as from for below/above, same x for left/right, same "
           "y for front/back)"
         : "End of the wall's face (same y as from for below/above, same x for left/right)", nullptr},
    {"geometry.walls[].layers", K::integer, "", "3", 1, 12, false,
     "Layers of boundary particles (at least the kernel support 2h / dx)", nullptr},
    {"geometry.walls[].velocity", K::vector, "m/s", kZero, -kInf, kInf, false,
     "Prescribed velocity; non-zero makes a moving wall (lid, plate)", nullptr},
    {"geometry.walls[].extend_ends", K::boolean, "", "false", 0, 0, false,
     "Extend the wall by layers*dx past both ends, to close corners", nullptr},
  };
}

// The schema rows of the inflow.
std::vector<KeySpec> inflow_keys() {
  using K = KeyType;
  return {
    {"geometry.inflow", K::section, "", "", 0, 0, false,
     "Inflow buffer zone on a vertical segment (3D: a vertical rectangle): buffer particles carry the profile into "
     "the domain", nullptr},
    {"geometry.inflow.side", K::choice, "", nullptr, 0, 0, false,
     "Side of the segment on which the buffer lies (the flow enters towards the other)", "left|right"},
    {"geometry.inflow.from", K::vector, "m", nullptr, -kInf, kInf, false,
     "Lower end of the segment (3D: the rectangle's lower corner of smallest y)", nullptr},
    {"geometry.inflow.to", K::vector, "m", nullptr, -kInf, kInf, false,
     "Upper end (same x as from; 3D: the opposite corner, larger y and z)", nullptr},
    {"geometry.inflow.layers", K::integer, "", "4", 1, 12, false,
     "Columns of buffer particles (at least the kernel support 2h / dx)", nullptr},
    {"geometry.inflow.profile", K::choice, "", nullptr, 0, 0, false,
     "u(y): uniform (speed), parabolic (speed at mid-segment, 0 at its ends), table (table_file), log_law "
     "(u*/kappa ln(z/z0), z above from); 3D only: duct (the parabolas across the height and the lateral width "
     "multiplied, Schafer & Turek's 3D inflow)", "uniform|parabolic|table|log_law|duct"},
    {"geometry.inflow.speed", K::number, "m/s", "", -kInf, kInf, false,
     "uniform: the speed; parabolic, duct: the largest speed", nullptr},
    {"geometry.inflow.table_file", K::string, "", "", 0, 0, false,
     "table: CSV of y (m), u (m/s) with a header line, y increasing and covering the segment; relative to the "
     "case file; a regular file of at most 64 MiB and 10^6 rows (CSV rules: docs/case_reference.md, Bad input)", nullptr},
    {"geometry.inflow.friction_velocity", K::number, "m/s", "", 0, kInf, true, "log_law: u*", nullptr},
    {"geometry.inflow.non_reflecting", K::boolean, "", "false", 0, 0, false,
     "Let plane sound waves leave upstream: the buffer's velocity U(y) - (p_face - p_mean) / (rho0 c) along x, "
     "p_face the fluid's mean pressure at the face, p_mean its mean over relaxation_time (an exponential "
     "average); false: U(y)", nullptr},
    {"geometry.inflow.relaxation_time", K::number, "s", "1", 0, kInf, true,
     "non_reflecting: the time over which p_mean follows p_face (longer than the channel's sound periods)", nullptr},
    {"geometry.inflow.ramp_time", K::number, "s", "", 0, kInf, true,
     "The profile rises as (1 - cos(pi t / ramp_time)) / 2 from t = 0: a start without the water hammer of an "
     "impulsive one; left out: the full profile from t = 0", nullptr},
    {"geometry.inflow.roughness_length", K::number, "m", "", 0, kInf, true, "log_law: z0", nullptr},
  };
}

// The schema rows of the outflow and the seabed.
std::vector<KeySpec> outflow_and_seabed_keys() {
  using K = KeyType;
  return {
    {"geometry.outflow", K::section, "", "", 0, 0, false,
     "Outflow buffer zone on a vertical segment (3D: rectangle): velocity from the fluid (zero gradient), "
     "pressure 0", nullptr},
    {"geometry.outflow.side", K::choice, "", nullptr, 0, 0, false,
     "Side of the segment on which the buffer lies (the flow leaves towards it)", "left|right"},
    {"geometry.outflow.from", K::vector, "m", nullptr, -kInf, kInf, false,
     "Lower end of the segment (3D: the rectangle's lower corner of smallest y)", nullptr},
    {"geometry.outflow.to", K::vector, "m", nullptr, -kInf, kInf, false,
     "Upper end (same x as from; 3D: the opposite corner, larger y and z)", nullptr},
    {"geometry.outflow.layers", K::integer, "", "4", 1, 12, false,
     "Columns of buffer particles (at least the kernel support 2h / dx)", nullptr},
    {"geometry.outflow.non_reflecting", K::boolean, "", "false", 0, 0, false,
     "Let plane sound waves leave: the buffer's pressure p_b + rho0 c (u_face - U_in), u_face the fluid's mean "
     "outward speed at the face, U_in the inflow's mean speed (needs geometry.inflow); false: p = p_b", nullptr},
    {"geometry.seabed", K::section, "", "", 0, 0, false,
     "A wall along a polyline (a bathymetry profile; 3D: a height map), its layers below it, the fluid above it",
     nullptr},
    {"geometry.seabed.file", K::string, "", nullptr, 0, 0, false,
     "CSV of x (m), z (m) with a header line, x increasing (3D: x (m), y (m), z (m) at every node of a regular "
     "grid, or an ESRI ASCII grid .asc), relative to the case file; a regular file of at most 64 MiB and 10^6 "
     "rows (CSV rules: docs/case_reference.md, Bad input)", nullptr},
    {"geometry.seabed.layers", K::integer, "", "3", 1, 12, false,
     "Layers of boundary particles: the particles within layers * dx below the line (at least the kernel "
     "support 2h / dx)", nullptr},
  };
}

// The schema rows of the bodies in the flow (geometry.obstacles): the 2D
// and the 3D shapes, each with the keys of its own.
std::vector<KeySpec> obstacle_keys() {
  using K = KeyType;
  return {
    {"geometry.obstacles", K::section, "", "[]", 0, 0, false,
     "List of fixed bodies filled with dynamic boundary particles; the fluid's force on each goes to forces.csv",
     nullptr},
    {"geometry.obstacles[].name", K::string, "", nullptr, 0, 0, false, "The body's name in forces.csv", nullptr},
    {"geometry.obstacles[].shape", K::choice, "", nullptr, 0, 0, false,
     "2D: circle (centre, diameter) or polygon (vertices); 3D: sphere (centre, diameter), box (min, max), "
     "cylinder (centre, diameter, axis, length) or stl (file)",
     "circle|polygon|sphere|box|cylinder|stl"},
    {"geometry.obstacles[].centre", K::vector, "m", "", -kInf, kInf, false,
     "Circle, sphere: its centre; cylinder: the middle of its axis", nullptr},
    {"geometry.obstacles[].diameter", K::number, "m", "", 0, kInf, true, "Circle, sphere, cylinder: its diameter",
     nullptr},
    {"geometry.obstacles[].vertices", K::vector_list, "m", "", -kInf, kInf, false,
     "Polygon (2D): at least 3 corners in order, not crossing itself", nullptr},
    {"geometry.obstacles[].min", K::vector, "m", "", -kInf, kInf, false, "Box (3D): its lower corner", nullptr},
    {"geometry.obstacles[].max", K::vector, "m", "", -kInf, kInf, false, "Box (3D): its upper corner", nullptr},
    {"geometry.obstacles[].axis", K::choice, "", "", 0, 0, false, "Cylinder (3D): the axis it lies along",
     "x|y|z"},
    {"geometry.obstacles[].length", K::number, "m", "", 0, kInf, true, "Cylinder (3D): its length along the axis",
     nullptr},
    {"geometry.obstacles[].file", K::string, "", "", 0, 0, false,
     "Stl (3D): a closed triangulated surface, binary or ASCII STL in m, relative to the case file (at most 64 MiB)",
     nullptr},
  };
}

// The schema rows of fluid: the fluid's properties, one row a key.
std::vector<KeySpec> fluid_keys() {
  using K = KeyType;
  return {
    {"fluid", K::section, "", nullptr, 0, 0, false, "Fluid properties", nullptr},
    {"fluid.density", K::number, "kg/m^3", "1000", 0, kInf, true, "Reference density rho0", nullptr},
    {"fluid.viscosity", K::number, "Pa s", nullptr, 0, kInf, false, "Dynamic viscosity mu (Morris, Eq. 4)", nullptr},
    {"fluid.body_force", K::vector, "m/s^2", kZero, -kInf, kInf, false, "Body force per unit mass F (Eq. 4)", nullptr},
    {"fluid.reference_speed", K::number, "m/s", nullptr, 0, kInf, true,
     "Expected maximum flow speed (sets c and is checked against it)", nullptr},
    {"fluid.sound_speed", K::number, "m/s", "", 0, kInf, true,
     "Speed of sound c; at least 10 x reference_speed (give this or sound_speed_factor)", nullptr},
    {"fluid.sound_speed_factor", K::number, "", "100", 10, kInf, false, "c = factor x reference_speed", nullptr},
    {"fluid.background_pressure", K::number, "Pa", "0", 0, kInf, false,
     "p_b added to the equation of state (Eq. 6): keeps the pressure positive where the flow's own is below the "
     "reference (a wake), against the tensile instability; dynamic wall pressure only", nullptr},
  };
}

// The schema rows of numerics: the solver's scheme, one row a key.
std::vector<KeySpec> numerics_keys() {
  using K = KeyType;
  return {
    {"numerics", K::section, "", "{}", 0, 0, false, "Solver settings", nullptr},
    {"numerics.neighbour_skin", K::number, "", "0.2", 0, 1, false,
     "Skin of the neighbour grid / h: the particles are re-sorted into cells only once one has moved half the "
     "skin since the last sort (cells of (2h + skin) / 3); 0: cells of h, re-sorted every step", nullptr},
    {"numerics.euler_every", K::integer, "steps", "50", 1, 1e9, false, "An Euler step every N Verlet steps", nullptr},
    {"numerics.rebalance_above", K::number, "", "0.1", 0, 10, false, "On several processes (mpirun): re-partition "
     "at a sort when one holds this fraction more load than the mean, to a better cut (docs/parallel.md)", nullptr},
    {"numerics.slab_axis", K::choice, "", "vertical", 0, 0, false,
     "The axis the slabs of several processes cut (docs/parallel.md): vertical (y in 2D, z in 3D), longest "
     "(the domain's), x, y or z (3D); any but vertical changes the cell order, so a run's round-off, on any "
     "number of processes alike",
     "vertical|longest|x|y|z"},
    {"numerics.density_smoothing", K::section, "", "{}", 0, 0, false, "Density smoothing, Eq. 5", nullptr},
    {"numerics.density_smoothing.coefficient", K::number, "", "0.05", 0, 0.5, false,
     "epsilon of Eq. 5 (0 disables)", nullptr},
    {"numerics.density_smoothing.period", K::integer, "steps", "20", 1, 1e9, false, "Apply every N steps", nullptr},
    {"numerics.density_diffusion", K::section, "", "{}", 0, 0, false,
     "Density diffusion (delta-SPH, Antuono et al. 2010, Fourtakas et al. 2019; docs/numerics.md)", nullptr},
    {"numerics.density_diffusion.coefficient", K::number, "", "0", 0, 1, false,
     "delta of delta h c sum_j psi_ij . grad W_ij V_j over fluid neighbours, a step of its own (0 disables)", nullptr},
    {"numerics.bulk_viscosity", K::section, "", "{}", 0, 0, false,
     "A bulk viscosity that damps compression alone: the fluid's pressure + nu_b d rho / dt of the step before "
     "(docs/numerics.md)", nullptr},
    {"numerics.bulk_viscosity.coefficient", K::number, "", "0", 0, 2, false,
     "beta of nu_b = beta h c, m^2/s (0 disables; at most 2, where nu_b dt / h^2 is 0.5 at the acoustic step)",
     nullptr},
    {"numerics.shifting", K::section, "", "{}", 0, 0, false, "Skillen-Lind particle shifting, Eq. 8-10", nullptr},
    {"numerics.shifting.coefficient", K::number, "", "2", 0, 100, false, "A in D = A h |v| dt (0 disables)", nullptr},
    {"numerics.viscous_renormalisation", K::boolean, "", "true", 0, 0, false,
     "Scale the Morris operator to be exact for quadratic fields (docs/numerics.md)", nullptr},
    {"numerics.pair_precision", K::choice, "", "mixed", 0, 0, false,
     "Arithmetic of the fluid's pair terms: mixed (single precision over 8 or 16 particles at once, per-particle terms in "
     "double; docs/numerics.md) or double (as the food, Eq. 18 and boundary particles always are)",
     "mixed|double"},
  };
}

// The schema rows of the walls' numerics: their pressure, ghost velocity and
// force, and the transport velocity that reads their pressure.
std::vector<KeySpec> wall_numerics_keys() {
  using K = KeyType;
  return {
    {"numerics.wall_pressure", K::choice, "", "dynamic", 0, 0, false,
     "Boundary particles' pressure: dynamic (continuity, the paper) or extrapolated from the fluid "
     "(Adami et al. 2012; docs/numerics.md)",
     "dynamic|extrapolated"},
    {"numerics.rubble_pressure", K::choice, "", "water", 0, 0, false,
     "Falling rubble's pressure in a break-down: water (extrapolated from the water around it, Adami et al. "
     "2012, and kept when it lands) or dynamic (continuity, as a resting boundary particle; docs/breakdown.md)",
     "water|dynamic"},
    {"numerics.wall_velocity", K::choice, "", "mirror", 0, 0, false,
     "Walls' ghost velocity in the viscous term: mirror (2 v_wall - the fluid's mean, Adami et al. 2012) or "
     "linear (the fluid's mean extrapolated along the wall's normal to each layer's depth; docs/numerics.md)",
     "mirror|linear"},
    {"numerics.transport_velocity", K::section, "", "{}", 0, 0, false,
     "Transport-velocity formulation (Adami et al. 2013; docs/numerics.md)", nullptr},
    {"numerics.transport_velocity.enabled", K::boolean, "", "false", 0, 0, false,
     "Move particles with v + dt a_b (a_b: Eq. 4's pressure term for p_b); needs wall_pressure: extrapolated", nullptr},
    {"numerics.transport_velocity.background_pressure_ratio", K::number, "", "1", 0, 2, true,
     "p_b / (rho0 c^2)", nullptr},
    {"numerics.wall_repulsion", K::section, "", "{}", 0, 0, false, "Lennard-Jones wall force, Eq. 18", nullptr},
    {"numerics.wall_repulsion.enabled", K::boolean, "", "false", 0, 0, false, "Repel fluid from boundary particles",
     nullptr},
    {"numerics.wall_repulsion.strength", K::number, "m^2/s^2", "", 0, kInf, false,
     "D of Eq. 18 (default 120 dx g)", nullptr},
    {"numerics.wall_repulsion.gravity", K::number, "m/s^2", "9.81", 0, kInf, true, "g in the default D = 120 dx g",
     nullptr},
    {"numerics.wall_repulsion.cutoff_ratio", K::number, "", "1", 0, 3, true, "r0 / dx", nullptr},
  };
}

// The schema rows of time: the integration's span and step.
std::vector<KeySpec> time_keys() {
  using K = KeyType;
  return {
    {"time", K::section, "", nullptr, 0, 0, false, "Time integration", nullptr},
    {"time.end", K::number, "s", nullptr, 0, kInf, true, "Simulated end time", nullptr},
    {"time.fixed_dt", K::number, "s", "", 0, kInf, true, "Fixed time step instead of the three limits", nullptr},
    {"time.dt_floor", K::number, "s", "", 0, kInf, true,
     "A time step below this stops the run (default 1e-6 of the first step)", nullptr},
  };
}

// The schema rows of the growth rules: the Goldilocks model and the readings of Algorithm 1, one row a key.
std::vector<KeySpec> growth_rule_keys() {
  using K = KeyType;
  return {
    {"growth", K::section, "", "{}", 0, 0, false, "The Goldilocks growth and death model (Section 2.2-2.3)", nullptr},
    {"growth.enabled", K::boolean, "", "false", 0, 0, false, "Grow a colony; the run ends after growth.steps", nullptr},
    {"growth.steps", K::integer, "", "0", 0, 1e7, false, "Growth steps to run", nullptr},
    {"growth.theta", K::number, "", "0.5", 0, 1, false, "Reserve gain in the optimal band, Eq. 13", nullptr},
    {"growth.energy_demand", K::number, "", "1", 0, 100, true,
     "Energy E a coral particle spends per growth step: ER -= E sub-optimal (Eq. 11), ER += theta + 1 - E optimal "
     "(Eq. 13); 1 is the paper's model; more acidic water raises it (docs/food.md)", nullptr},
    {"growth.initial_reserves", K::number, "", ".inf", 0, kInf, true,
     "ER0 of new coral (.inf: no death, case A)", nullptr, true},
    {"growth.optimal_speed_band", K::pair, "m/s", "[0.02, 0.06]", 0, kInf, false,
     "Goldilocks band [min, max] of the window-averaged speed", nullptr},
    {"growth.neighbour_radius_ratio", K::number, "", "1.5", 0, 1.99, true,
     "Growth cut-off / dx (Algorithm 1 line 8: 1.5)", nullptr},
    {"growth.reserve_radius_ratio", K::number, "", "", 0, 5, true,
     "Radius of the local fluid speed that updates the reserves / dx (line 17); default the kernel support "
     "2h / dx, at most that (docs/growth_study.md)", nullptr},
    {"growth.local_speed", K::choice, "", "mean", 0, 0, false,
     "Local fluid speed of line 17: mean of the neighbours' averaged speeds, or kernel (Shepard) "
     "interpolation", "mean|kernel"},
    {"growth.local_speed_solids", K::choice, "", "exclude", 0, 0, false,
     "Solid neighbours (seabed, coral) in the local speed: exclude, or zero (with their zero velocity)",
     "exclude|zero"},
    {"growth.death", K::choice, "", "below_zero", 0, 0, false,
     "Coral death: below_zero (ER < 0, Section 2.2 and Algorithm 1 line 19) or at_zero (ER <= 0, Eq. 12)", "at_zero|below_zero"},
    {"growth.reserve_update", K::choice, "", "start_of_step", 0, 0, false,
     "Reserve update: coral live at the start of the step against the window's fluid (start_of_step), or "
     "every live coral after growth against the remaining fluid (after_growth, Algorithm 1 literally)",
     "start_of_step|after_growth"},
    {"growth.reserve_speed", K::choice, "", "window_fluid", 0, 0, false,
     "Fluid of the reserves' local speed: window_fluid (all fluid of the window; under start_of_step the water "
     "this step converts included) or settled (only the fluid that stays fluid after this step's growth)",
     "window_fluid|settled"},
    {"growth.speed_window", K::choice, "", "steady", 0, 0, false,
     "What the band test (line 9) averages: the averaging window after the steady state (steady), or every "
     "flow step since the last growth step, the transient included (whole_interval)",
     "steady|whole_interval"},
    {"growth.conversions_per_coral", K::choice, "", "unlimited", 0, 0, false,
     "Fluid particles one live coral particle converts per growth step: unlimited, or one (the in-band "
     "neighbour closest to the band's centre, ties by id; line 7 read per coral particle)",
     "unlimited|one"},
  };
}

// The schema rows of a growth run: real units, the seeds and the steady state, one row a key.
std::vector<KeySpec> growth_run_keys() {
  using K = KeyType;
  return {
    {"growth.extension_rate", K::number, "m/yr", "0.026", 0, kInf, true,
     "Linear extension rate of the colony front (Gass & Roberts 2006: 26 +- 5 mm/yr); one growth step lasts "
     "particles.spacing / extension_rate years (growth.csv: years)", nullptr},
    {"growth.driving_factors", K::number_list, "", "[1]", -100, 100, false,
     "Factors of the moving walls' prescribed velocity, one a growth interval, cycled: the flow phase before "
     "growth step n + 1 drives the walls at driving_factors[n mod length] times their velocity (a current "
     "that varies between growth steps, negative: reversed; non-zero; [1]: a steady current; "
     "fluid.reference_speed at least the fastest wall times the largest |factor|)", nullptr},
    {"growth.seed_points", K::vector_list, "m", "[]", -kInf, kInf, false,
     k3D ? "Seed points on the seabed face, e.g. [[0.5, 0.25, 0.0]]" : "Seed points on the seabed face, e.g. [[2.0, 0.0]]",
     nullptr},
    {"growth.seed_height", K::number, "m", "0", 0, kInf, false,
     "Fluid up to this height above a seed point starts as live coral", nullptr},
    {"growth.steady_state", K::section, "", "{}", 0, 0, false, "When the flow counts as steady", nullptr},
    {"growth.steady_state.check_every", K::integer, "steps", "50", 1, 1e9, false,
     "Steps between checks of the mean fluid speed", nullptr},
    {"growth.steady_state.tolerance", K::number, "", "1e-3", 0, 1, true,
     "Relative change of the mean fluid speed between checks", nullptr},
    {"growth.steady_state.margin", K::number, "m", "0.5", 0, kInf, false,
     "Steadiness is measured on the fluid within this distance of the colony's bounding box", nullptr},
    {"growth.steady_state.required_checks", K::integer, "", "3", 1, 1e6, false,
     "Consecutive checks below the tolerance", nullptr},
    {"growth.steady_state.min_steps", K::integer, "steps", "200", 0, 1e9, false,
     "Least steps of a flow phase before averaging", nullptr},
    {"growth.steady_state.max_steps", K::integer, "steps", "20000", 1, 1e9, false,
     "Most steps of a flow phase; then averaging starts anyway (reported as forced)", nullptr},
    {"growth.steady_state.spin_up_steps", K::integer, "steps", "0", 0, 1e9, false,
     "Least steps of the first flow phase, in which the flow develops from its initial state (an open current "
     "from rest); max_steps count after them", nullptr},
    {"growth.averaging_steps", K::integer, "steps", "200", 1, 1e9, false,
     "Steps of the per-particle speed average before a growth step", nullptr},
  };
}

// The schema rows of growth.collapse: the gravity break-down (coral/collapse.hpp).
std::vector<KeySpec> collapse_keys() {
  using K = KeyType;
  return {
    {"growth.collapse", K::section, "", "[]", 0, 0, false,
     "List of gravity break-down steps (Section 3.6; docs/breakdown.md)", nullptr},
    {"growth.collapse[].after_step", K::integer, "", nullptr, 1, 1e7, false,
     "Growth step after which the framework breaks down (before growth.steps)", nullptr},
    {"growth.collapse[].gravity", K::number, "m/s^2", "9.81", 0, kInf, true,
     "Gravitational acceleration acting on the coral during the collapse", nullptr},
    {"growth.collapse[].density_ratio", K::number, "", "2", 1, kInf, true,
     "Coral framework / water density; rubble falls with g (1 - 1/ratio)", nullptr},
    {"growth.collapse[].fall_speed", K::number, "m/s", "0.1", 0, kInf, true,
     "Terminal speed of falling rubble in water (at most fluid.reference_speed)", nullptr},
    {"growth.collapse[].load_capacity", K::number, "", "100", 0, kInf, true,
     "Coral particles one dead coral particle can carry before it breaks", nullptr, true},
    {"growth.collapse[].live_load_capacity", K::number, "", ".inf", 0, kInf, true,
     "The same for live coral (.inf: live coral never breaks)", nullptr, true},
    {"growth.collapse[].contact_ratio", K::number, "", "1", 0, 1.5, true,
     "Contact distance of rubble / dx (at most growth.neighbour_radius_ratio)", nullptr},
    {"growth.collapse[].pore_water_ratio", K::number, "", "0.9", 0.5, 1.0, false,
     "Rubble rests this far (/ dx) from water caught against a solid (pore water)", nullptr},
    {"growth.collapse[].max_steps", K::integer, "steps", "50000", 1, 1e9, false,
     "Most time steps of the collapse; then rubble still falling is fixed where it is", nullptr},
    {"growth.collapse[].rounds", K::integer, "", "3", 0, 1000, false,
     "Times the landed framework is checked and may break again", nullptr},
    {"growth.collapse[].recovery_steps", K::integer, "steps", "0", 0, 1e9, false,
     "Least flow steps after the collapse before the steady-state test may end that flow phase", nullptr},
  };
}

// The schema rows of food, one row a key (docs/food.md).
std::vector<KeySpec> food_keys() {
  using K = KeyType;
  return {
    {"food", K::section, "", "{}", 0, 0, false,
     "Food carried by the water (C / C_inf) and taken up by live coral (docs/food.md)", nullptr},
    {"food.enabled", K::boolean, "", "false", 0, 0, false,
     "Carry, diffuse and take up food; growth needs food (false: the paper's infinite food)", nullptr},
    {"food.diffusivity", K::number, "m^2/s", "", 0, kInf, false,
     "D of the food's diffusion (Cleary & Monaghan 1999); default the fluid's nu (turbulent Schmidt number 1)",
     nullptr},
    {"food.relaxation_zones", K::section, "", "[]", 0, 0, false,
     "List of boxes in which C relaxes to 1 (the upstream supply of a periodic channel)", nullptr},
    {"food.relaxation_zones[].min", K::vector, "m", nullptr, -kInf, kInf, false, "Box lower-left corner", nullptr},
    {"food.relaxation_zones[].max", K::vector, "m", nullptr, -kInf, kInf, false, "Box upper-right corner", nullptr},
    {"food.relaxation_time", K::number, "s", "0.5", 0, kInf, true,
     "Time scale tau of the relaxation: C -> 1 + (C - 1) exp(-dt / tau)", nullptr},
    {"food.uptake_rate", K::number, "m/s", "5e-5", 0, kInf, false,
     "Capture velocity k: a live coral particle takes k dx C_local per second (reefs: 16-144 um/s, Thomas & "
     "Atkinson 1997)", nullptr},
    {"food.growth_threshold", K::number, "", "0.5", 0, 1, false,
     "C_g: fluid grows into coral only where its window-averaged C >= C_g; a live coral particle is fed when it "
     "captured at least E C_g k dx T over the window T", nullptr},
  };
}

// The schema rows of output, one row a key.
std::vector<KeySpec> output_keys() {
  using K = KeyType;
  return {
    {"output", K::section, "", nullptr, 0, 0, false, "Output", nullptr},
    {"output.every", K::number, "s", nullptr, 0, kInf, true, "Snapshot interval in simulated time", nullptr},
    {"output.progress_every", K::number, "s", "2", 0, kInf, true, "Progress line interval in wall time", nullptr},
    {"output.forces_every", K::number, "s", "", 0, kInf, true,
     "Interval of the rows of forces.csv (the fluid's force on each obstacle), at most time.end; below the time "
     "step: a row every step; left out: no forces.csv", nullptr},
    {"output.energy_every", K::number, "s", "", 0, kInf, true,
     "Interval of the rows of energy.csv (the fluid's kinetic energy and the power of each force on it), at most "
     "time.end; below the time step: a row every step; left out: no energy.csv", nullptr},
    {"output.force_reference_speed", K::number, "m/s", "", 0, kInf, true,
     "U of the coefficients c_D = 2 F_x / (rho U^2 L), c_L = 2 F_y / (rho U^2 L) in forces.csv", nullptr},
    {"output.force_reference_length", K::number, "m", "", 0, kInf, true,
     "L of the coefficients (with force_reference_speed)", nullptr},
  };
}

}  // namespace

// Every key, in the order of `coralsph keys`.
const std::vector<KeySpec>& case_schema() {
  static const std::vector<KeySpec> schema = [] {
    std::vector<KeySpec> all;
    for (const auto& part :
         {input_keys(), inflow_keys(), outflow_and_seabed_keys(), obstacle_keys(), fluid_keys(), numerics_keys(),
          wall_numerics_keys(), time_keys(), growth_rule_keys(), growth_run_keys(), collapse_keys(), food_keys(),
          output_keys()})
      all.insert(all.end(), part.begin(), part.end());
    return all;
  }();
  return schema;
}

std::string schema_markdown() {
  std::ostringstream out;
  out << "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
  auto type_name = [](KeyType t) {
    switch (t) {
      case KeyType::number: return "number";
      case KeyType::integer: return "integer";
      case KeyType::boolean: return "bool";
      case KeyType::string: return "string";
      case KeyType::vector: return kDimension == 2 ? "[x, y]" : "[x, y, z]";
      case KeyType::bools: return kDimension == 2 ? "[bool, bool]" : "[bool, bool, bool]";
      case KeyType::pair: return kDimension == 2 ? "[x, y]" : "[min, max]";
      case KeyType::section: return "section";
      case KeyType::choice: return "choice";
      case KeyType::vector_list: return kDimension == 2 ? "list of [x, y]" : "list of [x, y, z]";
      case KeyType::number_list: return "list of numbers";
    }
    return "";
  };
  auto num = [](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    std::ostringstream s;
    s << v;
    return s.str();
  };
  for (const KeySpec& k : case_schema()) {
    std::string allowed;
    if (k.type == KeyType::number || k.type == KeyType::integer || k.type == KeyType::number_list) {
      if (!(std::isinf(k.min) && std::isinf(k.max)))
        allowed = (k.min_open ? "(" : "[") + num(k.min) + ", " + num(k.max) + (std::isinf(k.max) ? ")" : "]");
    } else if (k.type == KeyType::choice) {
      for (const char* c = k.choices; *c; ++c) allowed += *c == '|' ? std::string(" \\| ") : std::string(1, *c);
    }
    std::string def = k.default_text == nullptr ? "required" : (k.default_text[0] ? k.default_text : "-");
    out << "| `" << k.path << "` | " << type_name(k.type) << " | " << k.unit << " | " << def << " | " << allowed
        << " | " << k.description << " |\n";
  }
  return out.str();
}

}  // namespace coralsph
