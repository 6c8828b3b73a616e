#!/usr/bin/env python3
"""3D cases through the one command, `coralsph CASE.yaml` (which runs
coralsph-3d for a case that declares `dimensions: 3`).

    $PYTHON tests/test_3d_cases.py --binary PATH_TO_CORALSPH [-v]

- tests/data/couette_3d.yaml (1 024 particles, 10 across the plates, about
  a second): the steady profile at t = 1 s against Eq. 16 within 0.5 % of the
  plate speed, as the 2D Couette test (tests/validation/test_validation.cpp);
  the cross-flow speeds stay negligible; the XDMF index has XYZ geometry;
- tests/data/coral_tiny_3d.yaml (2 816 particles, 4 growth steps, seconds):
  the colony grows, scripts/check_growth_rules.py passes on its snapshots,
  scripts/plot_colony_3d.py draws it, and a run stopped between growth
  steps and restarted (`--restart latest`) ends bitwise equal to the
  straight run (scripts/compare_runs.py);
- the refusals of a 3D case: a vector of two numbers in a 3D case, one of
  three in a 2D case, a polygon obstacle, a seabed and the 2D case given to
  coralsph-3d, each naming the file and the key (exit code 2); bad 3D bodies
  (missing or foreign keys, too small, overlapping a wall or each other,
  open or empty STL surfaces, a sphere in 2D);
- cases/duct_poiseuille_3d.yaml at 10 across against the duct's series
  (scripts/duct_poiseuille.py);
- couette_3d.yaml turned to lie across y and across x equals the run across z;
- a fine Couette run from a coarse 3D snapshot (geometry.initial_flow)
  starts steady, and a 2D snapshot is refused;
- food that never limits grows coral_tiny_3d's colony without food.
"""
from __future__ import annotations

import csv
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import unittest_main  # noqa: E402

unittest_main.require("h5py", "numpy", "yaml")
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "scripts"))
import check_growth_rules as cgr  # noqa: E402
import coralsph_io as cio  # noqa: E402

REAL_BINARY = None
COUETTE = os.path.join(HERE, "data", "couette_3d.yaml")
TINY = os.path.join(HERE, "data", "coral_tiny_3d.yaml")
TANK = os.path.join(HERE, "data", "buoyancy_tank_3d.yaml")
COUETTE_2D = os.path.join(REPO, "cases", "couette.yaml")

V0, L, NU = 1.25e-5, 1e-3, 1e-6  # couette_3d.yaml: plate speed, gap, kinematic viscosity


def couette_exact(z: np.ndarray, t: float) -> np.ndarray:
    """Eq. 16: the start-up Couette profile (the series of Morris et al. 1997)."""
    u = V0 * z / L
    for n in range(1, 2000):
        u += 2 * V0 / (n * math.pi) * (-1.0 if n % 2 else 1.0) * np.sin(n * math.pi * z / L) * \
            math.exp(-NU * n * n * math.pi ** 2 * t / L ** 2)
    return u


class ThreeDimensionalCases(unittest_main.TempDirTestCase):
    def run_binary(self, *args, binary=None):
        return subprocess.run([binary or REAL_BINARY, *args], capture_output=True, text=True)

    def run_case(self, case, name, *extra):
        out = self.path(name)
        r = self.run_binary(case, "--output", out, "--quiet", "--threads", "1", *extra)
        self.assertEqual(r.returncode, 0, r.stderr)
        return out

    def test_duct_poiseuille_matches_the_series(self):
        # The square duct at 10 across (cases/duct_poiseuille_3d.yaml, 2 048
        # particles) against the double sine series over 0.0225-1 s: measured
        # 2.43 % of the centreline speed (the 2D channel at 20 across: 0.48 %),
        # no cross-flow; a viscosity 10 % off gives about 10 %.
        out = self.path("duct")
        r = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "duct_poiseuille.py"), "--resolutions",
                            "10", "--threads", "1", "--binary", REAL_BINARY, "--output", out],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(out, "duct.csv")) as f:
            row = next(csv.DictReader(f))
        self.assertEqual(int(row["particles"]), 2048)
        self.assertLess(float(row["max_error"]), 0.05)
        self.assertLess(float(row["steady_error"]), 0.05)
        self.assertLess(float(row["cross_flow"]), 1e-3)

    def test_a_fine_run_from_a_coarse_3d_snapshot_starts_steady(self):
        # geometry.initial_flow in 3D, as tests/validation/test_initial_flow.cpp in 2D: 10 across
        # to t = 1 s (steady), then 20 across from its last snapshot for 0.05 s.
        def steady_error(path):
            s = cio.read_snapshot(path)
            fluid = s["kind"] == cio.FLUID
            z, u = s["position"][fluid, 2], s["velocity"][fluid, 0]
            return float(np.max(np.abs(u - V0 * z / L))) / V0, int(np.count_nonzero(fluid))
        coarse = self.run_case(COUETTE, "coarse", "--set", "output.every=1.0")
        snapshot = cio.list_snapshots(coarse, required=True)[-1]
        coarse_error, _ = steady_error(snapshot)
        fine = self.run_case(COUETTE, "fine", "--set", "particles.spacing=5e-5", "--set",
                             "geometry.initial_flow=" + snapshot, "--set", "time.end=0.05", "--set",
                             "output.every=0.05")
        start, end = cio.list_snapshots(fine, required=True)
        start_error, fluid = steady_error(start)
        end_error, _ = steady_error(end)
        self.assertEqual(fluid, 20 * 16 * 16)
        # Measured: 1.97 % at the start (the particles next to the walls take the walls' own
        # velocity; 2D: 2 %), 0.036 % after 0.05 s against the coarse run's 0.061 %.
        self.assertLess(start_error, 0.03)
        self.assertLess(end_error, coarse_error)
        # A 2D snapshot is refused, naming the key and the dimensions.
        flat = self.path("flat")
        r = self.run_binary(COUETTE_2D, "--output", flat, "--quiet", "--set", "time.end=0.01")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.refused([COUETTE, "--output", self.path("bad"), "--quiet", "--set",
                      "geometry.initial_flow=" + cio.list_snapshots(flat, required=True)[-1]],
                     f"{COUETTE}: geometry.initial_flow", "(a 2D snapshot; this is the 3D program)")

    def test_food_that_never_limits_grows_the_colony_without_food(self):
        # Food in 3D (docs/food.md): a coral particle's exposed surface is dx^2, for its
        # uptake k dx^2 C and for its demand C_g k dx^2 T alike. With a supply that never
        # limits (k = 1e-6 m/s, no relaxation zone, C about 1) every coral in reach of water
        # is fed and the colony is the one without food, particle for particle; a demand
        # per dx (2D's) would be 1 / (2 dx) = 20 times the uptake and feed none.
        plain = self.run_case(TINY, "plain")
        fed = self.run_case(TINY, "fed", "--set", "food.enabled=true", "--set", "food.uptake_rate=1e-6",
                            "--set", "food.growth_threshold=0.5")
        a, b = cio.read_growth_csv(plain), cio.read_growth_csv(fed)
        for column in ("coral", "live", "dead"):
            self.assertEqual(a[column], b[column], column)
        self.assertTrue(all(n > 0 for n in b["fed"]), b["fed"])
        self.assertTrue(all(f > 0 for f in b["food_captured"]), b["food_captured"])
        last_a = cio.read_snapshot(cio.list_snapshots(plain, required=True)[-1])
        last_b = cio.read_snapshot(cio.list_snapshots(fed, required=True)[-1])
        self.assertTrue(np.array_equal(last_a["kind"], last_b["kind"]))

    def test_couette_flow_is_the_same_in_every_orientation(self):
        # couette_3d.yaml's plates across z, turned to lie across y (the plate moving along
        # x) and across x (moving along z): the rows' mean speed at t = 1 s equals the
        # z run's to round-off. Measured: 1.4e-16 V0 (across y), 2.6e-8 V0 (across x: the
        # mixed-precision lanes' float sums, taken in another order).
        def turned(across, along, periodic):
            lo, hi, vel = [0.0] * 3, [0.0008] * 3, [0.0] * 3
            lo[across], hi[across], vel[along] = 0.0, 0.001, V0
            dom_lo, dom_hi = list(lo), list(hi)
            dom_lo[across], dom_hi[across] = -0.0005, 0.0015
            face_lo, face_hi = list(hi), list(hi)
            face_lo[across] = face_hi[across] = 0.0
            top_lo, top_hi = list(lo), list(hi)
            top_lo[across] = 0.001
            low, high = ("front", "back") if across == 1 else ("left", "right")
            walls = (f"[{{side: {low}, from: {lo}, to: {face_hi}, layers: 3}}, "
                     f"{{side: {high}, from: {top_lo}, to: {top_hi}, layers: 3, velocity: {vel}}}]")
            return ["--set", f"domain.min={dom_lo}", "--set", f"domain.max={dom_hi}", "--set",
                    f"domain.periodic={periodic}", "--set", f"geometry.fluid=[{{min: {lo}, max: {hi}}}]",
                    "--set", f"geometry.walls={walls}"]

        def rows(run, across, along):
            s = cio.read_snapshot(cio.list_snapshots(run, required=True)[-1])
            fluid = s["kind"] == cio.FLUID
            k = np.round(s["position"][fluid, across] / 1e-4 - 0.5).astype(int)
            u = s["velocity"][fluid, along]
            self.assertEqual(sorted(set(k.tolist())), list(range(10)))
            return np.array([u[k == n].mean() for n in range(10)])
        base = rows(self.run_case(COUETTE, "z"), 2, 0)
        across_y = rows(self.run_case(COUETTE, "y", *turned(1, 0, "[true, false, true]")), 1, 0)
        across_x = rows(self.run_case(COUETTE, "x", *turned(0, 2, "[false, true, true]")), 0, 2)
        self.assertLess(np.max(np.abs(across_y - base)) / V0, 1e-12)
        self.assertLess(np.max(np.abs(across_x - base)) / V0, 1e-6)

    def test_couette_profile_matches_eq_16(self):
        out = self.run_case(COUETTE, "couette")
        snaps = cio.list_snapshots(out, required=True)
        last = cio.read_snapshot(snaps[-1])
        self.assertEqual(cio.dimensions(last), 3)
        t = float(last["attrs"]["time"])
        self.assertAlmostEqual(t, 1.0, places=9)
        fluid = last["kind"] == cio.FLUID
        z, v = last["position"][fluid, 2], last["velocity"][fluid]
        error = np.max(np.abs(v[:, 0] - couette_exact(z, t))) / V0
        # Measured: 0.061 % at t = 1 s; |v_y| ~ 1e-17, |v_z| 6e-4 of V0.
        self.assertLess(error, 0.005, f"error {100 * error:.3f} % of V0")
        self.assertLess(np.max(np.abs(v[:, 1])), 1e-6 * V0)
        self.assertLess(np.max(np.abs(v[:, 2])), 1e-2 * V0)
        with open(os.path.join(out, "couette_3d.xdmf")) as f:
            xdmf = f.read()
        self.assertIn('GeometryType="XYZ"', xdmf)
        self.assertIn('Dimensions="1024 3"', xdmf)

    def test_colony_grows_by_the_rules_and_restarts_bitwise(self):
        straight = self.run_case(TINY, "straight")
        growth = cio.read_growth_csv(straight)
        self.assertEqual(growth["growth_step"], [1, 2, 3, 4])
        self.assertGreater(growth["coral"][-1], 2 * growth["coral"][0])
        self.assertGreater(growth["colony_height"][-1], growth["colony_height"][0])
        steps, updates, problems = cgr.check_run(straight)
        self.assertEqual((steps, problems), (4, []))
        self.assertGreater(updates, 0)
        # The drawing of the colony from two viewpoints.
        r = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "plot_colony_3d.py"), straight],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertGreater(os.path.getsize(os.path.join(straight, "colony_3d.png")), 10000)
        # Stopped at t = 1 s (an output time between growth steps 2 and 3), then resumed.
        leg = self.run_case(TINY, "leg", "--set", "time.end=1.0")
        self.run_case(TINY, "leg", "--restart", "latest")
        r = subprocess.run([sys.executable, os.path.join(REPO, "scripts", "compare_runs.py"), straight, leg, "--tables"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    def refused(self, args, *texts, binary=None):
        r = self.run_binary(*args, binary=binary)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        for text in texts:
            self.assertIn(text, r.stderr)

    def test_refusals_name_the_file_and_the_key(self):
        self.refused(["check", COUETTE, "--set", "domain.max=[0.0008, 0.0015]"],
                     f"{COUETTE}: domain.max (from --set): expected a vector [x, y, z] in m", "dimensions: 3")
        self.refused(["check", COUETTE_2D, "--set", "domain.max=[0.001, 0.0015, 0.1]"],
                     f"{COUETTE_2D}: domain.max (from --set): expected a pair [x, y] in m", "dimensions: 3")
        self.refused(["check", COUETTE, "--set",
                      "geometry.obstacles=[{name: p, shape: polygon, vertices: [[0, 0], [1, 0], [0, 1]]}]"],
                     f"{COUETTE}: geometry.obstacles.0.shape (from --set): a polygon obstacle is 2D only")
        self.refused(["check", COUETTE, "--set", "geometry.seabed.file=x.csv"], f"{COUETTE}: geometry.seabed")
        three_d = os.path.join(os.path.dirname(REAL_BINARY), "coralsph-3d")
        self.refused(["check", COUETTE_2D], f"{COUETTE_2D}:", "dimensions: the case is 2D", binary=three_d)
        self.refused(["check", COUETTE, "--set", "geometry.walls.0.side=front"],
                     "geometry.walls.0.to: a 'front' wall runs along x and z")

    def test_bad_bodies_are_refused_with_the_key(self):
        def bodies(text):
            return ["check", TANK, "--set", "geometry.obstacles=" + text]
        self.refused(bodies("[{name: s, shape: sphere, centre: [0.1, 0.08, 0.1]}]"),
                     f"{TANK}: geometry.obstacles.0.diameter (from --set): a sphere obstacle needs diameter")
        self.refused(bodies("[{name: s, shape: sphere, centre: [0.1, 0.08, 0.1], diameter: 0.05, axis: x}]"),
                     "geometry.obstacles.0.axis (from --set): a sphere obstacle takes no axis")
        self.refused(bodies("[{name: b, shape: box, min: [0.1, 0.05, 0.05], max: [0.105, 0.1, 0.1]}]"),
                     "geometry.obstacles.0.max (from --set): expected max >= min + dx along each axis")
        self.refused(bodies("[{name: c, shape: cylinder, centre: [0.1, 0.08, 0.1], diameter: 0.04, axis: w, "
                            "length: 0.05}]"), "geometry.obstacles.0.axis (from --set): expected one of x|y|z")
        self.refused(bodies("[{name: s, shape: sphere, centre: [0.1, 0.08, 0.02], diameter: 0.06}]"),
                     "geometry.obstacles.0 (from --set): the obstacle's box", "overlaps the layers of geometry.walls.0")
        self.refused(bodies("[{name: a, shape: sphere, centre: [0.1, 0.08, 0.1], diameter: 0.06}, "
                            "{name: b, shape: box, min: [0.12, 0.05, 0.05], max: [0.2, 0.1, 0.1]}]"),
                     "geometry.obstacles.1 (from --set): the obstacle's box overlaps that of geometry.obstacles.0 ('a')")
        # STL surfaces: a missing file, an open surface, a bad vertex line, no volume.
        with open(os.path.join(HERE, "data", "block.stl")) as f:
            block = f.read()
        facets = block.split("  facet")
        broken = {"open.stl": "  facet".join(facets[:-1]) + "endsolid block\n",
                  "vertex.stl": block.replace("vertex 0.15 ", "vertex 0.15m ", 1),
                  "tiny.stl": block.replace("0.21", "0.151").replace("0.11", "0.051").replace("0.13", "0.071")}
        for name, text in broken.items():
            with open(self.path(name), "w") as f:
                f.write(text)

        def stl(name):
            return bodies("[{name: s, shape: stl, file: " + self.path(name) + "}]")
        self.refused(stl("none.stl"), "geometry.obstacles.0.file (from --set): cannot open")
        self.refused(stl("open.stl"), "open.stl: not a closed surface: an edge belongs to 1 triangle(s), not 2")
        self.refused(stl("vertex.stl"), "vertex.stl:", "expected 'vertex x y z' (three numbers, m)")
        self.refused(stl("tiny.stl"), "geometry.obstacles.0.file (from --set): the surface encloses", "below dx^3")
        self.refused(["check", COUETTE_2D, "--set",
                      "geometry.obstacles=[{name: s, shape: sphere, centre: [0.0005, 0.0005], diameter: 0.0002}]"],
                     f"{COUETTE_2D}: geometry.obstacles.0.shape (from --set): a sphere obstacle is 3D only")


if __name__ == "__main__":
    sys.exit(unittest_main.main(sys.modules[__name__]))
