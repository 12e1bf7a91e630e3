#!/usr/bin/python3
"""Write the Markdown reproduction report from the result stores and the drawn figures.

    report.py [--results DIR] [--figures DIR] [--out FILE.md]

Sections: a short introduction; the stores (scenario name, hash, software version, points
done / failed / pending, diverged repetitions, failed points with their errors); the
headline-claims table (claims.py: claim, paper's number, our number, holds?, experiment,
why); the rules behind each verdict; the figures (relative links to figures.py's PNGs).
Missing stores or figures are reported as missing, never fatal.
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stopping  # noqa: E402

stopping.install("report")  # before the slow imports: Ctrl-C during them exits quietly
from claims import CLAIMS, rule_text  # noqa: E402
from figures import DEFAULT_RESULTS_DIR, FIGURES, Stores  # noqa: E402
from store import Store, results_dir_problem  # noqa: E402

EXPERIMENTS = ("random_access", "contention_free", "adra_threshold", "estimation_error",
               "pendulum", "pendulum_trajectories", "pendulum_raw_mse")

# Why a claim does not (fully) hold, as we understand it from our runs at the paper's scale
# (./run); edit the explanations here, in one place. Shown in the "why" column for verdicts
# other than "yes"; a claim without an entry gets DEFAULT_WHY. Numbers belong in the
# measured column, so these texts name mechanisms.
WHY = {
    "cf_wifresh_lowest_aoi":
        "WiFresh is lowest at large N, by the paper's margin at N = 15. For N <= 5 a poll round "
        "trip is so short that WiFresh and pMEF both poll every loop within each sampling "
        "period: their rankings never matter and they tie, which fails 'lowest at every N'.",
    "cf_rr_aoi_theory":
        "(N+1)/2 assumes updates generated at slot starts. On the lab medium each loop samples "
        "with its own random phase and a sample waits for its loop's slot, adding about half "
        "a sampling period to every age; that offset is large against (N+1)/2 at small N and "
        "small at N = 15. On the ideal medium the simulator gives (N+1)/2 exactly "
        "(tests/sim/simulator_test.cpp).",
    "cf_mef_aoi_above_rr":
        "MEF's mean AoI is above RR's, as in the paper, but not above 20: the paper puts MEF's "
        "high AoI down to the beacon protocols' lower throughput on its radios; our lab medium "
        "delivers nearly every scheduled slot, so MEF starves the easy loops less. (Its LQG "
        "advantage over RR is correspondingly larger than the paper's.)",
    "ra_below_theory":
        "At large N both are below theory, as in the paper (3 ms frames in 10 ms slots overlap "
        "only partly; capture). At small N (SA at 2, ADRA at 2..5) they are a few percent "
        "above: each loop's random sampling phase adds about half a step of age that the "
        "slotted formulas do not model (RR's offset), and with few nodes the overlap and "
        "capture gains are too small to make up for it.",
    "cs_ip_angle_5deg":
        "The paper shows one example trajectory inside ±5°; we check every pMEF pendulum trace "
        "(5 pendulums x 20 runs x 2000 steps). With the paper's plant noise Σ̃ (σ of about "
        "0.3° per step in φ) an excursion past 5° somewhere in 2000 steps is likely under any "
        "schedule; the typical angle stays within a few degrees (fig. angle_traj).",
}
# Where a claim holds in direction but our number differs from the paper's; shown in the
# "why" column for "yes" verdicts.
NOTES = {
    "cf_pmef_wifresh_lqg":
        "Somewhat larger than the paper's gain: the simulated channel has fewer impairments "
        "than the SDRs, so the scheduler's choice decides more of the cost.",
    "cf_mef_rr_lqg":
        "Larger than the paper's 47 %: RR leaves each hard loop (A = 1.2) up to N steps without "
        "an update and its MSE grows like 1.44^Δ, so that tail dominates RR's cost; how heavy "
        "the tail is depends on the losses, which the paper's radios added and our lab medium "
        "mostly does not (docs/calibration.md).",
    "ra_sa_diverges_n8":
        "SA already diverges in some runs below N = 8: a hard loop (A = 1.2) blows up whenever "
        "its AoI runs long, and SA's geometric AoI tail makes that likely.",
}
DEFAULT_WHY = ("no explanation recorded: the claim held at the paper's scale when the WHY "
               "texts of tools/paper/report.py were written")
NO_DATA_WHY = "not measured: the store or its points are missing"

FIGURE_CAPTIONS = {
    "error_distr": "pdf of the estimation error for A = 1.0 and 1.2 at AoI 1..8 (model "
                   "lines, traced histograms).",
    "state_evol": "snapshot of x, x̂, u and AoI of one traced loop around its longest AoI "
                  "excursion.",
    "adra": "ADRA mean AoI against δ for N = 3, 5, 7; dotted: SA's optimum at p = 1/N.",
    "ra_mean_aoi": "mean AoI of SA and ADRA against N, 99 % CIs, with theory.",
    "ra_lqg_cost": "LQG cost of SA and ADRA against N; y-axis limited, triangles: diverged.",
    "sch_mean_aoi": "mean AoI of RR, MEF, WiFresh, pMEF against N (log y, 99 % CIs).",
    "fractions": "share of deliveries per loop class at N = 15.",
    "sch_mse": "network-wide MSE of the contention-free protocols (log y, 99 % CIs).",
    "sch_lqg_cost": "LQG cost of the contention-free protocols (log y, 99 % CIs).",
    "norm_mse": "nMSE against AoI for IP, I_easy, I_mid, I_hard and the IP's raw MSE.",
    "angle_traj": "pendulum angle φ (deg): pMEF example and MEF/pMEF min/max bands.",
    "pos_traj": "cart position ξ (m): pMEF example and MEF/pMEF min/max bands.",
    "mses_pend": "per-loop mean nMSE per class × protocol in the pendulum network (log y).",
}


def markdown_cell(text) -> str:
    """Text safe inside a Markdown table cell."""
    return str(text).replace("|", "\\|").replace("\n", " ")


def store_section(results_dir: str) -> list[str]:
    lines = ["## Result stores", "",
             "| experiment | scenario | hash | software | schema | points done / failed / "
             "pending | diverged repetitions |", "|---|---|---|---|---|---|---|"]
    failures = []
    for experiment in EXPERIMENTS:
        store = Store.find(results_dir, experiment)
        if store is None:
            lines.append(f"| {experiment} | *missing* | | | | | |")
            continue
        try:
            info, meta, counts = store.experiment(), store.meta(), store.status_counts()
            diverged = store.db.execute(
                "select coalesce(sum(diverged), 0), count(*) from repetitions").fetchone()
            lines.append("| " + " | ".join(markdown_cell(v) for v in (
                experiment, info.get("name", "?"), f"`{info.get('scenario_hash', '?')}`",
                info.get("software_version") or meta.get("software_version", "?"),
                meta.get("schema_version", "?"),
                f"{counts.get('done', 0)} / {counts.get('failed', 0)} / "
                f"{counts.get('pending', 0)}", f"{diverged[0]} of {diverged[1]}")) + " |")
            for point in store.points():
                if point.status == "failed":
                    failures.append(f"- {experiment} point {point.point_id} "
                                    f"(`{point.label or 'no sweep'}`): "
                                    f"{point.error or 'no message'}")
        finally:
            store.close()
    lines.append("")
    if failures:
        lines += ["Failed points (skipped in every figure and claim):", ""] + failures + [""]
    thresholds = divergence_thresholds(results_dir)
    if thresholds:
        lines += ["A repetition diverged when a loop's state passed |x|² > "
                  f"{' or '.join(f'{t:g}' for t in thresholds)} (`run.divergence_threshold`, "
                  "docs/divergence.md); its LQG cost and estimation error count as infinite, "
                  "its AoI and frames as measured (the run goes on).", ""]
    return lines


def divergence_thresholds(results_dir: str) -> list[float]:
    """The distinct run.divergence_threshold values of the stores' points, ascending."""
    found = set()
    for experiment in EXPERIMENTS:
        store = Store.find(results_dir, experiment)
        if store is None:
            continue
        try:
            found |= {p.divergence_threshold for p in store.points()
                      if not math.isnan(p.divergence_threshold)}
        finally:
            store.close()
    return sorted(found)


def claims_section(stores: Stores) -> list[str]:
    lines = ["## Headline claims", "",
             "| id | claim | paper | measured (ours) | holds? | experiment | why |",
             "|---|---|---|---|---|---|---|"]
    for claim in CLAIMS:
        verdict = claim.evaluate(stores)
        if verdict.holds == "yes":
            why = NOTES.get(claim.claim_id, "")
        elif verdict.holds == "n/a":
            why = NO_DATA_WHY
        else:
            why = WHY.get(claim.claim_id, DEFAULT_WHY)
        lines.append("| " + " | ".join(markdown_cell(v) for v in (
            f"`{claim.claim_id}`", claim.text, claim.paper, verdict.measured,
            f"**{verdict.holds}**", ", ".join(claim.experiments), why)) + " |")
    lines += ["", "### How each verdict is decided", "",
              "Percentages are relative reductions (worse − better) / worse of the per-point "
              "means over repetitions. A repetition counts as diverged when the simulator "
              "flagged it (a state passed the point's run.divergence_threshold); its LQG cost "
              "counts as infinite.", ""]
    lines += [f"- `{claim.claim_id}`: {rule_text(claim)}" for claim in CLAIMS]
    return lines + [""]


def figures_section(figures_dir: str, out_file: str) -> list[str]:
    lines = ["## Figures", ""]
    base = os.path.dirname(os.path.abspath(out_file))
    for name in FIGURES:
        png = os.path.join(figures_dir, f"{name}.png")
        lines.append(f"### fig. {name}")
        lines.append("")
        if os.path.isfile(png):
            relative = os.path.relpath(os.path.abspath(png), base)
            lines.append(f"![{name}]({relative})")
            lines.append("")
            lines.append(f"*{FIGURE_CAPTIONS.get(name, '')}* "
                         f"([SVG]({os.path.splitext(relative)[0]}.svg))")
        else:
            lines.append("*not drawn: its input is missing (see figures.py's warnings).*")
        lines.append("")
    return lines


def write_report(results_dir: str, figures_dir: str, out_file: str) -> None:
    stores = Stores(results_dir)
    try:
        lines = [
            "# Reproduction report: task-oriented scheduling for networked control systems",
            "",
            "Reproduces Ayan et al., \"Task-Oriented Scheduling for Networked Control "
            "Systems: An Age of Information-Aware Implementation on Software-Defined Radios\" "
            "with the ncsmac simulator. Every number below is computed from the result "
            f"stores in `{results_dir}` (docs/results-store.md); the figures are drawn by "
            "tools/paper/figures.py. Means are over repetitions with 99 % Student-t "
            "confidence intervals, as in the paper.",
            "",
            f"Generated {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M UTC}.",
            "",
        ]
        lines += store_section(results_dir)
        lines += claims_section(stores)
        lines += figures_section(figures_dir, out_file)
    finally:
        stores.close()
    os.makedirs(os.path.dirname(os.path.abspath(out_file)), exist_ok=True)

    def write(path: str) -> None:
        with open(path, "w", encoding="utf-8") as handle:
            handle.write("\n".join(lines))
    stopping.write_atomically(out_file, write)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Write the Markdown reproduction report.")
    parser.add_argument("--results", default=DEFAULT_RESULTS_DIR,
                        help="directory with <experiment>.sqlite (default results/paper)")
    parser.add_argument("--figures", default=os.path.join(DEFAULT_RESULTS_DIR, "figures"),
                        help="directory with figures.py's output (default results/paper/figures)")
    parser.add_argument("--out", default=os.path.join(DEFAULT_RESULTS_DIR, "report.md"),
                        help="Markdown file to write (default results/paper/report.md)")
    args = parser.parse_args(argv)
    problem = results_dir_problem(args.results) or (
        f"{args.out}: --out: is a directory, not a Markdown file" if os.path.isdir(args.out)
        else None)
    if problem:
        print(f"report: error: {problem}", file=sys.stderr)
        return 2
    write_report(args.results, args.figures, args.out)
    print(f"report: wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(stopping.run(main, "the report was not written (an earlier one is left as it was)"))
