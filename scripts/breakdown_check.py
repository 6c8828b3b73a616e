#!/usr/bin/env python3
"""The water around a gravity break-down (docs/breakdown.md) in a coralsph run.

From the run's first break-down snapshot (phase = collapse) on: the fluid
particles ever found below the seabed face (how many, the deepest, m), the
densest water against the case's fluid.density, and the coral's pressure
range (Pa) in the last break-down snapshot, the settled colony. One line a
run directory.

Usage:
    $PYTHON scripts/breakdown_check.py RUN_DIR [RUN_DIR ...] [--face 0.0]

    --face  the seabed face's height, m (the coral cases': 0)

Errors (a missing run, a run without a break-down) give one line on stderr
and exit status 1. Needs numpy, h5py and yaml (PYTHON=/usr/bin/python3 on Debian).
"""

from __future__ import annotations

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import requirements  # noqa: E402  (one line and exit 2 when a package is missing)
requirements.require("numpy", "h5py", "yaml")
import numpy as np  # noqa: E402
import yaml  # noqa: E402
import coralsph_io as io  # noqa: E402


def breakdown_measures(run_dir: str, face: float = 0.0) -> dict:
    """{'below': fluid ids below the face, 'deepest': m, 'densest': rho_max / rho0 - 1,
    'coral_pressure': (min, max) Pa of the settled snapshot}; OutputError without a break-down."""
    paths = io.list_snapshots(run_dir, required=True)
    phases = [io.read_snapshot_attributes(p).get("phase", "flow") for p in paths]
    collapse = [i for i, ph in enumerate(phases) if ph == io.COLLAPSE_PHASE]
    if not collapse:
        raise io.OutputError(f"{run_dir}: no break-down snapshot (phase = collapse)")
    below: set[int] = set()
    deepest, densest, rho0 = 0.0, 0.0, None
    for path in paths[collapse[0]:]:
        s = io.read_snapshot(path, ("position", "kind", "density", "id"))
        if rho0 is None:
            rho0 = float(yaml.safe_load(s["attrs"]["case_yaml"]).get("fluid", {}).get("density", 1000.0))
        fluid = s["kind"] == io.FLUID
        height = s["position"][:, -1]
        under = fluid & (height < face)
        below.update(int(i) for i in s["id"][under])
        if under.any():
            deepest = max(deepest, float(face - height[under].min()))
        if fluid.any():
            densest = max(densest, float(s["density"][fluid].max()) / rho0 - 1.0)
    settled = io.read_snapshot(paths[collapse[-1]], ("kind", "pressure"))
    coral = (settled["kind"] == io.LIVE_CORAL) | (settled["kind"] == io.DEAD_CORAL)
    pressure = settled["pressure"][coral]
    return {"below": below, "deepest": deepest, "densest": densest,
            "coral_pressure": (float(pressure.min()), float(pressure.max())) if coral.any() else (0.0, 0.0)}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("run_dirs", nargs="+")
    p.add_argument("--face", type=float, default=0.0, help="the seabed face's height, m")
    a = p.parse_args(argv)
    try:
        for d in a.run_dirs:
            m = breakdown_measures(d, a.face)
            lo, hi = m["coral_pressure"]
            print(f"{d}: fluid below the seabed face {len(m['below'])}, the deepest {1000 * m['deepest']:.1f} mm; "
                  f"densest water {100 * m['densest']:+.1f} %; coral pressure when settled {lo:.0f} to {hi:.0f} Pa")
    except io.OutputError as exc:
        print(f"breakdown_check.py: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
