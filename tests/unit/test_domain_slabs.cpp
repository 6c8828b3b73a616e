#include <catch2/catch.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "coralsph/core/deterministic_sum.hpp"
#include "coralsph/core/neighbours.hpp"
#include "coralsph/parallel/domain_slabs.hpp"

using namespace coralsph;

TEST_CASE("Slabs split the layers' load as evenly as whole units allow", "[parallel]") {
  const std::vector<std::uint64_t> uniform(10, 1);
  CHECK(balance_slabs(uniform, 3, 1) == std::vector<int>{0, 3, 6, 10});
  CHECK(slab_imbalance(uniform, {0, 3, 6, 10}) == Approx(4.0 * 3 / 10 - 1));
  // All the load in the top layers: every rank still gets a layer.
  std::vector<std::uint64_t> top(10, 0);
  top[8] = top[9] = 100;
  const std::vector<int> first = balance_slabs(top, 4, 1);
  for (int q = 0; q < 4; ++q) CHECK(first[q + 1] > first[q]);
  CHECK(first.back() == 10);
  // 3D: slabs of whole pairs of layers (the lane tiles).
  for (int b : balance_slabs(std::vector<std::uint64_t>(11, 5), 3, 2)) CHECK((b % 2 == 0 || b == 11));
  CHECK(owner_of_layer({0, 3, 6, 10}, 0) == 0);
  CHECK(owner_of_layer({0, 3, 6, 10}, 5) == 1);
  CHECK(owner_of_layer({0, 3, 6, 10}, 9) == 2);
  CHECK_THROWS_AS(balance_slabs(uniform, 11, 1), std::invalid_argument);
}

TEST_CASE("A partition is kept while balanced, and replaced only by a better balanced one", "[parallel]") {
  // Three layers of 10 on two ranks: 20 against 10 is the best whole layers give (a third over the mean).
  const std::vector<std::uint64_t> three(3, 10);
  const std::vector<int> best = balance_slabs(three, 2, 1);
  CHECK(slab_imbalance(three, best) == Approx(1.0 / 3));
  CHECK(rebalanced(best, three, 1, 0.1) == best);  // over the limit, but nothing better: no trading places
  const std::vector<int> mirror{0, 1, 3};           // as good the other way round
  CHECK(rebalanced(mirror, three, 1, 0.1) == mirror);
  // A colony growing in the lower layers lightens them (coral weighs 2 fifths of fluid)...
  CHECK(particle_load(Kind::live_coral) * 5 == 2 * particle_load(Kind::fluid));
  CHECK(particle_load(Kind::dead_coral) == particle_load(Kind::wall));
  CHECK(particle_load(Kind::inflow_buffer) == particle_load(Kind::fluid));
  std::vector<std::uint64_t> layers(8, 10 * kFluidLoad);
  const std::vector<int> even{0, 4, 8};
  CHECK(rebalanced(even, layers, 1, 0.1) == even);
  for (int l = 0; l < 3; ++l) layers[l] = 10 * kBoundaryLoad;  // ...three layers turned to coral
  const std::vector<int> next = rebalanced(even, layers, 1, 0.1);
  CHECK(next[1] > 4);  // the colony's rank takes more layers
  CHECK(slab_imbalance(layers, next) < slab_imbalance(layers, even));
  CHECK(rebalanced(even, layers, 1, 0.5) == even);  // within a looser limit it stays
}

// A rank's window of a periodic axis: its own layers and 3 more on each side,
// those beyond the axis's ends holding the images of the layers a period
// away. Each owned particle meets its neighbours in the order, with the
// same r_ij to the last bit, as in the grid of the whole set.
TEST_CASE("A rank's window of layers finds each neighbour as the whole grid does, periodic images included",
          "[parallel]") {
  // Slabs across y (the default) or x (numerics.slab_axis: x).
  const int slab_axis = GENERATE(1, 0);
  INFO("slab axis " << slab_axis);
  Domain d;
  d.min = Vec(0.0, 0.0);
  d.max = Vec(1.0, 1.0);
  d.periodic = {true, true};
  const double support = 0.1;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec> r;
  std::vector<std::uint64_t> id;
  for (std::uint64_t k = 0; k < 1500; ++k) {
    r.push_back(Vec(u(rng), u(rng)));
    id.push_back(k);
  }
  CellGrid whole = make_neighbour_grid(d, support, 0.01);
  whole.slab = slab_axis;
  sort_by_cell(r, id, whole);
  std::vector<Vec> rw;
  std::vector<std::uint64_t> idw;
  for (std::uint32_t k : whole.order) {
    rw.push_back(r[k]);
    idw.push_back(id[k]);
  }
  const int n = whole.cells[slab_axis];
  CellGrid part = make_neighbour_grid(d, support, 0.01);
  part.slab = slab_axis;
  part.owned_begin = 0;
  part.owned_end = n / 3;
  part.window_begin = -part.reach;
  part.window_layers = part.owned_end + 2 * part.reach;
  part.cell_start.assign(part.cell_count() + 1, 0);
  // The rank's set: its own particles and the copies its window holds.
  std::vector<Vec> rp;
  std::vector<std::uint64_t> idp;
  std::vector<std::int8_t> image;
  for (std::size_t i = 0; i < rw.size(); ++i) {
    const int layer = cell_of_point(whole, rw[i])[slab_axis];
    for (int k = -1; k <= 1; ++k)
      if (part.stores_layer(layer + k * n)) {
        rp.push_back(rw[i]);
        idp.push_back(idw[i]);
        image.push_back(static_cast<std::int8_t>(k));
      }
  }
  sort_by_cell(rp, idp, part, &image);
  std::vector<Vec> rs;
  std::vector<std::uint64_t> ids;
  for (std::uint32_t k : part.order) {
    rs.push_back(rp[k]);
    ids.push_back(idp[k]);
  }
  const auto [begin, end] = part.owned_particles(rs.size());
  REQUIRE(end > begin);
  std::size_t compared = 0;
  for (std::size_t i = begin; i < end; ++i) {
    std::size_t w = 0;
    while (idw[w] != ids[i]) ++w;
    std::vector<std::pair<std::uint64_t, Vec>> a, b;
    for_each_neighbour(whole, rw, w, support * support, [&](std::uint32_t j, const Vec& rij, double) { a.push_back({idw[j], rij}); });
    for_each_neighbour(part, rs, i, support * support, [&](std::uint32_t j, const Vec& rij, double) { b.push_back({ids[j], rij}); });
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      CHECK(a[k].first == b[k].first);
      CHECK((a[k].second.array() == b[k].second.array()).all());
    }
    compared += a.size();
  }
  CHECK(compared > 1000);
}

TEST_CASE("A sum carried from stretch to stretch of its terms is the one process's sum to the bit", "[parallel]") {
  // The ranks' stretches of one process's order, of any lengths, some
  // empty, across the sum's blocks; terms of both signs, many zero.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> term_value(-0.1, 0.3);
  for (std::size_t n : {std::size_t{1}, std::size_t{4096}, std::size_t{50001}}) {
    std::vector<double> term(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      if ((i / 3000) % 4 != 1 && rng() % 10 < 3) term[i] = term_value(rng);
    const double dense = deterministic_sum(n, [&](std::size_t i) { return term[i]; });
    for (std::size_t ranks : {std::size_t{1}, std::size_t{3}, std::size_t{7}}) {
      BlockedSum carried;
      for (std::size_t q = 0; q < ranks; ++q) {
        BlockedSum stretch = carried;  // what the rank before passed on
        for (std::size_t i = n * q / ranks; i < n * (q + 1) / ranks; ++i) stretch.add(term[i]);
        carried = stretch;
      }
      CHECK(carried.terms == n);
      CHECK(carried.result() == dense);
    }
    // Summed as one sequence instead (no blocks), the round-off differs: the blocks matter.
    double straight = 0.0;
    for (double t : term) straight += t;
    if (n > 4096) CHECK(straight != dense);
  }
  CHECK(BlockedSum{}.result() == 0.0);
}

TEST_CASE("A snapshot's rows are the places of the ids in the order of all of them", "[parallel]") {
  bool unique = false;
  CHECK(places_in_id_order(Communicator{}, {3, 7, 10, 11}, unique) == std::vector<std::uint64_t>{0, 1, 2, 3});
  CHECK(unique);
  places_in_id_order(Communicator{}, {1, 1, 4}, unique);
  CHECK_FALSE(unique);
  CHECK(places_in_id_order(Communicator{}, {}, unique).empty());
}
