#pragma once
// Inflow and outflow buffer zones (Tafuni, Dominguez, Vacondio & Crespo
// 2018, Comput. Methods Appl. Mech. Engrg. 342; docs/open_boundaries.md).
// A buffer is `layers` columns of particles beyond a vertical segment (the
// open face). Buffer particles are neighbours of the fluid like boundary
// particles, but move: an inflow buffer carries the imposed profile u(y) and
// takes its density from the fluid (zero gradient of pressure across the
// face); an outflow buffer takes its velocity from the fluid (zero gradient,
// its x component: the flow leaves along x)
// and holds the pressure at p_b (do-nothing; p_b = fluid.background_pressure, 0 by default). Values "from the fluid" are the
// kernel (Shepard) averages over the fluid around the mirror image of the
// buffer particle in the face.
// Crossings, after each step: an inflow buffer particle that crosses the face
// becomes fluid and a new buffer particle takes its place layers*dx behind
// it (same y, a fresh id); a fluid particle that crosses the outflow face
// becomes an outflow buffer particle, which is removed once it is layers*dx
// beyond the face; an outflow buffer particle that comes back becomes fluid.
// The inflow face admits no outflow: a fluid particle pushed back behind it
// (by pressure noise or shifting, where the imposed speed is small: near a
// wall) is mirrored back in with the imposed speed, so that no mass is lost
// and no void opens at the inlet.
#include <cstdint>
#include <vector>

#include "coralsph/core/geometry.hpp"
#include "coralsph/core/kernel.hpp"
#include "coralsph/core/neighbours.hpp"
#include "coralsph/core/particles.hpp"
#include "coralsph/fluid/interactions.hpp"
#include "coralsph/parallel/communicator.hpp"
#include "coralsph/parallel/domain_slabs.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// duct (3D only): the parabola across the face's height times the one across
// its lateral width (Schäfer & Turek 1996's 3D inflow).
enum class InflowProfile { uniform, parabolic, table, log_law, duct };

// An inflow or outflow buffer zone (Tafuni et al. 2018; docs/open_boundaries.md):
// `layers` columns of buffer particles on one side of a vertical segment
// (in 3D a vertical rectangle: from and to its opposite corners, same x).
struct OpenBoundarySettings {
  bool enabled = false;
  WallSide side = WallSide::left;  // the side of the segment on which the buffer lies (left | right)
  Vec from = Vec::Zero(), to = Vec::Zero();  // the segment (3D: rectangle's corners), m (same x)
  int layers = 4;
  // The inflow's velocity profile u(y) along x, m/s.
  InflowProfile profile = InflowProfile::uniform;
  double speed = 0.0;               // uniform: u; parabolic, duct: u at the middle of the face
  double friction_velocity = 0.0;   // log law: u*, m/s
  double roughness_length = 0.0;    // log law: z0, m
  std::vector<PlaneVec> table;      // table: (height, u) points in increasing height (from table_file)
  double ramp_time = 0.0;           // s; 0: the full profile from t = 0
  // Outflow: p = p_b + rho0 c (u_face - U_in); inflow: u = U(y) - (p_face -
  // p_mean) / (rho0 c) (update_buffer_fields).
  bool non_reflecting = false;
  double relaxation_time = 1.0;     // s: the inflow's p_mean follows p_face over it (non_reflecting)
  // 3D with a seabed height map: the strip of the case's map under the face
  // (seabed_strip). The buffer holds no particle below the bed under the
  // face, and the log law's z is the height above it (bed_under_face);
  // disabled in 2D, without a seabed and where the face is off the map.
  Seabed bed;
};

// von Karman's constant of the log law.
inline constexpr double kVonKarman = 0.41;

// The inflow's u(y) along x, m/s, y the height (axis kUp: y in 2D, z in 3D;
// positive into the domain for a buffer on the left of its face, so the
// sign follows the side). For the duct profile, its parabola along the height.
double inflow_profile_speed(const OpenBoundarySettings& inflow, double y);

// The inflow's u along x at the point r of its face, m/s: inflow_profile_speed
// at r's height; the duct profile (3D) times 4 (y - y0)(y1 - y) / W^2 across
// the face's lateral width W from from[1] to to[1], so that it is
// 16 U (y - y0)(y1 - y)(z - z0)(z1 - z) / (W^2 H^2).
double inflow_speed_at(const OpenBoundarySettings& inflow, const Vec& r);

// The factor of the profile at time t: (1 - cos(pi t / ramp_time)) / 2 until ramp_time, then 1.
double inflow_ramp(const OpenBoundarySettings& inflow, double t);

// One buffer zone as the solver uses it.
struct OpenFace {
  bool enabled = false;
  double x = 0.0;          // the face, m
  double outward = -1.0;   // +1: the buffer lies at x > face (right), -1: at x < face (left)
  double up_min = 0.0, up_max = 0.0;  // the face's extent along the vertical (kUp), m
  double depth = 0.0;      // layers * dx, m
  // True when the point lies beyond the face (in the buffer or past it).
  bool beyond(const Vec& r) const { return outward * (r[0] - x) > 0.0; }
  // True when it lies beyond the buffer too (an outflow particle there is removed).
  bool past_buffer(const Vec& r) const { return outward * (r[0] - x) > depth; }
};

// The buffers (solver settings).
struct OpenBoundaries {
  OpenBoundarySettings inflow_config;
  OpenFace inflow, outflow;
  bool non_reflecting_outflow = false;  // geometry.outflow.non_reflecting
  bool non_reflecting_inflow = false;   // geometry.inflow.non_reflecting
  double inflow_mean_speed = 0.0;       // m/s: the full inflow's flux / the outflow face's height
  double inflow_face_speed = 0.0;       // m/s: the full inflow's flux / its face's height (non_reflecting_inflow)
  bool any() const { return inflow.enabled || outflow.enabled; }
};

// What crossed them (solver state, in the restart state of a snapshot).
struct OpenFlux {
  std::uint64_t next_id = 0;  // the id the next new particle gets (ids are never reused)
  double mass_in = 0.0;       // kg/m (3D: kg), net mass that entered the fluid through the inflow face
  double mass_out = 0.0;      // kg/m (3D: kg), net mass that left the fluid through the outflow face
  std::uint64_t removed = 0;  // particles removed
  std::uint64_t reflected = 0;  // fluid particles mirrored back in through the inflow face
  // A non-reflecting inflow's p_mean, Pa: the exponential average of the
  // fluid's pressure at its face over relaxation_time, from 0 (p_b's).
  double inflow_mean_pressure = 0.0;
};

// The buffers of the case's inflow and outflow on the lattice of spacing dx (m).
OpenBoundaries make_open_boundaries(const OpenBoundarySettings& inflow, const OpenBoundarySettings& outflow,
                                    double spacing);

// The rows of a buffer: particles per column along its face's height, dx apart.
int buffer_rows(const OpenBoundarySettings& boundary, double dx);
// In 3D the columns of a layer along the face's lateral width, dx apart (1 in 2D).
int buffer_lateral_rows(const OpenBoundarySettings& boundary, double dx);
// The buffer particle of layer k, lateral row m and row j (m).
Vec buffer_point(const OpenBoundarySettings& boundary, int k, int m, int j, double dx);
// The bed's height under r on the face (its x at the face's), m; NaN in 2D,
// without a seabed or off its map.
double bed_under_face(const OpenBoundarySettings& boundary, const Vec& r);
// True when r lies below the bed under the face (never in 2D).
bool below_bed_under_face(const OpenBoundarySettings& boundary, const Vec& r);
// The buffer's initial particles' positions, layer by layer (k, then m, then
// j), those below the bed left out: what add_buffer_particles places.
std::vector<Vec> buffer_points(const OpenBoundarySettings& boundary, double dx);
// The y of a buffer row's particles, m (the rows sit half a spacing off the segment's ends).
double buffer_row_y(const OpenBoundarySettings& boundary, int row, double dx);
// What the inflow's conveyor delivers at the full profile: dx^(D-1) sum over the
// face's rows |u|, m^2/s per unit depth (3D: m^3/s; its mass flux over rho0).
double inflow_volume_flux(const OpenBoundarySettings& inflow, double dx);
// The face's height (3D: its area), m (m^2).
double open_face_area(const OpenBoundarySettings& boundary);

// The buffers' initial particles (appended by build_particles after the
// obstacles): the fluid lattice continued into the buffer, layers columns
// (in 3D: layers planes, the face's rows along the lateral y from
// from[1] to to[1] too).
// dx in m, rho0 in kg/m^3.
void add_buffer_particles(const OpenBoundarySettings& inflow, const OpenBoundarySettings& outflow, double spacing,
                          double density, ParticleSet& particles);

// The mean outward speed of the fluid within width of an outflow face, m/s
// (0 with no fluid there); the particles sorted into grid. Of a decomposed
// run (grid a rank's window): over the owned fluid of every rank of comm.
// inflow_face_pressure: the mean pressure there, Pa.
double inflow_face_pressure(const ParticleSet& particles, const CellGrid& grid, const OpenFace& face, double width,
                            const Communicator& comm = {});
double outflow_face_speed(const ParticleSet& particles, const CellGrid& grid, const OpenFace& face, double width,
                          const Communicator& comm = {});

// Before the pair loop (grid sorted; the fluid's density and velocity current): the buffers'
// velocity, density and pressure from the profile and the fluid near the
// mirror points. The pair loop then sees a buffer particle move with that
// velocity, in continuity and in the viscous term (pack_pair_fields), and
// gives it no density rate, so what this sets holds until the next call.
// On a step that smooths the density it runs before the smoothing too.
// The outflow holds rho0, so its pressure is the background pressure p_b, or
// with non_reflecting the pressure of an outgoing plane wave,
// p_b + rho0 c (outflow_face_speed - U_in). A non-reflecting inflow's
// velocity is the profile's scaled by 1 - w / U_face, w = (p_face -
// inflow_mean_pressure) / (rho0 c) the speed of a plane wave leaving
// upstream (p_face: inflow_face_pressure), U_face the profile's mean;
// returns p_face (0 without), which the step averages into
// inflow_mean_pressure (OpenFlux).
// A decomposed run sets its halo's buffers from their owners (refresh_halo) afterwards.
double update_buffer_fields(ParticleSet& particles, const CellGrid& grid, const WendlandKernel& kernel,
                            const FluidProperties& fluid, const OpenBoundaries& open, double time,
                            double inflow_mean_pressure = 0.0, const Communicator& comm = {});

// With the transport velocity: within `width` (the kernel support) of the
// inflow face, the correction dv may not point back through the face (its x
// component against the inflow is removed; the rest is kept). The correction
// pushes particles away from where they crowd, and at the face the crowd
// forms where a wall slows the entering water below the conveyor's speed,
// against the buffer's lattice, which cannot give way: the push would point
// back through the face and can press particles through the wall. The rest of
// the correction stays, as without it the inlet's wall corners drain
// (docs/open_boundaries.md §3).
void clamp_transport_near_inflow(PairFields& fields, const OpenBoundaries& open, double width);

// What one step's crossings found (reused from step to step: no allocation
// in the time loop): the particles that stay and those that entered (as
// indices), the mass that crossed each face in particle order (kg/m; 3D: kg;
// negative: back into the domain), the removed and reflected counts.
struct CrossingScratch {
  std::vector<std::uint32_t> keep, entered;
  std::vector<double> mass_in, mass_out;
  std::uint64_t removed = 0, reflected = 0;
};

// The crossings above of every particle (kinds changed, reflections made);
// those of particles [begin, end) tallied in scratch (a decomposed run: its
// own particles; the halo copies cross as their owners do).
void find_crossings(ParticleSet& particles, const OpenBoundaries& open, double time, std::size_t begin,
                    std::size_t end, CrossingScratch& scratch);
// The set reduced to scratch.keep, then a new buffer particle behind each
// that entered (ids from first_id on, in their order); compaction is reused storage.
void replace_crossed(ParticleSet& particles, const OpenBoundaries& open, std::uint64_t first_id,
                     CrossingScratch& scratch, ParticleSet& compaction);

// After the step: the crossings, flux updated. Changes the particle count.
// Returns whether a particle was added or removed (the set's order then
// differs from the step's grid).
bool cross_open_faces(ParticleSet& particles, const OpenBoundaries& open, double time, OpenFlux& flux,
                      CrossingScratch& scratch, ParticleSet& compaction);
// The same for a rank of a decomposed run (grid: the step's): the flux and
// the new ids as one process counts them (the ranks' tallies in rank order).
// When a particle was added or removed on any rank, every rank is left with
// its own particles alone (d.owned_only, the halo dropped), the marker
// one process sets in its first particle's grid_position on the rank that
// holds it, and returns true: the next sort rebuilds the halo.
bool cross_open_faces(ParticleSet& particles, const OpenBoundaries& open, double time, OpenFlux& flux,
                      CrossingScratch& scratch, ParticleSet& compaction, SlabDecomposition& d,
                      const CellGrid& grid);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
