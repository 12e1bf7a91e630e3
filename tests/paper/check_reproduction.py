#!/usr/bin/python3
"""Checks what scripts/reproduce left in OUT: every paper store with all its points done,
every figure as PNG and SVG, and a report with every claim's row and every figure.
    check_reproduction.py OUT"""
import os
import sqlite3
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "paper"))
from claims import CLAIMS  # noqa: E402
from figures import FIGURES  # noqa: E402
from report import EXPERIMENTS  # noqa: E402


def main(out: str) -> int:
    problems = []
    for experiment in EXPERIMENTS:
        path = os.path.join(out, experiment + ".sqlite")
        if not os.path.exists(path):
            problems.append(f"missing store {path}")
            continue
        db = sqlite3.connect(path)
        statuses = dict(db.execute("select status, count(*) from points group by status").fetchall())
        if set(statuses) != {"done"}:
            problems.append(f"{path}: points by status {statuses}")
        if db.execute("select count(*) from repetitions").fetchone()[0] == 0:
            problems.append(f"{path}: no repetitions")
    names = list(FIGURES)
    for name in names:
        for extension in ("png", "svg"):
            path = os.path.join(out, "figures", f"{name}.{extension}")
            if not os.path.exists(path) or os.path.getsize(path) < 1000:
                problems.append(f"missing or empty figure {path}")
    report_path = os.path.join(out, "report.md")
    report = open(report_path, encoding="utf-8").read() if os.path.exists(report_path) else ""
    if not report:
        problems.append(f"missing report {report_path}")
    for claim in CLAIMS:
        if f"| `{claim.claim_id}` |" not in report:
            problems.append(f"report has no row for claim {claim.claim_id}")
    for name in names:
        if f"{name}.png" not in report:
            problems.append(f"report does not show figure {name}")
    for p in problems:
        print("FAIL:", p)
    print(f"checked {len(EXPERIMENTS)} stores, {len(names)} figures, {len(CLAIMS)} claims:",
          "ok" if not problems else f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
