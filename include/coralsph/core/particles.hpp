#pragma once
// The particle set: structure of arrays, one entry per particle.
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// Stored as uint8 in snapshots (docs/input_output.md).
// Buffer particles of the open boundaries (fluid/open_boundaries.hpp) are 5 and 6.
enum class Kind : std::uint8_t {
  fluid = 0,
  wall = 1,
  moving_wall = 2,
  live_coral = 3,
  dead_coral = 4,
  inflow_buffer = 5,
  outflow_buffer = 6
};

inline bool is_fluid(Kind k) { return k == Kind::fluid; }
inline bool is_coral(Kind k) { return k == Kind::live_coral || k == Kind::dead_coral; }
inline bool is_buffer(Kind k) { return k == Kind::inflow_buffer || k == Kind::outflow_buffer; }
// The particles whose speed and food the growth window averages (speed_sum,
// food_sum): the fluid, and the inflow buffer, whose particles are the water
// upstream and may enter the domain during a window; averaged over the buffer
// time too, a particle that entered has a mean over the whole window instead
// of a partial sum divided by all of it.
inline bool in_growth_window(Kind k) { return k == Kind::fluid || k == Kind::inflow_buffer; }

// The particle set: one std::vector per field, each declared in the struct
// and listed once in for_each_field below, which resize, push_back, permute,
// the snapshot writer and reader and the XDMF index all go through.
struct ParticleSet {
  // Hot fields, read in every pair loop.
  std::vector<Vec> position;
  std::vector<Vec> velocity;
  std::vector<double> density;
  std::vector<double> pressure;
  std::vector<double> mass;
  std::vector<Kind> kind;
  // Cold fields.
  std::vector<std::uint64_t> id;
  std::vector<double> energetic_reserves;
  std::vector<double> mean_speed;
  std::vector<double> speed_sum;
  std::vector<double> local_speed;
  // Food (docs/food.md): concentration C / C_inf, its window sums and what coral captured.
  std::vector<double> food;
  std::vector<double> mean_food;
  std::vector<double> food_sum;
  std::vector<double> food_captured;
  std::vector<Vec> velocity_previous;
  std::vector<double> density_previous;
  // The transport velocity's a_b of the last pair loop (fluid/interactions.hpp): the
  // next step's correction dv = dt a_b (zero without the transport velocity).
  std::vector<Vec> background_acceleration;
  // The continuity equation's d rho / dt of the last pair loop (Eq. 3),
  // kg/m^3/s, kept with numerics.bulk_viscosity alone (zero without), whose
  // pressure reads the fluid's (update_pressure).
  std::vector<double> density_rate;
  // A wall particle's way to its wall's face: the face's inward normal times
  // the particle's depth below it, m (build_particles), and a body's
  // particle's way to the nearest point of the body's surface (body_face);
  // zero for any other particle (fluid, coral, seabed, buffers, a wall's
  // extended ends). numerics.wall_velocity: linear reads it.
  std::vector<Vec> wall_face;
  // Where the particle was when the solver last sorted the particles into the
  // neighbour grid's cells (NaN before the first sort): the cells stay valid
  // until one has moved half the grid's skin from here (fluid/solver.cpp), and a
  // restart sorts by these positions to continue in the same order.
  std::vector<Vec> grid_position;

  std::size_t size() const { return position.size(); }
  // New entries hold each field's FieldInfo::fill.
  void resize(std::size_t n);
  // id = the new index; velocity_previous = v, density_previous = rho; the
  // other fields their FieldInfo::fill.
  void push_back(const Vec& r, const Vec& v, double rho, double m, Kind k);
};

// True for coral that is falling (rubble in a break-down, coral/collapse.hpp):
// coral is fixed with a zero velocity otherwise.
inline bool is_falling(const ParticleSet& p, std::size_t i) {
  return is_coral(p.kind[i]) && (p.velocity[i].array() != 0.0).any();
}

// What a field is, beyond its C++ type (which fixes its HDF5 type and width:
// Vec = N x kDimension float64, double = float64, Kind = uint8, uint64).
enum FieldFlags : unsigned {
  kSnapshot = 1u << 0,  // written to every snapshot, read back by read_snapshot
  kRestart = 1u << 1,   // restart state only: not in the XDMF index
  kOptional = 1u << 2,  // absent from older snapshots: read as fill
  kGeometry = 1u << 3,  // the XDMF geometry (the others are its attributes)
};

struct FieldInfo {
  const char* name;  // the snapshot dataset and XDMF attribute
  const char* unit;  // SI; "" where none
  unsigned flags;    // FieldFlags
  double fill = 0.0; // the value of a new particle (resize, push_back) and of an absent optional field
};

// Calls f(info, &ParticleSet::field) for every field, in the order of the
// snapshot datasets and the XDMF attributes. The one list of the fields: a
// new field is added here and in the struct.
template <class F>
constexpr void for_each_field(F&& f) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  f(FieldInfo{"position", "m", kSnapshot | kGeometry}, &ParticleSet::position);
  f(FieldInfo{"velocity", "m/s", kSnapshot}, &ParticleSet::velocity);  // prescribed for walls
  f(FieldInfo{"density", "kg/m^3", kSnapshot}, &ParticleSet::density);
  f(FieldInfo{"pressure", "Pa", kSnapshot}, &ParticleSet::pressure);
  f(FieldInfo{"mass", "kg", kSnapshot}, &ParticleSet::mass);  // per unit depth in 2D
  // Growth model units (Eq. 11-13).
  f(FieldInfo{"energetic_reserves", "", kSnapshot}, &ParticleSet::energetic_reserves);
  // Averaged over the growth window.
  f(FieldInfo{"mean_speed", "m/s", kSnapshot}, &ParticleSet::mean_speed);
  // The local fluid speed that decided each coral particle's reserve update
  // at the last growth step (Algorithm 1 line 17); NaN elsewhere. Snapshots
  // of versions before it lack it: NaN, as before any growth step.
  f(FieldInfo{"local_speed", "m/s", kSnapshot | kOptional, nan}, &ParticleSet::local_speed);
  // Food (docs/food.md), all absent from older snapshots. food: C / C_inf,
  // carried by the fluid (1, the far field, where food is off); mean_food:
  // its average over the last growth window (fluid); food_captured: the
  // food a live coral particle took up since its window began, in m^2 of
  // far-field water (per unit depth) whose food it equals.
  f(FieldInfo{"food", "", kSnapshot | kOptional, 1.0}, &ParticleSet::food);
  f(FieldInfo{"mean_food", "", kSnapshot | kOptional, nan}, &ParticleSet::mean_food);
  f(FieldInfo{"food_captured", "m^2", kSnapshot | kOptional, 0.0}, &ParticleSet::food_captured);
  f(FieldInfo{"kind", "", kSnapshot}, &ParticleSet::kind);
  f(FieldInfo{"id", "", kSnapshot}, &ParticleSet::id);  // stable across the run
  // Restart state: the Verlet scheme's previous step (n-1) and the running
  // sum of |v| dt over the averaging window.
  f(FieldInfo{"velocity_previous", "m/s", kSnapshot | kRestart}, &ParticleSet::velocity_previous);
  f(FieldInfo{"density_previous", "kg/m^3", kSnapshot | kRestart}, &ParticleSet::density_previous);
  f(FieldInfo{"speed_sum", "m", kSnapshot | kRestart}, &ParticleSet::speed_sum);
  // The running sum of C dt over the averaging window (food).
  f(FieldInfo{"food_sum", "s", kSnapshot | kRestart | kOptional, 0.0}, &ParticleSet::food_sum);
  // The transport velocity's a_b of the step before (absent before it: zero).
  f(FieldInfo{"background_acceleration", "m/s^2", kSnapshot | kRestart | kOptional, 0.0},
    &ParticleSet::background_acceleration);
  // The bulk viscosity's d rho / dt of the step before (absent before it: zero).
  f(FieldInfo{"density_rate", "kg/m^3/s", kSnapshot | kRestart | kOptional, 0.0}, &ParticleSet::density_rate);
  // The wall particles' way to their face (absent before it: zero, the
  // mirror ghost velocity of numerics.wall_velocity for every particle).
  f(FieldInfo{"wall_face", "m", kSnapshot | kRestart | kOptional, 0.0}, &ParticleSet::wall_face);
  // The position at the neighbour grid's last sort (absent before it: NaN, sort again).
  f(FieldInfo{"grid_position", "m", kSnapshot | kRestart | kOptional, nan}, &ParticleSet::grid_position);
}

// The element type of a field, from its pointer to member: Vec, double, Kind, std::uint64_t.
template <class Member>
struct FieldElementOf;
template <class T>
struct FieldElementOf<std::vector<T> ParticleSet::*> {
  using type = T;
};
template <class Member>
using FieldElement = typename FieldElementOf<Member>::type;

// FieldInfo::fill as an element of field.
template <class T>
T field_fill(const std::vector<T>& /*field*/, const FieldInfo& info) {
  if constexpr (std::is_same_v<T, Vec>) return Vec::Constant(info.fill);
  else if constexpr (std::is_enum_v<T>) return static_cast<T>(static_cast<std::underlying_type_t<T>>(info.fill));
  else return static_cast<T>(info.fill);
}

// Ends an averaging window of a fluid field: mean[i] = sum[i] / window_duration
// (s) for fluid particles, other particles' means left as they are, and every
// sum restarts at 0. Throws std::invalid_argument unless window_duration > 0;
// what names the field in the message (the growth window's speed, the food).
void finish_fluid_window_average(ParticleSet& particles, std::vector<double> ParticleSet::*sum,
                                 std::vector<double> ParticleSet::*mean, double window_duration, const char* what);

// Reorders every field so that new[i] = old[order[i]]; scratch is reused storage.
void permute(ParticleSet& particles, const std::vector<std::uint32_t>& order, ParticleSet& scratch);

// The particle indices in increasing id order: result[k] is the index of the
// particle with the k-th smallest id, for ids 0..N-1 that of id k. (Ids are
// unique; with open boundaries they are not 0..N-1: removed ids are not reused.)
std::vector<std::uint32_t> index_by_id(const ParticleSet& particles);

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
