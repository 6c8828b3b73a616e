#include "coralsph/setup/memory_estimate.hpp"

#include <algorithm>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "coralsph/setup/particle_builder.hpp"
#include "coralsph/core/neighbours.hpp"

namespace coralsph {

MemoryEstimate estimate_memory(const CaseConfig& c) {
  MemoryEstimate e;
  e.particles = estimate_particle_count(c);
  const CellGrid shape = neighbour_grid_shape(make_domain(c), 2.0 * c.smoothing_length(), c.neighbour_skin());
  e.cells = 1;
  for (int d = 0; d < kDimension; ++d) e.cells *= static_cast<std::uint64_t>(shape.cells[d]);
  e.bytes = kBaseBytes + kBytesPerParticle * static_cast<double>(e.particles) +
            kBytesPerCell * static_cast<double>(e.cells);
  return e;
}

double meminfo_available_bytes(const std::string& text) {
  std::istringstream in(text);
  std::string key, unit;
  double value = 0.0;
  while (in >> key >> value) {
    std::getline(in, unit);  // " kB" (the kernel's kB are KiB)
    if (key == "MemAvailable:") return value * 1024.0;
  }
  return -1.0;
}

double available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::stringstream text;
  text << in.rdbuf();
  const double available = meminfo_available_bytes(text.str());
  if (available >= 0.0) return available;
  // No MemAvailable (kernels before 3.14, no /proc): the physical memory.
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

std::string bytes_text(double bytes) {
  char buf[32];
  const double mib = bytes / (1024.0 * 1024.0);
  if (mib < 1024.0) std::snprintf(buf, sizeof buf, "%.0f MiB", mib);
  else std::snprintf(buf, sizeof buf, "%.3g GiB", mib / 1024.0);
  return buf;
}

double run_memory_bytes(const MemoryEstimate& e, int processes) {
  const double p = std::max(1, processes);
  return e.bytes * (1.0 + (p - 1.0) * std::min(1.0, 2.0 / p));
}

std::string memory_refusal(const CaseConfig& c, const MemoryEstimate& e, double available, int processes) {
  const double need = run_memory_bytes(e, processes);
  if (need <= available) return "";
  std::ostringstream m;
  m << c.source_path << ": the case needs about " << bytes_text(e.bytes) << " of memory (" << e.particles
    << " particles at particles.spacing = " << c.spacing << " m)";
  if (processes > 1)
    m << " in the root of the " << processes << " processes on this machine, which builds the whole set, and up to "
      << bytes_text(need - e.bytes) << " in the others, which hold a slab and its halo (" << bytes_text(need)
      << " in all)";
  m << ", more than the " << bytes_text(available)
    << " available; coarsen particles.spacing, free memory, or run anyway with --ignore-memory-limit";
  return m.str();
}

std::string index_limit_refusal(const CaseConfig& c, const MemoryEstimate& e) {
  std::ostringstream m;
  if (e.particles > kMaxParticles)
    m << c.source_path << ": particles.spacing: the case would have " << e.particles
      << " particles at particles.spacing = " << c.spacing << " m, more than the " << kMaxParticles
      << " the 32-bit particle index holds: expected a coarser spacing or a smaller geometry";
  else if (e.cells > kMaxGridCells)
    m << c.source_path << ": domain: the neighbour grid of the domain would have " << e.cells
      << " cells at particles.spacing = " << c.spacing << " m, more than the " << kMaxGridCells
      << " its index holds: expected a smaller domain or a coarser spacing";
  return m.str();
}

}  // namespace coralsph
