#!/usr/bin/env python3
"""Tests of scripts/growth_study.py on hand-made sweep directories: the trend
checks of the report (a rise counts only above the combined seed spread) and
the sensitivity table (robust within twice the base's seed spread).

    $PYTHON tests/test_growth_study.py [-v]

Standard library only; the last line is "N passed, N failed".
"""
from __future__ import annotations

import csv
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "scripts"))
import unittest_main  # noqa: E402
import growth_study as gs  # noqa: E402

SUMMARY = ["theta", "initial_reserves", "growth_step", "live_ratio_mean", "live_ratio_std",
           "relative_reserves_mean", "relative_reserves_std", "runs"]
GROWTH = ["growth_step", "time", "coral", "live", "dead", "live_ratio", "mean_reserves_live", "relative_reserves",
          "colony_height", "colony_width", "flow_steps", "forced"]


def summary_row(theta, step, live, live_std, rel, rel_std):
    return {"theta": theta, "initial_reserves": 3.1, "growth_step": step, "live_ratio_mean": live,
            "live_ratio_std": live_std, "relative_reserves_mean": rel, "relative_reserves_std": rel_std, "runs": 3}


class TrendChecks(unittest.TestCase):
    def test_a_rise_counts_only_above_the_combined_spread(self):
        rows = [summary_row(0.0, 20, 0.35, 0.02, 0.7, 0.01), summary_row(0.9, 20, 0.36, 0.02, 0.8, 0.01),
                summary_row(0.0, 40, 0.25, 0.01, 0.6, 0.01), summary_row(0.9, 40, 0.30, 0.01, 0.9, 0.02)]
        checks = dict(gs.trend_checks(rows, [20, 40]))
        self.assertFalse(checks["live/total higher at theta 0.9 than at 0, step 20"])  # 0.01 < hypot(0.02, 0.02)
        self.assertTrue(checks["live/total higher at theta 0.9 than at 0, step 40"])   # 0.05 > 0.014
        self.assertTrue(checks["relative reserves higher at theta 0.9, step 40"])
        self.assertTrue(checks["live/total falls from step 20 to 40 (theta 0 and 0.9)"])
        self.assertFalse(checks["live/total inside the in-situ 10-27 % at steps 20 and 40"])  # 0.35, 0.36, 0.30

    def test_missing_steps_give_no_checks(self):
        self.assertEqual(gs.trend_checks([summary_row(0.0, 20, 0.3, 0.0, 0.7, 0.0)], [20, 40]), [])


class Sensitivity(unittest_main.TempDirTestCase):
    def sweep_dir(self, name, runs):
        """runs: list of {step: (live_ratio, coral, height, width)}."""
        d = self.path(name)
        for k, steps in enumerate(runs):
            os.makedirs(os.path.join(d, f"0_3.1_{k}"))
            with open(os.path.join(d, f"0_3.1_{k}", "growth.csv"), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(GROWTH)
                for step, (live, coral, height, width) in sorted(steps.items()):
                    w.writerow([step, step, coral, 0, 0, live, 1, 1, height, width, 300, 0])
        return d

    def test_robust_within_twice_the_seed_spread(self):
        base = self.sweep_dir("base", [{20: (0.30, 140, 0.70, 0.50), 40: (0.25, 540, 1.2, 0.9)},
                                       {20: (0.34, 150, 0.72, 0.48), 40: (0.27, 560, 1.24, 0.92)}])
        # base std at step 40: live 0.01414, coral 14.1, height 0.0283, width 0.0141
        change = self.sweep_dir("change", [{20: (0.33, 146, 0.71, 0.49), 40: (0.28, 420, 1.0, 0.91)}])
        lines = gs.sensitivity_table(base, [("finer", change)], [20, 40])
        self.assertEqual(len(lines), 4)
        cells = [c.strip() for c in lines[3].strip("|").split("|")]
        self.assertEqual(cells[0], "finer")
        self.assertEqual(cells[1], "1")
        step20, step40 = cells[2:6], cells[6:10]
        self.assertTrue(all("robust" in c for c in step20), step20)
        self.assertIn("robust", step40[0])   # |0.28 - 0.26| = 0.02 <= 2 x 0.0141
        self.assertIn("changes", step40[1])  # 420 against 550 +- 14
        self.assertIn("changes", step40[2])  # 1.0 against 1.22 +- 0.03
        self.assertIn("robust", step40[3])

    def test_base_row_shows_mean_and_spread(self):
        base = self.sweep_dir("base", [{20: (0.30, 140, 0.70, 0.50)}, {20: (0.34, 150, 0.72, 0.48)}])
        lines = gs.sensitivity_table(base, [], [20])
        self.assertIn("32.0 ± 2.8", lines[2])
        self.assertIn("145 ± 7", lines[2])


if __name__ == "__main__":
    sys.exit(unittest_main.main(sys.modules[__name__]))
