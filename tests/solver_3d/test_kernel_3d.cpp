// The Wendland C2 kernel in 3D (Eq. 1-2 with alpha_3D = 21 / (16 pi h^3)).
#include <catch2/catch.hpp>
#include <cmath>

#include "coralsph/core/kernel.hpp"

using namespace coralsph;

namespace {
// Wendland C2 from its formula, W = 21 / (16 pi h^3) (1 - q/2)^4 (2q + 1) for q < 2.
double wendland_3d(double r, double h) {
  const double q = r / h;
  if (q >= 2.0) return 0.0;
  const double t = 1.0 - 0.5 * q;
  return 21.0 / (16.0 * M_PI * h * h * h) * t * t * t * t * (2.0 * q + 1.0);
}

// Sums over the midpoints of a cubic lattice of spacing h / m filling the
// support: int W dV, int grad W dV (a vector) and int r . grad W dV.
struct LatticeIntegrals {
  double w = 0.0, gradient[3] = {0.0, 0.0, 0.0}, gradient_abs = 0.0, moment = 0.0;
};
LatticeIntegrals lattice_integrals(const WendlandKernel& k, int m) {
  const double h = k.smoothing_length, step = h / m, volume = step * step * step;
  LatticeIntegrals out;
  for (int a = -2 * m; a < 2 * m; ++a)
    for (int b = -2 * m; b < 2 * m; ++b)
      for (int c = -2 * m; c < 2 * m; ++c) {
        const double r[3] = {(a + 0.5) * step, (b + 0.5) * step, (c + 0.5) * step};
        const double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        if (r2 >= 4.0 * h * h) continue;
        out.w += k.value(std::sqrt(r2)) * volume;
        const double f = k.gradient_factor(r2) * volume;  // grad W = r F
        for (int d = 0; d < 3; ++d) out.gradient[d] += r[d] * f;
        out.gradient_abs += std::sqrt(r2) * std::abs(f);
        out.moment += r2 * f;
      }
  return out;
}
}  // namespace

TEST_CASE("3D: the Wendland C2 kernel integrates to one over a fine lattice, its gradient to zero", "[3d][kernel]") {
  for (double h : {1.0, 6.5e-5}) {
    const WendlandKernel k = make_wendland_kernel(h);
    CHECK(k.alpha == Approx(21.0 / (16.0 * M_PI * h * h * h)).epsilon(1e-15));
    CHECK(k.value(0.0) == Approx(21.0 / (16.0 * M_PI * h * h * h)).epsilon(1e-15));
    CHECK(k.support_radius() == 2.0 * h);
    CHECK(k.value(2.0 * h) == 0.0);
    CHECK(k.value(2.5 * h) == 0.0);
    for (double q : {0.1, 0.7, 1.3, 1.9}) CHECK(k.value(q * h) == Approx(wendland_3d(q * h, h)).epsilon(1e-14));
    // Midpoints of a lattice of h / 40: 0.5 million points within the support.
    const LatticeIntegrals s = lattice_integrals(k, 40);
    INFO("h = " << h << ": int W dV - 1 = " << s.w - 1.0 << ", |int grad W dV| / int |grad W| dV = "
                << std::hypot(s.gradient[0], s.gradient[1], s.gradient[2]) / s.gradient_abs
                << ", int r . grad W dV = " << s.moment);
    CHECK(std::abs(s.w - 1.0) < 1e-4);  // measured 1.3e-6 (the midpoint rule's error)
    CHECK(std::hypot(s.gradient[0], s.gradient[1], s.gradient[2]) < 1e-12 * s.gradient_abs);
    // By parts: int r . grad W dV = -3 int W dV (the gradient's normalisation).
    CHECK(s.moment == Approx(-3.0).epsilon(1e-4));
  }
}

TEST_CASE("3D: the kernel gradient is the derivative of the kernel", "[3d][kernel]") {
  const double h = 1.3;
  const WendlandKernel k = make_wendland_kernel(h);
  for (double r : {0.1, 0.5, 1.0, 1.7, 2.4}) {
    const double eps = 1e-6;
    const double dwdr = (k.value(r + eps) - k.value(r - eps)) / (2 * eps);
    CHECK(k.gradient_factor(r * r) * r == Approx(dwdr).epsilon(1e-6));
  }
  CHECK(std::abs(k.gradient_factor(4.0 * h * h)) < 1e-12 * std::abs(k.grad_factor));
}
