#!/usr/bin/env python3
"""The Schaefer-Turek 2D-1 quantities of a cylinder run (cases/cylinder_re20.yaml)
against the reference intervals (data/reference/schafer_turek_2d1.csv), and
those of 3D-1Z for a 3D run (cases/cylinder_3d1z.yaml, schafer_turek_3d1z.csv):

    $PYTHON scripts/cylinder.py RUN_DIR [--window S] [--snapshots N] [--since T]
                                [--figure PNG] [--output CSV] [--body NAME]

- c_D, c_L: the mean of forces.csv's c_D and c_L over the last --window
  seconds (default 1 s; the mean removes the acoustic noise of the weakly
  compressible pressure);
- dp = p(0.15, 0.2) - p(0.25, 0.2), the pressure in front of and behind the
  cylinder (on its surface: a kernel-weighted linear least-squares fit to the
  fluid particles within 2h, which the fluid reaches from one side only), and
  the recirculation length L_a (from the back of the cylinder, x = 0.25 m, to
  where u_x on y = 0.2 m turns positive again; kernel (Shepard) averages of
  the fluid), from the last --snapshots snapshots (default 1) or those from
  --since T on: dp averaged, L_a from the averaged centreline profile, with
  the standard error of the mean dp printed (the weakly compressible
  pressure's acoustic noise is of the order of dp itself in one snapshot);
- --figure: the speed with streamlines around the cylinder.

In 3D (the snapshot's dimension decides): c_D = 2 F_x / (rho U_mean^2 D H)
and c_L from F_y, from forces.csv's Fx, Fy (rho = 1 kg/m^3, U_mean =
0.2 m/s, H = 0.41 m: the benchmark's), dp = p(0.45, 0.2, 0.205) -
p(0.55, 0.2, 0.205); 3D-1Z has no L_a.

Prints one line per quantity (value, reference interval, error against the
interval's middle) and, with --output, writes them as CSV
(quantity,value,lower,upper,relative_error). Exit 0, or 2 with a one-line
message when the run directory is unusable.
"""

from __future__ import annotations

import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import requirements  # noqa: E402  (one line and exit 2 when a package is missing)
requirements.require("numpy", "h5py", "scipy")
import numpy as np  # noqa: E402
import coralsph_io as cio  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFERENCE = os.path.join(REPO, "data", "reference", "schafer_turek_2d1.csv")
REFERENCE_3D = os.path.join(REPO, "data", "reference", "schafer_turek_3d1z.csv")
CENTRE = np.array([0.2, 0.2])   # m
DIAMETER = 0.1                  # m
FRONT, BACK = np.array([0.15, 0.2]), np.array([0.25, 0.2])
# 3D-1Z: the cylinder along z at (0.5, 0.2), dp at mid-height; the force's reference area D H.
CENTRE_3D = np.array([0.5, 0.2])
FRONT_3D, BACK_3D = np.array([0.45, 0.2, 0.205]), np.array([0.55, 0.2, 0.205])
HEIGHT_3D, DENSITY_3D, MEAN_SPEED_3D = 0.41, 1.0, 0.2  # m, kg/m^3, m/s
NAMES = {"drag_coefficient": "c_D", "lift_coefficient": "c_L",
         "pressure_difference": "dp", "recirculation_length": "L_a"}


def wendland(r, h):
    """The Wendland C2 kernel without its constant (Shepard averages do not need it)."""
    q = np.clip(r / h, 0.0, 2.0)
    return (1.0 - 0.5 * q) ** 4 * (2.0 * q + 1.0)


def shepard(points, positions, values, h):
    """Kernel average of values (N or N x k) at each point, support 2h; NaN where none is near."""
    from scipy.spatial import cKDTree

    tree = cKDTree(positions)
    out = []
    for p in np.atleast_2d(points):
        idx = tree.query_ball_point(p, 2.0 * h)
        if not idx:
            out.append(np.full(np.shape(values)[1:], np.nan))
            continue
        w = wendland(np.linalg.norm(positions[idx] - p, axis=1), h)
        out.append(np.tensordot(w, values[idx], axes=1) / w.sum())
    return np.array(out)


def linear_fit(points, positions, values, h):
    """Kernel-weighted least-squares fit of a + b.(r - point) to values around each point, support 2h: a.

    Exact for linear fields, so unbiased at a wall, where the fluid lies on one
    side of the point and a Shepard average would give the value at the
    centroid of the fluid near it, not at the point."""
    from scipy.spatial import cKDTree

    tree = cKDTree(positions)
    out = []
    for p in np.atleast_2d(points):
        idx = tree.query_ball_point(p, 2.0 * h)
        if len(idx) < 3:
            out.append(np.nan)
            continue
        d = positions[idx] - p
        w = wendland(np.linalg.norm(d, axis=1), h)
        basis = np.column_stack([np.ones(len(idx)), d])
        gram = basis.T @ (w[:, None] * basis)
        out.append(np.linalg.solve(gram, basis.T @ (w * values[idx]))[0])
    return np.array(out)


def fluid_of(snap):
    keep = snap["kind"] == cio.FLUID
    return snap["position"][keep], snap["velocity"][keep], snap["pressure"][keep]


def pressure_difference(snap, h):
    pos, _, p = fluid_of(snap)
    points = np.array([FRONT_3D, BACK_3D] if pos.shape[1] == 3 else [FRONT, BACK])
    front, back = linear_fit(points, pos, p, h)
    return float(front - back)


def centreline_profile(snap, h, dx):
    """u_x on y = 0.2 m from the back of the cylinder over 5 D (kernel averages of the fluid): xs, u."""
    pos, vel, _ = fluid_of(snap)
    xs = np.arange(BACK[0], BACK[0] + 5 * DIAMETER, dx / 4)
    return xs, shepard(np.column_stack([xs, np.full_like(xs, BACK[1])]), pos, vel[:, 0], h)


def wake_end(xs, u):
    """From x = 0.25 m: where u, negative behind the cylinder, turns positive; 0 without a wake."""
    negative = np.where(u < 0)[0]
    if len(negative) == 0:
        return 0.0
    after = np.where((np.arange(len(u)) > negative[0]) & (u >= 0))[0]
    if len(after) == 0:
        return float("nan")
    k = after[0]   # u[k-1] < 0 <= u[k]: linear interpolation of the zero
    x0 = xs[k - 1] + (xs[k] - xs[k - 1]) * (-u[k - 1]) / (u[k] - u[k - 1])
    return float(x0 - BACK[0])


def read_reference(path=REFERENCE):
    with open(path, newline="") as f:
        return {row["quantity"]: (float(row["lower"]), float(row["upper"])) for row in csv.DictReader(f)}


def force_rows(run_dir, window, body, since=None):
    """The times, c_D and c_L of forces.csv's rows in the last window s, or from time since on.

    A 3D forces.csv (Fz present) gives them from Fx, Fy over the benchmark's D H."""
    forces = cio.read_forces_csv(run_dir, body)
    if "Fz" in forces:
        scale = 2.0 / (DENSITY_3D * MEAN_SPEED_3D ** 2 * DIAMETER * HEIGHT_3D)
        forces["c_D"] = [scale * f for f in forces["Fx"]]
        forces["c_L"] = [scale * f for f in forces["Fy"]]
    if "c_D" not in forces:
        raise cio.OutputError(f"{run_dir}/forces.csv has no c_D, c_L (set output.force_reference_speed and _length)")
    t = np.array(forces["time"])
    if len(t) == 0:
        raise cio.OutputError(f"{run_dir}/forces.csv has no row for body '{body}'")
    late = t >= window_start(t, window, since)
    if not late.any():
        raise cio.OutputError(f"{run_dir}/forces.csv has no row at or after t = {since} s")
    return t[late], np.array(forces["c_D"])[late], np.array(forces["c_L"])[late]


def window_start(t, window, since=None):
    """The averaging window's first time, s: since, or the last window s of the times t."""
    return t[-1] - window if since is None else since


def row_statistics(c_d, c_l):
    """Means of c_D and c_L over the rows, and their standard deviations (the force signal's noise)."""
    return float(np.mean(c_d)), float(np.mean(c_l)), float(np.std(c_d)), float(np.std(c_l))


def coefficients(run_dir, window, body, since=None):
    """row_statistics of force_rows."""
    return row_statistics(*force_rows(run_dir, window, body, since)[1:])


def averaging_for(t, values, tolerance=0.01):
    """The shortest averaging time, s, at which the mean over every window of
    rows of that length lies within tolerance (relative) of the mean of all
    the rows: how long a signal must be averaged for an answer to that
    tolerance. NaN when no window shorter than all the rows does."""
    values = np.asarray(values, dtype=float)
    n = len(values)
    if n < 2:
        return float("nan")
    mean = np.mean(values)
    step = (t[-1] - t[0]) / (n - 1)
    sums = np.concatenate(([0.0], np.cumsum(values)))
    for k in range(1, n):
        means = (sums[k:] - sums[:-k]) / k
        if np.max(np.abs(means - mean)) <= tolerance * abs(mean):
            return float(k * step)
    return float("nan")


def figure(snap, path, h):
    requirements.require("matplotlib")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pos, vel, _ = fluid_of(snap)
    three_d = pos.shape[1] == 3   # 3D: the slice at the dp points' height, z = 0.205 m
    centre = CENTRE_3D if three_d else CENTRE
    xs, ys = np.linspace(0.0, 1.5 if three_d else 1.0, 300 if three_d else 200), np.linspace(0.0, 0.41, 83)
    gx, gy = np.meshgrid(xs, ys)
    points = np.column_stack([gx.ravel(), gy.ravel()])
    if three_d:
        points = np.column_stack([points, np.full(len(points), FRONT_3D[2])])
    uv = shepard(points, pos, vel, h)[:, :2]
    inside = np.linalg.norm(points[:, :2] - centre, axis=1) < DIAMETER / 2
    uv[inside] = np.nan
    u, v = uv[:, 0].reshape(gx.shape), uv[:, 1].reshape(gx.shape)
    fig, ax = plt.subplots(figsize=(10, 4.6))
    m = ax.pcolormesh(gx, gy, np.hypot(u, v), shading="auto", cmap="viridis")
    ax.streamplot(xs, ys, np.nan_to_num(u), np.nan_to_num(v), color="w", density=1.6, linewidth=0.6, arrowsize=0.6)
    ax.add_patch(plt.Circle(centre, DIAMETER / 2, color="0.5"))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    name = "3D-1Z (slice at z = 0.205 m)" if three_d else "2D-1"
    ax.set_title(f"Schaefer-Turek {name}, Re = 20, t = {snap['attrs']['time']:.2f} s, "
                 f"D/dx = {DIAMETER / snap['attrs']['spacing']:.0f}")
    fig.colorbar(m, ax=ax, label="|u| (m/s)", shrink=0.8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def forces_figure(run_dir, body, window, since, reference, path):
    """c_D and c_L of forces.csv against time: the averaging window (as
    force_rows takes it) shaded, its mean with a band of +-1 % of it (the
    noise's goal), and the reference intervals."""
    requirements.require("matplotlib")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t, drag, lift = force_rows(run_dir, float("inf"), body)
    start = window_start(t, window, since)
    rows = t >= start
    mean_d, mean_l, noise_d, noise_l = row_statistics(drag[rows], lift[rows])
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    for ax, values, mean, noise, name, key in ((axes[0], drag, mean_d, noise_d, "c_D", "drag_coefficient"),
                                               (axes[1], lift, mean_l, noise_l, "c_L", "lift_coefficient")):
        ax.plot(t, values, color="0.3", linewidth=0.6, label="forces.csv")
        ax.axvspan(start, t[-1], color="C0", alpha=0.08)
        drag_axis = key == "drag_coefficient"
        shown = f"{100 * noise / abs(mean):.2f} % of it" if drag_axis else f"{noise:.3g}"
        ax.axhline(mean, color="C0", linewidth=1.2, label=f"mean from {start:g} s: {mean:.4g}, noise {shown}")
        if drag_axis:
            ax.axhspan(0.99 * mean, 1.01 * mean, color="C0", alpha=0.2, label="mean +- 1 %")
        lo, hi = reference[key]
        ax.axhspan(lo, hi, color="C3", alpha=0.35, label=f"Schaefer & Turek [{lo:g}, {hi:g}]")
        spread = np.percentile(values[rows], [0.5, 99.5])
        margin = 0.5 * (spread[1] - spread[0])
        ax.set_ylim(min(spread[0], lo) - margin, max(spread[1], hi) + margin)
        ax.set_ylabel(name)
        ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    axes[1].set_xlabel("t (s)")
    axes[0].set_title(f"{os.path.basename(os.path.normpath(run_dir))}: the force on '{body}'")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def measure(run_dir, window=1.0, snapshots=1, body="cylinder", since=None):
    """{quantity: value} for the four reference quantities, the last snapshot, and the spread of dp.

    dp is the mean over the snapshots; L_a comes from the mean of their
    centreline profiles (a single snapshot's acoustic noise can end the wake
    early at a noisy point; the mean profile cannot). With since, the
    snapshots and forces.csv rows from that time on replace --window and
    --snapshots. The spread: the standard error of the mean dp over the
    snapshots (NaN for one)."""
    paths = cio.list_snapshots(run_dir, required=True)
    t, drag, lift = force_rows(run_dir, window, body, since)
    c_d, c_l, sd_d, sd_l = row_statistics(drag, lift)
    dps, profiles = [], []
    three_d = False
    for path in (paths if since is not None else paths[-snapshots:]):
        if since is not None and cio.read_snapshot_attributes(path)["time"] < since - 1e-9:
            continue
        snap = cio.read_snapshot(path, datasets=("position", "velocity", "pressure", "kind"))
        h, dx = snap["attrs"]["smoothing_length"], snap["attrs"]["spacing"]
        dps.append(pressure_difference(snap, h))
        three_d = snap["position"].shape[1] == 3
        if not three_d:
            xs, u = centreline_profile(snap, h, dx)
            profiles.append(u)
    if not dps:
        raise cio.OutputError(f"{run_dir}: no snapshot at or after t = {since} s")
    spread = float(np.std(dps, ddof=1) / np.sqrt(len(dps))) if len(dps) > 1 else float("nan")
    values = {"drag_coefficient": c_d, "lift_coefficient": c_l, "pressure_difference": float(np.mean(dps))}
    if not three_d:
        values["recirculation_length"] = wake_end(xs, np.mean(profiles, axis=0))
    return values, snap, {"snapshots": len(dps), "dp_standard_error": spread, "c_D_std": sd_d, "c_L_std": sd_l,
                          "c_D_averaging_1pc": averaging_for(t, drag)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--window", type=float, default=1.0, help="s of forces.csv to average (the last)")
    ap.add_argument("--snapshots", type=int, default=1, help="last snapshots to average dp and L_a over")
    ap.add_argument("--since", type=float, help="average forces.csv and the snapshots from this time (s) on")
    ap.add_argument("--body", default="cylinder")
    ap.add_argument("--figure", help="PNG of the flow (3D: the slice at mid-height)")
    ap.add_argument("--forces-figure", help="PNG of c_D and c_L against time, the window and the reference")
    ap.add_argument("--output")
    ap.add_argument("--reference", help="the reference CSV (default: the run's dimension's, data/reference/)")
    a = ap.parse_args(argv)
    try:
        values, last, spread = measure(a.run_dir, a.window, a.snapshots, a.body, a.since)
        three_d = last["position"].shape[1] == 3
        reference = read_reference(a.reference or (REFERENCE_3D if three_d else REFERENCE))
    except (cio.OutputError, OSError, KeyError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    rows = []
    for q, v in values.items():
        lo, hi = reference[q]
        err = v / (0.5 * (lo + hi)) - 1.0
        rows.append((q, v, lo, hi, err))
        print(f"{NAMES[q]:4s} {v:10.5g}   reference [{lo:g}, {hi:g}]   error {100 * err:+.1f} %")
    print(f"({spread['snapshots']} snapshots; standard error of the mean dp {spread['dp_standard_error']:.2g})")
    print(f"(noise of forces.csv's rows: standard deviation of c_D {spread['c_D_std']:.3g}, "
          f"{100 * spread['c_D_std'] / abs(values['drag_coefficient']):.2f} % of its mean; of c_L {spread['c_L_std']:.3g})")
    print(f"(a mean of c_D within 1 % of the window's needs {spread['c_D_averaging_1pc']:.3g} s of averaging)")
    if a.output:
        with open(a.output, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["quantity", "value", "lower", "upper", "relative_error"])
            w.writerows(rows)
    if a.figure:
        figure(last, a.figure, last["attrs"]["smoothing_length"])  # 3D: the slice at mid-height
    if a.forces_figure:
        forces_figure(a.run_dir, a.body, a.window, a.since, reference, a.forces_figure)
    return 0


if __name__ == "__main__":
    sys.exit(main())
