#pragma once
// The memory guard: what a case needs, estimated from its geometry before any
// particle exists, against what the machine has free. A run that would not fit
// is refused up front instead of swapping or being killed hours later.
#include <cstdint>
#include <string>

#include "coralsph/config/case_config.hpp"

namespace coralsph {

// Peak resident bytes per particle of a run. Calibrated on the peak RSS
// (/usr/bin/time %M, i.e. VmHWM) of runs at 0.25, 0.5 and 1 M particles, the
// slope between them: Poiseuille 386 B, a growth run with a break-down
// (coral_tiny_collapse) 403 B, the Re 1000 cavity with the transport velocity
// 426 B; the same with 2 threads and on a restart. That is two particle sets
// (the fields and the reorder scratch, 121 B each), the pair-loop fields, the
// rates and the grid's per-particle arrays. 640 B is 1.5 x the largest: a
// margin for the allocator and for options not calibrated. The four food
// fields (docs/food.md) add 32 B to each set, food on or off, and food on
// 24 B more (two pair-loop arrays, one rate): 514 B at the largest. The
// mixed-precision pair loop's single rows add 32 B (48 B with the transport
// velocity; food runs have none): 474 B for the transport velocity, 1.35
// times under the estimate. The boundary pass's fluid runs and the walls'
// continuity rate add 16 B (530 B at the largest, 1.2 times under it; in
// 3D 788 B, 1.46 times under).
// In 3D every vector field has a third component and the pair loop's rows
// are longer: cases/coral_quick_3d.yaml (28 800 particles, 2 threads) peaks
// at 36.2 MiB, 772 B a particle above the 15 MiB base; 1152 B is 1.5 x that.
inline constexpr double kBytesPerParticle = kDimension == 3 ? 1152.0 : 640.0;
// The neighbour grid's per-cell arrays: cell_start and cursor, uint32 each.
inline constexpr double kBytesPerCell = 8.0;
// A run with (almost) no particles: code, libraries (HDF5, OpenMP), stacks;
// 15 MiB (the intercept of the fits above), 64 MiB with the margin.
inline constexpr double kBaseBytes = 64.0 * 1024 * 1024;

struct MemoryEstimate {
  std::uint64_t particles = 0;  // estimate_particle_count
  std::uint64_t cells = 0;      // of the neighbour grid
  double bytes = 0.0;           // peak resident memory of the run
};

MemoryEstimate estimate_memory(const CaseConfig& config);

// Bytes this process may still take: MemAvailable of /proc/meminfo, else
// the physical memory (sysconf).
double available_memory_bytes();
// MemAvailable from the text of /proc/meminfo, in bytes; negative when absent.
double meminfo_available_bytes(const std::string& meminfo_text);

// The bytes a run on this many processes of this machine needs: the root
// the whole set's estimate (it builds or reads the set, then keeps its slab),
// each other rank its slab and a halo as large (2 / processes of the set, at
// most the whole).
double run_memory_bytes(const MemoryEstimate& estimate, int processes);

// "" when the estimate fits in `available`, else why the run is refused
// (the estimate, the memory available and the option that overrides it).
// processes: those of a run over several (mpirun) on this machine, whose
// root builds the whole set and the others hold a slab each (run_memory_bytes).
std::string memory_refusal(const CaseConfig& config, const MemoryEstimate& estimate, double available,
                           int processes = 1);

// The particle index is 32-bit (the neighbour grid's order and cell starts,
// the pair loop's indices): the most particles a run may have, and the most
// cells of its neighbour grid (an int cell index).
inline constexpr std::uint64_t kMaxParticles = 4294967295ull - 1;  // uint32 max, less one for the end index
inline constexpr std::uint64_t kMaxGridCells = 2147483647ull - 1;  // int max, less one for the end
// "" when the estimate fits the index types, else why the case is refused
// ("FILE: KEY: ..."); no option overrides it.
std::string index_limit_refusal(const CaseConfig& config, const MemoryEstimate& estimate);

// "512 MiB", "3.2 GiB".
std::string bytes_text(double bytes);

}  // namespace coralsph
