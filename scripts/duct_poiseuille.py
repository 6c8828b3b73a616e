#!/usr/bin/env python3
"""Start-up Poiseuille flow in a square duct (3D) at several resolutions.

Runs cases/duct_poiseuille_3d.yaml at N particles across the 1 mm duct
(dx = L / N; the periodic length along x 8 dx), compares every snapshot with
the duct's double sine series (scripts/analytic.py, duct_poiseuille_velocity)
and writes the error table.

Error measure, as the 2D tables' (docs/validation.md): at each snapshot time
t > 0, e(t) = max over fluid particles |u_x - u_exact(y, z, t)| / U, with U the
steady centreline speed 0.0737 F L^2 / nu and (y, z) the particle's current
position; the walls' faces are at y, z = 0 and L. Reported: the maximum of
e(t) over the snapshots, e at t = 1 s (steady), and the largest cross-flow
speed |(v_y, v_z)| / U.

Usage:
    $PYTHON scripts/duct_poiseuille.py [--resolutions 10,20,40] [--binary build/coralsph]
        [--output out/duct] [--threads N] [--no-run] [--set KEY=VALUE ...]

Outputs (in --output): duct_N<N>/ (one coralsph run each), duct.md, duct.csv.
A run whose run.log says it finished is not rerun.
"""

from __future__ import annotations

import argparse
import csv
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import requirements  # noqa: E402  (one line and exit 2 when a package is missing)
requirements.require("numpy", "h5py")
import numpy as np  # noqa: E402
import analytic  # noqa: E402
import coralsph_io as cio  # noqa: E402
import study_runs  # noqa: E402

CASE = os.path.join(REPO, "cases", "duct_poiseuille_3d.yaml")
L = 1.0e-3  # m, the duct's side
NU = 1.0e-6  # m^2/s
F = 1.0e-4  # m/s^2
END = 1.0  # s
EVERY = 0.0225  # s, the 2D tables' comparison interval
PERIOD_SPACINGS = 8  # the periodic length along x, in spacings (at least 6h)


def resolution_sets(n: int) -> list[str]:
    """The case's keys at n particles across: dx = L / n, the periodic length 8 dx."""
    dx = L / n
    lx = PERIOD_SPACINGS * dx
    room = 3 * dx  # the walls' three layers
    sets = [f"particles.spacing={dx!r}", f"domain.min=[0, {-room!r}, {-room!r}]",
            f"domain.max=[{lx!r}, {L + room!r}, {L + room!r}]", f"geometry.fluid.0.max=[{lx!r}, {L!r}, {L!r}]"]
    sets += [f"geometry.walls.0.from=[0, {-room!r}, 0]", f"geometry.walls.0.to=[{lx!r}, {L + room!r}, 0]",
             f"geometry.walls.1.from=[0, {-room!r}, {L!r}]", f"geometry.walls.1.to=[{lx!r}, {L + room!r}, {L!r}]",
             f"geometry.walls.2.to=[{lx!r}, 0, {L!r}]", f"geometry.walls.3.to=[{lx!r}, {L!r}, {L!r}]"]
    return sets + [f"time.end={END}", f"output.every={EVERY}"]


def run(n: int, a) -> str:
    out = os.path.join(a.output, f"duct_N{n}")
    if a.no_run:
        return out
    return study_runs.run_once(a.binary, CASE, out, resolution_sets(n) + a.set, a.threads,
                               f"duct_poiseuille: {n} across")
    cmd = [a.binary, CASE, "--output", out, "--overwrite", "--quiet", "--threads", str(a.threads)]
    for s in resolution_sets(n) + a.set:
        cmd += ["--set", s]
    print("duct_poiseuille:", n, "across:", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)
    return out


def errors(run_dir: str) -> dict:
    """The error measure over the run's snapshots (module docstring)."""
    scale = analytic.duct_centre_speed(L, F, NU)
    worst, steady, across, particles = 0.0, float("nan"), 0.0, 0
    for path in cio.list_snapshots(run_dir, required=True):
        s = cio.read_snapshot(path, ["position", "velocity", "kind"], ["time"])
        t = float(s["attrs"]["time"])
        if t <= 0.0:
            continue
        fluid = s["kind"] == 0
        r, v = s["position"][fluid], s["velocity"][fluid]
        exact = analytic.duct_poiseuille_velocity(r[:, 1], r[:, 2], t, L, F, NU)
        e = float(np.max(np.abs(v[:, 0] - exact))) / scale
        worst = max(worst, e)
        across = max(across, float(np.max(np.hypot(v[:, 1], v[:, 2]))) / scale)
        particles = len(s["kind"])
        if abs(t - END) < 1e-9:
            steady = e
    return {"particles": particles, "max_error": worst, "steady_error": steady, "cross_flow": across}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--resolutions", default="10,20,40")
    p.add_argument("--binary", default=os.path.join(REPO, "build", "coralsph"))
    p.add_argument("--output", default=os.path.join(REPO, "out", "duct"))
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--no-run", action="store_true", help="only analyse the runs in --output")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="passed to every run")
    a = p.parse_args(argv)
    os.makedirs(a.output, exist_ok=True)
    rows = []
    for n in [int(x) for x in a.resolutions.split(",")]:
        rows.append({"across": n, **errors(run(n, a))})
    lines = ["| particles across | particles | max error, 0.0225-1 s | error at 1 s (steady) | cross-flow speed |",
             "|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['across']} | {r['particles']} | {100 * r['max_error']:.3f} % | "
                     f"{100 * r['steady_error']:.3f} % | {100 * r['cross_flow']:.3f} % |")
    study_runs.write_study(a.output, "duct", lines, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
