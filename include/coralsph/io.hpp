#pragma once
// Writers and readers: HDF5 snapshots (DESIGN 5b), the XDMF index for
// ParaView, and the run log. Snapshots are written to a temporary name and
// renamed, so a crash never leaves a half-written snapshot.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "coralsph/particles.hpp"

namespace coralsph {

struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SnapshotInfo {
  double time = 0.0;             // s
  std::uint64_t step = 0;
  std::uint64_t growth_step = 0;
  std::string phase = "flow";    // flow | collapse
  double spacing = 0.0;          // m
  double smoothing_length = 0.0; // m
  double last_dt = 0.0;          // s, the step before this snapshot (restart)
  std::string case_yaml;
  std::string version;
};

// Writes the particles in id order. Throws IoError on any failure; the
// previous file at path (if any) is then left as it was.
void write_snapshot(const std::string& path, const ParticleSet& particles, const SnapshotInfo& info);

// Reads a snapshot written by write_snapshot (particles in id order).
ParticleSet read_snapshot(const std::string& path, SnapshotInfo& info);

struct XdmfEntry {
  std::string file;  // relative to the XDMF file
  double time;
  std::size_t particles;
};
// Rewrites the whole XDMF time series (atomically, via rename).
void write_xdmf(const std::string& path, const std::vector<XdmfEntry>& entries);

// "snapshots/snapshot_000012.h5"
std::string snapshot_name(std::size_t index);

}  // namespace coralsph
