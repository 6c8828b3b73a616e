// Compiled in 2D (CORALSPH_DIMENSION=2, the coralsph_reference_2d library).
#include "solver_3d/reference_2d.hpp"

#include <stdexcept>

#include "lattice.hpp"

namespace coralsph_test {

std::vector<std::vector<double>> couette_rows_2d(bool linear_start, bool linear_ghost, const std::vector<double>& times) {
  static_assert(coralsph::kDimension == 2, "the 2D reference is compiled in 2D");
  Channel c = couette_channel(0);
  c.linear_start = linear_start;
  c.linear_ghost = linear_ghost;
  coralsph::SolverState s = channel_solver(c);
  std::vector<std::vector<double>> rows;
  for (double t : times) {
    if (coralsph::advance_to(s, t).failed) throw std::runtime_error("the 2D reference Couette run failed");
    rows.push_back(row_mean_speed(s.particles, c));
  }
  return rows;
}

}  // namespace coralsph_test
