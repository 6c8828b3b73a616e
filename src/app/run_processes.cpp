// A run over the processes of mpirun (docs/parallel.md): what every rank
// agrees on.
#include "run_common.hpp"
#include "run_state.hpp"

#include <algorithm>
#include <cstring>
#include <sstream>

#include "coralsph/coral/growth_loop.hpp"
#include "coralsph/setup/solver_setup.hpp"

namespace coralsph::app_detail {

// The exit code of a start phase as every process of the run sees it: the
// largest of the ranks' (each phase but the output directory's, which the
// root alone opens, gives the same on every rank).
int agreed(const Run& r, int code) { return static_cast<int>(max_over_ranks(r.comm, static_cast<double>(code))); }

std::string processes_text(const Run& r) {
  if (!r.comm.parallel() || r.s.slabs.holds_whole_set) return "";
  const SlabCounts n = slab_counts(r.s.slabs, r.s.particles, r.s.grid);
  // Rank q's owned, halo and load at 3q, 3q + 1, 3q + 2 (a load may pass an int's range).
  const std::vector<double> counts = all_doubles(
      r.comm, {static_cast<double>(n.owned), static_cast<double>(n.halo), static_cast<double>(n.load)});
  const std::vector<int>& first = r.s.slabs.first_layer;
  std::ostringstream t;
  t << "; " << r.comm.size << " processes, slabs of layers across " << "xyz"[r.s.grid.slab_axis()] << ":";
  double owned_total = 0, halo_total = 0, load_total = 0, load_most = 0;
  for (int q = 0; q < r.comm.size; ++q) {
    const double owned = counts[3 * q], halo = counts[3 * q + 1], load = counts[3 * q + 2];
    t << (q ? ", " : " ") << first[q] << "-" << first[q + 1] - 1 << " (" << static_cast<long long>(owned) << " + "
      << static_cast<long long>(halo) << " halo)";
    owned_total += owned;
    halo_total += halo;
    load_total += load;
    load_most = std::max(load_most, load);
  }
  t << "; halo " << 100.0 * halo_total / owned_total << " % of the particles; most loaded rank "
    << 100.0 * (load_most * r.comm.size / load_total - 1.0) << " % over the mean; " << r.s.slabs.repartitions
    << " repartitions";
  if (r.s.slabs.colony_gathered > 0)
    t << "; the colony's last pass gathered " << r.s.slabs.colony_gathered << " of "
      << static_cast<long long>(owned_total) << " particles";
  return t.str();
}

CollapseContext shared_collapse_context(const Communicator& comm, const ParticleSet& built) {
  CollapseContext c = make_collapse_context(built);
  if (!comm.parallel()) return c;
  std::vector<char> bytes;
  if (comm.root()) {
    bytes.resize(c.anchored_by_id.size() * (1 + sizeof(Vec)));
    std::memcpy(bytes.data(), c.anchored_by_id.data(), c.anchored_by_id.size());
    std::memcpy(bytes.data() + c.anchored_by_id.size(), c.wall_velocity_by_id.data(), c.anchored_by_id.size() * sizeof(Vec));
  }
  broadcast_bytes(comm, bytes);
  const std::size_t n = bytes.size() / (1 + sizeof(Vec));
  c.anchored_by_id.resize(n);
  c.wall_velocity_by_id.resize(n);
  std::memcpy(c.anchored_by_id.data(), bytes.data(), n);
  std::memcpy(static_cast<void*>(c.wall_velocity_by_id.data()), bytes.data() + n, n * sizeof(Vec));
  return c;
}

}  // namespace coralsph::app_detail
