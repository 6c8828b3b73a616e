// The double pair loop: every particle on its own, each pair term in double.
// It runs food, Eq. 18 and numerics.pair_precision: double, and shares its
// per-particle steps with the lanes' fallback (detail/pair_terms.hpp).
#include <algorithm>
#include <cstddef>

#include "coralsph/fluid/detail/pair_terms.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {
namespace detail {

template <bool kTransport, bool kFood>
double double_pair_loop(const PairArrays& a, const PairConstants& c, const CellGrid& grid, std::size_t n,
                        bool boundary_continuity, InteractionRates& rates) {
  double max_acc2 = 0.0;
  // The owned particles (all of them but a decomposed run's halo).
  const auto [begin, end] = grid.owned_particles(n);
#pragma omp parallel for schedule(dynamic, 512) reduction(max : max_acc2)
  for (std::size_t i = begin; i < end; ++i) {
    if (a.boundary[i]) boundary_rates<kTransport, kFood>(a, c, grid, i, boundary_continuity, rates);
    else max_acc2 = std::max(max_acc2, fluid_rates<kTransport, kFood>(a, c, grid, i, rates));
  }
  return max_acc2;
}

template double double_pair_loop<false, false>(const PairArrays&, const PairConstants&, const CellGrid&,
                                               std::size_t, bool, InteractionRates&);
template double double_pair_loop<false, true>(const PairArrays&, const PairConstants&, const CellGrid&,
                                              std::size_t, bool, InteractionRates&);
template double double_pair_loop<true, false>(const PairArrays&, const PairConstants&, const CellGrid&,
                                              std::size_t, bool, InteractionRates&);
template double double_pair_loop<true, true>(const PairArrays&, const PairConstants&, const CellGrid&,
                                             std::size_t, bool, InteractionRates&);

}  // namespace detail
}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
