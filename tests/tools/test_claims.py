#!/usr/bin/python3
"""The verdict of every claim rule (tools/paper/claims.py CLAIMS) on stores built to a known
outcome.

Plain script (exit status 0 = pass, 1 = fail), run by CTest as tools.paper_claims:
    /usr/bin/python3 tests/tools/test_claims.py
For every claim id, CASES holds stores whose KPI values are set by hand
(make_synthetic_stores.KpiPoint) so that the rule, as its docstring states it, must answer
"yes", "partly" or "no"; each claim needs at least one case of each. The thresholds below
are the paper's numbers and the rules' stated limits, written out here rather than read from
claims.py, so a changed rule fails this test instead of moving it along.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
import unittest
from dataclasses import dataclass
from typing import Callable

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(os.path.dirname(os.path.dirname(HERE)), "tools", "paper")
sys.path.insert(0, HERE)
sys.path.insert(0, TOOLS)
os.environ.setdefault("MPLBACKEND", "Agg")  # figures.Stores comes with matplotlib

from make_synthetic_stores import (KpiPoint, add_pendulum_trace, open_kpi_store,  # noqa: E402
                                   write_kpi_store)
from claims import CLAIMS  # noqa: E402
from figures import Stores  # noqa: E402

OUTCOMES = ("yes", "partly", "no")
P = KpiPoint


@dataclass
class Case:
    holds: str
    why: str  # what the stores contain that decides the verdict
    build: Callable[[str], None]  # writes the stores into a results directory


def kpis(**experiments: list[KpiPoint]) -> Callable[[str], None]:
    """Writes one store of KpiPoints per experiment."""
    def build(directory: str) -> None:
        for experiment, points in experiments.items():
            write_kpi_store(os.path.join(directory, f"{experiment}.sqlite"), experiment, points)
    return build


# ----------------------------------------------------------------- contention_free KPIs
def pair(better: str, worse: str, column: str, values: dict[int, tuple[float, float]],
         **better_extra) -> list[KpiPoint]:
    """`better` and `worse` at each N with `column` = values[N] = (better's, worse's)."""
    points = []
    for n, (good, bad) in values.items():
        points += [P(better, n, **{column: good}, **better_extra), P(worse, n, **{column: bad})]
    return points


def percentage_cases(better, worse, column, paper_fraction) -> list[Case]:
    """Rule: yes if `better` is lower at N = 15 and the largest reduction over N is at least
    half the paper's; partly if only lower at N = 15; no if not lower at N = 15."""
    big, small = 1 - 0.6 * paper_fraction, 1 - 0.4 * paper_fraction  # 60 % / 40 % of paper's
    cases = [
        Case("yes", "60 % of the paper's reduction at N = 15, none at N = 5",
             kpis(contention_free=pair(better, worse, column,
                                       {5: (100, 100), 15: (100 * big, 100)}))),
        Case("yes", "largest reduction (at N = 5) counts though N = 15's is small",
             kpis(contention_free=pair(better, worse, column,
                                       {5: (100 * big, 100), 15: (99, 100)}))),
        Case("partly", "lower at N = 15, but 40 % of the paper's reduction at most",
             kpis(contention_free=pair(better, worse, column,
                                       {5: (100 * small, 100), 15: (99, 100)}))),
        Case("no", "higher at N = 15 despite a large reduction at N = 5",
             kpis(contention_free=pair(better, worse, column, {5: (50, 100), 15: (101, 100)}))),
    ]
    if column == "mean_lqg_cost":
        cases += [
            Case("no", f"{better} diverged in one repetition at N = 15 (mean cost inf), "
                 "though its finite repetitions are half the cost",
                 kpis(contention_free=pair(better, worse, column, {15: (50, 100)}, diverged=1))),
            Case("yes", f"{worse} diverged in one repetition at N = 15",
                 kpis(contention_free=[P(better, 15, mean_lqg_cost=100),
                                       P(worse, 15, mean_lqg_cost=50, diverged=1)])),
        ]
    return cases


def mef_rr(mef_mse, mef_aoi, rr_mse=2.0, rr_aoi=8.0):
    return kpis(contention_free=[P("mef", 15, mean_mse=mef_mse, mean_aoi=mef_aoi),
                                 P("round_robin", 15, mean_mse=rr_mse, mean_aoi=rr_aoi)])


def aoi_at(values: dict[int, dict[str, float]]) -> Callable[[str], None]:
    """contention_free with mean_aoi = values[N][protocol]."""
    return kpis(contention_free=[P(p, n, mean_aoi=v) for n, row in values.items()
                                 for p, v in row.items()])


def rr_aoi(deviation_at: dict[int, float], theory=True):
    """RR at each N with mean AoI (N+1)/2 · (1 + deviation), theory.mean_aoi (N+1)/2 stored."""
    return kpis(contention_free=[
        P("round_robin", n, mean_aoi=(n + 1) / 2 * (1 + d),
          theory={"mean_aoi": (n + 1) / 2} if theory else {})
        for n, d in deviation_at.items()])


EQUAL = None  # every loop the same share: 1/3 per class
FAVOUR_HARD = {"easy": 0.2, "mid": 0.3, "hard": 0.5}


def shares(rr, wifresh, mef, pmef, small_n=None):
    """contention_free at N = 15 with these class shares; with `small_n`, N = 5 points with
    those shares for every protocol as well (the rule reads the largest N only)."""
    points = [P(p, 15, class_shares=s) for p, s in
              (("round_robin", rr), ("wifresh", wifresh), ("mef", mef), ("pmef", pmef))]
    if small_n is not None:
        points += [P(p, 5, class_shares=small_n) for p in ("round_robin", "wifresh", "mef", "pmef")]
    return kpis(contention_free=points)


# ------------------------------------------------------------------ random_access KPIs
RA_N = (3, 5, 8, 15)


def adra_sa(adra_lower_at: set[int]):
    """SA mean AoI 20 at every N of RA_N; ADRA 15 where listed, 25 elsewhere."""
    return kpis(random_access=[P("slotted_aloha", n, mean_aoi=20) for n in RA_N] +
                [P("adra", n, mean_aoi=15 if n in adra_lower_at else 25) for n in RA_N])


def below_theory(above: set[tuple[str, int]]):
    """SA and ADRA at N = 3, 8, theory.mean_aoi 20; measured 18 except 22 at `above`."""
    return kpis(random_access=[
        P(p, n, mean_aoi=22 if (p, n) in above else 18, theory={"mean_aoi": 20})
        for p in ("slotted_aloha", "adra") for n in (3, 8)])


def diverging(protocol, at: dict[int, dict]):
    """`protocol` at N = 3, 8, 12, 15; the KpiPoint fields at[N] where given (LQG 100 else)."""
    return kpis(random_access=[P(protocol, n, **at.get(n, {})) for n in (3, 8, 12, 15)])


def max_aoi(aloha, sa):
    return kpis(random_access=[P("aloha", 3, max_aoi=aloha), P("slotted_aloha", 3, max_aoi=sa)])


def free_vs_based(free: dict[int, float], sa: dict[int, float], adra=None, **sa_extra):
    """Every contention-free protocol's LQG cost free[N] (RR's free[N] + 1: the worst);
    SA's sa[N] and ADRA's adra[N] (default sa[N] + 1)."""
    adra = adra or {n: c + 1 for n, c in sa.items()}
    return kpis(
        contention_free=[P(p, n, mean_lqg_cost=c + (p == "round_robin")) for n, c in free.items()
                         for p in ("round_robin", "mef", "wifresh", "pmef")],
        random_access=[P("slotted_aloha", n, mean_lqg_cost=c, **sa_extra) for n, c in sa.items()]
        + [P("adra", n, mean_lqg_cost=c) for n, c in adra.items()])


# ------------------------------------------------------------------------- pendulum
PENDULUM_CLASSES = ("easy", "pendulum", "hard")  # N = 3: loop 2 is the pendulum


def trajectories(angles: dict[str, list[float]], positions: dict[str, float] | None = None,
                 **trace_extra):
    """pendulum_trajectories with MEF and pMEF at N = 3; the pendulum loop's trace of
    repetition r has |φ| peaking at angles[protocol][r] degrees, |ξ| at positions[protocol]."""
    positions = positions or {}
    def build(directory):
        store, ids = open_kpi_store(
            os.path.join(directory, "pendulum_trajectories.sqlite"), "pendulum_trajectories",
            [P(p, 3, classes=PENDULUM_CLASSES) for p in angles])
        for point_id, protocol in zip(ids, angles):
            for repetition, angle in enumerate(angles[protocol]):
                add_pendulum_trace(store, point_id, repetition, 2, angle_deg=angle,
                                   position_m=positions.get(protocol, 0.1), **trace_extra)
        store.close()
    return build


def nmse_curves(ip):
    """pendulum store whose error models are nMSE(Δ) = Δ (easy), 3Δ (hard) and ip(Δ) (IP),
    all 1 at Δ = 1 (fig. norm_mse)."""
    def build(directory):
        store, (point_id,) = open_kpi_store(os.path.join(directory, "pendulum.sqlite"),
                                            "pendulum", [P("pmef", 3, classes=PENDULUM_CLASSES)])
        ages = range(1, 31)
        for loop_class, curve in (("easy", lambda a: a), ("hard", lambda a: 3 * a),
                                  ("pendulum", ip)):
            store.replace_error_model(point_id, loop_class,
                                      [1.0 if a == 1 else curve(a) for a in ages])
        store.close()
    return build


def hard_nmse(rr, mef, wifresh, pmef, others_reversed=False):
    """pendulum store: each protocol's I_hard loops at this nMSE; with others_reversed, I_easy
    and the IP in the opposite order (they must not matter)."""
    hard = {"round_robin": rr, "mef": mef, "wifresh": wifresh, "pmef": pmef}
    return kpis(pendulum=[
        P(p, 3, classes=PENDULUM_CLASSES,
          class_nmse={"hard": v, "easy": 10 - v if others_reversed else 1.0, "pendulum": 1.0})
        for p, v in hard.items()])


def raw_mse(ip_share_mse: dict[str, float], ip_share_nmse=0.3, **raw_extra):
    """pendulum_raw_mse (metric mse) and pendulum (nmse), MEF and pMEF at N = 3: the IP's
    share of deliveries ip_share_mse[protocol] and ip_share_nmse, the rest to the others."""
    def point(protocol, share, metric, **extra):
        rest = (1 - share) / 2
        return P(protocol, 3, classes=PENDULUM_CLASSES, metric=metric,
                 class_shares={"easy": rest, "pendulum": share, "hard": rest}, **extra)
    return kpis(
        pendulum_raw_mse=[point(p, s, "mse", **raw_extra) for p, s in ip_share_mse.items()],
        pendulum=[point(p, ip_share_nmse, "nmse") for p in ip_share_mse])


# ------------------------------------------------------------------------ the cases
CASES: dict[str, list[Case]] = {
    # Paper numbers: pMEF −21 % LQG and −18 % MSE against WiFresh, MEF −47 % LQG against RR.
    "cf_pmef_wifresh_lqg": percentage_cases("pmef", "wifresh", "mean_lqg_cost", 0.21),
    "cf_pmef_wifresh_mse": percentage_cases("pmef", "wifresh", "mean_mse", 0.18),
    "cf_mef_rr_lqg": percentage_cases("mef", "round_robin", "mean_lqg_cost", 0.47),
    "cf_mef_rr_mse_vs_aoi": [
        Case("yes", "MEF's MSE below RR's, its AoI above", mef_rr(1.0, 12.0)),
        Case("partly", "MEF's MSE below RR's, its AoI below too", mef_rr(1.0, 7.0)),
        Case("no", "MEF's MSE above RR's though its AoI is above", mef_rr(2.5, 12.0)),
    ],
    "cf_wifresh_lowest_aoi": [
        Case("yes", "lowest at N = 5 and 15, 25 % below pMEF at N = 15", aoi_at({
            5: {"round_robin": 3, "mef": 4, "wifresh": 2, "pmef": 2.5},
            15: {"round_robin": 8, "mef": 12, "wifresh": 6, "pmef": 8}})),
        Case("partly", "lowest at every N but only 5 % below pMEF at N = 15", aoi_at({
            5: {"round_robin": 3, "mef": 4, "wifresh": 2, "pmef": 2.5},
            15: {"round_robin": 8, "mef": 12, "wifresh": 7.6, "pmef": 8}})),
        Case("partly", "25 % below at N = 15 but tied with pMEF at N = 5", aoi_at({
            5: {"round_robin": 3, "mef": 4, "wifresh": 2, "pmef": 2},
            15: {"round_robin": 8, "mef": 12, "wifresh": 6, "pmef": 8}})),
        Case("no", "pMEF lower at N = 15", aoi_at({
            5: {"round_robin": 3, "mef": 4, "wifresh": 2, "pmef": 2.5},
            15: {"round_robin": 8, "mef": 12, "wifresh": 7, "pmef": 6}})),
    ],
    # Rule limits: |deviation| ≤ 5 % yes, ≤ 15 % partly.
    "cf_rr_aoi_theory": [
        Case("yes", "2 % above (N+1)/2 at N = 3 and 15", rr_aoi({3: 0.02, 15: 0.02})),
        Case("yes", "(N+1)/2 itself when no theory row is stored",
             rr_aoi({3: 0.0, 15: -0.03}, theory=False)),
        Case("partly", "10 % below at N = 3, 1 % at N = 15", rr_aoi({3: -0.10, 15: 0.01})),
        Case("no", "20 % above at N = 3", rr_aoi({3: 0.20, 15: 0.01})),
    ],
    # Rule limits: MEF > 20 and RR < 10 at N = 15.
    "cf_mef_aoi_above_rr": [
        Case("yes", "MEF 25, RR 8", aoi_at({15: {"mef": 25, "round_robin": 8}})),
        Case("partly", "MEF 15 > RR 8 but not above 20",
             aoi_at({15: {"mef": 15, "round_robin": 8}})),
        Case("partly", "MEF 25 > RR 12 but RR not below 10",
             aoi_at({15: {"mef": 25, "round_robin": 12}})),
        Case("no", "MEF 8 below RR 8.5", aoi_at({15: {"mef": 8, "round_robin": 8.5}})),
    ],
    # Rule limit: |share − 1/3| ≤ 0.05 is equal; I_hard > 1/3 + 0.05 and > I_easy favoured.
    "cf_class_shares": [
        Case("yes", "RR, WiFresh equal; MEF, pMEF favour I_hard at N = 15 (N = 5 reversed)",
             shares(EQUAL, EQUAL, FAVOUR_HARD, FAVOUR_HARD,
                    small_n={"easy": 0.5, "mid": 0.3, "hard": 0.2})),
        Case("partly", "RR and MEF behave; WiFresh favours I_hard, pMEF is equal",
             shares(EQUAL, FAVOUR_HARD, FAVOUR_HARD, EQUAL)),
        Case("no", "only RR behaves", shares(EQUAL, FAVOUR_HARD, EQUAL, EQUAL)),
    ],
    "ra_adra_beats_sa": [
        Case("yes", "ADRA below SA at all 4 N", adra_sa(set(RA_N))),
        Case("partly", "ADRA below SA at 3 of 4 N", adra_sa({5, 8, 15})),
        Case("no", "ADRA below SA at 2 of 4 N (half)", adra_sa({8, 15})),
    ],
    "ra_below_theory": [
        Case("yes", "all 4 SA/ADRA points below theory", below_theory(set())),
        Case("partly", "3 of 4 below", below_theory({("adra", 3)})),
        Case("no", "2 of 4 below (half)", below_theory({("adra", 3), ("slotted_aloha", 3)})),
    ],
    # Rule: a repetition diverged when the simulator flagged it (docs/divergence.md); a large
    # cost without the flag is not a second definition.
    "ra_sa_diverges_n8": [
        Case("yes", "one flagged inf repetition at N = 8",
             diverging("slotted_aloha", {8: {"diverged": 1}})),
        Case("no", "LQG cost 1e12 at N = 3, not flagged",
             diverging("slotted_aloha", {3: {"mean_lqg_cost": 1e12}})),
        Case("partly", "diverged at N = 12 and 15 only",
             diverging("slotted_aloha", {12: {"diverged": 1}, 15: {"diverged": 3}})),
        Case("no", "never: costs up to 1e9",
             diverging("slotted_aloha", {15: {"mean_lqg_cost": 1e9}})),
    ],
    "ra_adra_diverges_n15": [
        Case("yes", "one diverged repetition at N = 15", diverging("adra", {15: {"diverged": 1}})),
        Case("partly", "diverged at N = 8 only", diverging("adra", {8: {"diverged": 2}})),
        Case("no", "never", diverging("adra", {})),
    ],
    # Rule limit: ALOHA's max AoI ≥ 190 (the paper's 1900 within a factor 10) and above SA's.
    "ra_aloha_max_aoi": [
        Case("yes", "ALOHA 1900, SA 60", max_aoi(1900, 60)),
        Case("partly", "ALOHA 150 above SA 60 but below 190", max_aoi(150, 60)),
        Case("no", "ALOHA 150 below SA 200", max_aoi(150, 200)),
        Case("no", "ALOHA 1900 below SA 2000", max_aoi(1900, 2000)),
    ],
    "cf_beats_cb_lqg": [
        Case("yes", "worst contention-free 101 below best contention-based 200 at N = 3, 8, 15",
             free_vs_based({3: 100, 8: 100, 15: 100}, {3: 200, 8: 200, 15: 200})),
        Case("yes", "SA's finite repetitions (50) are lower, but one diverged at every N: "
             "ADRA's 200 is the best contention-based",
             free_vs_based({3: 100, 8: 100, 15: 100}, {3: 50, 8: 50, 15: 50},
                           {3: 200, 8: 200, 15: 200}, diverged=1)),
        Case("partly", "below at N = 8 and 15, above at N = 3",
             free_vs_based({3: 300, 8: 100, 15: 100}, {3: 200, 8: 200, 15: 200})),
        Case("no", "below at N = 15 only",
             free_vs_based({3: 300, 8: 300, 15: 100}, {3: 200, 8: 200, 15: 200})),
    ],
    # Rule limit: |φ| ≤ 5° over steps 500..2500.
    "cs_ip_angle_5deg": [
        Case("yes", "pMEF's 3 traces peak at 3°, 4°, 4.9°", trajectories({"pmef": [3, 4, 4.9]})),
        Case("yes", "20° only before step 500 and after 2500",
             trajectories({"pmef": [3, 3, 3]}, first_step=0, steps=3000, outside_angle_deg=20)),
        Case("partly", "2 of 3 traces within 5°", trajectories({"pmef": [3, 4, 7]})),
        Case("no", "1 of 3 traces within 5° (MEF's within 5° do not count)",
             trajectories({"pmef": [3, 6, 7], "mef": [1, 1, 1]})),
    ],
    "cs_pmef_tighter_than_mef": [
        Case("yes", "pMEF's largest |φ| 2° < MEF's 4° and |ξ| 0.1 m < 0.3 m",
             trajectories({"mef": [4, 1, 1], "pmef": [2, 2, 1]}, {"mef": 0.3, "pmef": 0.1})),
        Case("partly", "pMEF's |φ| smaller, its |ξ| 0.5 m larger",
             trajectories({"mef": [4, 1, 1], "pmef": [2, 2, 1]}, {"mef": 0.3, "pmef": 0.5})),
        Case("no", "pMEF's |φ| 4° and |ξ| 0.3 m larger than MEF's",
             trajectories({"mef": [2, 1, 1], "pmef": [4, 1, 1]}, {"mef": 0.1, "pmef": 0.3})),
        Case("no", "equal extremes are not smaller",
             trajectories({"mef": [3, 1, 1], "pmef": [3, 1, 1]}, {"mef": 0.2, "pmef": 0.2})),
    ],
    # Rule: Δ = 2..30 (29 values) with nMSE_easy < nMSE_IP < nMSE_hard; Δ = 1 (all 1) ignored.
    "cs_ip_nmse_between": [
        Case("yes", "IP nMSE 2Δ at every Δ ≥ 2", nmse_curves(lambda a: 2 * a)),
        Case("partly", "IP above I_hard for Δ ≥ 21 (between at 19 of 29)",
             nmse_curves(lambda a: 2 * a if a <= 20 else 4 * a)),
        Case("no", "IP above I_hard for Δ ≥ 11 (between at 9 of 29)",
             nmse_curves(lambda a: 2 * a if a <= 10 else 4 * a)),
    ],
    "cs_hard_nmse_control_aware": [
        Case("yes", "I_hard: MEF 2 < RR 4, pMEF 1.5 < WiFresh 3 (I_easy ordered the other way)",
             hard_nmse(rr=4, mef=2, wifresh=3, pmef=1.5, others_reversed=True)),
        Case("partly", "MEF 2 < RR 4, pMEF 3.5 > WiFresh 3",
             hard_nmse(rr=4, mef=2, wifresh=3, pmef=3.5)),
        Case("no", "MEF 5 > RR 4, pMEF 3.5 > WiFresh 3 (I_easy ordered as yes)",
             hard_nmse(rr=4, mef=5, wifresh=3, pmef=3.5, others_reversed=True)),
    ],
    # Rule: the IP's share under mse at most half its share under nMSE, or IP loops diverge.
    "cs_raw_mse_starves": [
        Case("yes", "IP share 0.1 under mse against 0.3 under nMSE for MEF and pMEF",
             raw_mse({"mef": 0.1, "pmef": 0.1})),
        Case("yes", "IP shares unchanged, but the IP loops diverge under mse",
             raw_mse({"mef": 0.3, "pmef": 0.3}, diverged=1, diverging_class="pendulum")),
        Case("partly", "MEF's IP share halves, pMEF's stays", raw_mse({"mef": 0.1, "pmef": 0.3})),
        Case("partly", "both drop, to 0.25 (not half)", raw_mse({"mef": 0.25, "pmef": 0.25})),
        Case("no", "IP share unchanged, nothing diverges", raw_mse({"mef": 0.3, "pmef": 0.3})),
        Case("no", "IP share unchanged; an I_hard loop, not an IP, diverges under mse",
             raw_mse({"mef": 0.3, "pmef": 0.3}, diverged=1, diverging_class="hard")),
    ],
}


class ClaimVerdictsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="paper-claims-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def verdict(self, claim, case, index):
        directory = os.path.join(self.tmp, f"{claim.claim_id}-{index}")
        os.makedirs(directory)
        case.build(directory)
        stores = Stores(directory)
        try:
            return claim.evaluate(stores)
        finally:
            stores.close()

    def test_every_claim_has_yes_partly_and_no_cases(self):
        ids = [claim.claim_id for claim in CLAIMS]
        self.assertEqual(len(ids), len(set(ids)), "claim ids repeat")
        self.assertEqual(sorted(CASES), sorted(ids), "CASES and CLAIMS name different claims")
        for claim_id, cases in CASES.items():
            self.assertEqual({c.holds for c in cases}, set(OUTCOMES), claim_id)

    def test_every_rule_gives_the_constructed_verdict(self):
        for claim in CLAIMS:
            for index, case in enumerate(CASES.get(claim.claim_id, [])):
                with self.subTest(claim=claim.claim_id, case=case.why):
                    verdict = self.verdict(claim, case, index)
                    self.assertEqual(verdict.holds, case.holds,
                                     f"{claim.claim_id}: {case.why}; measured {verdict.measured}")

    def test_every_claim_is_na_without_stores(self):
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty)
        stores = Stores(empty)
        try:
            for claim in CLAIMS:
                verdict = claim.evaluate(stores)
                self.assertEqual(verdict.holds, "n/a", claim.claim_id)
                self.assertTrue(verdict.measured.startswith("no data"), claim.claim_id)
        finally:
            stores.close()


if __name__ == "__main__":
    result = unittest.main(exit=False, verbosity=2).result
    sys.exit(0 if result.wasSuccessful() else 1)
