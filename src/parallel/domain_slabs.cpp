#include "coralsph/parallel/domain_slabs.hpp"

#include "coralsph/core/deterministic_sum.hpp"

#include <algorithm>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <string>
#include <tuple>

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

SlabDecomposition make_slab_decomposition(const Communicator& comm) {
  SlabDecomposition d;
  d.comm = comm;
  return d;
}

std::vector<int> balance_slabs(const std::vector<std::uint64_t>& layer_load, int ranks, int granularity) {
  const int layers = static_cast<int>(layer_load.size());
  const int units = (layers + granularity - 1) / granularity;
  if (ranks > units)
    throw std::invalid_argument("the domain has " + std::to_string(layers) + " cell layers across its slab axis, " +
                                std::to_string(units) + " slabs at most; run it on fewer than " +
                                std::to_string(ranks) + " processes");
  std::vector<std::uint64_t> unit_load(static_cast<std::size_t>(units), 0);
  std::uint64_t total = 0;
  for (int l = 0; l < layers; ++l) {
    unit_load[l / granularity] += layer_load[l];
    total += layer_load[l];
  }
  std::vector<int> first(static_cast<std::size_t>(ranks) + 1, 0);
  first[ranks] = layers;
  std::uint64_t cumulative = 0;
  int unit = 0;
  for (int q = 1; q < ranks; ++q) {
    // The unit start whose load before it is nearest q / ranks of the
    // total (the lower one on a tie), leaving each rank at least one unit.
    const std::uint64_t target = total / ranks * q + total % ranks * q / ranks;
    const int lowest = first[q - 1] / granularity + 1, highest = units - (ranks - q);
    while (unit < lowest || (unit < highest && cumulative + unit_load[unit] <= target)) cumulative += unit_load[unit++];
    if (unit < highest && cumulative + unit_load[unit] - target < target - cumulative) cumulative += unit_load[unit++];
    first[q] = unit * granularity;
  }
  return first;
}

int owner_of_layer(const std::vector<int>& first_layer, int layer) {
  const auto it = std::upper_bound(first_layer.begin(), first_layer.end(), layer);
  return static_cast<int>(it - first_layer.begin()) - 1;
}

double slab_imbalance(const std::vector<std::uint64_t>& layer_load, const std::vector<int>& first_layer) {
  const int ranks = static_cast<int>(first_layer.size()) - 1;
  std::uint64_t total = 0, most = 0;
  for (int q = 0; q < ranks; ++q) {
    std::uint64_t load = 0;
    for (int l = first_layer[q]; l < first_layer[q + 1]; ++l) load += layer_load[l];
    total += load;
    most = std::max(most, load);
  }
  return total == 0 ? 0.0 : static_cast<double>(most) * ranks / static_cast<double>(total) - 1.0;
}

std::vector<int> rebalanced(const std::vector<int>& first_layer, const std::vector<std::uint64_t>& layer_load,
                            int granularity, double limit) {
  const double now = slab_imbalance(layer_load, first_layer);
  if (now <= limit) return first_layer;
  std::vector<int> next = balance_slabs(layer_load, static_cast<int>(first_layer.size()) - 1, granularity);
  return slab_imbalance(layer_load, next) < now ? next : first_layer;
}

namespace {

// ---- Particles as bytes: a count, then each field's values (for_each_field's order).

template <class T>
void append_values(std::vector<char>& out, const std::vector<T>& field, const std::vector<std::uint32_t>& index) {
  const std::size_t at = out.size();
  out.resize(at + index.size() * sizeof(T));
  char* w = out.data() + at;
  for (std::uint32_t i : index) {
    std::memcpy(w, &field[i], sizeof(T));
    w += sizeof(T);
  }
}

template <class T>
const char* read_values(const char* r, std::vector<T>& field, std::size_t at, std::size_t count) {
  for (std::size_t k = 0; k < count; ++k) {
    std::memcpy(static_cast<void*>(&field[at + k]), r, sizeof(T));
    r += sizeof(T);
  }
  return r;
}

void pack_particles(const ParticleSet& p, const std::vector<std::uint32_t>& index,
                    const std::vector<std::int8_t>& image, std::vector<char>& out) {
  const std::uint64_t count = index.size();
  out.resize(sizeof count);
  std::memcpy(out.data(), &count, sizeof count);
  for_each_field([&](const FieldInfo&, auto member) { append_values(out, p.*member, index); });
  const std::size_t at = out.size();
  out.resize(at + image.size());
  std::memcpy(out.data() + at, image.data(), image.size());
}

// Appends the particles packed at in to p, their images to image and their
// source rank to source; returns the end of what it read.
const char* unpack_particles(const char* in, int from, ParticleSet& p, std::vector<std::int8_t>& image,
                             std::vector<int>& source) {
  std::uint64_t count = 0;
  std::memcpy(&count, in, sizeof count);
  const std::size_t at = p.size();
  p.resize(at + count);
  const char* r = in + sizeof count;
  for_each_field([&](const FieldInfo&, auto member) { r = read_values(r, p.*member, at, count); });
  image.resize(at + count);
  std::memcpy(image.data() + at, r, count);
  source.resize(at + count, from);
  return r + count;
}

// The same for a message from rank from (empty: none).
void unpack_particles(const std::vector<char>& in, int from, ParticleSet& p, std::vector<std::int8_t>& image,
                      std::vector<int>& source) {
  if (!in.empty()) unpack_particles(in.data(), from, p, image, source);
}

std::vector<std::uint32_t> range_index(std::uint32_t begin, std::uint32_t end) {
  std::vector<std::uint32_t> index(end - begin);
  for (std::uint32_t k = 0; k < end - begin; ++k) index[k] = begin + k;
  return index;
}

int slab_layer(const CellGrid& grid, const Vec& r) { return cell_of_point(grid, r)[grid.slab_axis()]; }

// The layers of rank q's window: its own and the grid's reach beyond them
// (beyond the axis's ends only where it is periodic).
std::pair<int, int> window_of(const std::vector<int>& first, int q, const CellGrid& grid) {
  int begin = first[q] - grid.reach, end = first[q + 1] + grid.reach;
  if (!grid.periodic[grid.slab_axis()]) {
    begin = std::max(begin, 0);
    end = std::min(end, grid.cells[grid.slab_axis()]);
  }
  return {begin, end};
}

// The particles that go to another rank (at the first sort, the root's whole
// set but its own), each to the owner of its layer; the rank keeps its own.
void migrate(SlabDecomposition& d, ParticleSet& p, const std::vector<int>& layer, ParticleSet& scratch) {
  const int ranks = d.comm.size, me = d.comm.rank;
  std::vector<std::vector<std::uint32_t>> going(static_cast<std::size_t>(ranks));
  std::vector<std::uint32_t> kept;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int q = owner_of_layer(d.first_layer, layer[i]);
    if (q == me) kept.push_back(static_cast<std::uint32_t>(i));
    else going[q].push_back(static_cast<std::uint32_t>(i));
  }
  std::vector<std::vector<char>> send(static_cast<std::size_t>(ranks)), receive;
  for (int q = 0; q < ranks; ++q)
    if (q != me) pack_particles(p, going[q], std::vector<std::int8_t>(going[q].size(), 0), send[q]);
  permute(p, kept, scratch);
  exchange_bytes(d.comm, send, receive);
  std::vector<std::int8_t> image;
  std::vector<int> source;
  for (int q = 0; q < ranks; ++q)
    if (q != me) unpack_particles(receive[q], q, p, image, source);
}

// A halo copy on its way: the receiver's cell key (layer with its image,
// then the cell within the layer) and id give its place in the receiver's order.
struct HaloCopy {
  std::int64_t key;
  std::uint64_t id;
  std::uint32_t index;
  std::int8_t image;
  bool operator<(const HaloCopy& o) const { return std::tie(key, id) < std::tie(o.key, o.id); }
};

// The owned particles' copies for every rank whose window holds their layer
// (a periodic image once per period it lies away), sorted into each
// receiver's order (halo[q]).
std::vector<std::vector<HaloCopy>> halo_copies(const SlabDecomposition& d, const ParticleSet& p,
                                               const std::vector<Vec>& sort_position, const CellGrid& grid) {
  const int ranks = d.comm.size, slab = grid.slab_axis(), layers = grid.cells[slab];
  const bool periodic = grid.periodic[slab];
  std::vector<std::pair<int, int>> windows;
  for (int q = 0; q < ranks; ++q) windows.push_back(window_of(d.first_layer, q, grid));
  std::vector<std::vector<HaloCopy>> halo(static_cast<std::size_t>(ranks));
  // The ranks (and periods) whose windows hold each of this rank's layers:
  // once a layer, not once a particle.
  const int own = d.first_layer[d.comm.rank], own_end = d.first_layer[d.comm.rank + 1];
  std::vector<std::vector<std::pair<int, int>>> copies(static_cast<std::size_t>(own_end - own));
  for (int layer = own; layer < own_end; ++layer)
    for (int q = 0; q < ranks; ++q)
      for (int k = periodic ? -1 : 0; k <= (periodic ? 1 : 0); ++k) {
        const int o = layer + k * layers;
        if (o < windows[q].first || o >= windows[q].second) continue;
        if (k == 0 && q == d.comm.rank) continue;  // its own particle
        copies[layer - own].push_back({q, k});
      }
  const std::int64_t per_layer = static_cast<std::int64_t>(grid.layer_cells());
  for (std::size_t i = 0; i < p.size(); ++i) {
    Cell c = cell_of_point(grid, sort_position[i]);
    const int layer = c[slab];
    c[slab] = grid.window_begin;
    const std::int64_t within = grid.cell_index(c);  // the cell within its layer
    for (const auto& [q, k] : copies[layer - own]) {
      const std::int64_t o = layer + k * layers;
      halo[q].push_back({o * per_layer + within, p.id[i], static_cast<std::uint32_t>(i), static_cast<std::int8_t>(k)});
    }
  }
  for (auto& h : halo) std::sort(h.begin(), h.end());
  return halo;
}

// The grid's window and owned layers for this rank's slab.
void set_window(const SlabDecomposition& d, CellGrid& grid) {
  const auto [begin, end] = window_of(d.first_layer, d.comm.rank, grid);
  grid.window_begin = begin;
  grid.window_layers = end - begin;
  grid.owned_begin = d.first_layer[d.comm.rank];
  grid.owned_end = d.first_layer[d.comm.rank + 1];
  grid.cell_start.assign(grid.cell_count() + 1, 0u);
}

// The partition for these layer loads: the first one, or rebalanced's.
void balance(SlabDecomposition& d, std::vector<std::uint64_t>& load) {
  const int granularity = kDimension == 3 ? 2 : 1;
  if (d.first_layer.empty()) {
    d.first_layer = balance_slabs(load, d.comm.size, granularity);
    return;
  }
  std::vector<int> next = rebalanced(d.first_layer, load, granularity, d.imbalance_limit);
  if (next == d.first_layer) return;
  ++d.repartitions;
  d.first_layer = std::move(next);
}

}  // namespace

void sort_decomposed(SlabDecomposition& d, ParticleSet& p, CellGrid& grid, ParticleSet& scratch,
                     const Domain& domain, bool by_grid_position) {
  const int ranks = d.comm.size, layers = grid.cells[grid.slab_axis()];
  if (!d.holds_whole_set && !d.owned_only) {
    const auto [begin, end] = grid.owned_particles(p.size());
    permute(p, range_index(begin, end), scratch);
  }
  d.owned_only = false;
  if (!by_grid_position) wrap_periodic(p.position, domain);
  // The member of p sorted by (permute swaps the fields' contents, not the members).
  const std::vector<Vec>& sort_position = by_grid_position ? p.grid_position : p.position;
  std::vector<int> layer(p.size());
  std::vector<std::uint64_t> load(static_cast<std::size_t>(layers), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    layer[i] = slab_layer(grid, sort_position[i]);
    load[layer[i]] += particle_load(p.kind[i]);
  }
  sum_over_ranks(d.comm, load);
  balance(d, load);
  migrate(d, p, layer, scratch);
  d.holds_whole_set = false;
  set_window(d, grid);

  // The halo: copies of the owned particles for the ranks whose windows reach them.
  const std::vector<std::vector<HaloCopy>> halo = halo_copies(d, p, sort_position, grid);
  std::vector<std::vector<char>> send(static_cast<std::size_t>(ranks)), receive;
  for (int q = 0; q < ranks; ++q) {
    std::vector<std::uint32_t> index;
    std::vector<std::int8_t> image;
    for (const HaloCopy& h : halo[q]) {
      index.push_back(h.index);
      image.push_back(h.image);
    }
    pack_particles(p, index, image, send[q]);
  }
  exchange_bytes(d.comm, send, receive);
  const std::size_t owned = p.size();
  std::vector<std::int8_t> image(owned, 0);
  std::vector<int> source(owned, d.comm.rank);
  for (int q = 0; q < ranks; ++q) unpack_particles(receive[q], q, p, image, source);

  // The rank's set in cell order, by id within a cell, as one process sorts it.
  sort_by_cell(sort_position, p.id, grid, &image);
  std::vector<std::uint32_t> new_index(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) new_index[grid.order[k]] = static_cast<std::uint32_t>(k);
  d.receive.assign(static_cast<std::size_t>(ranks), {});
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::uint32_t old = grid.order[k];
    if (old >= owned) d.receive[source[old]].push_back(static_cast<std::uint32_t>(k));
  }
  d.send.assign(static_cast<std::size_t>(ranks), {});
  for (int q = 0; q < ranks; ++q)
    for (const HaloCopy& h : halo[q]) d.send[q].push_back(new_index[h.index]);
  permute(p, grid.order, scratch);
}

namespace {
template <class T>
void scatter_values(const char*& r, std::vector<T>& field, const std::vector<std::uint32_t>& index) {
  for (std::uint32_t i : index) {
    std::memcpy(static_cast<void*>(&field[i]), r, sizeof(T));
    r += sizeof(T);
  }
}
}  // namespace

template <class... T>
void refresh_halo(SlabDecomposition& d, std::vector<T>&... fields) {
  if (!d.active()) return;
  const int ranks = d.comm.size;
  std::vector<std::vector<char>> send(static_cast<std::size_t>(ranks)), receive(static_cast<std::size_t>(ranks));
  for (int q = 0; q < ranks; ++q) {
    (append_values(send[q], fields, d.send[q]), ...);
    receive[q].resize(d.receive[q].size() * (sizeof(T) + ...));
  }
  exchange_known_bytes(d.comm, send, receive);
  for (int q = 0; q < ranks; ++q) {
    const char* r = receive[q].data();
    (scatter_values(r, fields, d.receive[q]), ...);
  }
}

template void refresh_halo<double>(SlabDecomposition&, std::vector<double>&);
template void refresh_halo<Vec>(SlabDecomposition&, std::vector<Vec>&);
template void refresh_halo<double, double, double>(SlabDecomposition&, std::vector<double>&, std::vector<double>&,
                                                   std::vector<double>&);
template void refresh_halo<double, double>(SlabDecomposition&, std::vector<double>&, std::vector<double>&);
template void refresh_halo<Vec, Vec, double, double, double>(SlabDecomposition&, std::vector<Vec>&, std::vector<Vec>&,
                                                             std::vector<double>&, std::vector<double>&,
                                                             std::vector<double>&);

std::pair<std::uint32_t, std::uint32_t> owned_range(const SlabDecomposition& d, const ParticleSet& p,
                                                    const CellGrid& grid) {
  if (!d.active() || d.owned_only || d.holds_whole_set) return {0u, static_cast<std::uint32_t>(p.size())};
  return grid.owned_particles(p.size());
}

ParticleSet owned_set(const SlabDecomposition& d, const ParticleSet& p, const CellGrid& grid) {
  const auto [begin, end] = owned_range(d, p, grid);
  ParticleSet own;
  own.resize(end - begin);
  for_each_field([&](const FieldInfo&, auto member) {
    std::copy(std::next((p.*member).begin(), begin), std::next((p.*member).begin(), end), (own.*member).begin());
  });
  return own;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> owned_runs(const SlabDecomposition& d, const ParticleSet& p,
                                                                const CellGrid& grid) {
  if (!d.owned_only) return {owned_range(d, p, grid)};
  const auto kept = static_cast<std::uint32_t>(d.owned_kept);
  return {{0u, kept}, {kept, static_cast<std::uint32_t>(p.size())}};
}

namespace {
// Every rank's owned particles (those keep picks; null: all) at the root, as
// bytes: each run of owned_runs in rank order, the runs one after another.
std::vector<std::vector<char>> gathered_bytes(const SlabDecomposition& d, const ParticleSet& p, const CellGrid& grid,
                                              const std::vector<std::uint8_t>* keep = nullptr) {
  std::vector<std::vector<char>> all;
  for (const auto& [begin, end] : owned_runs(d, p, grid)) {
    std::vector<std::uint32_t> index = range_index(begin, end);
    if (keep != nullptr)
      index.erase(std::remove_if(index.begin(), index.end(), [&](std::uint32_t i) { return !(*keep)[i]; }), index.end());
    std::vector<char> bytes;
    pack_particles(p, index, std::vector<std::int8_t>(index.size(), 0), bytes);
    for (std::vector<char>& b : gather_bytes(d.comm, bytes)) all.push_back(std::move(b));
  }
  return all;
}

ParticleSet unpacked(const std::vector<std::vector<char>>& all) {
  ParticleSet whole;
  std::vector<std::int8_t> image;
  std::vector<int> source;
  for (std::size_t q = 0; q < all.size(); ++q) unpack_particles(all[q], static_cast<int>(q), whole, image, source);
  return whole;
}
}  // namespace

void refresh_halo_step(SlabDecomposition& d, ParticleSet& p) {
  refresh_halo(d, p.position, p.velocity, p.velocity_previous, p.background_acceleration, p.density,
               p.density_previous);
}

template void refresh_halo<Vec, Vec, Vec, Vec, double, double>(SlabDecomposition&, std::vector<Vec>&,
                                                               std::vector<Vec>&, std::vector<Vec>&,
                                                               std::vector<Vec>&, std::vector<double>&,
                                                               std::vector<double>&);

ParticleSet gather_owned(const SlabDecomposition& d, const ParticleSet& p, const CellGrid& grid,
                         const std::vector<std::uint8_t>* keep) {
  if (!d.active()) return p;
  return unpacked(gathered_bytes(d, p, grid, keep));
}

ParticleSet allgather_owned(const SlabDecomposition& d, const ParticleSet& p, const CellGrid& grid,
                            const std::vector<std::uint8_t>* keep) {
  if (!d.active() && keep == nullptr) return p;
  // One message from the root: the ranks' parts one after another.
  std::vector<char> joined;
  for (const std::vector<char>& b : gathered_bytes(d, p, grid, keep)) joined.insert(joined.end(), b.begin(), b.end());
  broadcast_bytes(d.comm, joined);
  ParticleSet whole;
  std::vector<std::int8_t> image;
  std::vector<int> source;
  for (const char* r = joined.data(); r < joined.data() + joined.size();) r = unpack_particles(r, 0, whole, image, source);
  return whole;
}

void refresh_halo_all(SlabDecomposition& d, ParticleSet& p) {
  if (!d.active() || d.holds_whole_set || d.owned_only) return;
  const int ranks = d.comm.size;
  std::size_t record = 0;
  for_each_field([&](const FieldInfo&, auto member) { record += sizeof((p.*member)[0]); });
  std::vector<std::vector<char>> send(static_cast<std::size_t>(ranks)), receive(static_cast<std::size_t>(ranks));
  for (int q = 0; q < ranks; ++q) {
    for_each_field([&](const FieldInfo&, auto member) { append_values(send[q], p.*member, d.send[q]); });
    receive[q].resize(d.receive[q].size() * record);
  }
  exchange_known_bytes(d.comm, send, receive);
  for (int q = 0; q < ranks; ++q) {
    const char* r = receive[q].data();
    for_each_field([&](const FieldInfo&, auto member) { scatter_values(r, p.*member, d.receive[q]); });
  }
}

double deterministic_sum_owned(const SlabDecomposition& d, const ParticleSet& p, const CellGrid& grid,
                               const std::vector<double>& term) {
  if (!d.active()) return deterministic_sum(p.size(), [&](std::size_t i) { return term[i]; });
  // The sum carried along the ranks, each adding its owned terms in their
  // order, run after run of owned_runs: one process's order and blocks.
  BlockedSum sum;
  for (const auto& [begin, end] : owned_runs(d, p, grid)) {
    const std::vector<double> state = pass_along_ranks(
        d.comm, {sum.total, sum.partial, static_cast<double>(sum.terms)}, [&](std::vector<double>& v) {
          BlockedSum s{v[0], v[1], static_cast<std::uint64_t>(v[2])};
          for (std::uint32_t i = begin; i < end; ++i) s.add(term[i]);
          v = {s.total, s.partial, static_cast<double>(s.terms)};
        });
    sum = {state[0], state[1], static_cast<std::uint64_t>(state[2])};
  }
  return sum.result();
}

SlabCounts slab_counts(const SlabDecomposition& d, const ParticleSet& p, const CellGrid& grid) {
  const auto [begin, end] = owned_range(d, p, grid);
  std::uint64_t load = 0;
  for (auto i = begin; i < end; ++i) load += particle_load(p.kind[i]);
  return {static_cast<std::size_t>(end - begin), p.size() - (end - begin), load};
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
