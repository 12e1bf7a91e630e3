#!/usr/bin/python3
"""Tests of tools/paper/store.py's reading of the definitions a store carries: its KPI columns
are the store's `kpis` table and its protocols the `protocols` table (no lists of their own),
and a store of another schema version is refused.

Plain script (exit status 0 = pass, 1 = fail), run by CTest as tools.store_kpis.
"""

from __future__ import annotations

import os
import re
import shutil
import sqlite3
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "tools", "paper"))

import make_synthetic_stores  # noqa: E402
from store import Store, StoreSchemaError, results_dir_problem  # noqa: E402


class StoreKpisTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="store-kpis-")
        self.path = make_synthetic_stores.write_all(self.tmp, repetitions=2,
                                                    only=["estimation_error"])[0]

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def edit(self, *statements: str) -> None:
        db = sqlite3.connect(self.path)
        for statement in statements:
            db.execute(statement)
        db.commit()
        db.close()

    def test_kpis_are_the_rows_of_the_kpis_table_in_column_order(self):
        db = sqlite3.connect(self.path)
        rows = db.execute("select table_name, name, unit, meaning from kpis order by rowid").fetchall()
        db.close()
        store = Store.open(self.path)
        try:
            for table in ("repetitions", "loop_results"):
                expected = {n: (u, m) for t, n, u, m in rows if t == table}
                self.assertTrue(expected, table)
                self.assertEqual(list(store.kpis(table).items()), list(expected.items()))
            self.assertEqual(store.kpis("repetitions")["mean_aoi"][0], "steps")
        finally:
            store.close()

    def test_a_kpi_the_table_defines_is_read_and_one_it_does_not_is_refused(self):
        self.edit("alter table repetitions add column energy_mj real",
                  "update repetitions set energy_mj = 2.5",
                  "insert into kpis values ('repetitions', 'energy_mj', 'mJ', 'radio energy')",
                  "delete from kpis where table_name = 'loop_results' and name = 'link_losses'")
        store = Store.open(self.path)
        try:
            point = store.points()[0].point_id
            self.assertEqual(list(store.repetition_column(point, "energy_mj")), [2.5, 2.5])
            with self.assertRaisesRegex(ValueError, "loop_results has no KPI column 'link_losses'"
                                        "; its KPIs: mean_aoi, "):
                store.loop_column(point, "link_losses")
            with self.assertRaisesRegex(ValueError, "repetitions has no KPI column 'divergence'"):
                store.repetition_column(point, "divergence")
        finally:
            store.close()

    def test_protocols_come_from_the_protocols_table_in_registry_order(self):
        # A protocol the registry adds (here a row and a point the test writes) is listed by
        # its mechanism and labelled as its row says, with no list in tools/paper to edit.
        self.edit("insert into protocols values ('max_age_poll', 'MaxAge', 'polling', 1, "
                  "'max_age', 'poll the loop of largest estimated AoI')",
                  "update points set protocol = 'max_age_poll' where point_id = "
                  "(select max(point_id) from points)")
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "tools", "paper"))
        import figures  # noqa: E402 (matplotlib; only this test needs it)
        store = Store.open(self.path)
        try:
            names = list(store.protocols())
            self.assertEqual(names[:7], ["aloha", "slotted_aloha", "adra", "round_robin", "mef",
                                         "wifresh", "pmef"])
            self.assertEqual(store.protocols()["pmef"]["label"], "pMEF")
            run = {p.protocol for p in store.points()}
            scheduled = store.protocols_run(scheduled=True)
            self.assertIn("max_age_poll", scheduled)
            self.assertEqual(scheduled, [n for n in names if n in run
                                         and store.protocols()[n]["scheduled"] == 1])
            self.assertTrue(all(store.protocols()[n]["scheduled"] == 0
                                for n in store.protocols_run(scheduled=False)))
            self.assertEqual(figures.protocol_label(store, "max_age_poll"), "MaxAge")
            self.assertEqual(figures.protocol_label(store, "unregistered"), "unregistered")
            self.assertIn(figures.protocol_style("max_age_poll"), figures.EXTRA_STYLES)
        finally:
            store.close()

    def test_divergence_is_the_flag_and_reads_state_kpis_of_a_diverged_repetition_as_inf(self):
        store = Store.open(self.path)
        point = store.points()[0]
        loop_2_class = [c for r, loop, c, _ in store.loop_column(point.point_id, "mean_aoi")
                        if r == 0 and loop == 2][0]
        store.close()
        self.assertEqual(point.divergence_threshold, 1e10)
        self.edit(f"update repetitions set diverged = 1, divergence = 'loop 2 ({loop_2_class}) "
                  f"diverged at step 63: |x|^2 = 1.3e+10' where point_id = {point.point_id} "
                  "and repetition = 0")
        store = Store.open(self.path)
        try:
            self.assertEqual(store.divergences(point.point_id), {0: (2, loop_2_class, 63)})
            cost = store.repetition_column(point.point_id, "mean_lqg_cost")
            self.assertEqual(cost[0], float("inf"))
            self.assertTrue(0 < cost[1] < float("inf"))
            self.assertTrue(all(0 < a < float("inf")
                                for a in store.repetition_column(point.point_id, "mean_aoi")))
            loops = {(r, loop): v for r, loop, _, v in
                     store.loop_column(point.point_id, "mean_estimation_error_sq")}
            self.assertEqual(loops[(0, 2)], float("inf"))
            self.assertTrue(loops[(0, 1)] < float("inf") and loops[(1, 2)] < float("inf"))
        finally:
            store.close()

    def test_a_results_directory_that_is_missing_or_a_file_is_named(self):
        self.assertIsNone(results_dir_problem(self.tmp))
        self.assertEqual(results_dir_problem(os.path.join(self.tmp, "nowhere")),
                         f"{self.tmp}/nowhere: --results: no such directory")
        self.assertRegex(results_dir_problem(self.path), r"--results: is a file, not a directory")

    def test_another_schema_version_is_refused_naming_the_file(self):
        self.edit("update meta set value = '1' where key = 'schema_version'")
        with self.assertRaisesRegex(StoreSchemaError,
                                    f"{re.escape(self.path)}: result store schema version '1'; tools/paper "
                                    "reads version 3 .* into a new --db file"):
            Store.open(self.path)


if __name__ == "__main__":
    result = unittest.main(exit=False, verbosity=2).result
    sys.exit(0 if result.wasSuccessful() else 1)
