#!/usr/bin/env python3
"""One coralsph run per point of a study (a resolution), skipped when done.

    finished(run_dir)                          run.log says the run finished
    run_once(binary, case, out, sets, threads, label)
                                               runs `binary case --output out --set ...`
                                               unless out already holds a finished run

For the resolution studies (scripts/duct_poiseuille.py, scripts/cylinder_3d.py).
"""

from __future__ import annotations

import os
import subprocess


def finished(run_dir: str) -> bool:
    """True when run_dir/run.log says the run finished."""
    log = os.path.join(run_dir, "run.log")
    if not os.path.exists(log):
        return False
    with open(log) as f:
        return "finished at t" in f.read()


def run_once(binary: str, case: str, out: str, sets: list[str], threads: int, label: str) -> str:
    """Runs the case into out (quiet, --overwrite) unless it finished there before; returns out."""
    if finished(out):
        return out
    cmd = [binary, case, "--output", out, "--overwrite", "--quiet", "--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    print(f"{label}:", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)
    return out
