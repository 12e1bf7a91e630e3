#!/usr/bin/python3
"""Figures and report of the beyond-the-paper scenarios (experiments/beyond/, issue 16).

    report.py [--results DIR] [--out FILE]

Reads DIR/<scenario>.sqlite (docs/results-store.md) for the scenarios of experiments/beyond/
and DIR/scaling_bound.json (`ncsmac bound experiments/beyond/scaling.toml --json`), draws
DIR/figures/*.png and *.svg and writes FILE (default DIR/report.md):

* the LQG cost of every (mechanism, policy, metric) under unequal channels, Gilbert-Elliott
  links and unequal tasks, with 99 % Student-t intervals, against the paper's pMEF (polling,
  ranking by r * nMSE); the goal of issue 16 is a new policy at least 10 % below it with
  intervals that do not overlap;
* each loop's share of the deliveries under unequal channels, by its link class;
* each policy's network-mean MSE and nMSE over the lower bound against N (scaling), and any
  other metric the bound reports that the store has as mean_<metric>.
A scenario whose store is missing is skipped with a line in the report.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tomllib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "paper"))
import stopping  # noqa: E402

stopping.install("beyond report")
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from store import Store, Summary, summarise  # noqa: E402

CHANNEL_SCENARIOS = [
    ("unequal_channels", "every other uplink at 20 % independent loss"),
    ("gilbert_elliott", "the easy and mid loops' uplinks Gilbert-Elliott (9.1 % long-run loss, "
                        "in bursts of 0.05 s)"),
    ("unequal_tasks", "unequal Q, R weights, every other uplink at 20 % loss"),
]
MECHANISM = {"mef": "beacon", "pmef": "polling", "round_robin": "beacon", "wifresh": "polling"}
POLICY_LABEL = {"round_robin": "RR", "max_age": "max-age", "mef": "MEF", "wifresh": "WiFresh",
                "pmef": "pMEF", "whittle": "Whittle", "max_weight": "max-weight",
                "bound_rate": "bound-rate"}
METRIC_BLIND = {"round_robin", "wifresh", "max_age"}  # policies that ignore protocol.metric
NEW_POLICIES = {"whittle", "max_weight", "bound_rate"}
# Scenarios whose report section is each policy's ratio to the bound against N, from
# DIR/<name>_bound.json (`ncsmac bound experiments/beyond/<name>.toml --json`).
BOUND_SCENARIOS = ["scaling", "bound_ideal"]
GOAL_REDUCTION = 0.10


def policy_of(point) -> str:
    return point.parameter("protocol.policy", point.protocol)


def point_name(point) -> str:
    policy = policy_of(point)
    name = f"{POLICY_LABEL.get(policy, policy)} ({MECHANISM.get(point.protocol, point.protocol)}"
    if policy not in METRIC_BLIND:
        name += f", {point.metric}"
    return name + ")"


def distinct_points(store: Store):
    """Done points, one per (mechanism, policy, metric the policy reads, other swept keys): a
    metric-blind policy's second metric point repeats the first and is left out."""
    seen = set()
    result = []
    for point in store.points(done_only=True):
        policy = policy_of(point)
        others = tuple(sorted((k, v) for k, v in point.parameters.items()
                              if not k.startswith("protocol.")))
        key = (point.protocol, policy, None if policy in METRIC_BLIND else point.metric, others)
        if key in seen:
            continue
        seen.add(key)
        result.append(point)
    return result


def is_papers_pmef(point) -> bool:
    return point.protocol == "pmef" and policy_of(point) == "pmef" and point.metric == "nmse"


def fmt(summary: Summary) -> str:
    if summary.n_finite == 0:
        return "diverged"
    text = f"{summary.mean:.4g} ± {summary.half_width:.2g}"
    if summary.n_nonfinite:
        text += f" ({summary.n_nonfinite} diverged)"
    return text


def save(fig, figures: str, name: str) -> str:
    os.makedirs(figures, exist_ok=True)
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(figures, f"{name}.{ext}"), bbox_inches="tight", dpi=120)
    plt.close(fig)
    return name


def channel_section(store: Store, name: str, what: str, figures: str) -> list[str]:
    lines = [f"## {name}: {what}", ""]
    points = distinct_points(store)
    rows = [(point_name(p), store.summary(p.point_id, "mean_lqg_cost"),
             store.summary(p.point_id, "mean_mse"), p) for p in points]
    rows.sort(key=lambda r: (math.inf if r[1].n_nonfinite or r[1].n_finite == 0
                             else r[1].mean))
    reference = next((r for r in rows if is_papers_pmef(r[3])), None)
    reps = max((r[1].n_total for r in rows), default=0)
    lines.append(f"N = {points[0].loops if points else '?'}, {reps} repetitions per point; "
                 "mean ± 99 % half-width; ratio to the paper's pMEF (polling, r·nMSE).")
    lines += ["", "| policy (mechanism, metric) | LQG cost | ratio to pMEF | MSE |",
              "|---|---|---|---|"]
    for label, lqg, mse, _ in rows:
        ratio = (f"{lqg.mean / reference[1].mean:.3f}"
                 if reference and lqg.n_finite and reference[1].n_finite else "–")
        lines.append(f"| {label} | {fmt(lqg)} | {ratio} | {fmt(mse)} |")
    lines.append("")
    if reference:
        ref = reference[1]
        new = [r for r in rows if policy_of(r[3]) in NEW_POLICIES and r[1].n_finite
               and not r[1].n_nonfinite]
        if new:
            best = new[0]
            reduction = 1.0 - best[1].mean / ref.mean
            apart = best[1].mean + best[1].half_width < ref.mean - ref.half_width
            met = reduction >= GOAL_REDUCTION and apart
            lines.append(
                f"Goal (a new policy ≥ {GOAL_REDUCTION:.0%} below pMEF's LQG cost, 99 % "
                f"intervals apart): **{'met' if met else 'not met'}**. Best new policy: "
                f"{best[0]}, {abs(reduction):.1%} {'below' if reduction >= 0 else 'above'} "
                f"pMEF ({best[1].mean:.4g} ± "
                f"{best[1].half_width:.2g} against {ref.mean:.4g} ± {ref.half_width:.2g}); "
                f"intervals {'apart' if apart else 'overlapping'}.")
            lines.append("")
    fig, ax = plt.subplots(figsize=(9, 4))
    finite = [r for r in rows if r[1].n_finite]
    ax.barh(range(len(finite)), [r[1].mean for r in finite],
            xerr=[r[1].half_width if math.isfinite(r[1].half_width) else 0 for r in finite],
            color=["tab:red" if is_papers_pmef(r[3]) else
                   "tab:purple" if policy_of(r[3]) in NEW_POLICIES else "tab:gray"
                   for r in finite])
    ax.set_yticks(range(len(finite)), [r[0] for r in finite], fontsize=7)
    ax.invert_yaxis()
    ax.set_xscale("log")  # the beacon schedule's unstable loops run away by many decades
    ax.set_xlabel("network-mean LQG cost (99 % CI, log scale)")
    ax.set_title(f"{name}: LQG cost per policy (red: the paper's pMEF, purple: new)")
    figure = save(fig, figures, f"{name}_lqg_cost")
    lines += [f"![LQG cost per policy](figures/{figure}.png)", ""]
    return lines


def link_classes(store: Store, loops: int) -> list[str]:
    """The link class of loops 1..N from the scenario's `network.links` pattern."""
    scenario = tomllib.loads(store.experiment().get("scenario_text", ""))
    pattern = scenario.get("network", {}).get("links", [""])
    return [pattern[i % len(pattern)] for i in range(loops)]


def share_section(store: Store, figures: str) -> list[str]:
    points = [p for p in distinct_points(store) if p.protocol == "pmef"
              and (is_papers_pmef(p) or (policy_of(p) in NEW_POLICIES | {"wifresh", "round_robin"}
                                         and p.metric in ("control_cost", "nmse")))]
    if not points:
        return []
    loops = points[0].loops
    links = link_classes(store, loops)
    lines = ["## Share of the channel per loop (unequal_channels, polling)", "",
             "Each loop's share of all deliveries, mean over repetitions (the figure's labels: "
             "loop, loop class, link class).", ""]
    fig, ax = plt.subplots(figsize=(10, 4))
    width = 0.8 / len(points)
    table = ["| policy | lossy loops' share | clean loops' share |", "|---|---|---|"]
    for k, point in enumerate(points):
        per_loop: dict[int, list[float]] = {}
        classes = {}
        for _rep, loop, loop_class, share in store.loop_column(point.point_id, "delivery_share"):
            per_loop.setdefault(loop, []).append(share)
            classes[loop] = loop_class
        means = [sum(per_loop[i]) / len(per_loop[i]) for i in sorted(per_loop)]
        xs = [i - 0.4 + (k + 0.5) * width for i in range(1, loops + 1)]
        ax.bar(xs, means, width, label=point_name(point))
        lossy = sum(m for m, link in zip(means, links) if link != "clean")
        table.append(f"| {point_name(point)} | {lossy:.3f} | {1 - lossy:.3f} |")
    ax.set_xticks(range(1, loops + 1),
                  [f"{i}\n{classes.get(i, '')}\n{links[i - 1]}" for i in range(1, loops + 1)],
                  fontsize=6)
    ax.set_ylabel("share of deliveries")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title("share of the channel per loop (loop, class, link)")
    figure = save(fig, figures, "unequal_channels_share")
    return lines + table + ["", f"![share per loop](figures/{figure}.png)", ""]


def scaling_section(store: Store, bound_file: str, figures: str, name: str = "scaling") -> list[str]:
    lines = [f"## Distance to the lower bound against N ({name})", ""]
    if not os.path.isfile(bound_file):
        return lines + [f"{bound_file} is missing (ncsmac bound --json); skipped.", ""]
    with open(bound_file, encoding="utf-8") as f:
        bound = json.load(f)
    by_loops = {int(p["loops"]): p["metrics"] for p in bound["points"]}
    metrics = sorted({m for ms in by_loops.values() for m in ms
                      if f"mean_{m}" in store.kpis("repetitions")})
    lines.append("Each policy's network-mean metric over the bound no scheduler can beat "
                 "(docs/bound.md; 1 is optimal). Bound metrics with a KPI in the store: "
                 + ", ".join(metrics) + ".")
    lines.append("")
    points = distinct_points(store)
    curves: dict[str, list] = {}
    for point in points:
        curves.setdefault(point_name(point), []).append(point)
    shown: list[str] = []
    for metric in metrics:
        same = next((m for m in shown if all(ms.get(m, {}).get("bound") == ms.get(metric, {})
                                              .get("bound") for ms in by_loops.values())), None)
        if same is not None:
            lines += [f"The bound on {metric} equals the bound on {same} at every N here; "
                      f"its ratios are not repeated.", ""]
            continue
        shown.append(metric)
        fig, ax = plt.subplots(figsize=(7, 4))
        header = "| policy | " + " | ".join(f"N = {n}" for n in sorted(by_loops)) + " |"
        table = [f"### {metric}", "", header, "|---|" + "---|" * len(by_loops)]
        for label, pts in curves.items():
            xs, ys, cells = [], [], {}
            for point in sorted(pts, key=lambda p: p.loops):
                b = by_loops.get(point.loops, {}).get(metric, {}).get("bound")
                s = store.summary(point.point_id, f"mean_{metric}")
                if b and s.n_finite and not s.n_nonfinite:
                    xs.append(point.loops)
                    ys.append(s.mean / b)
                    cells[point.loops] = f"{s.mean / b:.3f}"
            ax.plot(xs, ys, marker="o", label=label)
            table.append(f"| {label} | " + " | ".join(cells.get(n, "–") for n in sorted(by_loops))
                         + " |")
        ax.set_xscale("log")
        ax.set_yscale("log")  # round robin runs away by decades at N = 100
        ax.set_xlabel("loops N")
        ax.set_title(f"network-mean {metric} over the lower bound")
        ax.set_ylabel(f"mean {metric} / lower bound")
        ax.axhline(1.0, color="black", linewidth=0.8)
        ax.legend(fontsize=7)
        figure = save(fig, figures, f"{name}_{metric}_ratio")
        lines += table + ["", f"![ratio to the bound, {metric}](figures/{figure}.png)", ""]
    lines += lqg_against_pmef(store, curves, sorted(by_loops))
    return lines


def lqg_against_pmef(store: Store, curves: dict, loop_counts: list[int]) -> list[str]:
    """The LQG cost of each policy over the paper's pMEF at every N, with whether the 99 %
    intervals are apart."""
    reference = {p.loops: store.summary(p.point_id, "mean_lqg_cost")
                 for pts in curves.values() for p in pts if is_papers_pmef(p)}
    if not reference:
        return []
    lines = ["### LQG cost over pMEF's", "",
             "Mean LQG cost over the paper's pMEF at the same N; * marks 99 % intervals that "
             "do not overlap.", "",
             "| policy | " + " | ".join(f"N = {n}" for n in loop_counts) + " |",
             "|---|" + "---|" * len(loop_counts)]
    for label, pts in curves.items():
        cells = {}
        for point in pts:
            s = store.summary(point.point_id, "mean_lqg_cost")
            r = reference.get(point.loops)
            if r is None or not s.n_finite or s.n_nonfinite or not r.n_finite:
                continue
            apart = (s.mean + s.half_width < r.mean - r.half_width
                     or s.mean - s.half_width > r.mean + r.half_width)
            cells[point.loops] = f"{s.mean / r.mean:.3f}{'*' if apart else ''}"
        lines.append(f"| {label} | " + " | ".join(cells.get(n, "–") for n in loop_counts) + " |")
    return lines + [""]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", default=os.path.join("results", "beyond"))
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    out = args.out or os.path.join(args.results, "report.md")
    figures = os.path.join(args.results, "figures")
    lines = ["# Beyond the paper: index policies under unequal channels and tasks", "",
             "Made by `./run --beyond` from experiments/beyond/ (tools/beyond/report.py). "
             "Mechanisms: beacon = the beacon schedule (the protocol mef with "
             "protocol.policy), polling = the polling GW (pmef with protocol.policy).", ""]
    for name, what in CHANNEL_SCENARIOS:
        store = Store.find(args.results, name)
        if store is None:
            lines += [f"## {name}", "", f"{name}.sqlite is missing; skipped.", ""]
            continue
        lines += channel_section(store, name, what, figures)
        if name == "unequal_channels":
            lines += share_section(store, figures)
        store.close()
    for name in BOUND_SCENARIOS:
        store = Store.find(args.results, name)
        if store is None:
            lines += [f"## {name}", "", f"{name}.sqlite is missing; skipped.", ""]
            continue
        lines += scaling_section(store, os.path.join(args.results, f"{name}_bound.json"),
                                 figures, name)
        store.close()
    text = "\n".join(lines) + "\n"

    def write(path: str) -> None:
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)

    stopping.write_atomically(out, write)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(stopping.run(main, "the stores are unchanged"))
