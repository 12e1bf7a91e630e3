#!/usr/bin/python3
"""Tests of tools/paper (store.py, confidence.py, figures.py, report.py) on synthetic stores.

Plain script (exit status 0 = pass, 1 = fail), run by CTest as tools.paper_plots:
    /usr/bin/python3 tests/tools/test_paper_tools.py
It writes synthetic schema-2 stores (make_synthetic_stores.py) into a temporary directory,
runs figures.py and report.py as the lead would (subprocess, /usr/bin/python3), and checks
that every paper figure exists as PNG and SVG, that the report's claims table lists every
claim id, and that missing stores are skipped with a warning instead of a crash.
"""

from __future__ import annotations

import math
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
TOOLS = os.path.join(REPO, "tools", "paper")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
sys.path.insert(0, HERE)
sys.path.insert(0, TOOLS)

import make_synthetic_stores  # noqa: E402
import confidence  # noqa: E402
from claims import CLAIMS  # noqa: E402
from store import Store, summarise  # noqa: E402

# The paper's figure labels (fig:<name>) that figures.py must draw from complete stores.
EXPECTED_FIGURES = ["ra_mean_aoi", "adra", "ra_lqg_cost", "sch_mean_aoi", "sch_mse",
                    "sch_lqg_cost", "fractions", "error_distr", "state_evol", "norm_mse",
                    "angle_traj", "pos_traj", "mses_pend"]


def run_tool(script: str, *arguments: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=tempfile.mkdtemp(prefix="mpl-"))
    return subprocess.run([PYTHON, os.path.join(TOOLS, script), *arguments],
                          capture_output=True, text=True, env=env, timeout=600)


class PaperToolsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="paper-tools-")
        cls.results = os.path.join(cls.tmp, "results")
        make_synthetic_stores.write_all(cls.results, repetitions=3)
        cls.figures = os.path.join(cls.tmp, "figures")
        cls.report = os.path.join(cls.tmp, "report", "report.md")
        cls.figures_run = run_tool("figures.py", "--results", cls.results, "--out", cls.figures)
        cls.report_run = run_tool("report.py", "--results", cls.results, "--figures",
                                  cls.figures, "--out", cls.report)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    # ------------------------------------------------------------ full stores
    def test_figures_exit_cleanly(self):
        self.assertEqual(self.figures_run.returncode, 0,
                         self.figures_run.stdout + self.figures_run.stderr)
        self.assertNotIn("skipping", self.figures_run.stderr)

    def test_every_figure_as_png_and_svg(self):
        for name in EXPECTED_FIGURES:
            for extension in ("png", "svg"):
                path = os.path.join(self.figures, f"{name}.{extension}")
                self.assertTrue(os.path.isfile(path), f"{path} missing")
                self.assertGreater(os.path.getsize(path), 1000, f"{path} looks empty")
        with open(os.path.join(self.figures, "ra_mean_aoi.png"), "rb") as handle:
            self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")

    def test_report_has_claims_table_with_every_claim(self):
        self.assertEqual(self.report_run.returncode, 0, self.report_run.stderr)
        with open(self.report, encoding="utf-8") as handle:
            text = handle.read()
        self.assertIn("| id | claim | paper | measured (ours) | holds? | experiment | why |", text)
        self.assertGreaterEqual(len(CLAIMS), 15)
        for claim in CLAIMS:
            rows = [line for line in text.splitlines() if line.startswith(f"| `{claim.claim_id}`")]
            self.assertEqual(len(rows), 1, f"claim {claim.claim_id} not in the table once")
            self.assertRegex(rows[0], r"\*\*(yes|no|partly)\*\*",
                             f"claim {claim.claim_id} not evaluated on complete stores")

    def test_report_lists_stores_failed_points_and_relative_figures(self):
        with open(self.report, encoding="utf-8") as handle:
            text = handle.read()
        self.assertIn(make_synthetic_stores.SOFTWARE_VERSION, text)
        self.assertIn("synthetic failure: scheduler assertion", text)  # the failed point
        self.assertIn("| random_access | random_access |", text)
        self.assertIn("](../figures/sch_lqg_cost.png)", text)  # relative to the report file

    # ------------------------------------------------------------ missing stores
    def test_missing_store_is_skipped_with_a_warning(self):
        partial = os.path.join(self.tmp, "partial")
        shutil.copytree(self.results, partial)
        os.remove(os.path.join(partial, "pendulum_trajectories.sqlite"))
        os.remove(os.path.join(partial, "random_access.sqlite"))
        out = os.path.join(self.tmp, "partial-figures")
        run = run_tool("figures.py", "--results", partial, "--out", out)
        self.assertEqual(run.returncode, 0, run.stderr)
        for skipped in ("angle_traj", "pos_traj", "ra_mean_aoi", "ra_lqg_cost"):
            self.assertIn(f"skipping {skipped}", run.stderr)
            self.assertFalse(os.path.exists(os.path.join(out, f"{skipped}.png")))
        self.assertTrue(os.path.isfile(os.path.join(out, "sch_mse.svg")))
        report = os.path.join(self.tmp, "partial.md")
        run = run_tool("report.py", "--results", partial, "--figures", out, "--out", report)
        self.assertEqual(run.returncode, 0, run.stderr)
        with open(report, encoding="utf-8") as handle:
            text = handle.read()
        self.assertIn("| random_access | *missing* |", text)
        row = next(line for line in text.splitlines() if line.startswith("| `cs_ip_angle_5deg`"))
        self.assertIn("**n/a**", row)
        self.assertIn("not drawn", text)

    def test_empty_results_directory(self):
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty)
        run = run_tool("figures.py", "--results", empty, "--out", os.path.join(self.tmp, "ef"))
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertEqual(run.stderr.count("skipping"), len(EXPECTED_FIGURES))
        run = run_tool("report.py", "--results", empty, "--figures", os.path.join(self.tmp, "ef"),
                       "--out", os.path.join(self.tmp, "empty.md"))
        self.assertEqual(run.returncode, 0, run.stderr)

    # ------------------------------------------------------------ helpers
    def test_summary_student_t_half_width(self):
        # values 1..4: mean 2.5, s = sqrt(5/3); t_{0.995,3} = 5.8409 -> 5.8409 s / 2
        summary = summarise([1.0, 2.0, 3.0, 4.0])
        self.assertAlmostEqual(summary.mean, 2.5)
        self.assertAlmostEqual(summary.half_width, 5.8409 * math.sqrt(5 / 3) / 2, places=3)
        # inf (a diverged repetition) and NULL are kept out of the mean but counted
        summary = summarise([1.0, math.inf, None, 3.0])
        self.assertEqual((summary.mean, summary.n_finite, summary.n_nonfinite), (2.0, 2, 2))
        self.assertEqual(summary.maximum, math.inf)

    def test_t_quantile_fallback_agrees(self):
        for df in (1, 3, 19, 30):
            self.assertAlmostEqual(confidence._T_0995[df - 1],
                                   confidence.student_t_quantile(0.995, df), places=3)
        for df in (19, 40, 200):
            self.assertAlmostEqual(confidence.cornish_fisher_t_quantile(0.995, df),
                                   confidence.student_t_quantile(0.995, df), places=4)

    def test_store_skips_failed_points_and_decodes_traces(self):
        store = Store.open(os.path.join(self.results, "contention_free.sqlite"))
        try:
            loops = [n for n, _, _ in store.series("mean_aoi", protocol="mef")]
            self.assertNotIn(7, loops)  # the synthetic failed point
            self.assertEqual(store.status_counts().get("failed"), 1)
        finally:
            store.close()
        store = Store.open(os.path.join(self.results, "pendulum_trajectories.sqlite"))
        try:
            trace = store.traces(store.points(protocol="pmef")[0].point_id)[0]
            self.assertEqual(trace.state.shape, (2001, 4))
            self.assertEqual(trace.input.shape, (2001, 1))
            self.assertEqual((trace.steps[0], trace.steps[-1]), (500, 2500))
            self.assertEqual(trace.loop_class, "pendulum")
        finally:
            store.close()

    def test_synthetic_store_matches_the_documented_columns(self):
        # The columns docs/results-store.md names, table by table (keeps the generator honest).
        documented = {
            "meta": {"key", "value"},
            "experiment": {"id", "name", "description", "file", "scenario_text", "overrides",
                           "scenario_hash", "seed", "software_version", "created_utc"},
            "points": {"point_id", "label", "protocol", "metric", "loops", "preset",
                       "repetitions", "divergence_threshold", "status", "error"},
            "point_parameters": {"point_id", "key", "value"},
            "kpis": {"table_name", "name", "unit", "meaning"},
            "repetitions": {"point_id", "repetition", "mean_aoi", "mean_mse", "mean_nmse",
                            "mean_estimation_error_sq", "mean_lqg_cost", "max_aoi",
                            "transmissions", "deliveries", "collisions", "poll_round_trips",
                            "mean_poll_round_trip_ms", "max_poll_round_trip_ms",
                            "poll_timeouts", "late_poll_answers", "diverged",
                            "divergence", "steps_simulated"},
            "loop_results": {"point_id", "repetition", "loop", "class", "mean_aoi", "mean_mse",
                             "mean_nmse", "mean_estimation_error_sq", "mean_lqg_cost",
                             "max_aoi", "transmissions", "deliveries", "collisions",
                             "link_losses", "half_duplex_losses", "delivery_share"},
            "loop_classes": {"point_id", "class", "state_dimension", "input_dimension",
                             "spectral_radius", "noise_trace"},
            "error_model": {"point_id", "class", "age", "mse", "nmse"},
            "theory": {"point_id", "quantity", "value"},
            "traces": {"point_id", "repetition", "loop", "first_step", "steps",
                       "state_dimension", "input_dimension", "age", "state", "estimate",
                       "input"},
        }
        db = sqlite3.connect(os.path.join(self.results, "random_access.sqlite"))
        try:
            for table, columns in documented.items():
                found = {row[1] for row in db.execute(f"pragma table_info({table})")}
                self.assertEqual(found, columns, table)
        finally:
            db.close()


if __name__ == "__main__":
    result = unittest.main(exit=False, verbosity=2).result
    sys.exit(0 if result.wasSuccessful() else 1)
