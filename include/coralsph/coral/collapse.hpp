#pragma once
// The gravity break-down step (paper Section 3.6, Figure 15; docs/model.md §4): the
// colony's framework breaks where it carries more than it can bear, and the
// pieces that lose their load path to the seabed fall as rubble, pile up on
// the seabed and on each other, and are fixed again.
//
// The mechanism (after Wilson 1979: the dead framework at the base of a
// Lophelia colony is weakened by bioeroders, the colony breaks under its own
// weight and its fragments, live coral among them, keep growing where they
// land, which is how a colony becomes a patch):
//   1. Load paths. Coral particles closer than the bond length (the growth
//      cut-off, 1.5 dx) are bonded. A coral particle bonded to a fixed wall
//      particle (the seabed) is grounded. Every coral particle hands its weight
//      to the ground along its shortest bonded path (breadth-first from the
//      grounded particles, ties broken by id); the load of a particle is the
//      number of coral particles whose path runs through it, itself included.
//   2. Breaking. While some particle carries more than its capacity (dead
//      coral: load_capacity; live coral: live_load_capacity, by default
//      unlimited, as the living tissue protects the skeleton), the most loaded
//      one breaks (ties to the smaller id) and the load paths are recomputed.
//      Coral that was part of the seabed itself (a seed on a seabed particle)
//      never breaks.
//   3. Release. Broken particles and every particle left without a path to
//      the ground are released. Everything else stays fixed.
//   4. Settling (one call per flow time step). A released particle falls
//      under the reduced gravity of a body in water, g (1 - rho_w / rho_c),
//      up to a terminal speed; it never comes closer than the contact distance
//      (contact_ratio dx) to a wall particle or another coral particle than it
//      already was (so nothing passes through the seabed or the colony); in
//      contact it slides and rolls along what it touches; water in the open
//      it pushes aside (through the pressure its approach builds), but water
//      that lies against a resting solid (within 1.25 dx) it cannot crush:
//      that holds it like a solid at pore_water_ratio dx (pore water, 0.9
//      by default: closer, the water in a rubble mound is compressed by tens
//      of per cent and leaks through the seabed); it comes to rest
//      when it is held from below on both sides (two contacts below its
//      centre, one to its left and one to its right), jammed (contacts and
//      no speed left) or creeping (in contact, below 5 % of the fall speed and
//      not speeding up). At rest it is fixed again: velocity zero.
//   5. When all rubble is at rest, steps 1-3 run again on the landed
//      framework (a canopy that landed on its broken stem overloads it); what
//      breaks or has no load path falls again (rubble left resting on rubble
//      that broke away must not hover). At most `rounds`
//      such rounds; the break-down ends when nothing more breaks, when a
//      round no longer lowers the colony, or after the last round.
// Gravity acts on the coral only: the water's own weight is balanced by its
// hydrostatic pressure, which in a weakly compressible solver would only
// compress it.
//
// State kept in the particle set alone, so that a snapshot restarts the
// collapse exactly: a coral particle is falling when its velocity is not
// zero. Released particles start with the speed of one time step of fall.
// Kinds (live/dead), reserves, ids and the particle count never change here.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "coralsph/core/neighbours.hpp"
#include "coralsph/core/particles.hpp"

namespace coralsph {

// One break-down step (growth.collapse[]); the member defaults are the schema's.
struct CollapseSettings {
  int after_step = 0;              // growth step after which it happens
  double gravity = 9.81;           // m/s^2, the acceleration of the break-down step
  double density_ratio = 2.0;      // coral framework / water density, > 1
  double fall_speed = 0.1;         // m/s, terminal speed of falling rubble in water
  double load_capacity = 100.0;    // coral particles one dead coral particle can carry
  double live_load_capacity = std::numeric_limits<double>::infinity();  // the same for live coral
  // Bond length / dx: the growth cut-off (growth.neighbour_radius_ratio, which
  // the case reader copies here; not a key of its own).
  double bond_ratio = 1.5;
  double contact_ratio = 1.0;      // contact distance / dx between rubble and anything solid
  // Rubble comes no closer than this (/ dx) to water that lies against a
  // resting solid than it already is, and rests on it: it never squeezes a
  // fluid particle into the seabed or the colony.
  double pore_water_ratio = 0.9;
  int max_steps = 50000;           // time steps of the break-down at most; then the rubble is fixed where it is
  int recovery_steps = 0;          // least flow steps after it before the steady-state test counts
  int rounds = 3;                  // times the landed framework may break again (step 5)
  // Reduced gravity of coral in water, m/s^2.
  double reduced_gravity() const { return gravity * (1.0 - 1.0 / density_ratio); }
};

// Throws std::invalid_argument unless every parameter is positive and finite
// (capacities may be +infinity), density_ratio > 1 and contact_ratio <= bond_ratio.
void check_collapse_settings(const CollapseSettings& params);

// The load each coral particle carries (steps 1-2 above, before breaking):
// result[i] = number of coral particles whose load path runs through i, 0 for
// non-coral particles and for coral without a path to the ground. anchored[i]
// marks particles that belong to the seabed (never break); may be empty.
std::vector<double> framework_loads(const ParticleSet& particles, const std::vector<std::uint8_t>& anchored,
                                    const Domain& domain, double spacing, const CollapseSettings& params);

struct CollapseRelease {
  std::size_t broken = 0;     // particles that broke (step 2)
  std::size_t released = 0;   // broken ones and those left without a load path (step 3)
  std::size_t coral = 0;      // coral particles in all
};

// Steps 1-3: marks the released coral as falling (velocity (0, -g' dt)) and
// returns the counts. anchored[i] (indexed like particles; may be empty)
// marks coral that is part of the seabed. dt is the flow time step, s.
CollapseRelease release_unsupported_framework(ParticleSet& particles, const std::vector<std::uint8_t>& anchored,
                                              const Domain& domain, double spacing,
                                              const CollapseSettings& params, double dt);

std::size_t count_falling(const ParticleSet& particles);

struct SettleStepResult {
  std::size_t falling = 0;    // still falling after the step
  std::size_t came_to_rest = 0;
};

// Step 4 for one time step dt (s): moves the falling coral, fixes what comes to
// rest. Positions of other particles do not change.
SettleStepResult settle_step(ParticleSet& particles, const Domain& domain, double spacing,
                             const CollapseSettings& params, double dt);

// Fixes every falling particle where it is (velocity zero); returns how many.
std::size_t stop_falling(ParticleSet& particles);

}  // namespace coralsph
