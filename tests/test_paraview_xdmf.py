#!/usr/bin/env python3
"""ParaView opens a 3D run's XDMF index as 3D points with every array.

    $PYTHON tests/test_paraview_xdmf.py --binary PATH_TO_CORALSPH [-v]

Runs tests/data/couette_3d.yaml to t = 0.5 s (3 snapshots), reads the XDMF
with ParaView's own reader under Debian's `pvpython` (tests/pvpython_xdmf.py)
and checks each time step against the HDF5 snapshots: its time, its point
count, the bounds of its points (x, y, z), each dataset of the snapshot as a
point array with its components, and the ranges of the velocity's x
component and of the density. ctest registers it where pvpython is found
(CMake's CORALSPH_PVPYTHON; scripts/setup.sh installs it with
CORALSPH_PARAVIEW=1, as CI does).
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import unittest_main  # noqa: E402

unittest_main.require("h5py", "numpy")
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "scripts"))
import coralsph_io as cio  # noqa: E402

REAL_BINARY = None
PVPYTHON = os.environ.get("CORALSPH_PVPYTHON", "pvpython")
COUETTE = os.path.join(HERE, "data", "couette_3d.yaml")


class ParaViewXdmf(unittest_main.TempDirTestCase):
    def test_paraview_reads_every_snapshot_as_3d_points(self):
        out = self.path("couette")
        r = subprocess.run([REAL_BINARY, COUETTE, "--output", out, "--quiet", "--threads", "1",
                            "--set", "time.end=0.5"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = subprocess.run([PVPYTHON, os.path.join(HERE, "pvpython_xdmf.py"), os.path.join(out, "couette_3d.xdmf")],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        steps = json.loads(r.stdout.strip().splitlines()[-1])
        snapshots = cio.list_snapshots(out, required=True)
        with open(os.path.join(out, "couette_3d.xdmf")) as f:
            first_grid = f.read().split("<Time ")[1]
        listed = re.findall(r'<Attribute Name="([^"]+)"', first_grid)
        self.assertIn("velocity", listed)
        self.assertEqual(len(steps), len(snapshots))
        self.assertEqual(len(steps), 3)
        for step, path in zip(steps, snapshots):
            s = cio.read_snapshot(path)
            self.assertAlmostEqual(step["time"], float(s["attrs"]["time"]), places=12)
            n = len(s["id"])
            self.assertEqual(step["points"], n)
            position = s["position"]
            self.assertEqual(position.shape, (n, 3))
            bounds = [v for d in range(3) for v in (position[:, d].min(), position[:, d].max())]
            np.testing.assert_allclose(step["bounds"], bounds, rtol=0, atol=1e-15)
            # Every attribute the index lists is a point array with its dataset's components.
            self.assertEqual(sorted(step["arrays"]), sorted(listed))
            for name in listed:
                values = s[name]
                self.assertEqual(step["arrays"][name][0], 1 if values.ndim == 1 else values.shape[1], name)
            np.testing.assert_allclose(step["arrays"]["velocity"][1], [s["velocity"][:, 0].min(),
                                                                       s["velocity"][:, 0].max()], rtol=1e-15)
            np.testing.assert_allclose(step["arrays"]["density"][1], [s["density"].min(), s["density"].max()],
                                       rtol=1e-15)


if __name__ == "__main__":
    sys.exit(unittest_main.main(sys.modules[__name__]))
