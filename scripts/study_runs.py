#!/usr/bin/env python3
"""One coralsph run per point of a study (a resolution), skipped when done.

    finished(run_dir)                          run.log says the run finished
    interrupted(run_dir)                       snapshots of a run that has not finished
    run_once(binary, case, out, sets, threads, label)
                                               runs `binary case --output out --set ...`
                                               unless out already holds a finished run;
                                               continues an interrupted one (--restart latest)
    write_study(output, name, table_lines, rows)
                                               writes output/name.md (the table) and
                                               output/name.csv (the rows), prints the table

For the resolution studies (scripts/duct_poiseuille.py, scripts/cylinder_3d.py).
"""

from __future__ import annotations

import csv
import os
import subprocess


def finished(run_dir: str) -> bool:
    """True when run_dir/run.log says the run finished."""
    log = os.path.join(run_dir, "run.log")
    if not os.path.exists(log):
        return False
    with open(log) as f:
        return "finished at t" in f.read()


def interrupted(run_dir: str) -> bool:
    """True when run_dir holds snapshots of a run that has not finished (it can continue)."""
    snapshots = os.path.join(run_dir, "snapshots")
    return (not finished(run_dir) and os.path.isdir(snapshots)
            and any(n.endswith(".h5") for n in os.listdir(snapshots)))


def run_once(binary: str, case: str, out: str, sets: list[str], threads: int, label: str) -> str:
    """Runs the case into out (quiet) unless it finished there before: an
    interrupted run continues from its last snapshot (--restart latest, the
    same sets), any other starts afresh (--overwrite). Returns out."""
    if finished(out):
        return out
    start = ["--restart", "latest"] if interrupted(out) else ["--overwrite"]
    cmd = [binary, case, "--output", out, *start, "--quiet", "--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    print(f"{label}:", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)
    return out


def write_study(output: str, name: str, table_lines: list[str], rows: list[dict]) -> None:
    """The study's Markdown table to output/name.md, its rows to output/name.csv, the table to stdout."""
    table = "\n".join(table_lines) + "\n"
    with open(os.path.join(output, f"{name}.md"), "w") as f:
        f.write(table)
    with open(os.path.join(output, f"{name}.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(table, end="")
