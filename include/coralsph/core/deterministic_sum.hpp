#pragma once
// A sum whose result does not depend on the thread count.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// sum_i term(i) for i < n in a fixed blocked order: the same result for any
// thread count (an OpenMP reduction's order depends on it).
constexpr std::size_t kDeterministicSumBlock = 4096;

template <class F>
double deterministic_sum(std::size_t n, F&& term) {
  constexpr std::size_t kBlock = kDeterministicSumBlock;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(blocks, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    double s = 0.0;
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) s += term(i);
    partial[b] = s;
  }
  double total = 0.0;
  for (double s : partial) total += s;
  return total;
}

// The same sum of a sequence given by its nonzero terms, (index, value) in
// increasing index: deterministic_sum's result to the bit for terms >= 0,
// since adding +0 changes no such sum. For sums over several processes,
// where only the nonzero terms travel.
inline double deterministic_sum_sparse(const std::vector<std::pair<std::uint64_t, double>>& terms) {
  double total = 0.0, partial = 0.0;
  std::uint64_t block = 0;
  for (const auto& [index, value] : terms) {
    if (index / kDeterministicSumBlock != block) {
      total += partial;
      partial = 0.0;
      block = index / kDeterministicSumBlock;
    }
    partial += value;
  }
  return total + partial;
}

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
