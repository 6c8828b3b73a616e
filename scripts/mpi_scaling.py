#!/usr/bin/env python3
"""Strong and weak scaling of one run over processes and threads on this machine.

    mpi_scaling.py [--binary build/coralsph] [--reps 3] [--case cases/cavity_re1000.yaml]
                   [--spacing 0.005] [--weak-spacing 0.00357] [--time 0.2]

Runs the case for --time seconds of simulated time as 1 process x 1 thread,
1 process x 2 threads and 2 processes x 1 thread (strong scaling: the same
particles), and 2 processes x 1 thread at spacing / sqrt(2) (weak scaling:
about twice the particles on twice the processes, --weak-spacing), --reps times each, interleaved,
and prints the median particle-steps/s of each (from run.log's end line),
the ratios and the halo's share of the particles (docs/parallel.md).
Needs coralsph built with MPI and mpirun on PATH.
"""
from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile

RATE = re.compile(r"\(([0-9.e+]+) particle-steps/s\)")
HALO = re.compile(r"halo ([0-9.]+) % of the particles")


def run(binary, case, spacing, time, processes, threads, out):
    command = [binary, case, "--output", out, "--overwrite", "--quiet", "--threads", str(threads),
               "--set", f"particles.spacing={spacing}", "--set", f"time.end={time}",
               "--set", f"output.every={time}"]
    if processes > 1:
        command = ["mpirun", "--oversubscribe", "-np", str(processes)] + command
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    subprocess.run(command, check=True, env=env)
    end = open(os.path.join(out, "run.log")).read().splitlines()[-1]
    halo = HALO.search(end)
    return float(RATE.search(end).group(1)), float(halo.group(1)) if halo else 0.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default="build/coralsph")
    parser.add_argument("--case", default="cases/cavity_re1000.yaml")
    parser.add_argument("--spacing", type=float, default=0.005)
    parser.add_argument("--time", type=float, default=0.2)
    parser.add_argument("--weak-spacing", type=float, default=1.0 / 280.0,
                        help="the spacing of about twice the particles (a lattice that fits the cavity's 1 m)")
    parser.add_argument("--reps", type=int, default=3)
    a = parser.parse_args()
    configs = [("1 process x 1 thread", 1, 1, a.spacing), ("1 process x 2 threads", 1, 2, a.spacing),
               ("2 processes x 1 thread", 2, 1, a.spacing),
               ("2 processes x 1 thread, 2x particles", 2, 1, a.weak_spacing),
               ("1 process x 1 thread, 2x particles", 1, 1, a.weak_spacing)]
    rates = {c[0]: [] for c in configs}
    halo = {}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(a.reps):
            for name, processes, threads, spacing in configs:
                r, h = run(a.binary, a.case, spacing, a.time, processes, threads, os.path.join(tmp, "run"))
                rates[name].append(r)
                halo[name] = h
    median = {k: statistics.median(v) for k, v in rates.items()}
    print("| run | particle-steps/s (median of %d) | halo | all |" % a.reps)
    print("|---|---|---|---|")
    for name, *_ in configs:
        print(f"| {name} | {median[name] / 1e6:.2f} M | {halo[name]:.1f} % | "
              + ", ".join(f"{r / 1e6:.2f}" for r in rates[name]) + " |")
    base = median["1 process x 1 thread"]
    print(f"strong: 2 threads / 1 = {median['1 process x 2 threads'] / base:.3f}, "
          f"2 processes / 1 = {median['2 processes x 1 thread'] / base:.3f}, "
          f"2 processes / 2 threads = {median['2 processes x 1 thread'] / median['1 process x 2 threads']:.3f}")
    print(f"weak: 2 processes at 2x particles / 1 process at 1x = "
          f"{median['2 processes x 1 thread, 2x particles'] / base:.3f} (ideal 2); "
          f"against 1 process at 2x particles: "
          f"{median['2 processes x 1 thread, 2x particles'] / median['1 process x 1 thread, 2x particles']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
