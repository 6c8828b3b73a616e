#!/usr/bin/env python3
"""Parameter sweeps of coralsph growth runs: theta x initial reserves x seeds.

Runs the cross product of the Goldilocks parameter theta (growth.theta), the
initial energetic reserves ER0 (growth.initial_reserves, 'inf' allowed) and N
seeds of the fluid lattice's jitter (particles.seed = 0..N-1; with N > 1 also
particles.jitter, default 0.05 dx, so the seeds differ), J runs at a time,
then averages the runs' growth.csv over the seeds into summary.csv.

Usage:
    $PYTHON scripts/sweep.py CASE.yaml --theta 0,0.1,0.3 --reserves 3.1,inf
        --seeds N --output DIR [--jobs J] [--threads T] [--set KEY=VALUE ...]
        [--binary PATH] [--retries 1] [--jitter 0.05] [--plot]
    $PYTHON scripts/sweep.py CASE.yaml ... --output DIR --slurm
        [--partition P] [--cpus-per-task C] [--time HH:MM:SS] [--mem 2G]
        [--account A] [--job-name NAME]
    $PYTHON scripts/sweep.py --aggregate DIR [--plot] [--table-steps 50,100]
        [--figure PNG] [--paper CSV]

Layout of DIR:
    DIR/<theta>_<reserves>_<seed>/   one coralsph run each (e.g. 0.3_3.1_2,
                                     0_inf_0); run.log, growth.csv, snapshots,
                                     sweep_command.txt (the run's command),
                                     stdout.txt (its stdout and stderr)
    DIR/case-<hash>.yaml             the copy of CASE that the runs read
    DIR/sweep.json                   the sweep's runs (read by --aggregate)
    DIR/summary.csv                  theta,initial_reserves,growth_step,
                                     live_ratio_mean,live_ratio_std,
                                     relative_reserves_mean,relative_reserves_std,runs
    DIR/table.csv, DIR/table.md      with --plot: the paper's Tables 7-8 layout
    DIR/sweep_live_ratio.png         with --plot (or --figure PNG)
    DIR/runs.txt, DIR/sweep.slurm    with --slurm, instead of running

The case file is copied to DIR/case-<hash>.yaml (hash: of its contents) and
the runs read the copy, so editing the case during a sweep does not mix two
versions of it.

Resume: a run whose run.log ends with "finished at" is skipped, unless the
command it was run with (sweep_command.txt; binary and --threads aside)
differs from this sweep's (other --set values, or an edited case file, whose
copy has another hash), in which case it is run again. A failed run (non-
zero exit, or a run.log without "finished at", or no growth.csv) is reported
and retried --retries times (default 1) while the other runs go on; the exit
status is 1 if any run failed in the end (summary.csv is still written from the
runs that finished), 2 for bad arguments.

Statistics (summary.csv): for each (theta, initial_reserves, growth_step), the
mean and the sample standard deviation (ddof = 1; 0 for a single run) over the
seeds, leaving out a run whose value at that step is nan (no live coral: the
relative reserves; no coral at all: the live ratio) or that has no such step.
`runs` counts the runs that contributed to live_ratio_mean; a statistic with no
contributing run is nan.

SLURM: runs.txt has one line per run, "INDEX<TAB>RUN_DIR<TAB>COMMAND" with
INDEX = 0..N-1; sweep.slurm is a job array (#SBATCH --array=0-(N-1)) whose task
$SLURM_ARRAY_TASK_ID runs the line whose INDEX field equals the task id (which
is also line number ID + 1 of the file). Submit with `sbatch DIR/sweep.slurm`,
then `sweep.py --aggregate DIR` when the array is done.

The running and the aggregation need only the Python standard library; --plot
needs matplotlib (run with PYTHON=/usr/bin/python3 on Debian).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import coralsph_io as cio  # noqa: E402  (its growth.csv reader needs only the standard library)
import requirements  # noqa: E402  (matplotlib for --plot: one line and exit 2 without it)

SWEPT_KEYS = ("growth.theta", "growth.initial_reserves", "particles.seed", "particles.jitter")
SUMMARY_COLUMNS = ("theta", "initial_reserves", "growth_step", "live_ratio_mean", "live_ratio_std",
                   "relative_reserves_mean", "relative_reserves_std", "runs")
FINISHED = "finished at"
PAPER_STEPS = (50, 100)


class SweepError(Exception):
    """A problem with the arguments or a sweep directory; reported in one line."""


# ---------------------------------------------------------------- values, names

def parse_number(text: str) -> float:
    """A theta or reserves value: a number, or inf / .inf / infinity."""
    t = text.strip().lower()
    if t in ("inf", ".inf", "+inf", "+.inf", "infinity"):
        return math.inf
    try:
        v = float(t)
    except ValueError:
        raise SweepError(f"'{text}' is not a number") from None
    if math.isnan(v):
        raise SweepError(f"'{text}' is not a number")
    return v


def parse_list(text: str, what: str) -> list[float]:
    items = [s for s in text.split(",") if s.strip()]
    if not items:
        raise SweepError(f"{what}: expected a comma-separated list of numbers, got '{text}'")
    try:
        values = [parse_number(s) for s in items]
    except SweepError as e:
        raise SweepError(f"{what}: {e}") from None
    return values


def format_value(v: float) -> str:
    """The short form used in directory names, summary.csv and --set:
    0 -> '0', 0.1 -> '0.1', 3.1 -> '3.1', 1e-5 -> '1e-05', inf -> 'inf'."""
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    s = f"{v:.12g}"
    return "0" if s == "-0" else s


def yaml_value(v: float) -> str:
    """A value as the case file's YAML reader wants it on --set (.inf)."""
    if math.isinf(v):
        return ".inf" if v > 0 else "-.inf"
    return format_value(v)


def run_name(theta: float, reserves: float, seed: int) -> str:
    return f"{format_value(theta)}_{format_value(reserves)}_{seed}"


def cross_product(thetas, reserves, seeds: int) -> list[dict]:
    """The runs of a sweep, in order theta, then reserves, then seed; each a
    dict with index, theta, initial_reserves, seed, name."""
    if seeds < 1:
        raise SweepError(f"--seeds: expected an integer >= 1, got {seeds}")
    for what, values in (("--theta", thetas), ("--reserves", reserves)):
        names = [format_value(v) for v in values]
        if len(set(names)) != len(names):
            raise SweepError(f"{what}: repeated value in {','.join(names)}")
    runs = []
    for t in thetas:
        for r in reserves:
            for s in range(seeds):
                runs.append({"index": len(runs), "theta": t, "initial_reserves": r, "seed": s,
                             "name": run_name(t, r, s)})
    return runs


def run_arguments(case: str, run: dict, run_dir: str, overrides: list[str], jitter: float | None) -> list[str]:
    """The coralsph arguments of one run, binary and --threads aside."""
    args = [case, "--output", run_dir]
    for kv in overrides:
        args += ["--set", kv]
    args += ["--set", f"growth.theta={yaml_value(run['theta'])}",
             "--set", f"growth.initial_reserves={yaml_value(run['initial_reserves'])}",
             "--set", f"particles.seed={run['seed']}"]
    if jitter is not None:
        args += ["--set", f"particles.jitter={format_value(jitter)}"]
    return args


def run_finished(run_dir: str) -> bool:
    """True when run_dir/run.log's last non-empty line says the run finished."""
    path = os.path.join(run_dir, "run.log")
    try:
        with open(path, errors="replace") as f:
            lines = [ln for ln in f.read().splitlines() if ln.strip()]
    except OSError:
        return False
    return bool(lines) and FINISHED in lines[-1]


# ------------------------------------------------------------------ aggregation

def _float(text: str) -> float:
    t = text.strip().lower()
    if t in ("", "nan", "-nan", "+nan"):
        return math.nan
    return parse_number(t)


def read_growth(path: str) -> dict[int, dict[str, float]]:
    """growth.csv -> {growth_step: {'live_ratio': x, 'relative_reserves': y}}."""
    try:
        c = cio.read_growth_csv(path, ("growth_step", "live_ratio", "relative_reserves"))
    except cio.OutputError as e:
        raise SweepError(str(e)) from None
    rows = {}
    for step, lr, rr in zip(c["growth_step"], c["live_ratio"], c["relative_reserves"]):
        if not math.isfinite(step):
            raise SweepError(f"{path}: a growth_step is {step}")
        rows[int(step)] = {"live_ratio": lr, "relative_reserves": rr}
    return rows


def mean_std(values) -> tuple[float, float, int]:
    """Mean, sample standard deviation (ddof = 1, 0 for one value) and count of
    the finite values; (nan, nan, 0) when there are none."""
    xs = [v for v in values if not math.isnan(v)]
    n = len(xs)
    if n == 0:
        return math.nan, math.nan, 0
    if any(math.isinf(x) for x in xs):
        m = sum(xs) / n
        return m, math.nan if n > 1 else 0.0, n
    m = sum(xs) / n
    if n == 1:
        return m, 0.0, 1
    var = sum((x - m) ** 2 for x in xs) / (n - 1)
    return m, math.sqrt(var), n


def discover_runs(sweep_dir: str) -> list[dict]:
    """The sweep's runs: from sweep.json, else from the <theta>_<reserves>_<seed>
    directory names."""
    manifest = os.path.join(sweep_dir, "sweep.json")
    if os.path.isfile(manifest):
        with open(manifest) as f:
            data = json.load(f)
        runs = []
        for r in data["runs"]:
            runs.append({"index": r["index"], "theta": parse_number(str(r["theta"])),
                         "initial_reserves": parse_number(str(r["initial_reserves"])),
                         "seed": int(r["seed"]), "name": r["name"]})
        return runs
    pattern = re.compile(r"^(-?[0-9.e+-]+|inf)_(-?[0-9.e+-]+|inf)_([0-9]+)$")
    runs = []
    for name in sorted(os.listdir(sweep_dir)):
        m = pattern.match(name)
        if m and os.path.isdir(os.path.join(sweep_dir, name)):
            try:
                runs.append({"index": len(runs), "theta": parse_number(m.group(1)),
                             "initial_reserves": parse_number(m.group(2)), "seed": int(m.group(3)),
                             "name": name})
            except SweepError:
                continue
    return runs


def aggregate(sweep_dir: str, runs: list[dict] | None = None, out=sys.stdout,
              include_unfinished: bool = False) -> list[dict]:
    """Write sweep_dir/summary.csv from the runs' growth.csv; returns its rows.
    Left out, with a note: a run without a growth.csv, and (unless
    include_unfinished) a run whose run.log does not say it finished: still
    running, or failed part-way. A growth.csv without a run.log (made by hand,
    or copied from elsewhere) counts."""
    if not os.path.isdir(sweep_dir):
        raise SweepError(f"sweep directory {sweep_dir} does not exist")
    if runs is None:
        runs = discover_runs(sweep_dir)
    if not runs:
        raise SweepError(f"no runs in {sweep_dir} (no sweep.json and no <theta>_<reserves>_<seed> directories)")
    groups: dict[tuple[float, float], list[dict]] = {}
    order: list[tuple[float, float]] = []
    missing, unfinished = [], []
    for run in runs:
        key = (run["theta"], run["initial_reserves"])
        if key not in groups:
            groups[key] = []
            order.append(key)
        path = os.path.join(sweep_dir, run["name"], "growth.csv")
        if not os.path.isfile(path):
            missing.append(run["name"])
            continue
        run_dir = os.path.join(sweep_dir, run["name"])
        if (not include_unfinished and os.path.isfile(os.path.join(run_dir, "run.log"))
                and not run_finished(run_dir)):
            unfinished.append(run["name"])
            continue
        groups[key].append(read_growth(path))
    if missing:
        print(f"sweep: no growth.csv in {len(missing)} run(s), left out: {', '.join(missing)}", file=out)
    if unfinished:
        print(f"sweep: {len(unfinished)} unfinished run(s) (running or failed; --include-unfinished to use them) "
              f"left out: {', '.join(unfinished)}", file=out)
    rows = []
    for key in sorted(order):
        data = groups[key]
        steps = sorted({s for d in data for s in d})
        for step in steps:
            lr = [d[step]["live_ratio"] if step in d else math.nan for d in data]
            rr = [d[step]["relative_reserves"] if step in d else math.nan for d in data]
            lm, ls, n = mean_std(lr)
            rm, rs, _ = mean_std(rr)
            rows.append({"theta": key[0], "initial_reserves": key[1], "growth_step": step,
                         "live_ratio_mean": lm, "live_ratio_std": ls,
                         "relative_reserves_mean": rm, "relative_reserves_std": rs, "runs": n})
    write_summary(os.path.join(sweep_dir, "summary.csv"), rows)
    return rows


def _cell(v) -> str:
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        return format_value(v) if (math.isinf(v) or v == int(v) and abs(v) < 1e15) else repr(v)
    return str(v)


def write_summary(path: str, rows: list[dict]) -> None:
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(SUMMARY_COLUMNS)
        for r in rows:
            w.writerow([_cell(r[c]) for c in SUMMARY_COLUMNS])
    os.replace(tmp, path)


def read_summary(path: str) -> list[dict]:
    if not os.path.isfile(path):
        raise SweepError(f"{path} does not exist (run the sweep or --aggregate first)")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = []
        for r in reader:
            rows.append({"theta": _float(r["theta"]), "initial_reserves": _float(r["initial_reserves"]),
                         "growth_step": int(r["growth_step"]),
                         "live_ratio_mean": _float(r["live_ratio_mean"]),
                         "live_ratio_std": _float(r["live_ratio_std"]),
                         "relative_reserves_mean": _float(r["relative_reserves_mean"]),
                         "relative_reserves_std": _float(r["relative_reserves_std"]),
                         "runs": int(r["runs"])})
    return rows


# ------------------------------------------------------------------------ table

def default_paper_path() -> str | None:
    for p in (os.environ.get("CORALSPH_PAPER_SWEEP", ""),
              os.path.join(REPO, "data", "reference", "paper_growth_theta_sweep.csv"),
              os.path.join(REPO, "shared", "reference", "paper_growth_theta_sweep.csv"),
              os.path.join(os.path.dirname(REPO), "shared", "reference", "paper_growth_theta_sweep.csv")):
        if p and os.path.isfile(p):
            return p
    return None


def read_paper(path: str | None) -> dict[str, dict[str, float]]:
    """The paper's Tables 7-8 by theta (format_value(theta) -> columns)."""
    if not path:
        return {}
    with open(path, newline="") as f:
        lines = [ln for ln in f if not ln.lstrip().startswith("#")]
    out = {}
    for r in csv.DictReader(lines):
        out[format_value(float(r["theta"]))] = {k: float(v) for k, v in r.items() if k != "theta"}
    return out


def pick_table_steps(rows: list[dict], requested: list[int] | None) -> tuple[list[int], str | None]:
    """The two growth steps of the table: --table-steps, else 50 and 100 when
    the runs reach them, else half the last step and the last step (with a note)."""
    have = {r["growth_step"] for r in rows}
    if requested:
        if len(requested) != 2:
            raise SweepError("--table-steps: expected two growth steps, e.g. 20,40")
        for s in requested:
            if s not in have:
                raise SweepError(f"--table-steps: growth step {s} is not in summary.csv (last step {max(have)})")
        return requested, None
    if all(s in have for s in PAPER_STEPS):
        return list(PAPER_STEPS), None
    last = max(have)
    first = max(1, last // 2)
    while first not in have and first < last:
        first += 1
    note = (f"the runs have {last} growth steps, fewer than the paper's 100: the table uses "
            f"growth steps {first} and {last} in place of the paper's 50 and 100")
    return [first, last], note


def build_table(rows: list[dict], steps: list[int], paper: dict) -> list[dict]:
    at = {(r["theta"], r["initial_reserves"], r["growth_step"]): r for r in rows}
    keys = sorted({(r["theta"], r["initial_reserves"]) for r in rows})
    s1, s2 = steps
    table = []
    for theta, er0 in keys:
        a, b = at.get((theta, er0, s1)), at.get((theta, er0, s2))
        nan = math.nan
        row = {"theta": theta, "initial_reserves": er0,
               f"live_percent_at_{s1}": 100 * a["live_ratio_mean"] if a else nan,
               f"live_percent_at_{s1}_std": 100 * a["live_ratio_std"] if a else nan,
               f"live_percent_at_{s2}": 100 * b["live_ratio_mean"] if b else nan,
               f"live_percent_at_{s2}_std": 100 * b["live_ratio_std"] if b else nan,
               f"relative_reserves_at_{s2}": b["relative_reserves_mean"] if b else nan,
               f"relative_reserves_at_{s2}_std": b["relative_reserves_std"] if b else nan,
               "runs": min(a["runs"] if a else 0, b["runs"] if b else 0)}
        p = paper.get(format_value(theta)) if not math.isinf(er0) else None
        for col in ("live_percent_at_50", "live_percent_at_50_spread", "live_percent_at_100",
                    "live_percent_at_100_spread", "relative_reserves_at_100", "relative_reserves_at_100_spread"):
            row["paper_" + col] = p[col] if p else nan
        table.append(row)
    return table


def _pm(m: float, s: float, digits: int) -> str:
    if math.isnan(m):
        return "n/a"
    return f"{m:.{digits}f} ± {s:.{digits}f}" if not math.isnan(s) else f"{m:.{digits}f}"


def write_table(sweep_dir: str, rows: list[dict], requested_steps, paper_path: str | None, out=sys.stdout) -> list[dict]:
    steps, note = pick_table_steps(rows, requested_steps)
    paper = read_paper(paper_path)
    table = build_table(rows, steps, paper)
    s1, s2 = steps
    columns = list(table[0].keys())
    with open(os.path.join(sweep_dir, "table.csv"), "w", newline="") as f:
        f.write(f"# sweep of {sweep_dir}: mean ± sample std over the seeds, at growth steps {s1} and {s2}; "
                "paper_* are the paper's Tables 7-8 at growth steps 50 and 100 (finite ER0 rows only)"
                + (f"; NOTE: {note}" if note else "") + "\n")
        w = csv.writer(f, lineterminator="\n")
        w.writerow(columns)
        for r in table:
            w.writerow([_cell(float(r[c])) if c != "runs" else r[c] for c in columns])
    same = (s1, s2) == PAPER_STEPS
    h1 = f"live/total % at step {s1}" + ("" if same else " (paper: at 50)")
    h2 = f"live/total % at step {s2}" + ("" if same else " (paper: at 100)")
    h3 = f"relative reserves at step {s2}" + ("" if same else " (paper: at 100)")
    lines = []
    if note:
        lines += [f"Note: {note}.", ""]
    lines += ["| theta | ER0 | runs | " + h1 + " | paper | " + h2 + " | paper | " + h3 + " | paper |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in table:
        lines.append("| " + " | ".join([
            format_value(r["theta"]), format_value(r["initial_reserves"]), str(r["runs"]),
            _pm(r[f"live_percent_at_{s1}"], r[f"live_percent_at_{s1}_std"], 1),
            _pm(r["paper_live_percent_at_50"], r["paper_live_percent_at_50_spread"], 2),
            _pm(r[f"live_percent_at_{s2}"], r[f"live_percent_at_{s2}_std"], 1),
            _pm(r["paper_live_percent_at_100"], r["paper_live_percent_at_100_spread"], 2),
            _pm(r[f"relative_reserves_at_{s2}"], r[f"relative_reserves_at_{s2}_std"], 2),
            _pm(r["paper_relative_reserves_at_100"], r["paper_relative_reserves_at_100_spread"], 2),
        ]) + " |")
    lines += ["", "Sweep: mean ± sample standard deviation over the seeds. Paper: Tables 7-8 "
              "(2D, dynamic reserves), mean ± spread as printed."]
    with open(os.path.join(sweep_dir, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines), file=out)
    return table


# ------------------------------------------------------------------------- plot

def plot_summary(rows: list[dict], path: str, title: str | None = None) -> None:
    requirements.require("matplotlib")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    reserves = sorted({r["initial_reserves"] for r in rows})
    thetas = sorted({r["theta"] for r in rows})
    cmap = plt.get_cmap("viridis")
    fig, axes = plt.subplots(len(reserves), 2, figsize=(11, 4.2 * len(reserves)), squeeze=False)
    for i, er0 in enumerate(reserves):
        for k, theta in enumerate(thetas):
            sel = sorted((r for r in rows if r["theta"] == theta and r["initial_reserves"] == er0),
                         key=lambda r: r["growth_step"])
            if not sel:
                continue
            colour = cmap(k / max(1, len(thetas) - 1) * 0.9)
            steps = [r["growth_step"] for r in sel]
            for j, (m, s) in enumerate((("live_ratio_mean", "live_ratio_std"),
                                        ("relative_reserves_mean", "relative_reserves_std"))):
                ax = axes[i][j]
                mean = [r[m] for r in sel]
                std = [0.0 if math.isnan(r[s]) else r[s] for r in sel]
                n = max(r["runs"] for r in sel)
                ax.plot(steps, mean, color=colour, lw=1.6,
                        label=f"θ = {format_value(theta)}" + (f" ({n} runs)" if j == 0 else ""))
                ax.fill_between(steps, [a - b for a, b in zip(mean, std)], [a + b for a, b in zip(mean, std)],
                                color=colour, alpha=0.12 if len(thetas) > 3 else 0.18, lw=0)
        er = format_value(er0)
        axes[i][0].set_ylabel("live / total coral")
        axes[i][0].set_title(f"(a) live/total, ER0 = {er}, mean ± std over seeds")
        axes[i][1].set_ylabel("relative reserves (mean ER live / ER0)")
        axes[i][1].set_title(f"(b) relative reserves, ER0 = {er}")
        for ax in axes[i]:
            ax.set_xlabel("growth step")
            ax.grid(alpha=0.3)
        axes[i][0].set_ylim(bottom=0)
        axes[i][0].legend(fontsize=8, loc="upper right")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)


# ---------------------------------------------------------------------- running

def fmt_duration(seconds: float) -> str:
    if seconds is None or math.isnan(seconds) or seconds < 0:
        return "?"
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600}h{s % 3600 // 60:02d}m"
    if s >= 60:
        return f"{s // 60}m{s % 60:02d}s"
    return f"{s}s"


class Progress:
    """Runs done/running/failed, elapsed and ETA: one updating line on a TTY,
    plain lines (one per event) otherwise."""

    def __init__(self, total: int, jobs: int, stream=sys.stderr):
        self.total, self.jobs, self.stream = total, jobs, stream
        self.tty = hasattr(stream, "isatty") and stream.isatty()
        self.t0 = time.monotonic()
        self.done = self.skipped = self.failed = 0
        self.durations: list[float] = []
        self.running: dict[str, float] = {}
        self._last_len = 0
        self._last_event = time.monotonic()

    def tick(self) -> None:
        """Refresh the TTY line every second; without a TTY, a plain line every 5 minutes."""
        now = time.monotonic()
        if (self.tty and now - self._last_event >= 1.0) or (not self.tty and now - self._last_event >= 300):
            self.event(None if self.tty else "(still running: " + ", ".join(sorted(self.running)) + ")")

    def eta(self) -> float:
        if not self.durations:
            return math.nan
        avg = sum(self.durations) / len(self.durations)
        now = time.monotonic()
        queued = self.total - self.done - self.skipped - self.failed - len(self.running)
        left = sum(max(avg - (now - t), 0.0) for t in self.running.values()) + queued * avg
        return left / max(1, min(self.jobs, queued + len(self.running)) or 1)

    def line(self) -> str:
        finished = self.done + self.skipped
        return (f"[{finished + self.failed}/{self.total}] done {self.done}"
                + (f" (+{self.skipped} skipped)" if self.skipped else "")
                + f", running {len(self.running)}, failed {self.failed}, "
                f"elapsed {fmt_duration(time.monotonic() - self.t0)}, ETA {fmt_duration(self.eta())}")

    def event(self, message: str | None = None, important: bool = False) -> None:
        self._last_event = time.monotonic()
        if self.tty:
            if message and important:
                self.stream.write("\r" + " " * self._last_len + "\r" + message + "\n")
            text = self.line()
            self.stream.write("\r" + text + " " * max(0, self._last_len - len(text)))
            self._last_len = len(text)
        elif message:
            self.stream.write(f"{self.line()}  {message}\n")
        self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def comparable(command: list[str]) -> list[str]:
    """A run's command without the binary and --threads, for the resume check."""
    out, skip = [], False
    for i, a in enumerate(command):
        if i == 0 or skip:
            skip = False
            continue
        if a == "--threads":
            skip = True
            continue
        out.append(a)
    return out


def recorded_command(run_dir: str) -> list[str] | None:
    try:
        with open(os.path.join(run_dir, "sweep_command.txt")) as f:
            return shlex.split(f.read())
    except (OSError, ValueError):
        return None


def clear_attempt(run_dir: str, attempt: int) -> None:
    """Before a (re)run: keep the failed attempt's run.log and stdout.txt as
    failed-<attempt>.log / failed-<attempt>.stdout.txt; remove growth.csv and
    snapshots so nothing stale stays behind."""
    for name, keep in (("run.log", f"failed-{attempt}.log"), ("stdout.txt", f"failed-{attempt}.stdout.txt")):
        p = os.path.join(run_dir, name)
        if os.path.isfile(p):
            if attempt > 0:
                os.replace(p, os.path.join(run_dir, keep))
            else:
                os.remove(p)
    for name in ("growth.csv",):
        p = os.path.join(run_dir, name)
        if os.path.isfile(p):
            os.remove(p)
    snap = os.path.join(run_dir, "snapshots")
    if os.path.isdir(snap):
        shutil.rmtree(snap, ignore_errors=True)


def failure_reason(run_dir: str, rc: int) -> str:
    if rc != 0:
        why = f"exit status {rc}"
    elif not run_finished(run_dir):
        why = "run.log does not say it finished"
    else:
        why = "no growth.csv"
    last = ""
    for name in ("stdout.txt", "run.log"):
        try:
            with open(os.path.join(run_dir, name), errors="replace") as f:
                lines = [ln.strip() for ln in f.read().splitlines() if ln.strip()]
            if lines:
                last = lines[-1]
                break
        except OSError:
            pass
    return why + (f": {last[:200]}" if last else "")


def run_sweep(runs: list[dict], commands: dict[int, list[str]], sweep_dir: str, jobs: int, retries: int,
              stream=sys.stderr) -> list[dict]:
    """Run the commands J at a time; returns the runs that failed in the end."""
    progress = Progress(len(runs), jobs, stream)
    queue = []
    for run in runs:
        run_dir = os.path.join(sweep_dir, run["name"])
        cmd = commands[run["index"]]
        if run_finished(run_dir) and os.path.isfile(os.path.join(run_dir, "growth.csv")):
            rec = recorded_command(run_dir)
            if rec is None or comparable(rec) == comparable(cmd):
                progress.skipped += 1
                continue
            progress.event(f"{run['name']}: finished, but with another command; running it again", True)
        queue.append((run, 0))
    if progress.skipped:
        progress.event(f"skipping {progress.skipped} finished run(s)", True)
    active: dict[str, tuple[subprocess.Popen, dict, int, float, object]] = {}
    failed: list[dict] = []
    try:
        while queue or active:
            while queue and len(active) < jobs:
                run, attempt = queue.pop(0)
                run_dir = os.path.join(sweep_dir, run["name"])
                os.makedirs(run_dir, exist_ok=True)
                clear_attempt(run_dir, attempt)
                cmd = commands[run["index"]]
                with open(os.path.join(run_dir, "sweep_command.txt"), "w") as f:
                    f.write(shlex.join(cmd) + "\n")
                log = open(os.path.join(run_dir, "stdout.txt"), "w")
                try:
                    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
                except OSError as e:
                    log.write(f"could not start {cmd[0]}: {e}\n")
                    log.close()
                    proc = None
                if proc is None:
                    active[run["name"]] = (None, run, attempt, time.monotonic(), None)
                else:
                    active[run["name"]] = (proc, run, attempt, time.monotonic(), log)
                progress.running[run["name"]] = time.monotonic()
                progress.event(f"started {run['name']}" + (f" (retry {attempt})" if attempt else ""))
            time.sleep(0.05 if len(active) == 0 else 0.2)
            progress.tick()
            for name in list(active):
                proc, run, attempt, t0, log = active[name]
                rc = 127 if proc is None else proc.poll()
                if rc is None:
                    continue
                if log:
                    log.close()
                del active[name]
                del progress.running[name]
                run_dir = os.path.join(sweep_dir, name)
                ok = rc == 0 and run_finished(run_dir) and os.path.isfile(os.path.join(run_dir, "growth.csv"))
                dt = time.monotonic() - t0
                if ok:
                    progress.done += 1
                    progress.durations.append(dt)
                    progress.event(f"finished {name} in {fmt_duration(dt)}")
                    continue
                why = failure_reason(run_dir, rc)
                if attempt < retries:
                    progress.event(f"FAILED {name} ({why}); retrying ({attempt + 1} of {retries})", True)
                    queue.append((run, attempt + 1))
                else:
                    progress.failed += 1
                    failed.append(dict(run, reason=why))
                    progress.event(f"FAILED {name} ({why})" + (f" after {attempt + 1} attempts" if attempt else ""),
                                   True)
    except KeyboardInterrupt:
        for proc, *_ in active.values():
            if proc is not None and proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
        for proc, *_ in active.values():
            if proc is not None:
                try:
                    proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    proc.kill()
        progress.close()
        raise
    progress.close()
    return failed


# ------------------------------------------------------------------------ SLURM

def write_slurm(runs: list[dict], commands: dict[int, list[str]], sweep_dir: str, a) -> tuple[str, str]:
    runs_txt = os.path.join(sweep_dir, "runs.txt")
    with open(runs_txt, "w") as f:
        for run in runs:
            cmd = shlex.join(commands[run["index"]])
            if "\t" in cmd or "\n" in cmd:
                raise SweepError(f"run {run['name']}: a tab or newline in the command")
            f.write(f"{run['index']}\t{os.path.join(sweep_dir, run['name'])}\t{cmd}\n")
    n = len(runs)
    lines = ["#!/bin/bash",
             f"#SBATCH --job-name={a.job_name}",
             f"#SBATCH --array=0-{n - 1}",
             f"#SBATCH --cpus-per-task={a.cpus_per_task}",
             f"#SBATCH --ntasks={a.ranks}",
             f"#SBATCH --time={a.time}",
             f"#SBATCH --mem={a.mem}",
             f"#SBATCH --output={os.path.join(sweep_dir, 'slurm-%A_%a.out')}"]
    if a.partition:
        lines.append(f"#SBATCH --partition={a.partition}")
    if a.account:
        lines.append(f"#SBATCH --account={a.account}")
    lines += [
        f"# coralsph sweep: {n} runs, one array task each; written by scripts/sweep.py.",
        "# Task ID runs the line of runs.txt whose first field is ID (its line number ID + 1, counting from 1).",
        "# Afterwards: $PYTHON scripts/sweep.py --aggregate " + shlex.quote(sweep_dir) + " --plot",
        "set -u",
        f"RUNS={shlex.quote(runs_txt)}",
        f"RETRIES={a.retries}",
        'ID="${SLURM_ARRAY_TASK_ID:?not set: submit with sbatch, or set it to run one task}"',
        'LINE=$(awk -F \'\\t\' -v id="$ID" \'$1 == id { print; exit }\' "$RUNS")',
        'if [ -z "$LINE" ]; then echo "sweep.slurm: no run $ID in $RUNS" >&2; exit 2; fi',
        'DIR=$(printf "%s\\n" "$LINE" | cut -f2)',
        'CMD=$(printf "%s\\n" "$LINE" | cut -f3-)',
        'export OMP_NUM_THREADS="${SLURM_CPUS_PER_TASK:-%d}"' % a.cpus_per_task,
        'finished() { [ -f "$DIR/run.log" ] && [ -f "$DIR/growth.csv" ] && '
        'grep -v "^[[:space:]]*$" "$DIR/run.log" | tail -n 1 | grep -q "finished at"; }',
        'if finished; then echo "run $ID ($DIR): already finished, skipped"; exit 0; fi',
        'mkdir -p "$DIR"',
        'printf "%s\\n" "$CMD" > "$DIR/sweep_command.txt"',
        "attempt=0",
        "while :; do",
        '  echo "run $ID ($DIR), attempt $attempt: $CMD"',
        # --ranks N: each run over the task's N processes (docs/parallel.md), each with its threads.
        ('  eval "mpirun -np ${SLURM_NTASKS:-%d} $CMD" > "$DIR/stdout.txt" 2>&1' % a.ranks if a.ranks > 1
         else '  eval "$CMD" > "$DIR/stdout.txt" 2>&1'),
        "  rc=$?",
        '  if [ "$rc" -eq 0 ] && finished; then echo "run $ID finished"; exit 0; fi',
        '  echo "run $ID FAILED (exit status $rc): $(tail -n 1 "$DIR/stdout.txt" 2>/dev/null)" >&2',
        '  if [ "$attempt" -ge "$RETRIES" ]; then exit 1; fi',
        "  attempt=$((attempt + 1))",
        '  [ -f "$DIR/run.log" ] && mv "$DIR/run.log" "$DIR/failed-$attempt.log"',
        "done",
    ]
    script = os.path.join(sweep_dir, "sweep.slurm")
    with open(script, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.chmod(script, 0o755)
    return runs_txt, script


# -------------------------------------------------------------------------- CLI

def find_binary() -> str:
    """The newest of build*/coralsph (a stale build/ should not win over a fresh
    build-dev/); build/coralsph when there is none."""
    found = []
    for d in sorted(os.listdir(REPO)):
        full = os.path.join(REPO, d, "coralsph")
        if d.startswith("build") and os.path.isfile(full) and os.access(full, os.X_OK):
            found.append((os.path.getmtime(full), full))
    return max(found)[1] if found else os.path.join(REPO, "build", "coralsph")


def snapshot_case(case: str, sweep_dir: str) -> str:
    """Copy the case file to DIR/case-<sha256[:10]>.yaml and return that path.
    The runs read the copy: an edit of the case file during a sweep cannot mix
    two versions of it, and after an edit the runs' commands (which name the
    copy) differ, so resuming runs them again instead of skipping them."""
    import hashlib
    with open(case, "rb") as f:
        data = f.read()
    path = os.path.join(sweep_dir, f"case-{hashlib.sha256(data).hexdigest()[:10]}.yaml")
    if not os.path.isfile(path):
        tmp = path + ".tmp"
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    return path


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="sweep.py", description="theta x initial reserves x seeds sweeps of coralsph growth runs",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="examples:\n"
               "  sweep.py cases/coral_quick.yaml --theta 0,0.5,0.9 --reserves 3.1 --seeds 3 --jobs 2 "
               "--output out/sweep --plot\n"
               "  sweep.py cases/coral_C.yaml --theta 0,0.5 --reserves 3.1,inf --seeds 5 --output /scratch/sw "
               "--slurm --cpus-per-task 8 --time 12:00:00\n"
               "  sweep.py --aggregate out/sweep --plot --table-steps 20,40")
    p.add_argument("case", nargs="?", help="the case file (not with --aggregate)")
    p.add_argument("--theta", help="comma-separated theta values, e.g. 0,0.1,0.3")
    p.add_argument("--reserves", help="comma-separated initial reserves ER0, 'inf' allowed, e.g. 3.1,inf")
    p.add_argument("--seeds", type=int, default=1, help="seeds per (theta, ER0): particles.seed = 0..N-1 (default 1)")
    p.add_argument("--jitter", type=float, default=None,
                   help="particles.jitter (fraction of dx) for the seeds; default 0.05 when --seeds > 1, unset for 1")
    p.add_argument("--jobs", "-j", type=int, default=1, help="runs at a time (default 1)")
    p.add_argument("--threads", type=int, default=None,
                   help="coralsph --threads per run (default 1; with --slurm, --cpus-per-task)")
    p.add_argument("--output", "-o", help="the sweep directory")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a case override for every run (repeatable)")
    p.add_argument("--binary", help="the coralsph executable (default build/coralsph or build-dev/coralsph)")
    p.add_argument("--retries", type=int, default=1, help="retries of a failed run (default 1)")
    p.add_argument("--aggregate", metavar="DIR", help="only aggregate DIR's runs into DIR/summary.csv")
    p.add_argument("--include-unfinished", action="store_true",
                   help="aggregate also runs whose run.log does not say they finished (running or failed)")
    p.add_argument("--plot", action="store_true", help="also write the plot, table.csv and table.md")
    p.add_argument("--figure", help="the plot's path (default DIR/sweep_live_ratio.png)")
    p.add_argument("--table-steps", help="the table's two growth steps (default 50,100 as in the paper, "
                                         "else half the last and the last)")
    p.add_argument("--paper", help="the paper's Tables 7-8 CSV (default shared/reference/paper_growth_theta_sweep.csv)")
    p.add_argument("--title", help="the plot's title")
    g = p.add_argument_group("SLURM")
    g.add_argument("--slurm", action="store_true", help="write DIR/runs.txt and DIR/sweep.slurm instead of running")
    g.add_argument("--partition")
    g.add_argument("--account")
    g.add_argument("--cpus-per-task", type=int, default=1)
    g.add_argument("--ranks", type=int, default=1,
                   help="MPI processes per run (default 1): #SBATCH --ntasks, each run under mpirun "
                        "with --cpus-per-task threads a process")
    g.add_argument("--time", default="02:00:00", help="per task (default 02:00:00)")
    g.add_argument("--mem", default="2G", help="per task (default 2G)")
    g.add_argument("--job-name", default="coralsph-sweep")
    return p.parse_args(argv)


def post_process(sweep_dir: str, a, rows: list[dict] | None = None) -> None:
    if rows is None:
        rows = aggregate(sweep_dir, include_unfinished=a.include_unfinished)
    print(f"sweep: wrote {os.path.join(sweep_dir, 'summary.csv')} ({len(rows)} rows)")
    if not a.plot:
        return
    if not rows:
        raise SweepError("summary.csv is empty: nothing to plot")
    steps = None
    if a.table_steps:
        try:
            steps = [int(s) for s in a.table_steps.split(",") if s.strip()]
        except ValueError:
            raise SweepError(f"--table-steps: expected two integers, got '{a.table_steps}'") from None
    paper = a.paper if a.paper else default_paper_path()
    write_table(sweep_dir, rows, steps, paper)
    figure = a.figure or os.path.join(sweep_dir, "sweep_live_ratio.png")
    plot_summary(rows, figure, a.title)
    print(f"sweep: wrote {os.path.join(sweep_dir, 'table.csv')}, table.md and {figure}")


def main(argv=None) -> int:
    a = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        if a.aggregate:
            if a.case or a.theta or a.reserves or a.slurm:
                raise SweepError("--aggregate DIR takes no case, --theta, --reserves or --slurm")
            post_process(os.path.abspath(a.aggregate), a)
            return 0
        if not a.case or a.theta is None or a.reserves is None or not a.output:
            raise SweepError("expected CASE --theta LIST --reserves LIST --output DIR (or --aggregate DIR)")
        if not os.path.isfile(a.case):
            raise SweepError(f"case file {a.case} does not exist")
        if a.jobs < 1:
            raise SweepError("--jobs: expected an integer >= 1")
        if a.retries < 0:
            raise SweepError("--retries: expected an integer >= 0")
        if a.ranks < 1:
            raise SweepError("--ranks: expected an integer >= 1")
        if a.ranks > 1 and not a.slurm:
            raise SweepError("--ranks: with --slurm only (a local sweep runs its runs side by side, --jobs)")
        if a.jitter is not None and not (0 <= a.jitter <= 0.25):
            raise SweepError("--jitter: expected a fraction of dx in [0, 0.25]")
        for kv in a.set:
            key = kv.split("=", 1)[0].strip()
            if "=" not in kv or not key:
                raise SweepError(f"--set {kv}: expected KEY=VALUE")
            if key in SWEPT_KEYS:
                raise SweepError(f"--set {kv}: {key} is set by the sweep (use --theta, --reserves, --seeds, --jitter)")
        runs = cross_product(parse_list(a.theta, "--theta"), parse_list(a.reserves, "--reserves"), a.seeds)
        jitter = a.jitter if a.jitter is not None else (0.05 if a.seeds > 1 else None)
        threads = a.threads if a.threads is not None else (a.cpus_per_task if a.slurm else 1)
        if threads < 1:
            raise SweepError("--threads: expected an integer >= 1")
        binary = os.path.abspath(a.binary) if a.binary else find_binary()
        if not a.slurm and not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
            raise SweepError(f"coralsph binary {binary} not found or not executable (build it, or give --binary)")
        sweep_dir = os.path.abspath(a.output)
        os.makedirs(sweep_dir, exist_ok=True)
        case = snapshot_case(a.case, sweep_dir)
        commands = {}
        for run in runs:
            commands[run["index"]] = ([binary] + run_arguments(case, run, os.path.join(sweep_dir, run["name"]),
                                                               a.set, jitter)
                                      + ["--threads", str(threads), "--quiet"])
        with open(os.path.join(sweep_dir, "sweep.json"), "w") as f:
            json.dump({"case": case, "case_source": os.path.abspath(a.case), "binary": binary, "overrides": a.set, "jitter": jitter, "seeds": a.seeds,
                       "threads": threads,
                       "runs": [{"index": r["index"], "theta": format_value(r["theta"]),
                                 "initial_reserves": format_value(r["initial_reserves"]), "seed": r["seed"],
                                 "name": r["name"], "command": shlex.join(commands[r["index"]])} for r in runs]},
                      f, indent=1)
            f.write("\n")
        if a.slurm:
            runs_txt, script = write_slurm(runs, commands, sweep_dir, a)
            print(f"sweep: wrote {runs_txt} ({len(runs)} runs) and {script}\n"
                  f"  submit:    sbatch {shlex.quote(script)}\n"
                  f"  aggregate: $PYTHON {os.path.relpath(os.path.abspath(__file__))} --aggregate "
                  f"{shlex.quote(sweep_dir)} --plot")
            return 0
        print(f"sweep: {len(runs)} runs of {a.case} in {sweep_dir}, {a.jobs} at a time, {threads} thread(s) each; "
              f"binary {binary}", file=sys.stderr)
        failed = run_sweep(runs, commands, sweep_dir, a.jobs, a.retries)
        try:
            post_process(sweep_dir, a)
        except SweepError as e:
            print(f"sweep: {e}", file=sys.stderr)
            if not failed:
                return 1
        if failed:
            print(f"sweep: {len(failed)} of {len(runs)} run(s) FAILED:", file=sys.stderr)
            for r in failed:
                print(f"  {r['name']}: {r['reason']}", file=sys.stderr)
            return 1
        return 0
    except SweepError as e:
        print(f"sweep: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sweep: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
