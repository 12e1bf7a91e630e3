"""The paper's headline claims (protocol-notes.md "Headline claims to reproduce"), each with
the rule that decides from the result stores whether it holds.

Every claim is a `Claim`: an id (stable, used by report.py's explanation dict), the claim,
the paper's number, the experiments it reads, the rule in words, and `evaluate(stores)`
returning a `Verdict` (our measured number as text and "yes" / "partly" / "no"). A claim
whose store or points are missing evaluates to "n/a" instead of failing.

The claims are qualitative reproductions ("with our own numbers", protocol-notes.md), so the
percentage rules accept a smaller effect: "yes" needs the same sign and at least half the
paper's size, "partly" the same sign only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from store import Store, Summary

# A repetition counts as diverged when the simulator flagged it (its `diverged` column: a
# state's |x|^2 passed the point's run.divergence_threshold, docs/divergence.md): the one
# definition that ncsmac, the store and this report share.
REFERENCE_LOOPS = 15  # the paper's largest network, where "up to" effects are largest
EQUAL_SHARE_TOLERANCE = 0.05  # fig. fractions: |class share − 1/#classes| for "equal"
ANGLE_BOUND_DEG = 5.0
PENDULUM_ANGLE_INDEX = 2      # x = [ξ, ξ̇, φ, φ̇]
PENDULUM_POSITION_INDEX = 0
PENDULUM_STEPS = (500, 2500)


class NoData(Exception):
    """The inputs a claim needs are missing."""


@dataclass
class Verdict:
    measured: str
    holds: str  # "yes", "partly", "no" or "n/a"


@dataclass
class Claim:
    claim_id: str
    text: str
    paper: str
    experiments: tuple[str, ...]
    evaluate_fn: Callable  # its docstring states the rule

    @property
    def rule(self) -> str:
        return self.evaluate_fn.__doc__ or ""

    def evaluate(self, stores) -> Verdict:
        try:
            return self.evaluate_fn(stores)
        except NoData as missing:
            return Verdict(f"no data ({missing})", "n/a")


# ------------------------------------------------------------------------------ helpers
def get_store(stores, experiment: str) -> Store:
    store = stores.optional(experiment)
    if store is None:
        raise NoData(f"{experiment}.sqlite missing")
    return store


def kpi_by_loops(store: Store, protocol: str, column: str) -> dict[int, Summary]:
    return {n: s for n, s, _ in store.series(column, protocol=protocol) if s.n_total}


def at_loops(series: dict[int, Summary], n: int, what: str) -> Summary:
    if n not in series:
        raise NoData(f"{what} has no done point at N={n}")
    return series[n]


def mean_or_inf(summary: Summary) -> float:
    """A point's mean, or inf when a repetition's value was not finite (a diverged LQG cost):
    such a point is worse than any finite one."""
    return math.inf if summary.n_nonfinite else summary.mean


def reduction(better: float, worse: float) -> float:
    """Relative reduction (worse − better) / worse; positive when `better` is lower, 1 when
    only `worse` is infinite, nan when both are or either is nan."""
    if math.isnan(better) or math.isnan(worse) or worse == 0 or \
            (math.isinf(better) and math.isinf(worse)):
        return math.nan
    if math.isinf(worse):
        return 1.0
    return (worse - better) / worse


def fraction_verdict(hits: int, total: int) -> str:
    """"yes" if every case holds, "partly" if more than half do, "no" otherwise."""
    if total == 0:
        return "n/a"
    if hits == total:
        return "yes"
    return "partly" if hits > total / 2 else "no"


def percent(value: float) -> str:
    return "n/a" if not math.isfinite(value) else f"{100 * value:.1f} %"


def diverged_repetitions(store: Store, point_id: int) -> tuple[int, int, float]:
    """(diverged, total, largest LQG cost of the others) of a point's repetitions."""
    flags = store.repetition_column(point_id, "diverged")
    costs = store.repetition_column(point_id, "mean_lqg_cost")
    controlled = costs[(flags != 1) & ~np.isnan(costs)]
    largest = float(controlled.max()) if controlled.size else math.nan
    return int(np.sum(flags == 1)), len(costs), largest


# ------------------------------------------------------------------------------ rules
def percentage_claim(better: str, worse: str, column: str, paper_fraction: float):
    """Rule for "`better` beats `worse` in `column` by up to paper_fraction": measured is the
    reduction at N = 15 and the largest over N; yes if better is lower at N = 15 and the
    largest reduction is ≥ half the paper's, partly if only lower at N = 15. A point with a
    non-finite repetition (diverged) counts as infinite, worse than any finite one."""
    def evaluate(stores) -> Verdict:
        store = get_store(stores, "contention_free")
        good, bad = kpi_by_loops(store, better, column), kpi_by_loops(store, worse, column)
        at_reference = reduction(mean_or_inf(at_loops(good, REFERENCE_LOOPS, better)),
                                 mean_or_inf(at_loops(bad, REFERENCE_LOOPS, worse)))
        per_n = {n: reduction(mean_or_inf(good[n]), mean_or_inf(bad[n]))
                 for n in good if n in bad}
        best_n = max(per_n, key=lambda n: per_n[n] if math.isfinite(per_n[n]) else -math.inf)
        measured = (f"{percent(at_reference)} at N={REFERENCE_LOOPS}; largest "
                    f"{percent(per_n[best_n])} at N={best_n}")
        if not at_reference > 0:
            return Verdict(measured, "no")
        return Verdict(measured, "yes" if per_n[best_n] >= paper_fraction / 2 else "partly")
    evaluate.__doc__ = (
        f"Reduction of {column} from {worse} to {better} at N = {REFERENCE_LOOPS} and the "
        f"largest over N: yes if {better} is lower at N = {REFERENCE_LOOPS} and the largest "
        f"reduction is at least {100 * paper_fraction / 2:.1f} % (half the paper's "
        f"{100 * paper_fraction:.0f} %); partly if only lower at N = {REFERENCE_LOOPS}; "
        "no otherwise. A point with a diverged (non-finite) repetition counts as infinite.")
    return evaluate


def wifresh_lowest_aoi(stores) -> Verdict:
    """yes: WiFresh has the lowest mean AoI at every N and ≥ 10 % below the next best at
    N = 15; partly: lowest at N = 15 only or by less; no: not lowest at N = 15."""
    store = get_store(stores, "contention_free")
    series = {p: kpi_by_loops(store, p, "mean_aoi")
              for p in ("round_robin", "mef", "wifresh", "pmef")}
    wifresh = series["wifresh"]
    lowest_at, gaps = [], {}
    for n in sorted(wifresh):
        others = [s[n].mean for p, s in series.items() if p != "wifresh" and n in s]
        if others:
            gaps[n] = reduction(wifresh[n].mean, min(others))
            if gaps[n] > 0:
                lowest_at.append(n)
    if REFERENCE_LOOPS not in gaps:
        raise NoData(f"no WiFresh and competitor at N={REFERENCE_LOOPS}")
    gap = gaps[REFERENCE_LOOPS]
    measured = (f"{percent(gap)} below the next best at N={REFERENCE_LOOPS}; lowest at "
                f"{len(lowest_at)}/{len(gaps)} N")
    if gap <= 0:
        return Verdict(measured, "no")
    return Verdict(measured, "yes" if gap >= 0.10 and len(lowest_at) == len(gaps) else "partly")


def rr_matches_theory(stores) -> Verdict:
    """Largest |measured / (N+1)/2 − 1| over N (theory.mean_aoi where stored): yes ≤ 5 %,
    partly ≤ 15 %, no otherwise."""
    store = get_store(stores, "contention_free")
    deviations = {}
    for point in store.points(done_only=True, protocol="round_robin"):
        theory = store.theory(point.point_id).get("mean_aoi", (point.loops + 1) / 2)
        deviations[point.loops] = store.summary(point.point_id, "mean_aoi").mean / theory - 1
    if not deviations:
        raise NoData("no done round_robin points")
    worst = max(deviations, key=lambda n: abs(deviations[n]))
    deviation = abs(deviations[worst])
    verdict = "yes" if deviation <= 0.05 else "partly" if deviation <= 0.15 else "no"
    return Verdict(f"largest deviation {percent(deviations[worst])} (N={worst})", verdict)


def mef_aoi_above_rr(stores) -> Verdict:
    """At N = 15: yes if MEF > 20 and RR < 10; partly if MEF > RR without both thresholds;
    no if MEF ≤ RR."""
    store = get_store(stores, "contention_free")
    mef = at_loops(kpi_by_loops(store, "mef", "mean_aoi"), REFERENCE_LOOPS, "mef").mean
    rr = at_loops(kpi_by_loops(store, "round_robin", "mean_aoi"), REFERENCE_LOOPS,
                  "round_robin").mean
    measured = f"MEF {mef:.1f}, RR {rr:.1f} at N={REFERENCE_LOOPS}"
    if mef <= rr:
        return Verdict(measured, "no")
    return Verdict(measured, "yes" if mef > 20 and rr < 10 else "partly")


def class_shares(stores) -> Verdict:
    """At the largest N: RR and WiFresh give every class 1/#classes ± 0.05; MEF and pMEF give
    I_hard more than 1/#classes + 0.05 and more than I_easy. yes if all four protocols
    behave so, partly if at least two do, no otherwise."""
    store = get_store(stores, "contention_free")
    results, texts = [], []
    for protocol in ("round_robin", "wifresh", "mef", "pmef"):
        points = store.points(done_only=True, protocol=protocol)
        if not points:
            continue
        point = max(points, key=lambda p: p.loops)
        shares = {c: s.mean for c, s in store.class_share(point.point_id).items()}
        if not shares:
            continue
        equal = 1 / len(shares)
        if protocol in ("round_robin", "wifresh"):
            results.append(max(abs(v - equal) for v in shares.values()) <= EQUAL_SHARE_TOLERANCE)
        else:
            hard, easy = shares.get("hard", math.nan), shares.get("easy", math.nan)
            results.append(hard > equal + EQUAL_SHARE_TOLERANCE and hard > easy)
        texts.append(f"{protocol} hard {shares.get('hard', math.nan):.2f}")
    if not results:
        raise NoData("no delivery shares")
    verdict = "yes" if all(results) and len(results) == 4 else \
        "partly" if sum(results) >= 2 else "no"
    return Verdict("; ".join(texts) + f" (equal = {equal:.2f})", verdict)


def adra_beats_sa(stores) -> Verdict:
    """Share of N where ADRA's measured mean AoI is below SA's: yes if at every N, partly if
    at more than half, no otherwise."""
    store = get_store(stores, "random_access")
    sa = kpi_by_loops(store, "slotted_aloha", "mean_aoi")
    adra = kpi_by_loops(store, "adra", "mean_aoi")
    common = sorted(set(sa) & set(adra))
    if not common:
        raise NoData("no N with both SA and ADRA")
    hits = [n for n in common if adra[n].mean < sa[n].mean]
    gain = reduction(adra[common[-1]].mean, sa[common[-1]].mean)
    return Verdict(f"lower at {len(hits)}/{len(common)} N; {percent(gain)} at N={common[-1]}",
                   fraction_verdict(len(hits), len(common)))


def measured_below_theory(stores) -> Verdict:
    """Share of SA and ADRA points whose measured mean AoI is below theory.mean_aoi: yes if
    all, partly if more than half, no otherwise."""
    store = get_store(stores, "random_access")
    hits = total = 0
    ratios = []
    for protocol in ("slotted_aloha", "adra"):
        for point in store.points(done_only=True, protocol=protocol):
            theory = store.theory(point.point_id).get("mean_aoi")
            if theory is None or not math.isfinite(theory):
                continue
            measured = store.summary(point.point_id, "mean_aoi").mean
            total += 1
            hits += measured < theory
            ratios.append(measured / theory)
    if not total:
        raise NoData("no SA/ADRA points with theory.mean_aoi")
    return Verdict(f"below at {hits}/{total} points; measured/theory "
                   f"{min(ratios):.2f}..{max(ratios):.2f}", fraction_verdict(hits, total))


def first_divergence(store: Store, protocol: str) -> tuple[int | None, dict[int, tuple]]:
    """Smallest N with a diverged repetition, and (diverged, total, largest cost) per N."""
    per_n = {p.loops: diverged_repetitions(store, p.point_id)
             for p in store.points(done_only=True, protocol=protocol)}
    if not per_n:
        raise NoData(f"no done {protocol} points")
    diverging = [n for n, (d, _, _) in per_n.items() if d]
    return (min(diverging) if diverging else None), per_n


def divergence_text(counts: tuple[int, int, float]) -> str:
    """"3/20 diverged, the others' LQG cost up to 4.2e+06" of diverged_repetitions' tuple."""
    diverged, total, largest = counts
    others = f", the others' LQG cost up to {largest:.3g}" if math.isfinite(largest) else ""
    return f"{diverged}/{total} diverged{others}"


def sa_diverges(stores) -> Verdict:
    """yes if SA has a diverged repetition (the simulator's flag) at some N ≤ 8; partly if
    only at larger N; no if never."""
    store = get_store(stores, "random_access")
    first, per_n = first_divergence(store, "slotted_aloha")
    at8 = per_n.get(8)
    text = (f"N=8: {divergence_text(at8)}; " if at8 else "") + \
        f"first divergence at N={first}"
    return Verdict(text, "no" if first is None else "yes" if first <= 8 else "partly")


def adra_diverges(stores) -> Verdict:
    """yes if ADRA has a diverged repetition at N = 15; partly if only at other N; no if never."""
    store = get_store(stores, "random_access")
    first, per_n = first_divergence(store, "adra")
    at15 = per_n.get(REFERENCE_LOOPS)
    text = (f"N={REFERENCE_LOOPS}: {divergence_text(at15)}; "
            if at15 else "") + f"first divergence at N={first}"
    if at15 and at15[0]:
        return Verdict(text, "yes")
    return Verdict(text, "no" if first is None else "partly")


def aloha_max_aoi(stores) -> Verdict:
    """Largest instantaneous AoI of pure ALOHA at N = 3 over the repetitions: yes if ≥ 190
    (the paper's 1900 within a factor 10) and above SA's; partly if only above SA's."""
    store = get_store(stores, "random_access")
    def largest(protocol):
        points = store.points(done_only=True, protocol=protocol, loops=3)
        if not points:
            raise NoData(f"no done {protocol} point at N=3")
        values = store.repetition_column(points[0].point_id, "max_aoi")
        return float(np.nanmax(values)) if values.size else math.nan
    aloha = largest("aloha")
    try:
        sa = largest("slotted_aloha")
    except NoData:
        sa = math.nan
    text = f"ALOHA {aloha:.0f}, SA {sa:.0f} (max AoI, N=3)"
    above_sa = not math.isfinite(sa) or aloha > sa
    return Verdict(text, "yes" if aloha >= 190 and above_sa else "partly" if above_sa else "no")


def contention_free_beats_based(stores) -> Verdict:
    """Share of N where the worst contention-free mean LQG cost is below the best
    contention-based (SA, ADRA) one (a point with an infinite repetition counts as worse than
    any): yes if at every common N, partly if at more than half, no otherwise."""
    free = get_store(stores, "contention_free")
    based = get_store(stores, "random_access")
    worst_free, best_based = {}, {}
    for protocol in ("round_robin", "mef", "wifresh", "pmef"):
        for n, s in kpi_by_loops(free, protocol, "mean_lqg_cost").items():
            worst_free[n] = max(worst_free.get(n, -math.inf), mean_or_inf(s))
    for protocol in ("slotted_aloha", "adra"):
        for n, s in kpi_by_loops(based, protocol, "mean_lqg_cost").items():
            best_based[n] = min(best_based.get(n, math.inf), mean_or_inf(s))
    common = sorted(set(worst_free) & set(best_based))
    if not common:
        raise NoData("no N in both stores")
    hits = [n for n in common if worst_free[n] < best_based[n]]
    return Verdict(f"every contention-free protocol lower at {len(hits)}/{len(common)} N",
                   fraction_verdict(len(hits), len(common)))


def pendulum_extremes(stores, protocol: str, component: int, scale: float) -> list[float]:
    """Largest |x[component]|·scale within steps 500..2500 of every pendulum trace."""
    store = get_store(stores, "pendulum_trajectories")
    extremes = []
    for point in store.points(done_only=True, protocol=protocol):
        for trace in store.traces(point.point_id):
            if trace.loop_class not in (None, "pendulum"):
                continue
            keep = (trace.steps >= PENDULUM_STEPS[0]) & (trace.steps <= PENDULUM_STEPS[1])
            values = np.abs(trace.state[keep, component]) * scale
            if values.size:
                extremes.append(float(np.nanmax(values)))
    if not extremes:
        raise NoData(f"no pendulum traces for {protocol}")
    return extremes


def angle_within_bound(stores) -> Verdict:
    """Share of pMEF pendulum traces (nMSE metric) whose |φ| stays ≤ 5° over steps
    500..2500: yes if all, partly if more than half, no otherwise (the paper shows one
    example inside ±5°)."""
    store = get_store(stores, "pendulum_trajectories")
    metrics = {p.metric for p in store.points(done_only=True, protocol="pmef")}
    extremes = pendulum_extremes(stores, "pmef", PENDULUM_ANGLE_INDEX, 180 / math.pi)
    inside = sum(e <= ANGLE_BOUND_DEG for e in extremes)
    return Verdict(f"{inside}/{len(extremes)} traces within ±5°, largest |φ| "
                   f"{max(extremes):.2f}° (metric {', '.join(sorted(metrics))})",
                   fraction_verdict(inside, len(extremes)))


def pmef_tighter_than_mef(stores) -> Verdict:
    """Largest |φ| and |ξ| over all pendulum traces: yes if pMEF's are both smaller than
    MEF's, partly if one is, no otherwise (figs. angle_traj, pos_traj bands)."""
    texts, hits = [], 0
    for name, component, scale, unit in (("φ", PENDULUM_ANGLE_INDEX, 180 / math.pi, "°"),
                                         ("ξ", PENDULUM_POSITION_INDEX, 1.0, " m")):
        mef = max(pendulum_extremes(stores, "mef", component, scale))
        pmef = max(pendulum_extremes(stores, "pmef", component, scale))
        hits += pmef < mef
        texts.append(f"max |{name}| MEF {mef:.3g}{unit}, pMEF {pmef:.3g}{unit}")
    return Verdict("; ".join(texts), "yes" if hits == 2 else "partly" if hits else "no")


def ip_between_easy_and_hard(stores) -> Verdict:
    """Share of Δ = 2..30 with nMSE_easy < nMSE_IP < nMSE_hard (fig. norm_mse; at Δ = 1 all
    are 1): yes at every Δ, partly at more than half, no otherwise."""
    models = {}
    for experiment in ("pendulum", "pendulum_trajectories", "pendulum_raw_mse", "contention_free"):
        store = stores.optional(experiment)
        if store is not None:
            for loop_class, model in store.error_model().items():
                models.setdefault(loop_class, model)
    if not all(c in models for c in ("easy", "pendulum", "hard")):
        raise NoData("error_model lacks easy, pendulum or hard")
    def by_age(c):
        return dict(zip(models[c]["age"].astype(int), models[c]["nmse"]))
    easy, ip, hard = by_age("easy"), by_age("pendulum"), by_age("hard")
    ages = [a for a in sorted(ip) if a >= 2 and a in easy and a in hard]
    hits = sum(easy[a] < ip[a] < hard[a] for a in ages)
    return Verdict(f"between at {hits}/{len(ages)} AoI values (Δ = 2..{max(ages, default=0)})",
                   fraction_verdict(hits, len(ages)))


def class_diverged_repetitions(store: Store, point_id: int, loop_class: str) -> tuple[int, int]:
    """(repetitions that diverged in a loop of `loop_class`, all repetitions) of a point: the
    loop the simulator names in its divergence, the first whose state passed the threshold."""
    diverged = [r for r, (_, c, _) in store.divergences(point_id).items() if c == loop_class]
    return len(diverged), len(store.repetition_column(point_id, "diverged"))


def raw_mse_starves(stores) -> Verdict:
    """IP share of deliveries with metric mse (pendulum_raw_mse) against metric nmse
    (pendulum) for MEF and pMEF: yes if it is at most half for both or the IP loops diverge
    under mse (the simulator names an IP loop as the one that diverged; another class
    diverging does not count);
    partly if it drops for one; no otherwise."""
    raw = get_store(stores, "pendulum_raw_mse")
    normalised = stores.optional("pendulum")
    texts, verdicts = [], []
    for protocol in ("mef", "pmef"):
        raw_points = raw.points(done_only=True, protocol=protocol)
        if not raw_points:
            continue
        raw_share = raw.class_share(raw_points[0].point_id).get("pendulum")
        diverged, total = class_diverged_repetitions(raw, raw_points[0].point_id, "pendulum")
        reference = None
        if normalised is not None:
            points = normalised.points(done_only=True, protocol=protocol)
            if points:
                reference = normalised.class_share(points[0].point_id).get("pendulum")
        raw_text = f"{raw_share.mean:.3f}" if raw_share else "n/a"
        ref_text = f"{reference.mean:.3f}" if reference else "n/a"
        texts.append(f"{protocol}: IP share {raw_text} (mse) vs {ref_text} (nmse), "
                     f"IP diverged in {diverged}/{total}")
        if diverged or (raw_share and reference and raw_share.mean <= 0.5 * reference.mean):
            verdicts.append(2)
        elif raw_share and reference and raw_share.mean < reference.mean:
            verdicts.append(1)
        else:
            verdicts.append(0)
    if not verdicts:
        raise NoData("no done MEF/pMEF points with metric mse")
    verdict = "yes" if min(verdicts) == 2 and len(verdicts) == 2 else \
        "partly" if max(verdicts) >= 1 else "no"
    return Verdict("; ".join(texts), verdict)


def hard_class_nmse(stores) -> Verdict:
    """Mean nMSE of the I_hard loops in the pendulum network: yes if MEF < RR and
    pMEF < WiFresh, partly if one holds, no otherwise (fig. mses_pend)."""
    store = get_store(stores, "pendulum")
    def hard_mean(protocol):
        points = store.points(done_only=True, protocol=protocol)
        if not points:
            raise NoData(f"no done {protocol} point")
        values = [v for _, _, c, v in store.loop_column(points[0].point_id, "mean_nmse")
                  if c == "hard" and math.isfinite(v)]
        if not values:
            raise NoData(f"no finite I_hard nMSE for {protocol}")
        return float(np.mean(values))
    means = {p: hard_mean(p) for p in ("round_robin", "mef", "wifresh", "pmef")}
    hits = (means["mef"] < means["round_robin"]) + (means["pmef"] < means["wifresh"])
    text = ", ".join(f"{p} {v:.3g}" for p, v in means.items())
    return Verdict(text, "yes" if hits == 2 else "partly" if hits else "no")


def mef_trades_aoi_for_mse(stores) -> Verdict:
    """At N = 15: yes if MEF's MSE is below RR's while its mean AoI is above; partly if only
    the MSE is lower; no otherwise (paper: "freshness traded for estimation performance")."""
    store = get_store(stores, "contention_free")
    def at15(protocol, column):
        return at_loops(kpi_by_loops(store, protocol, column), REFERENCE_LOOPS, protocol).mean
    mse_gain = reduction(at15("mef", "mean_mse"), at15("round_robin", "mean_mse"))
    aoi_higher = at15("mef", "mean_aoi") > at15("round_robin", "mean_aoi")
    text = f"MSE {percent(mse_gain)} below RR, AoI {'above' if aoi_higher else 'not above'} RR"
    if not mse_gain > 0:
        return Verdict(text, "no")
    return Verdict(text, "yes" if aoi_higher else "partly")


CLAIMS = [
    Claim("cf_pmef_wifresh_lqg", "pMEF beats WiFresh in LQG cost", "up to 21 % (N = 15)",
          ("contention_free",),
          percentage_claim("pmef", "wifresh", "mean_lqg_cost", 0.21)),
    Claim("cf_pmef_wifresh_mse", "pMEF beats WiFresh in MSE", "up to 18 % (N = 15)",
          ("contention_free",),
          percentage_claim("pmef", "wifresh", "mean_mse", 0.18)),
    Claim("cf_mef_rr_lqg", "MEF beats RR in LQG cost", "47 %", ("contention_free",),
          percentage_claim("mef", "round_robin", "mean_lqg_cost", 0.47)),
    Claim("cf_mef_rr_mse_vs_aoi", "MEF has lower MSE than RR although higher mean AoI",
          "qualitative (fig. sch_mse)", ("contention_free",),
          mef_trades_aoi_for_mse),
    Claim("cf_wifresh_lowest_aoi", "WiFresh has the lowest mean AoI", "≥ 10 % below the others",
          ("contention_free",), wifresh_lowest_aoi),
    Claim("cf_rr_aoi_theory", "RR's mean AoI matches (N+1)/2", "matches",
          ("contention_free",), rr_matches_theory),
    Claim("cf_mef_aoi_above_rr", "MEF's mean AoI exceeds 20 at N = 15 while RR stays below 10",
          "MEF > 20, RR < 10", ("contention_free",), mef_aoi_above_rr),
    Claim("cf_class_shares", "MEF/pMEF give more of the channel to I_hard, RR/WiFresh share "
          "it equally", "qualitative (fig. fractions)", ("contention_free",), class_shares),
    Claim("ra_adra_beats_sa", "ADRA beats SA in mean AoI", "qualitative (fig. ra_mean_aoi)",
          ("random_access",), adra_beats_sa),
    Claim("ra_below_theory", "SA and ADRA measured below their theory",
          "qualitative (fig. ra_mean_aoi)", ("random_access",),
          measured_below_theory),
    Claim("ra_sa_diverges_n8", "SA's LQG cost diverges", "up to 1e16 at N = 8",
          ("random_access",), sa_diverges),
    Claim("ra_adra_diverges_n15", "ADRA's LQG cost diverges", "at N = 15", ("random_access",),
          adra_diverges),
    Claim("ra_aloha_max_aoi", "Pure ALOHA's instantaneous AoI is huge", "up to 1900 at N = 3",
          ("random_access",), aloha_max_aoi),
    Claim("cf_beats_cb_lqg", "Contention-free protocols beat contention-based ones in LQG cost",
          "qualitative (figs. ra_lqg_cost, sch_lqg_cost)", ("contention_free", "random_access"),
          contention_free_beats_based),
    Claim("cs_ip_angle_5deg", "IP angle stays within ±5° under pMEF with nMSE", "±5°",
          ("pendulum_trajectories",), angle_within_bound),
    Claim("cs_pmef_tighter_than_mef", "pMEF keeps φ and ξ closer to 0 than MEF",
          "qualitative (figs. angle_traj, pos_traj)", ("pendulum_trajectories",),
          pmef_tighter_than_mef),
    Claim("cs_ip_nmse_between", "The IP's nMSE curve lies between I_easy and I_hard",
          "qualitative (fig. norm_mse)", ("pendulum",),
          ip_between_easy_and_hard),
    Claim("cs_hard_nmse_control_aware", "MEF/pMEF lower I_hard's nMSE against RR/WiFresh",
          "qualitative (fig. mses_pend)", ("pendulum",),
          hard_class_nmse),
    Claim("cs_raw_mse_starves", "Scheduling by raw MSE starves the pendulums",
          "qualitative (fig. norm_mse text)", ("pendulum_raw_mse", "pendulum"), raw_mse_starves),
]


def rule_text(claim: Claim) -> str:
    """The rule's docstring on one line."""
    return " ".join((claim.rule or "").split())
