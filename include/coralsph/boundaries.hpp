#pragma once
// Geometry builder: fills the case's regions (fluid blocks, walls of N layers,
// moving walls) on the lattice of spacing dx. Walls are dynamic boundary
// particles (Crespo et al. 2007). The wall's face lies half a spacing beyond
// its first layer of particles, and half a spacing before the first fluid layer.
#include <cstdint>

#include "coralsph/config.hpp"
#include "coralsph/neighbours.hpp"
#include "coralsph/particles.hpp"

namespace coralsph {

ParticleSet build_particles(const CaseConfig& config);
// The number of particles build_particles makes, counted from the same
// lattices without building them (the memory guard runs it before any
// allocation; exact, tests/unit/test_memory.cpp checks it against the built sets).
std::uint64_t estimate_particle_count(const CaseConfig& config);
Domain make_domain(const CaseConfig& config);

}  // namespace coralsph
