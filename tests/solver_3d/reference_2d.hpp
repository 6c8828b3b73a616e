#pragma once
// The 2D solver's runs that the 3D tests compare with (reference_2d.cpp,
// compiled in 2D and linked into coralsph_tests_3d beside the 3D solver).
#include <vector>

namespace coralsph_test {

// The Couette channel of tests/lattice.hpp (couette_channel) in 2D, from rest
// or from the linear profile, with the mirror or the linear ghost velocity:
// at each time (s, increasing) the mean u_x of each fluid row, m/s.
std::vector<std::vector<double>> couette_rows_2d(bool linear_start, bool linear_ghost, const std::vector<double>& times);

}  // namespace coralsph_test
