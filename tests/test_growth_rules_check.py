#!/usr/bin/env python3
"""End-to-end check of the growth rules from a real run's snapshots
(scripts/check_growth_rules.py) and of the checker itself.

    $PYTHON tests/test_growth_rules_check.py --binary PATH [-v]

Runs coralsph on tests/data/coral_tiny.yaml (6 growth steps, seconds) with
today's rules and with the literal reading of Algorithm 1 (after_growth,
death below zero, the kernel local speed over 2h, solids at zero), then checks
every growth step: new coral only from in-band fluid next to coral that was
live before the step, every reserve change +theta or -1 in agreement with
local_speed and the band, death exactly at the death test. Corrupted copies
of the snapshots must fail the check. Without the binary, numpy, h5py or yaml
the run fails with one line saying what is missing.
"""
from __future__ import annotations

import glob
import os
import shutil
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import unittest_main  # noqa: E402

unittest_main.require("h5py", "numpy", "yaml")
import h5py  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "scripts"))
import check_growth_rules as cgr  # noqa: E402

REAL_BINARY = None
CASE = os.path.join(HERE, "data", "coral_tiny.yaml")


class GrowthRulesFromSnapshots(unittest_main.TempDirTestCase):
    def run_case(self, name, *sets):
        out = self.path(name)
        cmd = [REAL_BINARY, CASE, "--output", out, "--quiet", "--threads", "1"]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, capture_output=True)
        return out

    def snapshot_after(self, run_dir, step):
        for f in sorted(glob.glob(os.path.join(run_dir, "snapshots", "snapshot_*.h5"))):
            with h5py.File(f, "r") as h:
                if h.attrs["growth_step"] == step:
                    return f
        self.fail(f"no snapshot after growth step {step}")

    def test_todays_rules_hold_in_every_step(self):
        run = self.run_case("today")
        steps, updates, problems = cgr.check_run(run)
        self.assertEqual(problems, [])
        self.assertEqual(steps, 6)
        self.assertGreater(updates, 20)
        # local_speed: finite only where a reserve update happened.
        with h5py.File(self.snapshot_after(run, 6), "r") as h:
            local, kind = h["local_speed"][()], h["kind"][()]
        self.assertTrue(np.all(np.isnan(local[kind == cgr.FLUID])))
        self.assertTrue(np.any(np.isfinite(local[kind == cgr.LIVE])))

    def test_the_variants_hold_their_own_rules(self):
        run = self.run_case("variants", "growth.reserve_update=after_growth", "growth.death=below_zero",
                            "growth.local_speed=kernel", "growth.local_speed_solids=zero",
                            "growth.reserve_radius_ratio=2.6")
        steps, _, problems = cgr.check_run(run)
        self.assertEqual(problems, [])
        self.assertEqual(steps, 6)

    def test_the_growth_front_readings_hold_their_own_rules(self):
        for name, sets in (("one_settled", ("growth.conversions_per_coral=one", "growth.reserve_speed=settled",
                                            "growth.speed_window=whole_interval")),
                           ("one_after", ("growth.conversions_per_coral=one", "growth.reserve_update=after_growth"))):
            with self.subTest(name):
                steps, _, problems = cgr.check_run(self.run_case(name, *sets))
                self.assertEqual(problems, [])
                self.assertEqual(steps, 6)

    def test_a_missing_pick_and_a_wrong_window_are_caught(self):
        run = self.run_case("one_corrupt", "growth.conversions_per_coral=one")
        bad = shutil.copytree(run, self.path("one_corrupt_copy"))
        with h5py.File(self.snapshot_after(bad, 1), "r") as h:
            kind_before = h["kind"][()]
        with h5py.File(self.snapshot_after(bad, 2), "r+") as h:
            kind = h["kind"][()]
            grown = np.flatnonzero((kind_before == cgr.FLUID) & (kind == cgr.LIVE))
            self.assertGreater(len(grown), 0)
            kind[grown[0]] = cgr.FLUID
            h["kind"][...] = kind
        _, _, problems = cgr.check_run(bad)
        self.assertTrue(any("did not convert although" in p for p in problems), problems)
        rules = cgr.rules_of("growth: {speed_window: whole_interval}")
        settling = {"phase": "flow", "growth_step": 1,
                    "attrs": {"window_duration": 0.0, "growth_phase_steps": 10, "growth_averaging": 0}}
        self.assertEqual(len(cgr.check_window(settling, rules)), 1)
        self.assertEqual(cgr.check_window(settling, cgr.rules_of("growth: {}")), [])

    def test_a_varying_current_holds_and_a_wrong_wall_speed_is_caught(self):
        run = self.run_case("current", "growth.driving_factors=[1,0.3,2]", "fluid.reference_speed=0.5")
        steps, _, problems = cgr.check_run(run)
        self.assertEqual(problems, [])
        self.assertGreaterEqual(steps, 5)
        bad = shutil.copytree(run, self.path("current_copy"))
        with h5py.File(self.snapshot_after(bad, 2), "r+") as h:
            kind, velocity = h["kind"][()], h["velocity"][()]
            walls = np.flatnonzero(kind == cgr.MOVING_WALL)
            self.assertGreater(len(walls), 0)
            velocity[walls] *= 1.0 / 2.0  # the steady current, not step 2's factor 2
            h["velocity"][...] = velocity
        _, _, problems = cgr.check_run(bad)
        self.assertTrue(any("moving wall particles not at 2" in p for p in problems), problems)

    def test_a_wrong_reserve_change_is_caught(self):
        run = self.run_case("corrupt")
        bad = shutil.copytree(run, self.path("corrupt_copy"))
        path = self.snapshot_after(bad, 4)
        with h5py.File(path, "r+") as h:
            er, kind = h["energetic_reserves"], h["kind"][()]
            live = np.flatnonzero(kind == cgr.LIVE)
            self.assertGreater(len(live), 0)
            values = er[()]
            values[live[0]] += 0.3
            er[...] = values
        _, _, problems = cgr.check_run(bad)
        self.assertTrue(any("reserves" in p for p in problems), problems)

    def test_growth_from_out_of_band_fluid_is_caught(self):
        run = self.run_case("corrupt_growth")
        bad = shutil.copytree(run, self.path("corrupt_growth_copy"))
        path = self.snapshot_after(bad, 2)
        before = self.snapshot_after(bad, 1)
        with h5py.File(before, "r") as h:
            kind_before = h["kind"][()]
        with h5py.File(path, "r+") as h:
            kind = h["kind"][()]
            grown = np.flatnonzero((kind_before == cgr.FLUID) & (kind == cgr.LIVE))
            self.assertGreater(len(grown), 0)
            speed = h["mean_speed"][()]
            speed[grown[0]] = 0.5
            h["mean_speed"][...] = speed
        _, _, problems = cgr.check_run(bad)
        self.assertTrue(any("became coral" in p for p in problems), problems)

    def test_open_faces_compare_the_shared_particles(self):
        # With open boundaries the particle sets differ between snapshots: the
        # particles are compared by id in the later snapshot's order, water
        # that entered counts as the inflow's (it may have grown into coral),
        # and coral that left is a violation.
        def snap(ids, kinds):
            s = {d: np.zeros((len(ids), 2)) if d == "position" else np.zeros(len(ids)) for d in cgr.DATASETS}
            s.update(id=np.array(ids), kind=np.array(kinds, dtype=np.uint8), growth_step=3)
            return s

        F, L, IN, OUT = cgr.FLUID, cgr.LIVE, cgr.INFLOW, cgr.OUTFLOW
        before = snap([0, 1, 2, 3, 5], [F, F, L, IN, F])  # 0 and 5 leave, 7 and 8 enter
        after = snap([1, 2, 3, 7, 8], [OUT, L, F, IN, L])
        before["energetic_reserves"][:] = 3.1
        b, a, problems = cgr.common_particles(before, after)
        self.assertEqual(problems, [])
        self.assertEqual(list(b["id"]), [1, 2, 3, 7, 8])
        self.assertEqual(list(b["kind"]), [F, L, IN, IN, IN])
        self.assertTrue(np.isnan(b["energetic_reserves"][3:]).all())
        self.assertEqual(list(b["energetic_reserves"][:3]), [3.1] * 3)
        self.assertEqual(list(a["id"]), [1, 2, 3, 7, 8])
        lost = snap([0, 1, 2, 4], [F, F, L, L])  # live coral 4 gone
        _, _, problems = cgr.common_particles(lost, after)
        self.assertTrue(any("coral particle 4 left" in p for p in problems), problems)

    def test_the_dead_only_front_counts_in_band_water_next_to_dead_coral_alone(self):
        dx = 0.025
        F, L, D = cgr.FLUID, cgr.LIVE, cgr.DEAD
        # x in dx: dead coral at 0, live coral at 10; fluid at 1 (next to the
        # dead coral only), 11 (next to the live one), 1.2 below the band, 3 beyond the cut-off.
        xs = [0, 10, 1, 11, 1.2, 3]
        kinds = [D, L, F, F, F, F]
        speeds = [np.nan, np.nan, 0.04, 0.04, 0.01, 0.04]

        def snap():
            s = {d: np.zeros(len(xs)) for d in cgr.DATASETS}
            s.update(position=np.array([[x * dx, 0.0] for x in xs]), id=np.arange(len(xs)),
                     kind=np.array(kinds, dtype=np.uint8), mean_speed=np.array(speeds), spacing=dx, growth_step=4)
            return s

        rules = cgr.rules_of("growth: {}")
        self.assertEqual(cgr.dead_front(snap(), snap(), rules), 1)
        kinds[0] = L  # the same water next to live coral is no dead-only front
        self.assertEqual(cgr.dead_front(snap(), snap(), rules), 0)


if __name__ == "__main__":
    sys.exit(unittest_main.main(sys.modules[__name__]))
