#pragma once
// A sum whose result does not depend on the thread count.
#include <algorithm>
#include <cstddef>
#include <cstdint>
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

// deterministic_sum taken one term at a time, in order: the same blocks and
// the same result to the bit. Its state (total, the open block's partial,
// the terms so far) can be carried from one stretch of the sequence to the
// next, as from rank to rank (deterministic_sum_owned).
struct BlockedSum {
  double total = 0.0, partial = 0.0;
  std::uint64_t terms = 0;
  void add(double term) {
    if (terms > 0 && terms % kDeterministicSumBlock == 0) {
      total += partial;
      partial = 0.0;
    }
    partial += term;
    ++terms;
  }
  double result() const { return total + partial; }
};

}  // namespace CORALSPH_DIM_NAMESPACE
}  // namespace coralsph
