#pragma once
// Writers and readers: HDF5 snapshots (docs/input_output.md), the XDMF index for
// ParaView, and the run log. Snapshots are written to a temporary name and
// renamed, so a crash never leaves a half-written snapshot.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "coralsph/core/particles.hpp"
#include "coralsph/parallel/communicator.hpp"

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
  // Named numbers the run loop needs to continue exactly (growth window,
  // steady-state detector, output schedule); stored as the dataset
  // restart_state with the attribute restart_state_names.
  std::vector<std::pair<std::string, double>> restart_state;
  double state(const std::string& name) const;  // throws IoError when absent
  // The same, or fallback when absent (state added after older snapshots were written).
  double state_or(const std::string& name, double fallback) const;
};

// Writes the particles in id order. Throws IoError on any failure; the
// previous file at path (if any) is then left as it was.
void write_snapshot(const std::string& path, const ParticleSet& particles, const SnapshotInfo& info);

// The same file written by every process of comm together (parallel HDF5's
// MPI-IO driver, collective writes), each its own particles into their rows
// of the whole set in id order: the layout of write_snapshot. Only where
// collective_snapshots(); the root renames the finished file into place.
void write_snapshot_collective(const std::string& path, const ParticleSet& own, const SnapshotInfo& info,
                               const Communicator& comm);
// Whether this build writes snapshots collectively (MPI and parallel HDF5).
bool collective_snapshots();

// Reads a snapshot written by write_snapshot (particles in id order); its
// info alone, no particles, without read_particles (a decomposed run's
// ranks but the root, which sends them their slabs).
ParticleSet read_snapshot(const std::string& path, SnapshotInfo& info, bool read_particles = true);

// A snapshot's time and particle count alone, from one opening of the file
// (for rebuilding the XDMF index on a restart; open boundaries change N).
struct SnapshotHeader {
  double time = 0.0;  // s
  std::size_t particles = 0;
};
SnapshotHeader read_snapshot_header(const std::string& path);

struct XdmfEntry {
  std::string file;  // relative to the XDMF file
  double time;
  std::size_t particles;
};
// Rewrites the whole XDMF time series (atomically, via rename).
void write_xdmf(const std::string& path, const std::vector<XdmfEntry>& entries);

// "snapshots/snapshot_000012.h5"
std::string snapshot_name(std::size_t index);

// The snapshot files of a run's output directory (DIR/snapshots/snapshot_*.h5),
// in order; empty when there are none (the diagnostic snapshot is not one).
std::vector<std::string> snapshot_files(const std::string& output_dir);

}  // namespace coralsph
