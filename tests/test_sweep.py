#!/usr/bin/env python3
"""Tests of scripts/sweep.py, without the C++ binary except for one
optional end-to-end test.

    $PYTHON tests/test_sweep.py [--binary PATH] [-v]

A fake coralsph (a small Python script written into a temporary directory and
passed with --binary) stands in for the solver: it writes a growth.csv whose
values follow from theta and the seed, a run.log ending with "finished at",
and counts its invocations; environment variables make it fail.
The end-to-end test runs the real binary (--binary, $CORALSPH_BINARY) on
tests/data/coral_tiny.yaml (two runs, a few seconds); the plot test needs
matplotlib. Exit status 0 when every test passed; the last line is "N passed,
N failed"; without the binary or matplotlib the run fails with one line saying
what is missing.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
SCRIPT = os.path.join(REPO, "scripts", "sweep.py")
DATA = os.path.join(HERE, "data", "sweep")
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(REPO, "scripts"))
import unittest_main  # noqa: E402

unittest_main.require("matplotlib")
import sweep  # noqa: E402

REAL_BINARY = None  # set from --binary in __main__

FAKE = r'''#!PYTHON
# Fake coralsph for tests/test_sweep.py: CASE --output DIR --set K=V ... --threads N --quiet
import os, sys
args = sys.argv[1:]
out, sets = None, {}
i = 1
while i < len(args):
    if args[i] == "--output": out = args[i + 1]; i += 2
    elif args[i] == "--set": k, v = args[i + 1].split("=", 1); sets[k] = v; i += 2
    elif args[i] == "--threads": i += 2
    else: i += 1
name = os.path.basename(out)
counter = os.environ.get("FAKE_COUNTER")
if counter:
    with open(counter, "a") as f: f.write(name + "\n")
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, "args.txt"), "w") as f: f.write("\n".join(sys.argv[1:]) + "\n")
def fail(msg):
    with open(os.path.join(out, "run.log"), "w") as f: f.write("[t] starting\n[t] error: " + msg + "\n")
    print("Error: " + msg, file=sys.stderr); sys.exit(1)
always = os.environ.get("FAKE_FAIL_ALWAYS", "")
if always and name in always.split(","): fail("always failing " + name)
once = os.environ.get("FAKE_FAIL_ONCE", "")
if once and name in once.split(","):
    marker = os.path.join(out, "..", ".failed_once_" + name)
    if not os.path.exists(marker):
        open(marker, "w").close(); fail("failing once " + name)
theta = float(sets["growth.theta"]); seed = int(sets["particles.seed"])
steps = int(sets.get("growth.steps", "4"))
with open(os.path.join(out, "growth.csv"), "w") as f:
    f.write("growth_step,time,coral,live,dead,live_ratio,mean_reserves_live,relative_reserves,colony_height,colony_width,flow_steps,forced\n")
    for s in range(1, steps + 1):
        lr = 0.5 + 0.1 * theta + 0.01 * seed - 0.02 * s
        f.write(f"{s},{s*0.5},10,5,5,{lr},1.0,{1 + theta + 0.1*seed},0.2,0.1,100,0\n")
with open(os.path.join(out, "run.log"), "w") as f:
    f.write("[t] growth step 1\n[t] finished at t = 1 s after 10 steps\n")
'''


def write_fake(directory: str) -> str:
    path = os.path.join(directory, "fake_coralsph")
    with open(path, "w") as f:
        f.write(FAKE.replace("PYTHON", sys.executable, 1))
    os.chmod(path, 0o755)
    return path


def write_case(directory: str) -> str:
    path = os.path.join(directory, "case.yaml")
    with open(path, "w") as f:
        f.write("name: fake\n")
    return path


def run_script(args, env_extra=None, cwd=None):
    env = dict(os.environ)
    env.pop("FAKE_FAIL_ALWAYS", None)
    env.pop("FAKE_FAIL_ONCE", None)
    env.update(env_extra or {})
    return subprocess.run([sys.executable, SCRIPT] + args, capture_output=True, text=True, env=env,
                          cwd=cwd or REPO, timeout=300)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(ln for ln in f if not ln.startswith("#")))


def write_growth(path, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("growth_step,time,coral,live,dead,live_ratio,mean_reserves_live,relative_reserves,"
                "colony_height,colony_width,flow_steps,forced\n")
        for step, lr, rr in rows:
            f.write(f"{step},{step},10,5,5,{lr},1,{rr},0.1,0.1,100,0\n")


class TestNaming(unittest.TestCase):
    def test_cross_product_order_and_count(self):
        runs = sweep.cross_product([0, 0.1, 0.3], [3.1, math.inf], 2)
        self.assertEqual(len(runs), 12)
        self.assertEqual([r["index"] for r in runs], list(range(12)))
        self.assertEqual([r["name"] for r in runs[:5]], ["0_3.1_0", "0_3.1_1", "0_inf_0", "0_inf_1", "0.1_3.1_0"])
        self.assertEqual(runs[-1]["name"], "0.3_inf_1")
        self.assertEqual(len({r["name"] for r in runs}), 12)
        self.assertEqual({(r["theta"], r["initial_reserves"], r["seed"]) for r in runs},
                         {(t, e, s) for t in (0, 0.1, 0.3) for e in (3.1, math.inf) for s in (0, 1)})

    def test_value_formatting(self):
        self.assertEqual(sweep.parse_list("0, 0.1,0.30,1", "--theta"), [0.0, 0.1, 0.3, 1.0])
        self.assertEqual([sweep.format_value(v) for v in (0.0, 0.1, 0.3, 1.0, 3.1, 1e-5, math.inf)],
                         ["0", "0.1", "0.3", "1", "3.1", "1e-05", "inf"])
        for text in ("inf", ".inf", "Inf", "infinity"):
            self.assertEqual(sweep.parse_number(text), math.inf)
        self.assertEqual(sweep.yaml_value(math.inf), ".inf")
        self.assertEqual(sweep.run_name(0.3, 3.1, 2), "0.3_3.1_2")
        self.assertEqual(sweep.run_name(0.0, math.inf, 0), "0_inf_0")

    def test_bad_values(self):
        with self.assertRaises(sweep.SweepError):
            sweep.parse_list("0,abc", "--theta")
        with self.assertRaises(sweep.SweepError):
            sweep.parse_list("", "--theta")
        with self.assertRaises(sweep.SweepError):
            sweep.cross_product([0.1, 0.10], [3.1], 1)  # the same directory twice
        with self.assertRaises(sweep.SweepError):
            sweep.cross_product([0.1], [3.1], 0)

    def test_run_arguments(self):
        run = sweep.cross_product([0.3], [math.inf], 3)[2]
        args = sweep.run_arguments("c.yaml", run, "D/0.3_inf_2", ["growth.steps=5"], 0.05)
        self.assertEqual(args, ["c.yaml", "--output", "D/0.3_inf_2", "--set", "growth.steps=5",
                                "--set", "growth.theta=0.3", "--set", "growth.initial_reserves=.inf",
                                "--set", "particles.seed=2", "--set", "particles.jitter=0.05"])
        self.assertFalse(any("jitter" in a for a in sweep.run_arguments("c.yaml", run, "D", [], None)))

    def test_run_finished(self):
        with tempfile.TemporaryDirectory() as d:
            self.assertFalse(sweep.run_finished(d))
            with open(os.path.join(d, "run.log"), "w") as f:
                f.write("[x] growth step 3\n[x] finished at t = 2 s after 10 steps\n\n")
            self.assertTrue(sweep.run_finished(d))
            with open(os.path.join(d, "run.log"), "w") as f:
                f.write("[x] finished at t = 1\n[x] reached time.end before the last growth step, at t = 3\n")
            self.assertFalse(sweep.run_finished(d))


class TestAggregation(unittest.TestCase):
    def test_mean_std_by_hand(self):
        with tempfile.TemporaryDirectory() as d:
            # theta 0.5, ER0 3.1, three seeds. Step 1: live ratio 0.2, 0.4, 0.6 -> mean 0.4,
            # std sqrt(((-.2)^2 + 0 + .2^2) / 2) = 0.2; reserves 1, 2, 4 -> mean 7/3,
            # std sqrt(((1-7/3)^2 + (2-7/3)^2 + (4-7/3)^2)/2) = sqrt(7/3).
            # Step 2: seed 1 has no live coral (relative reserves nan): reserves mean of 3 and 5
            # = 4, std sqrt(2); live ratio 0.1, 0, 0.5 -> mean 0.2, std sqrt((.01+.04+.09)/2).
            # Step 3: only seed 0 reached it -> std 0, runs 1.
            # Step 4: seed 0 has no coral at all (live ratio nan) -> runs 1 (seed 2).
            write_growth(os.path.join(d, "0.5_3.1_0", "growth.csv"),
                         [(1, 0.2, 1), (2, 0.1, 3), (3, 0.3, 2.5), (4, "nan", "nan")])
            write_growth(os.path.join(d, "0.5_3.1_1", "growth.csv"), [(1, 0.4, 2), (2, 0.0, "nan")])
            write_growth(os.path.join(d, "0.5_3.1_2", "growth.csv"), [(1, 0.6, 4), (2, 0.5, 5), (4, 0.25, 1.5)])
            # a second group, one seed: std 0
            write_growth(os.path.join(d, "0_inf_0", "growth.csv"), [(1, 0.9, 1), (2, 0.8, 1)])
            rows = sweep.aggregate(d, out=io.StringIO())
            got = {(r["theta"], r["initial_reserves"], r["growth_step"]): r for r in read_csv(
                os.path.join(d, "summary.csv"))}
            with open(os.path.join(d, "summary.csv")) as f:
                self.assertEqual(f.readline().strip(), ",".join(sweep.SUMMARY_COLUMNS))
            self.assertEqual(len(rows), 6)
            r = got[("0.5", "3.1", "1")]
            self.assertAlmostEqual(float(r["live_ratio_mean"]), 0.4, places=12)
            self.assertAlmostEqual(float(r["live_ratio_std"]), 0.2, places=12)
            self.assertAlmostEqual(float(r["relative_reserves_mean"]), 7 / 3, places=12)
            self.assertAlmostEqual(float(r["relative_reserves_std"]), math.sqrt(7 / 3), places=12)
            self.assertEqual(r["runs"], "3")
            r = got[("0.5", "3.1", "2")]
            self.assertAlmostEqual(float(r["live_ratio_mean"]), 0.2, places=12)
            self.assertAlmostEqual(float(r["live_ratio_std"]), math.sqrt(0.07), places=12)
            self.assertAlmostEqual(float(r["relative_reserves_mean"]), 4.0, places=12)
            self.assertAlmostEqual(float(r["relative_reserves_std"]), math.sqrt(2), places=12)
            self.assertEqual(r["runs"], "3")
            r = got[("0.5", "3.1", "3")]
            self.assertEqual((float(r["live_ratio_mean"]), float(r["live_ratio_std"]), r["runs"]), (0.3, 0.0, "1"))
            r = got[("0.5", "3.1", "4")]
            self.assertEqual((float(r["live_ratio_mean"]), float(r["live_ratio_std"]), r["runs"]), (0.25, 0.0, "1"))
            self.assertEqual(float(r["relative_reserves_mean"]), 1.5)
            r = got[("0", "inf", "2")]
            self.assertEqual((float(r["live_ratio_mean"]), float(r["live_ratio_std"]), r["runs"]), (0.8, 0.0, "1"))

    def test_all_nan_step(self):
        with tempfile.TemporaryDirectory() as d:
            write_growth(os.path.join(d, "0.1_3.1_0", "growth.csv"), [(1, "nan", "nan")])
            write_growth(os.path.join(d, "0.1_3.1_1", "growth.csv"), [(1, "nan", "nan")])
            sweep.aggregate(d, out=io.StringIO())
            r = read_csv(os.path.join(d, "summary.csv"))[0]
            self.assertEqual((r["live_ratio_mean"], r["live_ratio_std"], r["relative_reserves_mean"], r["runs"]),
                             ("nan", "nan", "nan", "0"))

    def test_aggregation_needs_only_the_standard_library(self):
        # coralsph_io's growth.csv reader must not import numpy or h5py.
        with tempfile.TemporaryDirectory() as d:
            write_growth(os.path.join(d, "0.1_3.1_0", "growth.csv"), [(2, 0.5, 1.5), (1, 0.75, "inf")])
            code = ("import sys; sys.modules['numpy'] = sys.modules['h5py'] = None; "
                    f"sys.path.insert(0, {os.path.join(REPO, 'scripts')!r}); import io, sweep; "
                    f"sweep.aggregate({d!r}, out=io.StringIO()); print(sorted(sweep.read_growth("
                    f"{os.path.join(d, '0.1_3.1_0', 'growth.csv')!r}).items()))")
            p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertEqual(p.stdout.strip(), "[(1, {'live_ratio': 0.75, 'relative_reserves': inf}), "
                                               "(2, {'live_ratio': 0.5, 'relative_reserves': 1.5})]")
            self.assertTrue(os.path.isfile(os.path.join(d, "summary.csv")))

    def test_malformed_growth_csv(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "growth.csv")
            for text, message in (("", "is empty"), ("growth_step,live_ratio\n1,0.5\n", "relative_reserves"),
                                  ("growth_step,live_ratio,relative_reserves\n1,0.5\n", ":2: 2 fields"),
                                  ("growth_step,live_ratio,relative_reserves\n1,x,1\n", "not a number")):
                with open(path, "w") as f:
                    f.write(text)
                with self.assertRaisesRegex(sweep.SweepError, message):
                    sweep.read_growth(path)

    def test_data_files_and_missing_run(self):
        # tests/data/sweep: two hand-made growth.csv of a real-looking run (copied), one run missing
        with tempfile.TemporaryDirectory() as d:
            shutil.copytree(DATA, os.path.join(d, "s"))
            d = os.path.join(d, "s")
            with open(os.path.join(d, "sweep.json"), "w") as f:
                json.dump({"runs": [{"index": i, "theta": "0.5", "initial_reserves": "3.1", "seed": i,
                                     "name": f"0.5_3.1_{i}"} for i in range(3)]}, f)
            # a fourth run still in progress (run.log without "finished at") is left out by default
            write_growth(os.path.join(d, "0.5_3.1_3", "growth.csv"), [(1, 0.0, 0.0), (2, 0.0, 0.0), (3, 0.0, 0.0)])
            with open(os.path.join(d, "0.5_3.1_3", "run.log"), "w") as f:
                f.write("[t] growth step 3\n")
            with open(os.path.join(d, "sweep.json"), "w") as f:
                json.dump({"runs": [{"index": i, "theta": "0.5", "initial_reserves": "3.1", "seed": i,
                                     "name": f"0.5_3.1_{i}"} for i in range(4)]}, f)
            note = io.StringIO()
            sweep.aggregate(d, out=note)
            self.assertIn("no growth.csv in 1 run(s), left out: 0.5_3.1_2", note.getvalue())
            self.assertIn("unfinished run(s)", note.getvalue())
            self.assertIn("0.5_3.1_3", note.getvalue())
            rows = {r["growth_step"]: r for r in read_csv(os.path.join(d, "summary.csv"))}
            self.assertEqual(sorted(rows, key=int), ["1", "2", "3"])
            # step 3: live ratio 0.5 and 0 (all dead) -> mean 0.25, std sqrt(2 * 0.25^2 / 1) = sqrt(0.125);
            # relative reserves 1.2 and nan (no live coral) -> 1.2, std 0
            self.assertAlmostEqual(float(rows["3"]["live_ratio_mean"]), 0.25, places=12)
            self.assertAlmostEqual(float(rows["3"]["live_ratio_std"]), math.sqrt(0.125), places=12)
            self.assertAlmostEqual(float(rows["3"]["relative_reserves_mean"]), 1.2, places=12)
            self.assertEqual(float(rows["3"]["relative_reserves_std"]), 0.0)
            self.assertEqual(rows["3"]["runs"], "2")
            # --include-unfinished: the fourth run counts: step 3 live ratio 0.5, 0, 0 -> mean 1/6
            sweep.aggregate(d, out=io.StringIO(), include_unfinished=True)
            rows = {r["growth_step"]: r for r in read_csv(os.path.join(d, "summary.csv"))}
            self.assertAlmostEqual(float(rows["3"]["live_ratio_mean"]), 0.5 / 3, places=12)
            self.assertEqual(rows["3"]["runs"], "3")


class FakeSweep(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="test_sweep_")
        self.fake = write_fake(self.tmp)
        self.case = write_case(self.tmp)
        self.out = os.path.join(self.tmp, "sw")
        self.counter = os.path.join(self.tmp, "calls.txt")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def calls(self):
        if not os.path.isfile(self.counter):
            return []
        with open(self.counter) as f:
            return f.read().split()

    def sweep(self, extra=(), env=None):
        return run_script([self.case, "--theta", "0,0.5", "--reserves", "3.1,inf", "--seeds", "2",
                           "--jobs", "3", "--output", self.out, "--binary", self.fake] + list(extra),
                          dict({"FAKE_COUNTER": self.counter}, **(env or {})))


class TestRunning(FakeSweep):
    def test_runs_and_summary(self):
        p = self.sweep(["--set", "growth.steps=3"])
        self.assertEqual(p.returncode, 0, p.stderr)
        names = sorted(self.calls())
        self.assertEqual(names, sorted(f"{t}_{e}_{s}" for t in ("0", "0.5") for e in ("3.1", "inf") for s in (0, 1)))
        with open(os.path.join(self.out, "0.5_inf_1", "args.txt")) as f:
            args = f.read().split("\n")
        for a in ("growth.theta=0.5", "growth.initial_reserves=.inf", "particles.seed=1",
                  "particles.jitter=0.05", "growth.steps=3", "--quiet"):
            self.assertIn(a, args)
        self.assertEqual(args[args.index("--threads") + 1], "1")
        rows = read_csv(os.path.join(self.out, "summary.csv"))
        self.assertEqual(len(rows), 4 * 3)  # (theta, ER0) groups x growth steps
        r = [r for r in rows if r["theta"] == "0.5" and r["initial_reserves"] == "inf" and r["growth_step"] == "2"][0]
        # seeds 0 and 1: live ratio 0.5 + 0.05 + 0.01 s - 0.04 -> 0.51 and 0.52
        self.assertAlmostEqual(float(r["live_ratio_mean"]), 0.515, places=12)
        self.assertAlmostEqual(float(r["live_ratio_std"]), math.sqrt(0.00005), places=12)
        self.assertEqual(r["runs"], "2")
        self.assertIn("done 8", p.stderr)  # plain progress lines (no TTY)
        self.assertIn("ETA", p.stderr)

    def test_resume_skips_finished_runs(self):
        p = self.sweep()
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(len(self.calls()), 8)
        p = self.sweep()
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(len(self.calls()), 8, "a finished run was run again")
        self.assertIn("skipped", p.stderr)
        # an unfinished run (its run.log lacks "finished at") is run again, only it
        with open(os.path.join(self.out, "0_inf_1", "run.log"), "w") as f:
            f.write("[t] growth step 1\n")
        shutil.rmtree(os.path.join(self.out, "0.5_3.1_0"))
        p = self.sweep()
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(sorted(self.calls()[8:]), ["0.5_3.1_0", "0_inf_1"])
        # a changed override reruns everything (the finished runs were made with another command)
        p = self.sweep(["--set", "growth.steps=2"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(len(self.calls()), 18)
        # so does an edited case file (the runs read a copy named by its hash)
        with open(self.case, "a") as f:
            f.write("# edited\n")
        p = self.sweep(["--set", "growth.steps=2"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(len(self.calls()), 26)
        copies = sorted(n for n in os.listdir(self.out) if n.startswith("case-") and n.endswith(".yaml"))
        self.assertEqual(len(copies), 2)
        with open(os.path.join(self.out, "0_3.1_0", "args.txt")) as f:
            used = f.read().split("\n")[0]
        with open(used) as f:
            self.assertIn("# edited", f.read())

    def test_failing_run_retried_once_and_reported(self):
        p = self.sweep(env={"FAKE_FAIL_ALWAYS": "0.5_3.1_1", "FAKE_FAIL_ONCE": "0_inf_0"})
        self.assertEqual(p.returncode, 1, p.stderr)
        calls = self.calls()
        self.assertEqual(calls.count("0.5_3.1_1"), 2, "a failing run should be tried twice (one retry)")
        self.assertEqual(calls.count("0_inf_0"), 2)
        self.assertEqual(len(calls), 10)
        self.assertIn("FAILED 0.5_3.1_1", p.stderr)
        self.assertIn("retrying", p.stderr)
        self.assertIn("1 of 8 run(s) FAILED", p.stderr)
        self.assertIn("always failing 0.5_3.1_1", p.stderr)
        self.assertTrue(os.path.isfile(os.path.join(self.out, "0.5_3.1_1", "failed-1.log")))
        # the others went on and were aggregated; the failed one is left out
        self.assertTrue(sweep.run_finished(os.path.join(self.out, "0_inf_0")))
        rows = read_csv(os.path.join(self.out, "summary.csv"))
        r = [r for r in rows if r["theta"] == "0.5" and r["initial_reserves"] == "3.1"][0]
        self.assertEqual(r["runs"], "1")
        # --retries 0: no retry
        open(self.counter, "w").close()
        p = self.sweep(["--retries", "0"], env={"FAKE_FAIL_ALWAYS": "0.5_3.1_1"})
        self.assertEqual(p.returncode, 1)
        self.assertEqual(self.calls(), ["0.5_3.1_1"])

    def test_bad_arguments(self):
        p = self.sweep(["--set", "growth.theta=0.2"])
        self.assertEqual(p.returncode, 2)
        self.assertIn("set by the sweep", p.stderr)
        p = run_script([self.case, "--theta", "0", "--reserves", "3.1", "--output", self.out,
                        "--binary", os.path.join(self.tmp, "nope")])
        self.assertEqual(p.returncode, 2)
        self.assertIn("not found", p.stderr)
        p = run_script(["--aggregate", os.path.join(self.tmp, "nowhere")])
        self.assertEqual(p.returncode, 2)


class TestSlurmRanks(FakeSweep):
    def test_each_run_over_ranks(self):
        p = self.sweep(["--slurm", "--ranks", "4", "--cpus-per-task", "2"])
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(self.out, "sweep.slurm")) as f:
            script = f.read().splitlines()
        self.assertIn("#SBATCH --ntasks=4", script)
        self.assertIn("#SBATCH --cpus-per-task=2", script)
        self.assertTrue(any(ln.strip().startswith('eval "mpirun -np ${SLURM_NTASKS:-4} $CMD"') for ln in script))
        p = self.sweep(["--ranks", "0", "--slurm"])
        self.assertEqual(p.returncode, 2)
        self.assertIn("--ranks", p.stderr)


class TestSlurm(FakeSweep):
    def test_array_and_indexing(self):
        p = self.sweep(["--slurm", "--partition", "short", "--cpus-per-task", "4", "--time", "01:30:00",
                        "--mem", "3G", "--set", "growth.steps=2"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(self.calls(), [], "--slurm must not run anything")
        with open(os.path.join(self.out, "sweep.slurm")) as f:
            script = f.read()
        arrays = [ln for ln in script.splitlines() if ln.startswith("#SBATCH --array")]
        self.assertEqual(arrays, ["#SBATCH --array=0-7"])
        for want in ("#SBATCH --partition=short", "#SBATCH --cpus-per-task=4", "#SBATCH --time=01:30:00",
                     "#SBATCH --mem=3G"):
            self.assertIn(want, script.splitlines())
        with open(os.path.join(self.out, "runs.txt")) as f:
            lines = f.read().splitlines()
        self.assertEqual(len(lines), 8)
        expected = sweep.cross_product([0, 0.5], [3.1, math.inf], 2)
        for i, (line, run) in enumerate(zip(lines, expected)):
            index, run_dir, command = line.split("\t")
            self.assertEqual(int(index), i)
            self.assertEqual(run_dir, os.path.join(self.out, run["name"]))
            self.assertIn(f"--output {run_dir}", command)
            self.assertIn("--threads 4", command)
        # Execute the array script (the #SBATCH lines are comments to bash) as task ID: it must
        # run exactly the run of line ID, with that run's theta, ER0 and seed.
        for task in (0, 5, 7):
            run = expected[task]
            r = subprocess.run(["bash", os.path.join(self.out, "sweep.slurm")], capture_output=True, text=True,
                               env=dict(os.environ, SLURM_ARRAY_TASK_ID=str(task), FAKE_COUNTER=self.counter),
                               timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr + r.stdout)
            self.assertEqual(self.calls()[-1], run["name"])
            with open(os.path.join(self.out, run["name"], "args.txt")) as f:
                args = f.read().split("\n")
            self.assertIn(f"growth.theta={sweep.yaml_value(run['theta'])}", args)
            self.assertIn(f"growth.initial_reserves={sweep.yaml_value(run['initial_reserves'])}", args)
            self.assertIn(f"particles.seed={run['seed']}", args)
            self.assertTrue(sweep.run_finished(os.path.join(self.out, run["name"])))
        self.assertEqual(self.calls(), [expected[t]["name"] for t in (0, 5, 7)])
        # a finished task is skipped when it runs again; a task id past the end fails
        r = subprocess.run(["bash", os.path.join(self.out, "sweep.slurm")], capture_output=True, text=True,
                           env=dict(os.environ, SLURM_ARRAY_TASK_ID="5", FAKE_COUNTER=self.counter))
        self.assertEqual(r.returncode, 0)
        self.assertEqual(len(self.calls()), 3)
        r = subprocess.run(["bash", os.path.join(self.out, "sweep.slurm")], capture_output=True, text=True,
                           env=dict(os.environ, SLURM_ARRAY_TASK_ID="8", FAKE_COUNTER=self.counter))
        self.assertNotEqual(r.returncode, 0)
        # a failing task is retried once and fails
        r = subprocess.run(["bash", os.path.join(self.out, "sweep.slurm")], capture_output=True, text=True,
                           env=dict(os.environ, SLURM_ARRAY_TASK_ID="1", FAKE_COUNTER=self.counter,
                                    FAKE_FAIL_ALWAYS=expected[1]["name"]))
        self.assertEqual(r.returncode, 1)
        self.assertEqual(self.calls()[-2:], [expected[1]["name"]] * 2)
        # --aggregate on the three finished runs
        p = run_script(["--aggregate", self.out])
        self.assertEqual(p.returncode, 0, p.stderr)
        rows = read_csv(os.path.join(self.out, "summary.csv"))
        self.assertEqual(sorted({(r["theta"], r["initial_reserves"]) for r in rows}),
                         [("0", "3.1"), ("0.5", "3.1"), ("0.5", "inf")])


class TestTableAndPlot(unittest.TestCase):
    def make_sweep(self, d, steps):
        for theta in (0.0, 0.5):
            for seed in range(2):
                write_growth(os.path.join(d, f"{sweep.format_value(theta)}_3.1_{seed}", "growth.csv"),
                             [(s, 0.5 + 0.2 * theta - 0.002 * s + 0.01 * seed, 1 + theta) for s in range(1, steps + 1)])

    def test_table_at_paper_steps(self):
        with tempfile.TemporaryDirectory() as d:
            self.make_sweep(d, 100)
            rows = sweep.aggregate(d, out=io.StringIO())
            paper = os.path.join(d, "paper.csv")
            with open(paper, "w") as f:
                f.write("# comment\ntheta,live_percent_at_50,live_percent_at_50_spread,live_percent_at_100,"
                        "live_percent_at_100_spread,relative_reserves_at_100,relative_reserves_at_100_spread\n"
                        "0.0,15.1,0.14,9.8,0.11,0.91,0.04\n0.5,16.2,0.15,11.2,0.11,1.56,0.07\n")
            out = io.StringIO()
            table = sweep.write_table(d, rows, None, paper, out=out)
            self.assertEqual(len(table), 2)
            t = table[1]
            self.assertAlmostEqual(t["live_percent_at_50"], 100 * (0.6 - 0.1 + 0.005), places=9)
            self.assertAlmostEqual(t["live_percent_at_50_std"], 100 * math.sqrt(0.00005), places=9)
            self.assertAlmostEqual(t["relative_reserves_at_100"], 1.5, places=12)
            self.assertEqual(t["paper_live_percent_at_100"], 11.2)
            self.assertNotIn("Note", out.getvalue())
            csv_rows = read_csv(os.path.join(d, "table.csv"))
            self.assertEqual(csv_rows[0]["paper_live_percent_at_50"], "15.1")
            self.assertIn("live_percent_at_100_std", csv_rows[0])
            with open(os.path.join(d, "table.md")) as f:
                md = f.read()
            self.assertIn("| 0.5 | 3.1 | 2 | 50.5 ± 0.7 | 16.20 ± 0.15 |", md)

    def test_table_steps_option_and_fallback(self):
        with tempfile.TemporaryDirectory() as d:
            self.make_sweep(d, 40)
            rows = sweep.aggregate(d, out=io.StringIO())
            out = io.StringIO()
            table = sweep.write_table(d, rows, [20, 40], None, out=out)
            self.assertIn("live_percent_at_20", table[0])
            self.assertIn("live/total % at step 20 (paper: at 50)", out.getvalue())
            out = io.StringIO()
            table = sweep.write_table(d, rows, None, None, out=out)
            self.assertIn("relative_reserves_at_40", table[0])
            self.assertIn("fewer than the paper's 100", out.getvalue())
            with open(os.path.join(d, "table.csv")) as f:
                self.assertIn("NOTE", f.readline())
            with self.assertRaises(sweep.SweepError):
                sweep.write_table(d, rows, [20, 60], None, out=io.StringIO())

    def test_plot_cli(self):
        with tempfile.TemporaryDirectory() as d:
            self.make_sweep(d, 10)
            p = run_script(["--aggregate", d, "--plot", "--table-steps", "5,10"])
            self.assertEqual(p.returncode, 0, p.stderr)
            for name in ("summary.csv", "table.csv", "table.md", "sweep_live_ratio.png"):
                self.assertTrue(os.path.isfile(os.path.join(d, name)), name)
            self.assertIn("live/total % at step 5", p.stdout)


class TestStudyRuns(unittest.TestCase):
    """scripts/study_runs.py's run_once (the resolution studies): a finished
    run is kept, an interrupted one continues from its last snapshot, any
    other starts afresh."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        self.calls = os.path.join(self.tmp, "calls.txt")
        self.binary = os.path.join(self.tmp, "coralsph")
        with open(self.binary, "w") as f:  # records its arguments, then finishes the run
            f.write(f"#!{sys.executable}\nimport os, sys\n"
                    f"open({self.calls!r}, 'a').write(' '.join(sys.argv[1:]) + '\\n')\n"
                    "out = sys.argv[sys.argv.index('--output') + 1]\n"
                    "os.makedirs(out, exist_ok=True)\n"
                    "open(os.path.join(out, 'run.log'), 'a').write('finished at t = 1 s\\n')\n")
        os.chmod(self.binary, 0o755)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def arguments(self):
        with open(self.calls) as f:
            return f.read().splitlines()

    def test_fresh_interrupted_and_finished_runs(self):
        import study_runs
        fresh, cut = os.path.join(self.tmp, "fresh"), os.path.join(self.tmp, "cut")
        os.makedirs(os.path.join(cut, "snapshots"))
        open(os.path.join(cut, "snapshots", "snapshot_000003.h5"), "w").close()
        open(os.path.join(cut, "run.log"), "w").write("started\n")
        self.assertTrue(study_runs.interrupted(cut))
        self.assertFalse(study_runs.interrupted(fresh))
        for out in (fresh, cut):
            study_runs.run_once(self.binary, "case.yaml", out, ["particles.spacing=0.01"], 1, "test")
        first, second = self.arguments()
        self.assertIn("--overwrite", first.split())
        self.assertNotIn("--restart", first.split())
        self.assertIn("--restart latest", second)
        self.assertNotIn("--overwrite", second.split())
        self.assertIn("--set particles.spacing=0.01", second)
        study_runs.run_once(self.binary, "case.yaml", cut, [], 1, "test")  # finished now: not run again
        self.assertEqual(len(self.arguments()), 2)
        self.assertFalse(study_runs.interrupted(cut))


class TestRealBinary(unittest.TestCase):
    def test_tiny_case(self):
        binary = REAL_BINARY
        case = os.path.join(REPO, "tests", "data", "coral_tiny.yaml")
        with tempfile.TemporaryDirectory() as d:
            p = run_script([case, "--theta", "0.5",
                            "--reserves", "1.1", "--seeds", "2", "--jobs", "2", "--output", d,
                            "--binary", binary, "--set", "growth.steps=2"])
            self.assertEqual(p.returncode, 0, p.stderr)
            rows = read_csv(os.path.join(d, "summary.csv"))
            self.assertEqual([r["growth_step"] for r in rows], ["1", "2"])
            self.assertEqual({r["runs"] for r in rows}, {"2"})
            with open(os.path.join(d, "0.5_1.1_0", "growth.csv")) as f0, \
                    open(os.path.join(d, "0.5_1.1_1", "growth.csv")) as f1:
                self.assertNotEqual(f0.read(), f1.read(), "the seeds should differ (jitter)")


if __name__ == "__main__":
    sys.exit(unittest_main.main(sys.modules[__name__]))
