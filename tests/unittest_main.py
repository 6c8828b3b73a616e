"""The command line shared by the Python tests (run by ctest):

    $PYTHON tests/test_X.py [--binary PATH_TO_CORALSPH] [-v]

`--binary` sets the test module's REAL_BINARY (tests that run coralsph skip
without it); prints "N passed, M failed" (and the skipped tests with their
reasons) and exits 0 only when nothing failed.
"""
from __future__ import annotations

import contextlib
import io
import os
import sys
import tempfile
import unittest


def require(*modules: str) -> None:
    """Exits with 77, which ctest reports as skipped (SKIP_RETURN_CODE), when
    this Python lacks one of the modules (Debian's has them all)."""
    import importlib

    for name in modules:
        try:
            importlib.import_module(name)
        except ImportError as exc:
            print(f"skipped: {exc}; run with a Python that has {', '.join(modules)} "
                  "(configure with PYTHON=/usr/bin/python3 on Debian)")
            sys.exit(77)


def run_main(script_main, *args):
    """Runs a script's main(argv) in-process; returns (status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = script_main([str(a) for a in args])
        except SystemExit as exc:  # argparse
            status = exc.code
    return status, out.getvalue(), err.getvalue()


class TempDirTestCase(unittest.TestCase):
    """A test case with a fresh temporary directory, self.dir, removed afterwards."""

    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.dir = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, *parts):
        return os.path.join(self.dir, *parts)


class Counting(unittest.TextTestResult):
    def __init__(self, *a, **k):
        super().__init__(*a, **k)
        self.passed = 0

    def addSuccess(self, test):
        super().addSuccess(test)
        self.passed += 1


def main(module) -> int:
    argv = sys.argv[1:]
    if "--binary" in argv:
        i = argv.index("--binary")
        module.REAL_BINARY = os.path.abspath(argv[i + 1])
        del argv[i:i + 2]
    verbosity = 2 if "-v" in argv else 1
    suite = unittest.defaultTestLoader.loadTestsFromModule(module)
    result = unittest.TextTestRunner(verbosity=verbosity, resultclass=Counting, stream=sys.stderr).run(suite)
    failed = len(result.failures) + len(result.errors) + len(result.unexpectedSuccesses)
    if result.skipped:
        print(f"{len(result.skipped)} skipped: " + "; ".join(f"{t.id().split('.')[-1]} ({why})"
                                                            for t, why in result.skipped))
    print(f"{result.passed} passed, {failed} failed")
    return 0 if failed == 0 else 1
