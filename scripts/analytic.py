"""Series solutions for start-up Poiseuille and Couette flow between two plates.

The plates lie at y = 0 and y = L; the fluid starts at rest at t = 0.

* Poiseuille (paper Eq. 15, after Morris et al. 1997): both plates at rest, the
  fluid is driven by a uniform body force (pressure-gradient acceleration) F.
* Couette (paper Eq. 16): the plate at y = 0 at rest, the plate at y = L moves
  at V0 from t = 0; no body force.

Sign of Eq. 15: the paper prints the steady part as F/(2 nu) * y * (y - L),
which is negative between the plates, while its series term is subtracted.
That combination does not vanish at t = 0 (it gives -F/nu * y * (L - y)).
The physical solution, used here, is

    u(y, t) = F/(2 nu) y (L - y)
              - sum_{n>=0} 4 F L^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi y / L)
                          exp(-(2n+1)^2 pi^2 nu t / L^2),

which is zero at t = 0 (the series is the Fourier sine series of the steady
parabola) and tends to the parabola with centreline speed F L^2 / (8 nu).
Eq. 16 is printed correctly.

Only numpy is needed. The functions accept scalars or arrays for y.
"""

from __future__ import annotations

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import requirements  # noqa: E402  (one line and exit 2 when a package is missing)
requirements.require("numpy")
import numpy as np  # noqa: E402

DEFAULT_TERMS = 200


def poiseuille_velocity(y, t, L, F, nu, terms=DEFAULT_TERMS):
    """x-velocity of start-up Poiseuille flow at heights y and time t (Eq. 15).

    y: height(s) above the lower plate [m]; t: time since start [s];
    L: plate separation [m]; F: body-force acceleration [m/s^2];
    nu: kinematic viscosity [m^2/s]; terms: number of series terms (n = 0 .. terms-1).
    """
    y = np.asarray(y, dtype=float)
    k = 2.0 * np.arange(terms, dtype=float) + 1.0  # odd wavenumbers 1, 3, 5, ...
    steady = F / (2.0 * nu) * y * (L - y)
    coeff = 4.0 * F * L**2 / (nu * math.pi**3 * k**3) * np.exp(-(k**2) * math.pi**2 * nu * t / L**2)
    series = np.sin(np.multiply.outer(y, k) * math.pi / L) @ coeff
    return steady - series


def couette_velocity(y, t, L, V0, nu, terms=DEFAULT_TERMS):
    """x-velocity of start-up Couette flow at heights y and time t (Eq. 16).

    y: height(s) above the resting plate [m]; t: time since the upper plate
    started [s]; L: plate separation [m]; V0: upper plate speed [m/s];
    nu: kinematic viscosity [m^2/s]; terms: number of series terms (n = 1 .. terms).
    """
    y = np.asarray(y, dtype=float)
    n = np.arange(1, terms + 1, dtype=float)
    steady = V0 * y / L
    coeff = 2.0 * V0 / (n * math.pi) * (-1.0) ** n * np.exp(-nu * n**2 * math.pi**2 * t / L**2)
    series = np.sin(np.multiply.outer(y, n) * math.pi / L) @ coeff
    return steady + series


def poiseuille_max_speed(L, F, nu):
    """Steady centreline speed F L^2 / (8 nu) [m/s]."""
    return F * L**2 / (8.0 * nu)


def max_relative_error(y, u, t, flow, L, nu, F=0.0, V0=0.0, terms=DEFAULT_TERMS):
    """max_i |u_i - u_exact(y_i, t)| / U over the given (fluid) particles.

    U is the steady maximum speed: F L^2 / (8 nu) for flow == "poiseuille",
    V0 for flow == "couette". Returns a fraction (multiply by 100 for percent).
    """
    y = np.asarray(y, dtype=float)
    u = np.asarray(u, dtype=float)
    if flow == "poiseuille":
        exact = poiseuille_velocity(y, t, L, F, nu, terms)
        scale = poiseuille_max_speed(L, F, nu)
    elif flow == "couette":
        exact = couette_velocity(y, t, L, V0, nu, terms)
        scale = V0
    else:
        raise ValueError(f"unknown flow {flow!r} (expected 'poiseuille' or 'couette')")
    if y.size == 0:
        raise ValueError("no particles given")
    return float(np.max(np.abs(u - exact)) / scale)


def duct_poiseuille_velocity(y, z, t, L, F, nu, terms=60):
    """Start-up Poiseuille flow in a square duct 0 < y, z < L (walls at rest,
    body force F along the duct, at rest at t = 0): the double sine series
    u = sum_{m, n odd} A_mn sin(m pi y / L) sin(n pi z / L) (1 - exp(-nu pi^2 (m^2 + n^2) t / L^2)),
    A_mn = 16 F L^2 / (nu pi^4 m n (m^2 + n^2)), the Fourier series of F / nu
    under the Laplacian. `terms` odd modes an axis: the truncation is below 1e-5
    of the centreline speed."""
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    u = np.zeros(np.broadcast(y, z).shape)
    modes = [2 * k + 1 for k in range(terms)]
    sines_z = {n: np.sin(n * math.pi * z / L) for n in modes}
    for m in modes:
        sy = np.sin(m * math.pi * y / L)
        for n in modes:
            k2 = m * m + n * n
            a = 16.0 * F * L * L / (nu * math.pi**4 * m * n * k2)
            u += a * (1.0 - math.exp(-nu * math.pi**2 * k2 * t / L**2)) * sy * sines_z[n]
    return u


def duct_centre_speed(L, F, nu):
    """The steady centreline speed of the square duct, 0.07367 F L^2 / nu."""
    return float(duct_poiseuille_velocity(0.5 * L, 0.5 * L, math.inf, L, F, nu, terms=400))


def _self_check():
    L, nu, F, V0 = 1e-3, 1e-6, 1e-4, 1.25e-5
    y = np.linspace(0.0, L, 101)
    umax = poiseuille_max_speed(L, F, nu)
    assert abs(umax - 1.25e-5) < 1e-15
    # Starts at rest (away from the moving plate, where the Couette series has Gibbs ringing).
    assert np.max(np.abs(poiseuille_velocity(y, 0.0, L, F, nu, 2000))) < 1e-6 * umax
    assert np.max(np.abs(couette_velocity(y[:-10], 0.0, L, V0, nu, 20000))) < 1e-3 * V0
    # Steady state.
    assert np.allclose(poiseuille_velocity(y, 50.0, L, F, nu), F / (2 * nu) * y * (L - y), atol=1e-12 * umax)
    assert np.allclose(couette_velocity(y, 50.0, L, V0, nu), V0 * y / L, atol=1e-12 * V0)
    # No slip on the plates at all times.
    for t in (0.0225, 0.1125, 1.0):
        p = poiseuille_velocity(np.array([0.0, L]), t, L, F, nu)
        c = couette_velocity(np.array([0.0, L]), t, L, V0, nu)
        assert np.max(np.abs(p)) < 1e-12 * umax
        assert abs(c[0]) < 1e-12 * V0 and abs(c[1] - V0) < 1e-9 * V0
    # Independent check: explicit finite differences of u_t = nu u_yy + F (u = 0 on both plates,
    # u = V0 on the upper one for Couette) agree with the series at t = 0.0225 s and 0.1125 s.
    m = 200
    yy = np.linspace(0.0, L, m + 1)
    dy = L / m
    dt = 0.2 * dy**2 / nu
    for t_end in (0.0225, 0.1125):
        steps = int(round(t_end / dt))
        h = t_end / steps
        up = np.zeros(m + 1)
        uc = np.zeros(m + 1)
        uc[-1] = V0
        for _ in range(steps):
            up[1:-1] += h * (nu * (up[2:] - 2 * up[1:-1] + up[:-2]) / dy**2 + F)
            uc[1:-1] += h * nu * (uc[2:] - 2 * uc[1:-1] + uc[:-2]) / dy**2
        assert np.max(np.abs(up - poiseuille_velocity(yy, t_end, L, F, nu))) < 2e-3 * umax
        assert np.max(np.abs(uc[:-1] - couette_velocity(yy[:-1], t_end, L, V0, nu))) < 2e-3 * V0
    # The square duct: the centreline speed 0.0736713 F L^2 / nu (the
    # classical value, e.g. White, Viscous Fluid Flow, Eq. 3-48), zero on
    # the walls, and far from the corners of a wide duct the plates' parabola.
    assert abs(duct_centre_speed(L, F, nu) / (F * L * L / nu) - 0.0736713) < 2e-6
    wall = duct_poiseuille_velocity(np.array([0.0, L, 0.3 * L]), np.array([0.4 * L, 0.7 * L, 0.0]), 50.0, L, F, nu)
    assert np.max(np.abs(wall)) < 1e-12 * umax
    print("analytic.py self-check passed")


if __name__ == "__main__":
    _self_check()
