#!/usr/bin/env python3
"""Tests of scripts/food_study.py on hand-made run directories: the colony
split at x, mean ± half the range over seeds, the demand table at a common
growth step, and the errors.

    $PYTHON tests/test_food_study.py [-v]
"""
from __future__ import annotations

import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import unittest_main  # noqa: E402

unittest_main.require("h5py", "numpy")
import h5py  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import food_study as fs  # noqa: E402


class FoodStudy(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def run_dir(self, sweep, name, kinds_x, ratios):
        """A run with one snapshot (kind, x of each particle) and growth.csv live_ratio by step."""
        d = os.path.join(self.tmp.name, sweep, name)
        os.makedirs(os.path.join(d, "snapshots"))
        kind = np.array([k for k, _ in kinds_x], dtype=np.uint8)
        pos = np.array([[x, 0.1] for _, x in kinds_x])
        with h5py.File(os.path.join(d, "snapshots", "snapshot_000001.h5"), "w") as f:
            f["kind"] = kind
            f["position"] = pos
            f.attrs["growth_step"] = max(ratios)
        with open(os.path.join(d, "growth.csv"), "w") as f:
            f.write("growth_step,live_ratio\n")
            for step, r in sorted(ratios.items()):
                f.write(f"{step},{r}\n")
        return os.path.dirname(d)

    def test_split_counts_and_spread(self):
        # upstream: 2 live + 1 dead; downstream: 1 live; fluid and wall ignored
        sweep = self.run_dir("pair", "s0", [(3, 0.8), (3, 0.9), (4, 0.7), (3, 2.0), (0, 1.0), (1, 2.0)], {5: 0.75})
        self.run_dir("pair", "s1", [(3, 0.8), (4, 0.9), (4, 0.7), (4, 2.0), (3, 2.1)], {5: 0.4})
        counts = [fs.colony_counts(fs.last_snapshot(r), 1.4) for r in fs.run_dirs(sweep)]
        self.assertEqual(counts[0]["upstream"], {"coral": 3, "live": 2})
        self.assertEqual(counts[0]["downstream"], {"coral": 1, "live": 1})
        self.assertEqual(counts[1]["downstream"], {"coral": 2, "live": 1})
        table = fs.colony_table(counts, counts)
        self.assertIn("| upstream (pair) | 3.0 ± 0.0 | 1.5 ± 0.5 |", table)
        self.assertIn("| downstream (pair) | 1.5 ± 0.5 | 1.0 ± 0.0 |", table)

    def test_demand_rows_at_the_common_step(self):
        a = self.run_dir("e1", "s0", [(3, 1.0)], {1: 1.0, 2: 0.5, 3: 0.4})
        b = self.run_dir("e2", "s0", [(3, 1.0)], {1: 0.9, 2: 0.2})
        step, rows = fs.demand_rows({1.0: fs.run_dirs(a), 2.0: fs.run_dirs(b)}, None)
        self.assertEqual(step, 2)
        self.assertEqual(rows, [(1.0, [0.5]), (2.0, [0.2])])
        with self.assertRaises(fs.StudyError):
            fs.demand_rows({1.0: fs.run_dirs(a), 2.0: fs.run_dirs(b)}, 3)

    def test_missing_runs_are_an_error(self):
        with self.assertRaises(fs.StudyError):
            fs.run_dirs(os.path.join(self.tmp.name, "nothing"))


if __name__ == "__main__":
    sys.exit(unittest_main.main(sys.modules[__name__]))
