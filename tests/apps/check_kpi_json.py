#!/usr/bin/python3
"""Checks that `ncsmac run --json` (one point) or `ncsmac report --json` (on stdin) carries
every KPI of the store's `kpis` table, with its unit, and no KPI the table does not define.

    ncsmac run ... --json | check_kpi_json.py STORE
    ncsmac report STORE --json | check_kpi_json.py STORE

STORE is any store this ncsmac wrote: its `kpis` table is ncsmac's definition of the KPIs.
Exit status 0 when they agree, 1 (with what differs) otherwise.
"""

import json
import sqlite3
import sys


def units(store: str, table: str) -> dict:
    db = sqlite3.connect(f"file:{store}?mode=ro", uri=True)
    try:
        return dict(db.execute("select name, unit from kpis where table_name = ? order by rowid",
                               (table,)))
    finally:
        db.close()


def compare(where: str, kpis: dict, found: dict, others=()) -> list:
    problems = []
    for name, unit in kpis.items():
        if name not in found:
            problems.append(f"{where}: no {name}")
        elif found[name].get("unit") != unit:
            problems.append(f"{where}.{name}: unit {found[name].get('unit')!r}, defined {unit!r}")
        elif "mean" not in found[name] or "ci99_half_width" not in found[name]:
            problems.append(f"{where}.{name}: no mean and ci99_half_width")
    for name in found:
        if name not in kpis and name not in others:
            problems.append(f"{where}: {name} is no KPI of the store")
    return problems


def main() -> int:
    store = sys.argv[1]
    doc = json.load(sys.stdin)
    network, loop = units(store, "repetitions"), units(store, "loop_results")
    if not network or not loop:
        print(f"{store}: no KPIs in its kpis table")
        return 1
    problems = []
    if "points" in doc:  # ncsmac report --json
        if not doc["points"]:
            problems.append("report: no points")
        for point in doc["points"]:
            problems += compare(f"points[{point['point_id']}].network", network, point["network"])
    else:  # ncsmac run --json
        problems += compare("network", network, doc["network"])
        if not doc["per_loop"]:
            problems.append("run: no per_loop entries")
        for entry in doc["per_loop"]:
            problems += compare(f"per_loop[{entry['loop']}]", loop, entry, ("loop", "class"))
    if problems:
        print("\n".join(problems))
        return 1
    print(f"every KPI with its unit: {len(network)} per repetition, {len(loop)} per loop")
    return 0


if __name__ == "__main__":
    sys.exit(main())
