#!/usr/bin/env python3
"""The Schaefer-Turek 3D-1Z cylinder (cases/cylinder_3d1z.yaml) at several resolutions.

Runs the case at N spacings across the H = 0.41 m channel (dx = H / N; the
outflow face at the lattice's last plane before x = 2.5 m) and measures c_D,
c_L and dp with scripts/cylinder.py (means from --since on) against
data/reference/schafer_turek_3d1z.csv.

Usage:
    $PYTHON scripts/cylinder_3d.py [--resolutions 25,33,41] [--binary build/coralsph]
        [--output out/cylinder_3d] [--threads N] [--since 3] [--no-run] [--set KEY=VALUE ...]

Outputs (in --output): N<N>/ (one coralsph run each), cylinder_3d.md,
cylinder_3d.csv. A run whose run.log says it finished is not rerun.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import requirements  # noqa: E402  (one line and exit 2 when a package is missing)
requirements.require("numpy", "h5py", "scipy")
import cylinder  # noqa: E402
import study_runs  # noqa: E402

CASE = os.path.join(REPO, "cases", "cylinder_3d1z.yaml")
H = 0.41        # m, the channel's side
LENGTH = 2.5    # m, the benchmark's channel
DIAMETER = 0.1  # m


def resolution_sets(n: int) -> list[str]:
    """The case's keys at n spacings across: dx = H / n, the channel's end on the lattice."""
    dx = H / n
    end = math.floor(LENGTH / dx + 1e-9) * dx
    sets = [f"particles.spacing={dx!r}", f"geometry.fluid.0.max=[{end!r}, {H}, {H}]",
            f"geometry.outflow.from=[{end!r}, 0.0, 0.0]", f"geometry.outflow.to=[{end!r}, {H}, {H}]"]
    return sets


def run(n: int, a) -> str:
    out = os.path.join(a.output, f"N{n}")
    if a.no_run:
        return out
    return study_runs.run_once(a.binary, CASE, out, resolution_sets(n) + a.set, a.threads, f"cylinder_3d: {n} across")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--resolutions", default="25,33,41")
    p.add_argument("--binary", default=os.path.join(REPO, "build", "coralsph"))
    p.add_argument("--output", default=os.path.join(REPO, "out", "cylinder_3d"))
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--since", type=float, default=3.0, help="average from this time (s) on")
    p.add_argument("--no-run", action="store_true", help="only analyse the runs in --output")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="passed to every run")
    a = p.parse_args(argv)
    os.makedirs(a.output, exist_ok=True)
    reference = cylinder.read_reference(cylinder.REFERENCE_3D)
    rows = []
    for n in [int(x) for x in a.resolutions.split(",")]:
        values, _, spread = cylinder.measure(run(n, a), since=a.since)
        row = {"across": n, "D_over_dx": DIAMETER * n / H}
        for q in ("drag_coefficient", "lift_coefficient", "pressure_difference"):
            lo, hi = reference[q]
            row[q] = values[q]
            row[q + "_error"] = values[q] / (0.5 * (lo + hi)) - 1.0
        row["dp_standard_error"] = spread["dp_standard_error"]
        rows.append(row)
    lines = ["| across | D/dx | c_D (6.05-6.25) | c_L (0.008-0.010) | dp, Pa (0.165-0.175) |", "|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['across']} | {r['D_over_dx']:.1f} | {r['drag_coefficient']:.3f} "
                     f"({100 * r['drag_coefficient_error']:+.1f} %) | {r['lift_coefficient']:.4f} "
                     f"({100 * r['lift_coefficient_error']:+.0f} %) | {r['pressure_difference']:.4f} "
                     f"({100 * r['pressure_difference_error']:+.1f} %, ± {r['dp_standard_error']:.3f}) |")
    study_runs.write_study(a.output, "cylinder_3d", lines, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
