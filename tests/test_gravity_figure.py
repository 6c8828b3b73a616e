#!/usr/bin/env python3
"""Tests of the break-down ('Nc') selection in scripts/plot_colony.py and of
scripts/gravity_figure.py.

    $PYTHON tests/test_gravity_figure.py [--binary PATH] [-v]

Synthetic snapshots (a few particles, written with h5py in the layout of
src/output/snapshots.cpp) test the selection rules without the solver. With the coralsph
binary (--binary, $CORALSPH_BINARY) the real tests run it on
tests/data/coral_tiny_collapse.yaml (break-down after growth step 3 of 6) and
on tests/data/coral_tiny.yaml (the same case without it) in a temporary
directory, a few seconds. Exit status 0 when every test passed (the last line
is "N passed, N failed"); without the binary, numpy, h5py or matplotlib the
run fails with one line saying what is missing.
"""

from __future__ import annotations

import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import unittest_main  # noqa: E402

unittest_main.require("h5py", "matplotlib", "numpy")
import h5py  # noqa: E402
import matplotlib  # noqa: E402,F401
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
SCRIPTS = os.path.join(REPO, "scripts")
sys.path.insert(0, SCRIPTS)
import plot_colony as pc  # noqa: E402

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
CASE_YAML = """name: synthetic
particles:
  spacing: 0.1
domain:
  min: [0.0, -0.3]
  max: [1.0, 1.0]
  periodic: [false, false]
"""

REAL_BINARY = None   # from --binary in main()
RUNS: dict[str, str] = {}   # 'with', 'without' -> run directories (setUpModule)
TMP = None


def script(name: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, os.path.join(SCRIPTS, name), *args],
                          capture_output=True, text=True, timeout=120)


def assert_png(test: unittest.TestCase, path: str, min_bytes: int = 10000) -> None:
    test.assertTrue(os.path.isfile(path), path)
    with open(path, "rb") as f:
        test.assertEqual(f.read(8), PNG_MAGIC, path)
    test.assertGreater(os.path.getsize(path), min_bytes, path)


def write_snapshot(path: str, growth_step: int, time: float, phase: str | None) -> None:
    """A tiny snapshot: a wall row, a fluid particle and two coral particles."""
    pos = np.array([[0.05, -0.05], [0.15, -0.05], [0.5, 0.5], [0.1, 0.05], [0.1, 0.15]])
    with h5py.File(path, "w") as f:
        f["position"] = pos
        f["velocity"] = np.zeros_like(pos)
        f["kind"] = np.array([1, 1, 0, 4, 3], dtype=np.uint8)
        f.attrs["growth_step"] = np.uint64(growth_step)
        f.attrs["time"] = time
        f.attrs["step"] = np.uint64(round(time * 100))
        f.attrs["spacing"] = 0.1
        f.attrs["case_yaml"] = np.bytes_(CASE_YAML)
        if phase is not None:
            f.attrs["phase"] = np.bytes_(phase)


def synthetic_run(directory: str, rows: list[tuple[int, str | None]]) -> list[str]:
    """Snapshots snapshot_000000.h5 ... with the given (growth_step, phase); returns the paths."""
    os.makedirs(os.path.join(directory, "snapshots"))
    paths = []
    for i, (k, phase) in enumerate(rows):
        p = os.path.join(directory, "snapshots", f"snapshot_{i:06d}.h5")
        write_snapshot(p, k, 0.5 * i, phase)
        paths.append(p)
    return paths


class TestSelectionRules(unittest.TestCase):
    """'k' and 'Nc' on synthetic snapshot sequences."""

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="gravity_sel_")
        self.addCleanup(shutil.rmtree, self.dir, ignore_errors=True)

    def pick(self, steps):
        return [s["path"] for s in pc.colony_snapshots(self.dir, steps)]

    def test_plain_step_is_the_flow_snapshot_nc_the_last_collapse_one(self):
        # growth step 1, then a break-down (two collapse snapshots, the second
        # written when it settled), a periodic flow snapshot, growth step 2.
        p = synthetic_run(self.dir, [(0, "flow"), (1, "flow"), (1, "collapse"), (1, "collapse"),
                                     (1, "flow"), (2, "flow")])
        self.assertEqual(self.pick("1"), [p[1]])
        self.assertEqual(self.pick("1c"), [p[3]])
        self.assertEqual(self.pick("0,1,1c,last"), [p[0], p[1], p[3], p[5]])
        self.assertEqual(self.pick([1, pc.StepPick(1, True), "2"]), [p[1], p[3], p[5]])

    def test_plain_step_never_picks_a_collapse_snapshot(self):
        # Even where a collapse snapshot comes first in file order.
        p = synthetic_run(self.dir, [(0, "flow"), (1, "collapse"), (1, "flow"), (2, "flow")])
        self.assertEqual(self.pick("1"), [p[2]])
        self.assertEqual(self.pick("1c"), [p[1]])

    def test_snapshots_without_phase_attribute_are_flow(self):
        p = synthetic_run(self.dir, [(0, None), (1, None), (2, None)])
        self.assertEqual(self.pick("1,last"), [p[1], p[2]])
        with self.assertRaisesRegex(pc.ColonyPlotError, r"no break-down after growth step 1\b"):
            self.pick("1c")

    def test_panel_titles(self):
        p = synthetic_run(self.dir, [(0, "flow"), (3, "flow"), (3, "collapse")])
        before, after = pc.colony_snapshots(self.dir, "3,3c")
        self.assertTrue(pc.panel_title(before).startswith("growth step 3: live/total = 1/2"))
        self.assertTrue(pc.panel_title(after).startswith(
            "after the break-down (growth step 3): live/total = 1/2 = 0.50"), pc.panel_title(after))
        self.assertEqual(after["path"], p[2])

    def test_bad_items(self):
        synthetic_run(self.dir, [(0, "flow"), (1, "flow"), (1, "collapse")])
        with self.assertRaisesRegex(pc.ColonyPlotError, r"--steps 0c: .*after growth step 0 .*followed growth step\(s\) 1\)"):
            self.pick("0c")
        with self.assertRaisesRegex(pc.ColonyPlotError, "'1d' is not a growth step"):
            self.pick("1d")
        with self.assertRaisesRegex(pc.ColonyPlotError, r"growth step\(s\) 5 not in this run"):
            self.pick("5")


class TestBreakdownCheck(unittest.TestCase):
    """scripts/breakdown_check.py on synthetic snapshots of known values."""

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="breakdown_check_")
        self.addCleanup(shutil.rmtree, self.dir, ignore_errors=True)

    def write(self, rows):
        """Snapshots of (phase, fluid heights, fluid densities, coral pressures); fluid.density 1000."""
        os.makedirs(os.path.join(self.dir, "snapshots"))
        for i, (phase, heights, densities, pressures) in enumerate(rows):
            n_f, n_c = len(heights), len(pressures)
            pos = np.array([[0.1 * k, h] for k, h in enumerate(heights)] + [[0.5, 0.05]] * n_c)
            with h5py.File(os.path.join(self.dir, "snapshots", f"snapshot_{i:06d}.h5"), "w") as f:
                f["position"] = pos
                f["velocity"] = np.zeros_like(pos)
                f["kind"] = np.array([0] * n_f + [4] * n_c, dtype=np.uint8)
                f["density"] = np.array(list(densities) + [1000.0] * n_c)
                f["pressure"] = np.array([0.0] * n_f + list(pressures))
                f["id"] = np.arange(n_f + n_c, dtype=np.uint64)
                f.attrs["growth_step"] = np.uint64(1)
                f.attrs["time"] = float(i)
                f.attrs["phase"] = np.bytes_(phase)
                f.attrs["case_yaml"] = np.bytes_(CASE_YAML + "fluid:\n  density: 1000.0\n")

    def test_from_the_first_break_down_snapshot_on(self):
        # Before the break-down: water below the face and dense water, not counted.
        self.write([("flow", [-0.5, 0.05], [1500.0, 1000.0], [1.0]),
                    ("collapse", [0.05, -0.003], [1000.0, 1050.0], [9.0, -9.0]),
                    ("collapse", [-0.001, -0.002], [1000.0, 1000.0], [-5.0, 7.0]),
                    ("flow", [0.05, -0.004], [1100.0, 1000.0], [100.0, 100.0])])
        p = script("breakdown_check.py", self.dir)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout.strip(), f"{self.dir}: fluid below the seabed face 2, the deepest 4.0 mm; "
                                           "densest water +10.0 %; coral pressure when settled -5 to 7 Pa")

    def test_a_run_without_a_break_down_is_refused(self):
        self.write([("flow", [0.05], [1000.0], [0.0])])
        p = script("breakdown_check.py", self.dir)
        self.assertEqual(p.returncode, 1)
        self.assertIn("no break-down snapshot (phase = collapse)", p.stderr)


def setUpModule():
    global TMP
    binary = REAL_BINARY
    TMP = tempfile.mkdtemp(prefix="gravity_fig_")
    for name, case in (("with", "coral_tiny_collapse.yaml"), ("without", "coral_tiny.yaml")):
        out = os.path.join(TMP, name)
        p = subprocess.run([binary, os.path.join(HERE, "data", case), "--output", out,
                            "--threads", "1", "--quiet"], capture_output=True, text=True,
                           timeout=300)
        if p.returncode != 0:
            raise RuntimeError(f"coralsph {case} failed ({p.returncode}): {p.stderr.strip()}")
        RUNS[name] = out


def tearDownModule():
    if TMP:
        shutil.rmtree(TMP, ignore_errors=True)


def snapshot_attrs(run_dir: str) -> list[tuple[str, int, str, float]]:
    """(path, growth_step, phase, time) of each snapshot, read here without plot_colony."""
    rows = []
    for p in sorted(glob.glob(os.path.join(run_dir, "snapshots", "snapshot_*.h5"))):
        with h5py.File(p, "r") as f:
            phase = f.attrs["phase"]
            rows.append((p, int(f.attrs["growth_step"]),
                         phase.decode() if isinstance(phase, bytes) else str(phase),
                         float(f.attrs["time"])))
    return rows


class TestRealRun(unittest.TestCase):
    """On the tiny case with a break-down after growth step 3 of 6."""

    def setUp(self):
        self.run_dir = RUNS["with"]
        self.out = tempfile.mkdtemp(prefix="gravity_out_", dir=TMP)

    def test_nc_is_the_last_collapse_snapshot_written_when_it_settled(self):
        rows = snapshot_attrs(self.run_dir)
        collapse = [r for r in rows if r[2] == "collapse"]
        self.assertTrue(collapse, "the run wrote no phase = collapse snapshot")
        self.assertEqual({r[1] for r in collapse}, {3})
        (snap,) = pc.colony_snapshots(self.run_dir, "3c")
        self.assertEqual(snap["path"], collapse[-1][0])
        self.assertEqual(snap["attrs"]["phase"], "collapse")
        self.assertEqual(int(snap["attrs"]["growth_step"]), 3)
        with open(os.path.join(self.run_dir, "run.log")) as f:
            m = re.search(r"break-down after growth step 3 ended after \d+ steps at t = (\S+) s",
                          f.read())
        self.assertIsNotNone(m, "run.log has no 'break-down ... ended' line")
        self.assertAlmostEqual(float(snap["attrs"]["time"]), float(m.group(1)), delta=1e-4)
        self.assertIn("after the break-down (growth step 3): live/total = ",
                      pc.panel_title(snap))

    def test_plain_step_is_the_flow_snapshot_after_the_growth_step(self):
        (snap,) = pc.colony_snapshots(self.run_dir, [3])
        self.assertEqual(snap["attrs"]["phase"], "flow")
        self.assertEqual(int(snap["attrs"]["growth_step"]), 3)
        with open(os.path.join(self.run_dir, "growth.csv")) as f:
            t3 = [float(line.split(",")[1]) for line in f if line.startswith("3,")][0]
        self.assertAlmostEqual(float(snap["attrs"]["time"]), t3, delta=1e-5 * t3)
        first_collapse = min(r[3] for r in snapshot_attrs(self.run_dir) if r[2] == "collapse")
        self.assertLess(float(snap["attrs"]["time"]), first_collapse)

    def test_coralsph_io_matches_what_coralsph_writes(self):
        import coralsph_io as cio

        with open(os.path.join(self.run_dir, "growth.csv")) as f:
            self.assertEqual(tuple(f.readline().strip().split(",")), cio.GROWTH_COLUMNS)
        growth = cio.read_growth_csv(self.run_dir, cio.GROWTH_COLUMNS)
        self.assertEqual(growth["growth_step"], [float(k) for k in range(1, 7)])
        paths = cio.list_snapshots(self.run_dir)
        self.assertEqual([p for p, _, _ in pc.snapshot_table(self.run_dir)], paths)
        self.assertEqual([r[0] for r in snapshot_attrs(self.run_dir)], paths)
        snap = cio.read_snapshot(paths[-1])
        with h5py.File(paths[-1], "r") as f:
            self.assertEqual(set(snap) - {"attrs", "path"}, set(f.keys()))
            self.assertEqual(set(snap["attrs"]), set(f.attrs.keys()))
        n = len(snap["id"])
        np.testing.assert_array_equal(snap["id"], np.arange(n))
        for name in cio.VECTOR_DATASETS:
            self.assertEqual(snap[name].shape, (n, cio.DIMENSION))
        self.assertLessEqual(set(np.unique(snap["kind"]).tolist()), set(cio.KIND_NAMES))
        # The kinds decode: fluid and coral in the last snapshot, live coral in
        # the first (whether any of it is still alive at the end depends on
        # the build's round-off: growth amplifies it).
        coral = (snap["kind"] == cio.LIVE_CORAL) | (snap["kind"] == cio.DEAD_CORAL)
        self.assertTrue(coral.any() and (snap["kind"] == cio.FLUID).any())
        self.assertTrue((cio.read_snapshot(paths[0])["kind"] == cio.LIVE_CORAL).any())
        self.assertTrue(np.isnan(snap["local_speed"][~coral]).all())
        self.assertEqual(cio.case_name(snap["attrs"]["case_yaml"]), "coral_tiny_collapse")

    def test_plot_colony_with_nc(self):
        png = os.path.join(self.out, "colony.png")
        p = script("plot_colony.py", self.run_dir, "--steps", "3,3c,last", "--output", png)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout.strip(), png)
        assert_png(self, png)

    def test_nc_without_a_break_down_is_an_error(self):
        png = os.path.join(self.out, "never.png")
        p = script("plot_colony.py", self.run_dir, "--steps", "2c", "--output", png)
        self.assertNotEqual(p.returncode, 0)
        self.assertRegex(p.stderr, r"^plot_colony\.py: error: --steps 2c: the run had no "
                                   r"break-down after growth step 2 .*growth step\(s\) 3\)\n$")
        self.assertFalse(os.path.exists(png))
        p = script("gravity_figure.py", self.run_dir, "--step", "2", "--output", png)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("no break-down after growth step 2", p.stderr)
        self.assertFalse(os.path.exists(png))
        p = script("gravity_figure.py", RUNS["without"], "--output", png)
        self.assertNotEqual(p.returncode, 0)
        self.assertRegex(p.stderr, r"error: .*has no break-down \(no snapshot with phase = collapse\)")

    def test_gravity_figures_are_written(self):
        png = os.path.join(self.out, "gravity.png")
        curves = os.path.join(self.out, "sub", "gravity_growth.png")
        p = script("gravity_figure.py", self.run_dir, "--without", RUNS["without"],
                   "--output", png, "--curves-output", curves, "--dpi", "60")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout.split(), [png, curves])
        assert_png(self, png)
        assert_png(self, curves)


if __name__ == "__main__":
    sys.exit(unittest_main.main(sys.modules[__name__]))
