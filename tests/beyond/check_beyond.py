#!/usr/bin/python3
"""Checks what `scripts/reproduce --beyond` left in OUT: a store per scenario of
experiments/beyond/ with every point done, the bound of scaling.toml, every figure as PNG and
SVG, and a report with a section, a goal verdict and a figure per channel scenario and the
ratio to the bound.
    check_beyond.py OUT"""
import glob
import importlib.util
import json
import os
import sqlite3
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools", "paper"))
# tools/beyond/report.py by its path: tools/paper has a report.py of its own.
_spec = importlib.util.spec_from_file_location(
    "beyond_report", os.path.join(ROOT, "tools", "beyond", "report.py"))
beyond_report = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(beyond_report)
CHANNEL_SCENARIOS = beyond_report.CHANNEL_SCENARIOS


def main(out: str) -> int:
    problems = []
    scenarios = sorted(os.path.basename(p)[:-5]
                       for p in glob.glob(os.path.join(ROOT, "experiments", "beyond", "*.toml")))
    for name in scenarios:
        path = os.path.join(out, name + ".sqlite")
        if not os.path.exists(path):
            problems.append(f"missing store {path}")
            continue
        db = sqlite3.connect(path)
        statuses = dict(db.execute("select status, count(*) from points group by status"))
        if set(statuses) != {"done"}:
            problems.append(f"{path}: points by status {statuses}")
    bound_path = os.path.join(out, "scaling_bound.json")
    try:
        with open(bound_path, encoding="utf-8") as f:
            loops = [p["loops"] for p in json.load(f)["points"]]
        if loops != [5, 10, 20, 50, 100]:
            problems.append(f"{bound_path}: bounds for N = {loops}")
    except (OSError, ValueError, KeyError) as error:
        problems.append(f"{bound_path}: {error}")
    figures = [f"{name}_lqg_cost" for name, _ in CHANNEL_SCENARIOS]
    figures += ["unequal_channels_share", "scaling_mse_ratio", "bound_ideal_mse_ratio"]
    for figure in figures:
        for extension in ("png", "svg"):
            path = os.path.join(out, "figures", f"{figure}.{extension}")
            if not os.path.exists(path) or os.path.getsize(path) < 1000:
                problems.append(f"missing or empty figure {path}")
    report_path = os.path.join(out, "report.md")
    report = open(report_path, encoding="utf-8").read() if os.path.exists(report_path) else ""
    for name, _ in CHANNEL_SCENARIOS:
        if f"## {name}:" not in report:
            problems.append(f"report has no section for {name}")
    if report.count("Goal (a new policy") != len(CHANNEL_SCENARIOS):
        problems.append("report does not give the goal's verdict for every channel scenario")
    for figure in figures:
        if f"figures/{figure}.png" not in report:
            problems.append(f"report does not show {figure}")
    for name, row in (("scaling", "| Whittle (polling, nmse) |"),
                      ("bound_ideal", "| bound-rate (polling, mse) |")):
        section = report.split(f"## Distance to the lower bound against N ({name})")
        if len(section) < 2 or row not in section[1].split("\n## ")[0]:
            problems.append(f"report has no ratio to the bound for {row} in {name}")
    for problem in problems:
        print(problem)
    print("beyond: ok" if not problems else f"beyond: {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
