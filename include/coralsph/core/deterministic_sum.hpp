#pragma once
// A sum whose result does not depend on the thread count.
#include <algorithm>
#include <cstddef>
#include <vector>
#include "coralsph/core/vec.hpp"

namespace coralsph {
inline namespace CORALSPH_DIM_NAMESPACE {

// sum_i term(i) for i < n in a fixed blocked order: the same result for any
// thread count (an OpenMP reduction's order depends on it).
template <class F>
double deterministic_sum(std::size_t n, F&& term) {
  constexpr std::size_t kBlock = 4096;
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

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
