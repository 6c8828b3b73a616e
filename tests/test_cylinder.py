#!/usr/bin/env python3
"""Tests of scripts/cylinder.py (the Schaefer-Turek 2D-1 quantities, and
3D-1Z's of a 3D run) on synthetic run directories: forces.csv rows and one snapshot written with h5py
in the layout of src/output/snapshots.cpp, with fields whose answers are known; and, with
the coralsph binary (--binary), the coarse regression run of
cases/cylinder_re20.yaml at D/dx = 10 (about a minute on one core).

    $PYTHON tests/test_cylinder.py [--binary PATH] [-v]

Exit status 0 when every test passed; without the binary, numpy, scipy, h5py
or matplotlib the run fails with one line saying what is missing.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import unittest_main  # noqa: E402

unittest_main.require("h5py", "matplotlib", "numpy", "scipy")
import h5py  # noqa: E402
import numpy as np  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "scripts"))
import cylinder  # noqa: E402

REAL_BINARY = None   # from --binary
DX, H = 0.005, 0.0065
L_A = 0.085        # m, the recirculation length of the synthetic wake
DP = 0.1           # Pa, the synthetic front-back pressure difference


def write_run(directory: str) -> None:
    """forces.csv (a transient, then c_D = 5.58 + noise and c_L = 0.0107) and one snapshot."""
    os.makedirs(os.path.join(directory, "snapshots"))
    t = np.arange(0.0, 5.0, 0.01)
    period = 0.05  # the noise: whole periods in the last second, mean zero
    c_d = np.where(t < 3.0, 20.0, 5.58 + 0.5 * np.sin(2 * np.pi * t / period))
    c_l = np.where(t < 3.0, 1.0, 0.0107 + 0.01 * np.cos(2 * np.pi * t / period))
    with open(os.path.join(directory, "forces.csv"), "w") as f:
        f.write("time,body,Fx,Fy,Fx_pressure,Fy_pressure,Fx_viscous,Fy_viscous,c_D,c_L\n")
        for k in range(len(t)):
            f.write(f"{t[k]!r},cylinder,0,0,0,0,0,0,{c_d[k]!r},{c_l[k]!r}\n")
            f.write(f"{t[k]!r},other,0,0,0,0,0,0,99,99\n")
    # Fluid on the lattice around the cylinder; u_x < 0 behind it on
    # 0.25 < x < 0.25 + L_A.
    xs = np.arange(DX / 2, 0.8, DX)
    ys = np.arange(DX / 2, 0.41, DX)
    gx, gy = np.meshgrid(xs, ys)
    pos = np.column_stack([gx.ravel(), gy.ravel()])
    outside = np.linalg.norm(pos - cylinder.CENTRE, axis=1) >= 0.05
    body = pos[~outside]
    pos = pos[outside]
    u = (pos[:, 0] - 0.25) * (pos[:, 0] - 0.25 - L_A) + 0.01 * (pos[:, 1] - 0.2) ** 2
    vel = np.column_stack([u, np.zeros(len(pos))])
    # A pressure falling linearly along x (a one-sided kernel average would be
    # biased at the surface points) plus a part symmetric about the cylinder.
    p = 1.0 - DP / 0.1 * (pos[:, 0] - 0.15) + 0.3 * np.linalg.norm(pos - cylinder.CENTRE, axis=1) ** 2
    n = len(pos) + len(body)
    with h5py.File(os.path.join(directory, "snapshots", "snapshot_000000.h5"), "w") as f:
        f["position"] = np.vstack([pos, body])
        f["velocity"] = np.vstack([vel, np.zeros((len(body), 2))])
        f["pressure"] = np.concatenate([p, np.full(len(body), 50.0)])  # the body's must not count
        f["kind"] = np.concatenate([np.zeros(len(pos)), np.ones(len(body))]).astype(np.uint8)
        f["id"] = np.arange(n, dtype=np.uint64)
        f.attrs["time"] = 5.0
        f.attrs["spacing"] = DX
        f.attrs["smoothing_length"] = H


class CylinderTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.run_dir = os.path.join(cls.tmp.name, "run")
        write_run(cls.run_dir)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_quantities(self):
        values, _, _ = cylinder.measure(self.run_dir, window=1.0)
        # The mean over the last second of the cylinder's rows, not the transient or the other body.
        self.assertAlmostEqual(values["drag_coefficient"], 5.58, delta=0.01)
        self.assertAlmostEqual(values["lift_coefficient"], 0.0107, delta=2e-4)
        # From the fluid alone (the body's particles hold 50 Pa): the linear fit
        # at the surface within 1 %, the kernel average of u_x within 1 %.
        self.assertAlmostEqual(values["pressure_difference"], DP, delta=0.01 * DP)
        self.assertAlmostEqual(values["recirculation_length"], L_A, delta=0.01 * L_A)

    def test_averaging_time_for_a_one_percent_answer(self):
        t = np.arange(0.0, 10.0, 0.01)
        # A steady signal: one row is enough.
        self.assertAlmostEqual(cylinder.averaging_for(t, np.full(len(t), 5.58)), 0.01, places=9)
        # A 2 % oscillation of period 0.5 s: a window of length L leaves
        # 2 % sinc(pi L / 0.5), within 1 % from L = 0.302 s on.
        wave = 1.0 + 0.02 * np.sin(2 * np.pi * t / 0.5)
        self.assertAlmostEqual(cylinder.averaging_for(t, wave), 0.30, delta=0.015)
        # Twice the amplitude: sinc within 1/4, from L = 0.39 s on.
        self.assertAlmostEqual(cylinder.averaging_for(t, 1.0 + 0.04 * np.sin(2 * np.pi * t / 0.5)), 0.39, delta=0.015)
        # A drift (not noise) needs nearly the whole series; a single row, no window.
        self.assertGreater(cylinder.averaging_for(t, 1.0 + 0.05 * t), 9.0)
        self.assertTrue(math.isnan(cylinder.averaging_for(t[:1], [5.58])))

    def test_command_line_writes_the_table_and_the_figure(self):
        out = os.path.join(self.tmp.name, "st.csv")
        png = os.path.join(self.tmp.name, "st.png")
        forces_png = os.path.join(self.tmp.name, "forces.png")
        status, stdout, _ = unittest_main.run_main(cylinder.main, self.run_dir, "--output", out, "--figure", png,
                                                   "--forces-figure", forces_png)
        self.assertEqual(status, 0)
        self.assertIn("c_D", stdout)
        # The noise of the last second's 101 rows (3.99-4.99 s): 0.5 sin, about 0.5 / sqrt(2), 6.3 % of 5.58.
        t = np.arange(0.0, 5.0, 0.01)
        last = 5.58 + 0.5 * np.sin(2 * np.pi * t[t >= t[-1] - 1.0] / 0.05)
        self.assertIn(f"standard deviation of c_D {np.std(last):.3g}, {100 * np.std(last) / np.mean(last):.2f} % "
                      "of its mean", stdout)
        with open(out) as f:
            lines = f.read().splitlines()
        self.assertEqual(lines[0], "quantity,value,lower,upper,relative_error")
        self.assertEqual(len(lines), 5)
        drag = [line for line in lines if line.startswith("drag_coefficient")][0].split(",")
        self.assertEqual((float(drag[2]), float(drag[3])), (5.57, 5.59))   # data/reference
        for path in (png, forces_png):
            with open(path, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_unusable_run_directory(self):
        status, _, stderr = unittest_main.run_main(cylinder.main, os.path.join(self.tmp.name, "missing"))
        self.assertEqual(status, 2)
        self.assertIn("error:", stderr)


def write_run_3d(directory: str) -> None:
    """A 3D run: forces.csv with Fx, Fy, Fz (c_D = 6.15, c_L = 0.009 over D H) and one snapshot."""
    os.makedirs(os.path.join(directory, "snapshots"))
    scale = 0.5 * cylinder.DENSITY_3D * cylinder.MEAN_SPEED_3D ** 2 * cylinder.DIAMETER * cylinder.HEIGHT_3D
    with open(os.path.join(directory, "forces.csv"), "w") as f:
        f.write("time,body,Fx,Fy,Fz,Fx_pressure,Fy_pressure,Fz_pressure,Fx_viscous,Fy_viscous,Fz_viscous\n")
        for t in np.arange(0.0, 4.0, 0.01):
            fx, fy = (6.15 * scale, 0.009 * scale) if t >= 3.0 else (50.0, 50.0)
            f.write(f"{t!r},cylinder,{fx!r},{fy!r},1,0,0,0,0,0,0\n")
    dx3 = 0.01
    xs, ys, zs = np.arange(0.3, 0.7, dx3) + dx3 / 2, np.arange(0.0, 0.41, dx3) + dx3 / 2, np.arange(0.1, 0.3, dx3)
    gx, gy, gz = np.meshgrid(xs, ys, zs, indexing="ij")
    pos = np.column_stack([gx.ravel(), gy.ravel(), gz.ravel()])
    pos = pos[np.linalg.norm(pos[:, :2] - cylinder.CENTRE_3D, axis=1) >= 0.05]
    p = 1.0 - 0.17 / 0.1 * (pos[:, 0] - 0.45) + 0.2 * (pos[:, 2] - 0.205)  # dp = 0.17 Pa at mid-height
    with h5py.File(os.path.join(directory, "snapshots", "snapshot_000000.h5"), "w") as f:
        f["position"] = pos
        f["velocity"] = np.zeros_like(pos)
        f["pressure"] = p
        f["kind"] = np.zeros(len(pos), dtype=np.uint8)
        f["id"] = np.arange(len(pos), dtype=np.uint64)
        f.attrs["time"] = 4.0
        f.attrs["spacing"] = dx3
        f.attrs["smoothing_length"] = 1.3 * dx3


class Cylinder3dTest(unittest.TestCase):
    """The 3D-1Z quantities of a 3D run: c_D, c_L from Fx, Fy over D H, dp at mid-height, no L_a."""

    def test_quantities_and_reference(self):
        with tempfile.TemporaryDirectory() as tmp:
            run = os.path.join(tmp, "run")
            write_run_3d(run)
            values, _, _ = cylinder.measure(run, since=3.0)
            self.assertAlmostEqual(values["drag_coefficient"], 6.15, delta=1e-9)
            self.assertAlmostEqual(values["lift_coefficient"], 0.009, delta=1e-9)
            self.assertAlmostEqual(values["pressure_difference"], 0.17, delta=0.01 * 0.17)
            self.assertNotIn("recirculation_length", values)
            out = os.path.join(tmp, "st.csv")
            status, stdout, _ = unittest_main.run_main(cylinder.main, run, "--since", "3", "--output", out)
            self.assertEqual(status, 0, stdout)
            with open(out) as f:
                drag = [line for line in f.read().splitlines() if line.startswith("drag_coefficient")][0].split(",")
            self.assertEqual((float(drag[2]), float(drag[3])), (6.05, 6.25))   # schafer_turek_3d1z.csv


# The coarse run: D/dx = 10 (the domain and walls widened for its 4-layer buffers of 0.04 m).
COARSE = ["particles.spacing=0.01", "domain.min=[-0.05,-0.05]", "domain.max=[2.25,0.46]",
          "geometry.walls.0.from=[-0.04,0.0]", "geometry.walls.0.to=[2.24,0.0]",
          "geometry.walls.1.from=[-0.04,0.41]", "geometry.walls.1.to=[2.24,0.41]",
          "output.every=1", "time.end=5"]


class CoarseRegressionTest(unittest.TestCase):
    """cases/cylinder_re20.yaml (h = 2 dx, the linear ghost velocity, the
    transport velocity, delta-SPH and the bulk viscosity, both open faces
    non-reflecting, Mach 0.1) at D/dx = 10 to t = 5 s: c_D and c_L over
    4-5 s, c_D's drift from 3-4 s, and the fluid's particle count. The
    inflow's mean pressure settles over the first seconds, so the mean falls
    by about 1.4 % from 3-4 s to 4-5 s.
    This test's run with the mixed and the double pair loop: c_D 5.701 over
    4-5 s with either (2.2 % above the reference 5.58), 5.778 and 5.779
    over 3-4 s; c_L 0.006, 0.011; the fluid count -0.28 % from start to end.
    c_D in [5.62, 5.78] fails the paper's kernel width h = 1.3 dx (5.82
    here, 3.4 % high at every resolution), half the viscosity (4.17), a
    body force without its viscous part (about a third of the drag at
    Re = 20) or with a wrong sign, and the paper's scheme (its start-up void
    in the wake gives 6.1). A drift below 2 % fails the standing sound wave
    of an outlet that reflects (1-s means 4.99 and 5.60 over 3-4 and 4-5 s).
    c_L (0.0107) is below the pressure noise (|c_L| < 0.08). The fluid count
    stays within 0.5 % of its start (the void takes 17 %, the transport
    velocity's correction removed near the inlet 6 %). dp and L_a are not
    checked: they need means over many snapshots."""

    def test_coarse_run(self):
        import coralsph_io as cio
        with tempfile.TemporaryDirectory() as tmp:
            args = [REAL_BINARY, os.path.join(REPO, "cases", "cylinder_re20.yaml"), "--output", tmp, "--quiet",
                    "--overwrite"]
            for s in COARSE:
                args += ["--set", s]
            done = subprocess.run(args, capture_output=True, text=True, timeout=900)
            self.assertEqual(done.returncode, 0, done.stderr)
            drag, lift = cylinder.coefficients(tmp, 1.0, "cylinder")[:2]
            t, c_d = cylinder.force_rows(tmp, 2.0, "cylinder")[:2]
            drag_before = float(np.mean(c_d[t < 4.0]))
            snapshots = sorted(os.listdir(os.path.join(tmp, "snapshots")))
            counts = [int(np.count_nonzero(cio.read_snapshot(os.path.join(tmp, "snapshots", name),
                                                             ("kind",))["kind"] == 0))
                      for name in (snapshots[0], snapshots[-1])]
        with self.subTest(quantity="drag_coefficient"):
            self.assertGreaterEqual(drag, 5.62)
            self.assertLessEqual(drag, 5.78)
        with self.subTest(quantity="drag_coefficient, 3-4 s against 4-5 s"):
            self.assertLess(abs(drag_before / drag - 1.0), 0.02)
        with self.subTest(quantity="lift_coefficient"):
            self.assertLess(abs(lift), 0.08)
        with self.subTest(quantity="fluid particles, end / start"):
            self.assertLess(abs(counts[1] / counts[0] - 1.0), 0.005)
        print(f"coarse cylinder: c_D {drag:.4f} (3-4 s: {drag_before:.4f}), c_L {lift:.4f}, "
              f"fluid {counts[0]} -> {counts[1]}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(unittest_main.main(sys.modules[__name__]))
