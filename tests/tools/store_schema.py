#!/usr/bin/python3
"""The schema of a result store as text, and the check that ncsmac, the synthetic stores and
docs/results-store.md agree on it (docs/results-store.md).

    store_schema.py dump STORE            the schema text of STORE (its CREATE TABLE statements,
                                          its schema version, its `kpis` and `protocols` rows)
    store_schema.py check NCSMAC_STORE    exit 1 unless the store ncsmac wrote, the committed
                                          result_store_schema.sql (which make_synthetic_stores.py
                                          builds its stores from), a synthetic store and the KPI
                                          tables of docs/results-store.md all agree

ncsmac writes the KPI columns and the `kpis` table from its one definition of the KPIs
(include/ncsmac/sim/run_kpis.hpp), so this check ties the synthetic stores and the docs to it.
After a change of the definition or the schema, rewrite the committed file from a new store:
    store_schema.py dump NEW.sqlite > tests/tools/result_store_schema.sql
"""

from __future__ import annotations

import difflib
import os
import re
import sqlite3
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SCHEMA_FILE = os.path.join(HERE, "result_store_schema.sql")
DOCS = os.path.join(REPO, "docs", "results-store.md")
HEADER = (
    "-- The schema of an ncsmac result store (docs/results-store.md), as ncsmac writes it:\n"
    "-- make_synthetic_stores.py builds its stores from this file. Written by\n"
    "--   tests/tools/store_schema.py dump STORE > tests/tools/result_store_schema.sql\n"
    "-- from a store ncsmac made; CTest tools.synthetic_store_schema_is_ncsmacs checks it.\n")


def literal(value) -> str:
    return "'" + str(value).replace("'", "''") + "'"


def schema_text(path: str) -> str:
    """The CREATE TABLE statements in creation order, the schema version, the kpis rows and
    the protocols rows."""
    db = sqlite3.connect(f"file:{os.path.abspath(path)}?mode=ro", uri=True)
    try:
        lines = [row[0] + ";" for row in db.execute(
            "select sql from sqlite_master where type = 'table' order by rowid")]
        version = db.execute("select value from meta where key = 'schema_version'").fetchone()
        lines.append(f"INSERT INTO meta VALUES ('schema_version', {literal(version[0])});")
        for row in db.execute("select table_name, name, unit, meaning from kpis order by rowid"):
            lines.append(f"INSERT INTO kpis VALUES ({', '.join(literal(v) for v in row)});")
        for row in db.execute("select * from protocols order by rowid"):
            lines.append(f"INSERT INTO protocols VALUES ({', '.join(literal(v) for v in row)});")
    finally:
        db.close()
    return "\n".join(lines) + "\n"


def committed_schema() -> str:
    with open(SCHEMA_FILE, encoding="utf-8") as handle:
        return "".join(line for line in handle if not line.startswith("--"))


def documented_kpis() -> list[tuple[str, str, str, str]]:
    """(table, name, unit, meaning) of the rows of the KPI tables in docs/results-store.md:
    a table row "| `name` | unit | meaning |" under a line naming `repetitions` or
    `loop_results` KPIs."""
    rows, table = [], None
    with open(DOCS, encoding="utf-8") as handle:
        for line in handle:
            heading = re.match(r"^KPI columns of `(\w+)`", line)
            if heading:
                table = heading.group(1)
                continue
            cells = re.match(r"^\| `(\w+)` \| (.*?) \| (.*?) \|$", line.rstrip("\n"))
            if cells and table:
                rows.append((table, cells.group(1), cells.group(2), cells.group(3)))
            elif line.strip() and not line.startswith("|"):
                table = None
    return rows


def stored_kpis(path: str) -> list[tuple[str, str, str, str]]:
    db = sqlite3.connect(f"file:{os.path.abspath(path)}?mode=ro", uri=True)
    try:
        return [tuple(r) for r in db.execute(
            "select table_name, name, unit, meaning from kpis order by rowid")]
    finally:
        db.close()


def differences(what: str, expected: str, found: str) -> list[str]:
    if expected == found:
        return []
    diff = difflib.unified_diff(expected.splitlines(), found.splitlines(), "ncsmac", what,
                                lineterm="")
    return [f"{what} differs from the store ncsmac wrote:", *diff]


def check(ncsmac_store: str) -> int:
    sys.path.insert(0, HERE)
    import make_synthetic_stores  # noqa: E402 — after the path is set

    expected = schema_text(ncsmac_store)
    problems = differences(SCHEMA_FILE, expected, committed_schema())
    with tempfile.TemporaryDirectory(prefix="store-schema-") as folder:
        synthetic = make_synthetic_stores.write_all(folder, repetitions=1,
                                                    only=["estimation_error"])[0]
        problems += differences("a synthetic store", expected, schema_text(synthetic))
    documented = "\n".join(" | ".join(row) for row in documented_kpis())
    problems += differences(f"{DOCS} (KPI tables)",
                            "\n".join(" | ".join(row) for row in stored_kpis(ncsmac_store)),
                            documented)
    if problems:
        print("\n".join(problems))
        print(f"\nIf ncsmac's store is right: {sys.argv[0]} dump {ncsmac_store} > {SCHEMA_FILE}"
              " and update the KPI tables of docs/results-store.md")
        return 1
    print(f"schema and KPIs agree: {ncsmac_store}, {SCHEMA_FILE}, synthetic store, {DOCS}")
    return 0


def main() -> int:
    if len(sys.argv) == 3 and sys.argv[1] == "dump":
        sys.stdout.write(HEADER + schema_text(sys.argv[2]))
        return 0
    if len(sys.argv) == 3 and sys.argv[1] == "check":
        return check(sys.argv[2])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
