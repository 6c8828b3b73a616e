// A run over the processes of mpirun (docs/parallel.md): what every rank
// agrees on.
#include "run_common.hpp"
#include "run_state.hpp"

#include <algorithm>
#include <sstream>

#include "coralsph/setup/solver_setup.hpp"

namespace coralsph::app_detail {

// The exit code of a start phase as every process of the run sees it: the
// largest of the ranks' (each phase but the output directory's, which the
// root alone opens, gives the same on every rank).
int agreed(const Run& r, int code) { return static_cast<int>(max_over_ranks(r.comm, static_cast<double>(code))); }

std::string processes_text(const Run& r) {
  if (!r.comm.parallel() || r.s.slabs.holds_whole_set) return "";
  const SlabCounts n = slab_counts(r.s.slabs, r.s.particles, r.s.grid);
  const std::vector<int> owned = all_ints(r.comm, static_cast<int>(n.owned));
  const std::vector<int> halo = all_ints(r.comm, static_cast<int>(n.halo));
  const std::vector<double> load = all_doubles(r.comm, {static_cast<double>(n.load)});  // may pass an int's range
  const std::vector<int>& first = r.s.slabs.first_layer;
  std::ostringstream t;
  t << "; " << r.comm.size << " processes, slabs of layers across " << "xyz"[kSlabAxis] << ":";
  double owned_total = 0, halo_total = 0, load_total = 0, load_most = 0;
  for (int q = 0; q < r.comm.size; ++q) {
    t << (q ? ", " : " ") << first[q] << "-" << first[q + 1] - 1 << " (" << owned[q] << " + " << halo[q] << " halo)";
    owned_total += owned[q];
    halo_total += halo[q];
    load_total += load[q];
    load_most = std::max(load_most, load[q]);
  }
  t << "; halo " << 100.0 * halo_total / owned_total << " % of the particles; most loaded rank "
    << 100.0 * (load_most * r.comm.size / load_total - 1.0) << " % over the mean; " << r.s.slabs.repartitions
    << " repartitions";
  return t.str();
}

}  // namespace coralsph::app_detail
