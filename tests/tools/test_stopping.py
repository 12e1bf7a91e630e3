#!/usr/bin/python3
"""Ctrl-C and SIGTERM stop tools/paper's scripts as issue 18 asks: exit status 130 / 143, one
line on stderr and no traceback, and no half-written figure (tools/paper/stopping.py).

Plain script (exit status 0 = pass, 1 = fail), run by CTest as tools.paper_stopping.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(os.path.dirname(os.path.dirname(HERE)), "tools", "paper")
sys.path.insert(0, HERE)
sys.path.insert(0, TOOLS)

import make_synthetic_stores  # noqa: E402
import stopping  # noqa: E402

# figures.py draws 13 figures from these stores in several seconds; the signal is sent once
# the first file is there, so it lands while figures are being drawn, and a stopped script
# must be gone within 10 s (it stops at once; a script that ignored the signal and drew the
# rest would be caught by the count of figures below, not by this bound).
EXIT_BOUND_S = 10.0


def catches(pid: int, signum: int) -> bool:
    """Whether process `pid` has a handler for `signum` (the SigCgt mask of /proc)."""
    try:
        with open(f"/proc/{pid}/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("SigCgt:"):
                    return bool(int(line.split()[1], 16) >> (signum - 1) & 1)
    except OSError:
        pass
    return False


class StoppingTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="paper-stopping-")
        cls.results = os.path.join(cls.tmp, "results")
        make_synthetic_stores.write_all(cls.results, repetitions=2)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def stop_figures(self, signum: int, out: str) -> tuple[int, str, list[str]]:
        process = subprocess.Popen(
            [sys.executable, os.path.join(TOOLS, "figures.py"), "--results", self.results,
             "--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
            env=dict(os.environ, MPLBACKEND="Agg"))
        deadline = time.monotonic() + 120
        while not (os.path.isdir(out) and os.listdir(out)):
            if process.poll() is not None or time.monotonic() > deadline:
                self.fail(f"figures.py wrote nothing (status {process.poll()})")
            time.sleep(0.005)
        process.send_signal(signum)
        _, err = process.communicate(timeout=EXIT_BOUND_S)
        return process.returncode, err, sorted(os.listdir(out))

    def test_a_signal_while_drawing_exits_quietly_with_its_status_and_whole_files(self):
        for signum in (signal.SIGINT, signal.SIGTERM):
            with self.subTest(signal=signal.Signals(signum).name):
                out = os.path.join(self.tmp, f"figures_{signum}")
                status, err, files = self.stop_figures(signum, out)
                self.assertEqual(status, 128 + signum, err)
                self.assertNotIn("Traceback", err)
                self.assertIn(f"figures: stopped by {signal.Signals(signum).name}", err)
                self.assertFalse([f for f in files if f.endswith(".partial")], files)
                # Stopped early: not all 13 figures (26 files) were drawn.
                self.assertLess(len(files), 26, files)

    def test_a_signal_during_the_imports_exits_quietly(self):
        process = subprocess.Popen(
            [sys.executable, os.path.join(TOOLS, "report.py"), "--results", self.results,
             "--out", os.path.join(self.tmp, "report.md")],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        # Python itself catches SIGINT from its start; SIGTERM is caught once report.py's
        # first lines have run stopping.install, before its slow imports (claims, numpy).
        deadline = time.monotonic() + 30
        while not catches(process.pid, signal.SIGTERM):
            if process.poll() is not None or time.monotonic() > deadline:
                self.fail(f"report.py never installed its handlers (status {process.poll()})")
            time.sleep(0.001)
        process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=EXIT_BOUND_S)
        # Usually still importing; on a fast host it may have finished (status 0).
        self.assertIn(process.returncode, (0, 130), err)
        self.assertNotIn("Traceback", err)

    def test_write_atomically_keeps_the_old_file_when_the_writer_is_stopped(self):
        path = os.path.join(self.tmp, "kept.txt")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write("old")

        def interrupted(temporary: str) -> None:
            with open(temporary, "w", encoding="utf-8") as handle:
                handle.write("half")
            raise stopping.Stopped(signal.SIGINT)
        with self.assertRaises(stopping.Stopped):
            stopping.write_atomically(path, interrupted)
        with open(path, encoding="utf-8") as handle:
            self.assertEqual(handle.read(), "old")
        self.assertEqual(sorted(os.listdir(self.tmp)).count("kept.txt.partial"), 0)


if __name__ == "__main__":
    sys.exit(0 if unittest.main(exit=False).result.wasSuccessful() else 1)
