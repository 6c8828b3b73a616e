#!/usr/bin/env python3
"""Draw a 3D coral colony (a run of a case with `dimensions: 3`) from two
viewpoints: live coral red, dead coral yellow, the seabed under the colony
light grey, one point a particle (matplotlib's 3D axes, equal aspect, axes
in metres); and beside them the vertical slice along the flow through the
colony's middle (the particles within half a spacing of the plane y = the
colony's mean y): the water coloured by its speed along the flow u_x, the
coral in the same colours.

"The colony at growth step k" is the first snapshot whose growth_step
attribute equals k, as in scripts/plot_colony.py (default: the run's last
growth step).

Usage:
    $PYTHON scripts/plot_colony_3d.py RUN_DIR [--step K|last] [--output PNG]
        [--views ELEV,AZIM;ELEV,AZIM] [--dpi 150]

    --views  the two viewpoints, degrees (default "20,-60;20,30": from
             upstream on one side, and from downstream on the other).

Output: --output, default RUN_DIR/colony_3d.png. Errors (no snapshots, a 2D
run, a growth step the run does not have) give one line on stderr and exit
status 1.

Reusable: colony_snapshot, plot_colony_3d (returns the matplotlib Figure).

Needs numpy, h5py and matplotlib (PYTHON=/usr/bin/python3 on Debian).
"""

from __future__ import annotations

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import requirements  # noqa: E402

requirements.require("numpy", "h5py", "matplotlib", script="plot_colony_3d.py")
import coralsph_io as cio  # noqa: E402

LIVE_COLOUR, DEAD_COLOUR, BED_COLOUR = "#d62728", "#f2c200", "#c8c8c8"


def colony_snapshot(run_dir: str, step: str = "last") -> dict:
    """The snapshot right after growth step `step` ('last': the run's last one)."""
    files = cio.list_snapshots(run_dir, required=True)
    by_step = {}
    for path in files:
        attrs = cio.read_snapshot_attributes(path)
        by_step.setdefault(int(attrs["growth_step"]), path)
    wanted = max(by_step) if step == "last" else int(step)
    if wanted not in by_step:
        raise cio.OutputError(f"{run_dir}: no snapshot after growth step {wanted} (the run has 0-{max(by_step)})")
    snap = cio.read_snapshot(by_step[wanted], ("position", "kind", "velocity"))
    if cio.dimensions(snap) != 3:
        raise cio.OutputError(f"{run_dir}: a 2D run; scripts/plot_colony.py draws it")
    return snap


def plot_colony_3d(snap: dict, views=((20.0, -60.0), (20.0, 30.0))):
    """The colony of one snapshot from each (elevation, azimuth) of views."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    r, kind = snap["position"], snap["kind"]
    live, dead = r[kind == cio.LIVE_CORAL], r[kind == cio.DEAD_CORAL]
    coral = r[(kind == cio.LIVE_CORAL) | (kind == cio.DEAD_CORAL)]
    if len(coral) == 0:
        raise cio.OutputError(f"{snap['path']}: no coral to draw")
    dx = float(snap["attrs"]["spacing"])
    lo, hi = coral.min(axis=0) - 2 * dx, coral.max(axis=0) + 2 * dx
    # The top layer of the seabed (the wall particles just below the colony's foot) under the colony.
    wall = r[kind == cio.WALL]
    top = wall[:, 2].max() if len(wall) else lo[2]
    bed = wall[(wall[:, 2] > top - 0.5 * dx) & np.all((wall[:, :2] >= lo[:2]) & (wall[:, :2] <= hi[:2]), axis=1)]
    span = float(np.max(hi - lo))
    centre = 0.5 * (lo + hi)
    fig = plt.figure(figsize=(6.0 * (len(views) + 1), 6.0))
    step = int(snap["attrs"]["growth_step"])
    for k, (elev, azim) in enumerate(views):
        ax = fig.add_subplot(1, len(views) + 1, k + 1, projection="3d")
        ax.scatter(*bed.T, s=4, c=BED_COLOUR, depthshade=False)
        ax.scatter(*dead.T, s=10, c=DEAD_COLOUR, edgecolors="none", label=f"dead coral ({len(dead)})")
        ax.scatter(*live.T, s=10, c=LIVE_COLOUR, edgecolors="none", label=f"live coral ({len(live)})")
        for axis, setter in enumerate((ax.set_xlim, ax.set_ylim, ax.set_zlim)):
            setter(centre[axis] - span / 2, centre[axis] + span / 2)
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=elev, azim=azim)
        ax.set_xlabel("x (m), the flow")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        ax.set_title(f"growth step {step}, view {elev:g}/{azim:g} deg")
        if k == 0:
            ax.legend(loc="upper left")
    plot_flow_slice(fig.add_subplot(1, len(views) + 1, len(views) + 1), snap, coral, lo, hi)
    fig.subplots_adjust(left=0.02, right=0.95, bottom=0.08, top=0.92, wspace=0.2)
    return fig


def plot_flow_slice(ax, snap: dict, coral, lo, hi) -> None:
    """The x-z slice through the colony's mean y: the water by u_x, the coral live/dead."""
    import numpy as np

    r, kind, v = snap["position"], snap["kind"], snap["velocity"]
    dx = float(snap["attrs"]["spacing"])
    y0 = float(np.mean(coral[:, 1]))
    near = np.abs(r[:, 1] - y0) < 0.5 * dx
    # Around the colony: its box widened by its own height on each side (the wake), up to the domain.
    height = hi[2] - lo[2]
    box = near & (r[:, 0] > lo[0] - height) & (r[:, 0] < hi[0] + 2 * height) & (r[:, 2] < hi[2] + height)
    water = box & (kind == cio.FLUID)
    m = ax.scatter(r[water, 0], r[water, 2], c=v[water, 0], s=6, cmap="viridis", edgecolors="none")
    for k, colour, name in ((cio.DEAD_CORAL, DEAD_COLOUR, "dead"), (cio.LIVE_CORAL, LIVE_COLOUR, "live")):
        sel = box & (kind == k)
        ax.scatter(r[sel, 0], r[sel, 2], s=12, c=colour, edgecolors="none", label=f"{name} coral")
    walls = box & (kind == cio.WALL)
    ax.scatter(r[walls, 0], r[walls, 2], s=6, c=BED_COLOUR, edgecolors="none")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m), the flow")
    ax.set_ylabel("z (m)")
    ax.set_title(f"slice y = {y0:.3f} m")
    ax.figure.colorbar(m, ax=ax, label="u_x (m/s)", shrink=0.7)


def parse_views(text: str):
    views = []
    for part in text.split(";"):
        elev, azim = (float(v) for v in part.split(","))
        views.append((elev, azim))
    return views


def main() -> int:
    ap = argparse.ArgumentParser(description="Draw a 3D colony from two viewpoints, and a slice with the flow.")
    ap.add_argument("run_dir")
    ap.add_argument("--step", default="last")
    ap.add_argument("--output")
    ap.add_argument("--views", default="20,-60;20,30")
    ap.add_argument("--dpi", type=int, default=150)
    args = ap.parse_args()
    try:
        snap = colony_snapshot(args.run_dir, args.step)
        fig = plot_colony_3d(snap, parse_views(args.views))
    except (cio.OutputError, ValueError) as exc:
        print(f"plot_colony_3d.py: {exc}", file=sys.stderr)
        return 1
    out = args.output or os.path.join(args.run_dir, "colony_3d.png")
    fig.savefig(out, dpi=args.dpi)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
