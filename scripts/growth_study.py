#!/usr/bin/env python3
"""The growth study: today's rules and each reading of Algorithm 1's open
choices, swept over theta and seeds, and compared with the paper's trends.

Each variant is a set of case keys (the growth.* choices of
docs/growth_study.md). For each variant the script runs scripts/sweep.py into
DIR/<variant>/ (resumable: finished runs are skipped), then writes DIR/report.md:
one table per variant in the layout of the paper's Tables 7-8 at two growth
steps, and the trend checks that decide whether a variant reproduces the
paper (live/total rising with theta at both steps by more than the seed
spread, falling with the step; relative reserves rising with theta).

Usage:
    $PYTHON scripts/growth_study.py run CASE.yaml --variants today,zero_kernel
        --theta 0,0.9 --seeds 2 --output DIR [--jobs 2] [--threads 1]
        [--set KEY=VALUE ...] [--binary PATH] [--reserves 3.1]
    $PYTHON scripts/growth_study.py report DIR [--steps 20,40]
    $PYTHON scripts/growth_study.py sensitivity BASE_SWEEP NAME=SWEEP ... [--steps 20,40]
    $PYTHON scripts/growth_study.py list

'sensitivity' compares single changes of the numerics (each a sweep
directory of runs at one theta) with a base sweep of several seeds: for each
output (live/total, coral count, colony height and width at both steps) the
change from the base mean, and whether it lies within twice the base's seed
standard deviation (robust) or not (follows the numerics).

'run' also writes the report when its sweeps are done. Only the standard
library is needed.
"""
from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import coralsph_io as cio  # noqa: E402  (the one growth.csv reader)
import sweep  # noqa: E402  (the project's sweep runner and its summary reader)

# The readings of Algorithm 1 that the study compares: name -> (case keys, what it means).
OLD = "growth.reserve_radius_ratio=1.5"  # the rules before the study (the default is now 2h)
VARIANTS: dict[str, tuple[list[str], str]] = {
    "today": ([OLD], "the rules before the study: mean of the fluid neighbours' speeds within 1.5 dx, "
                     "start-of-step fluid, ER <= 0"),
    "mean_2h": (["growth.reserve_radius_ratio=2.6"], "the mean over the kernel support 2h = 2.6 dx (the default now)"),
    "kernel_2h": (["growth.local_speed=kernel", "growth.reserve_radius_ratio=2.6"],
                  "Shepard kernel interpolation of the fluid speeds over 2h"),
    "mean_zero": ([OLD, "growth.local_speed_solids=zero"],
                  "mean within 1.5 dx, solid neighbours at zero velocity"),
    "kernel_zero_2h": (["growth.local_speed=kernel", "growth.local_speed_solids=zero",
                        "growth.reserve_radius_ratio=2.6"],
                       "kernel interpolation over 2h, solid neighbours at zero velocity (SPH's local velocity)"),
    "literal": ([OLD, "growth.reserve_update=after_growth"],
                "Algorithm 1 literally: reserves after growth, new coral included, converted fluid no longer fluid"),
    "below_zero": ([OLD, "growth.death=below_zero"], "the old rules with death at ER < 0 (Algorithm 1 line 19)"),
    "mean_2h_below_zero": (["growth.reserve_radius_ratio=2.6", "growth.death=below_zero"],
                           "the mean over 2h with death at ER < 0"),
    # The readings of the growth front (docs/growth_study.md), on the shipped rules.
    "default": ([], "the shipped rules (reserve radius 2h, death at ER < 0, steady window, unlimited conversions)"),
    "whole": (["growth.speed_window=whole_interval"],
              "band test on the mean speed over the whole interval since the last growth step (line 9)"),
    "one": (["growth.conversions_per_coral=one"],
            "each live coral particle converts at most one in-band neighbour per step (line 7)"),
    "settled": (["growth.reserve_speed=settled"],
                "reserves from the fluid that stays fluid after the step's growth"),
    "whole_one": (["growth.speed_window=whole_interval", "growth.conversions_per_coral=one"],
                  "whole-interval band test and one conversion per coral particle"),
    "one_settled": (["growth.conversions_per_coral=one", "growth.reserve_speed=settled"],
                    "one conversion per coral particle, reserves from the fluid that stays fluid"),
    "whole_after": (["growth.speed_window=whole_interval", "growth.reserve_update=after_growth"],
                    "whole-interval band test, reserves after growth (Algorithm 1 literally)"),
    "one_after": (["growth.conversions_per_coral=one", "growth.reserve_update=after_growth"],
                  "one conversion per coral particle, reserves after growth (Algorithm 1 literally)"),
    "whole_one_after": (["growth.speed_window=whole_interval", "growth.conversions_per_coral=one",
                         "growth.reserve_update=after_growth"],
                        "Algorithm 1 read line by line: whole interval, one conversion per coral, reserves after growth"),
    # A current that varies between growth steps (growth.driving_factors), on the shipped rules.
    "slack2": (["growth.driving_factors=[1,1,1,1,1,1,0.3,0.3]"],
               "a slack current (0.3 x) over 2 of every 8 growth intervals"),
    "slack3": (["growth.driving_factors=[1,1,1,1,1,0.3,0.3,0.3]"],
               "a slack current (0.3 x) over 3 of every 8 growth intervals"),
    "slack3_12": (["growth.driving_factors=[1,1,1,1,1,1,1,1,1,0.3,0.3,0.3]"],
                  "a slack current (0.3 x) over 3 of every 12 growth intervals"),
    # A surge needs the sound speed of its fastest wall (Mach 0.1): the
    # reference speeds below are for a 0.5 m/s lid (coral_quick, coral_study).
    "surge2": (["growth.driving_factors=[1,1,1,1,1,1,2,2]", "fluid.reference_speed=1.0"],
               "a surge (2 x) over 2 of every 8 growth intervals"),
    "surge5": (["growth.driving_factors=[1,1,1,1,1,1,5,5]", "fluid.reference_speed=2.5"],
               "a surge (5 x) over 2 of every 8 growth intervals"),
    "storm": (["growth.driving_factors=[1,1,1,1,1,0.3,0.3,0.3,1,1,1,1,1,4,4]", "fluid.reference_speed=2.0"],
              "a slack (0.3 x, 3 intervals) and a surge (4 x, 2 intervals) in every 15"),
    "spring2": (["growth.driving_factors=[1,1,5,1,1,1,1,1,0.3,0.3,0.3,1]", "fluid.reference_speed=2.5"],
                "one surge (5 x) and a slack (0.3 x, 3 intervals) in every 12"),
    "rev4": (["growth.driving_factors=[1,1,1,1,-1,-1,-1,-1]"], "the current reversed every 4 growth intervals"),
    "rev8": (["growth.driving_factors=[1,1,1,1,1,1,1,1,-1,-1,-1,-1,-1,-1,-1,-1]"],
             "the current reversed every 8 growth intervals"),
}


def parse_steps(text: str) -> list[int]:
    steps = [int(s) for s in text.split(",") if s.strip()]
    if len(steps) != 2 or steps[0] >= steps[1]:
        raise SystemExit(f"growth_study: --steps: expected two increasing growth steps, got '{text}'")
    return steps


def variant_sets(name: str) -> list[str]:
    if name not in VARIANTS:
        raise SystemExit(f"growth_study: unknown variant '{name}'; known: {', '.join(VARIANTS)}")
    return VARIANTS[name][0]


def run_variants(a) -> int:
    status = 0
    for name in a.variants.split(","):
        sets = variant_sets(name) + a.set
        cmd = [sys.executable, os.path.join(HERE, "sweep.py"), a.case, "--theta", a.theta, "--reserves", a.reserves,
               "--seeds", str(a.seeds), "--jobs", str(a.jobs), "--threads", str(a.threads),
               "--output", os.path.join(a.output, name)]
        for s in sets:
            cmd += ["--set", s]
        if a.binary:
            cmd += ["--binary", a.binary]
        print("growth_study:", name, " ".join(sets) or "(today's rules)", flush=True)
        status = max(status, subprocess.call(cmd))
    write_report(a.output, a.steps)
    return status


def summaries(study_dir: str) -> dict[str, list[dict]]:
    found = {}
    for name in sorted(os.listdir(study_dir)):
        path = os.path.join(study_dir, name, "summary.csv")
        if os.path.isfile(path):
            found[name] = sweep.read_summary(path)
    return found


def at(rows: list[dict], theta: float, step: int) -> dict | None:
    for r in rows:
        if r["theta"] == theta and r["growth_step"] == step:
            return r
    return None


def pm(mean: float, std: float, scale: float, digits: int) -> str:
    if math.isnan(mean):
        return "nan"
    return f"{mean * scale:.{digits}f} ± {std * scale:.{digits}f}"


def rises(lo: dict, hi: dict, key: str) -> bool:
    """hi's mean above lo's by more than their combined seed spread."""
    spread = math.hypot(lo[key + "_std"], hi[key + "_std"])
    return hi[key + "_mean"] - lo[key + "_mean"] > spread


def trend_checks(rows: list[dict], steps: list[int]) -> list[tuple[str, bool]]:
    thetas = sorted({r["theta"] for r in rows})
    t0, t1 = thetas[0], thetas[-1]
    s1, s2 = steps
    cells = {(t, s): at(rows, t, s) for t in (t0, t1) for s in (s1, s2)}
    if any(c is None for c in cells.values()) or t0 == t1:
        return []
    checks = [
        (f"live/total higher at theta {t1:g} than at {t0:g}, step {s1}", rises(cells[t0, s1], cells[t1, s1], "live_ratio")),
        (f"live/total higher at theta {t1:g} than at {t0:g}, step {s2}", rises(cells[t0, s2], cells[t1, s2], "live_ratio")),
        (f"relative reserves higher at theta {t1:g}, step {s2}",
         rises(cells[t0, s2], cells[t1, s2], "relative_reserves")),
        (f"live/total falls from step {s1} to {s2} (theta {t0:g} and {t1:g})",
         all(cells[t, s2]["live_ratio_mean"] < cells[t, s1]["live_ratio_mean"] for t in (t0, t1))),
        (f"live/total inside the in-situ 10-27 % at steps {s1} and {s2}",
         all(0.10 <= cells[t, s]["live_ratio_mean"] <= 0.27 for t in (t0, t1) for s in (s1, s2))),
    ]
    return checks


def variant_table(name: str, rows: list[dict], steps: list[int]) -> list[str]:
    s1, s2 = steps
    sets = " ".join(f"`{s}`" for s in VARIANTS.get(name, ([], ""))[0]) or "(defaults)"
    lines = [f"### {name}", "", f"{VARIANTS.get(name, ([], 'not a named variant'))[1]}; keys: {sets}", "",
             f"| θ | runs | live/total % at step {s1} | live/total % at step {s2} | relative reserves at step {s2} |",
             "|---|---|---|---|---|"]
    for theta in sorted({r["theta"] for r in rows}):
        a, b = at(rows, theta, s1), at(rows, theta, s2)
        if a is None or b is None:
            lines.append(f"| {theta:g} | | (runs do not reach step {s2}) | | |")
            continue
        lines.append(f"| {theta:g} | {b['runs']} | {pm(a['live_ratio_mean'], a['live_ratio_std'], 100, 1)} | "
                     f"{pm(b['live_ratio_mean'], b['live_ratio_std'], 100, 1)} | "
                     f"{pm(b['relative_reserves_mean'], b['relative_reserves_std'], 1, 2)} |")
    lines.append("")
    for text, ok in trend_checks(rows, steps):
        lines.append(f"- {'yes' if ok else 'no'}: {text}")
    lines.append("")
    return lines


def write_report(study_dir: str, steps_text: str | None) -> str:
    found = summaries(study_dir)
    if not found:
        raise SystemExit(f"growth_study: no summary.csv under {study_dir}/*/")
    last = min(max(r["growth_step"] for r in rows) for rows in found.values())
    steps = parse_steps(steps_text) if steps_text else [last // 2, last]
    lines = [f"# Growth study: {study_dir}", "",
             "Mean ± sample standard deviation over the seeds. A trend counts only when the difference "
             "exceeds the combined seed spread.", ""]
    for name, rows in found.items():
        lines += variant_table(name, rows, steps)
    path = os.path.join(study_dir, "report.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))
    print(f"growth_study: wrote {path}")
    return path


SENSITIVITY_COLUMNS = [("live_ratio", "live/total %", 100.0, 1), ("coral", "coral", 1.0, 0),
                       ("colony_height", "height m", 1.0, 2), ("colony_width", "width m", 1.0, 2)]


def read_growth_table(path: str) -> dict[int, dict[str, float]]:
    """Every column of a growth.csv, as floats, by growth step."""
    cols = cio.read_growth_csv(path)
    return {int(step): {k: cols[k][i] for k in cols} for i, step in enumerate(cols["growth_step"])}


def run_rows(sweep_dir: str) -> list[dict[int, dict[str, float]]]:
    """growth.csv of every run of a sweep directory, by growth step (a run
    stopped early counts at the steps it reached)."""
    rows = []
    for name in sorted(os.listdir(sweep_dir)):
        path = os.path.join(sweep_dir, name, "growth.csv")
        if os.path.isfile(path):
            rows.append(read_growth_table(path))
    if not rows:
        raise SystemExit(f"growth_study: no run with a growth.csv in {sweep_dir}")
    return rows


def sensitivity_table(base_dir: str, changes: list[tuple[str, str]], steps: list[int]) -> list[str]:
    base = run_rows(base_dir)
    header = ["change", "runs"] + [f"{label} @{s}" for s in steps for _, label, _, _ in SENSITIVITY_COLUMNS]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]

    def cells(runs, reference=None):
        out = []
        for s in steps:
            for key, _, scale, digits in SENSITIVITY_COLUMNS:
                values = [r[s][key] for r in runs if s in r]
                mean, std, n = sweep.mean_std(values)
                if n == 0:
                    out.append("-")
                elif reference is None:
                    out.append(f"{mean * scale:.{digits}f} ± {std * scale:.{digits}f}")
                else:
                    ref_mean, ref_std = reference[(s, key)]
                    robust = abs(mean - ref_mean) <= 2 * ref_std
                    out.append(f"{mean * scale:.{digits}f} ({'robust' if robust else 'changes'})")
        return out

    reference = {}
    for s in steps:
        for key, *_ in SENSITIVITY_COLUMNS:
            m, sd, _ = sweep.mean_std([r[s][key] for r in base if s in r])
            reference[(s, key)] = (m, sd)
    lines.append("| base (seed spread) | " + str(len(base)) + " | " + " | ".join(cells(base)) + " |")
    for name, d in changes:
        runs = run_rows(d)
        lines.append(f"| {name} | {len(runs)} | " + " | ".join(cells(runs, reference)) + " |")
    return lines


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="sweep each variant, then report")
    r.add_argument("case")
    r.add_argument("--variants", required=True, help="comma-separated names (see 'list')")
    r.add_argument("--theta", default="0,0.9")
    r.add_argument("--reserves", default="3.1")
    r.add_argument("--seeds", type=int, default=2)
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("--threads", type=int, default=1)
    r.add_argument("--output", required=True)
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="passed to every run")
    r.add_argument("--binary")
    r.add_argument("--steps", help="the report's two growth steps (default: half the last and the last)")
    rep = sub.add_parser("report", help="write DIR/report.md from the variants' summary.csv")
    rep.add_argument("dir")
    rep.add_argument("--steps")
    sen = sub.add_parser("sensitivity", help="single changes of the numerics against a base sweep")
    sen.add_argument("base")
    sen.add_argument("changes", nargs="+", metavar="NAME=SWEEP_DIR")
    sen.add_argument("--steps", default="20,40")
    sub.add_parser("list", help="the named variants")
    a = p.parse_args(argv)
    if a.command == "list":
        for name, (sets, text) in VARIANTS.items():
            print(f"{name:16s} {' '.join(sets) or '(defaults)':70s} {text}")
        return 0
    if a.command == "sensitivity":
        changes = [tuple(c.rsplit("=", 1)) for c in a.changes]
        if any(len(c) != 2 for c in changes):
            raise SystemExit("growth_study: sensitivity: expected NAME=SWEEP_DIR")
        print("\n".join(sensitivity_table(a.base, changes, parse_steps(a.steps))))
        return 0
    if a.command == "report":
        write_report(a.dir, a.steps)
        return 0
    return run_variants(a)


if __name__ == "__main__":
    sys.exit(main())
