#pragma once
// Continuing a run from a snapshot (--restart): the restart state a snapshot
// carries beyond its particles, the check that the case may continue it, and
// the XDMF series rebuilt from the snapshots before it. A restart continues
// the run bitwise: the same particles, time step, growth window, steady-state
// detector, break-down and output schedule as the run that wrote it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "coralsph/config/case_config.hpp"
#include "coralsph/coral/growth_loop.hpp"
#include "coralsph/output/snapshots.hpp"
#include "coralsph/fluid/solver.hpp"

namespace coralsph {

// The snapshot of a run as it stands: time, step, growth step, phase ("flow",
// "collapse" or "diagnostic"), the case and the restart state. index: the
// snapshot's place in the series; next_output: when the next scheduled
// snapshot falls due, s.
SnapshotInfo snapshot_info(const CaseConfig& config, const SolverState& state, const GrowthLoopState& loop,
                           double next_output, std::size_t index, const std::string& phase);

// A run continued from a snapshot.
struct ResumedRun {
  std::string snapshot;           // the file it continues from
  SolverState solver;
  GrowthLoopState loop;
  double next_output = 0.0;       // s, when the next scheduled snapshot falls due
  std::vector<XdmfEntry> series;  // the snapshots up to this one, for the XDMF index
};

// Loads the snapshot that --restart names (a path, or "latest": the last one
// in dir/snapshots) to continue it with config (read from case_path). Throws
// CaseError when there is none, it cannot be read, the case changed what must
// stay (restart_incompatibility) or dir/snapshots lacks the snapshots before
// it; IoError when one of those cannot be read.
ResumedRun resume_run(const Communicator& comm, const std::string& restart, const std::string& dir, const CaseConfig& config,
                      const std::string& case_path);

// Why a restart may not continue from a snapshot: the first case key that
// differs in a way that breaks continuity, or "" when the cases are
// compatible. name, output.*, time.end and growth.steps may change, and so may
// the break-downs (growth.collapse items) with after_step above past_collapses,
// which have not started at the snapshot.
std::string restart_incompatibility(const std::string& snapshot_case_yaml, const std::string& case_yaml,
                                    std::uint64_t past_collapses = UINT64_MAX);

}  // namespace coralsph
