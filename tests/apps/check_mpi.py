#!/usr/bin/python3
"""`mpirun -np K ncsmac run` gives the store and the output of a run on threads, bit for bit,
resumes a store, stops cleanly and refuses ranks that read another scenario (docs/mpi.md):

    check_mpi.py NCSMAC MPIRUN SCENARIO WORKDIR

Checked, with SCENARIO a small sweep (data/small_sweep.toml):
- under -np 2 and -np 3 (one thread per rank, oversubscribed on a small host) every table of
  the store equals a single process's on two threads, row for row (the experiment's creation
  time aside), and so does `ncsmac report --json`; progress is printed once, by rank 0;
- a single point's `run --json` (no store) is byte for byte the threads' output;
- an MPI run stopped by SIGTERM to mpirun (which passes it to every rank) keeps only whole
  repetitions, and a rerun under MPI with another rank count resumes to the uninterrupted
  store;
- a rank given another --set list is refused with a message naming it, and nothing is run.
As root, mpirun needs OMPI_ALLOW_RUN_AS_ROOT (CI runs as root): set here when the user is.
"""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time

REPETITIONS = 30  # per point: 6 points, 180 tasks, enough to spread over 3 ranks


def fail(message: str) -> None:
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def table_rows(db: str) -> dict[str, list]:
    """Every table's rows in a fixed order; the experiment's creation time left out."""
    with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as connection:
        tables = [r[0] for r in connection.execute(
            "select name from sqlite_master where type = 'table' order by name")]
        rows = {}
        for table in tables:
            columns = [r[1] for r in connection.execute(f"pragma table_info({table})")
                       if r[1] != "created_utc"]
            listed = ", ".join(columns)
            rows[table] = connection.execute(
                f"select {listed} from {table} order by {listed}").fetchall()
        return rows


def count(db: str) -> int:
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5) as connection:
            return connection.execute("select count(*) from repetitions").fetchone()[0]
    except sqlite3.Error:
        return 0  # not made yet


def expect_same_store(db: str, reference: str, what: str) -> None:
    got, want = table_rows(db), table_rows(reference)
    if got.keys() != want.keys():
        fail(f"{what}: tables {sorted(got)} differ from {sorted(want)}")
    for table in want:
        if got[table] != want[table]:
            fail(f"{what}: table {table} differs from the single process's "
                 f"({len(got[table])} rows, expected {len(want[table])})")


def main() -> int:
    ncsmac, mpirun, scenario, work = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    for stale in os.listdir(work):
        os.remove(os.path.join(work, stale))
    environment = dict(os.environ)
    if os.geteuid() == 0:
        environment.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    sweep = [scenario, "--set", f"run.repetitions={REPETITIONS}"]

    def run(command: list[str], **kwargs) -> subprocess.CompletedProcess:
        return subprocess.run(command, env=environment, text=True, capture_output=True, **kwargs)

    def mpi(ranks: int, *args: str) -> list[str]:
        return [mpirun, "-np", str(ranks), "--oversubscribe", ncsmac, *args]

    def report(db: str) -> str:
        return run([ncsmac, "report", db, "--json"], check=True).stdout

    reference = os.path.join(work, "threads.sqlite")
    run([ncsmac, "run", *sweep, "--db", reference, "--threads", "2", "--quiet"], check=True)

    for ranks in (2, 3):
        db = os.path.join(work, f"np{ranks}.sqlite")
        done = run(mpi(ranks, "run", *sweep, "--db", db, "--threads", "1"))
        if done.returncode != 0:
            fail(f"-np {ranks}: exit status {done.returncode}: {done.stderr}")
        expect_same_store(db, reference, f"-np {ranks}")
        if report(db) != report(reference):
            fail(f"-np {ranks}: report --json differs from the single process's")
        finals = done.stderr.count(f"100 %  {6 * REPETITIONS}/{6 * REPETITIONS} repetitions")
        if finals != 1:
            fail(f"-np {ranks}: the last progress line appears {finals} times: {done.stderr}")
        print(f"-np {ranks}: store and report identical to the threads'")

    point = [scenario, "--set", "protocol.name=pmef", "--set", "network.loops=5",
             "--set", "run.repetitions=7", "--json", "--quiet"]
    threads_json = run([ncsmac, "run", *point, "--threads", "2"], check=True).stdout
    mpi_json = run(mpi(3, "run", *point, "--threads", "1"), check=True).stdout
    if not threads_json or mpi_json != threads_json:
        fail("-np 3: run --json of one point differs from the threads' output")
    print("-np 3: run --json identical to the threads'")

    # Runs of 300 s (not the file's 5 s; about 2 s for the 120 on this script's two ranks)
    # leave time to stop the sweep half-way.
    longer = [*sweep, "--set", "run.duration_s=300", "--set", "run.repetitions=20"]
    whole = os.path.join(work, "whole.sqlite")
    run([ncsmac, "run", *longer, "--db", whole, "--threads", "2", "--quiet"], check=True)
    total = count(whole)
    stopped = os.path.join(work, "stopped.sqlite")
    process = subprocess.Popen(mpi(2, "run", *longer, "--db", stopped, "--threads", "1", "--quiet"),
                               env=environment, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               text=True)
    deadline = time.monotonic() + 120
    while count(stopped) < 3:
        if process.poll() is not None or time.monotonic() > deadline:
            fail(f"stop: no repetitions were stored (status {process.poll()})")
        time.sleep(0.02)
    process.send_signal(signal.SIGTERM)
    try:
        _, err = process.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        process.kill()
        fail("stop: mpirun still ran 60 s after SIGTERM")
    if process.returncode == 0:
        fail(f"stop: mpirun exited 0 after SIGTERM: {err}")
    kept = count(stopped)
    if kept >= total:
        fail(f"stop: SIGTERM came too late to test a resume ({kept} of {total} stored)")
    resumed = run(mpi(3, "run", *longer, "--db", stopped, "--threads", "1"))
    if resumed.returncode != 0 or f"resuming; {kept} repetitions are stored" not in resumed.stderr:
        fail(f"resume: status {resumed.returncode}: {resumed.stderr}")
    expect_same_store(stopped, whole, "resumed under -np 3")
    print(f"SIGTERM after {kept} of {total} repetitions; resumed under -np 3 to the "
          "uninterrupted store")

    other = os.path.join(work, "other.sqlite")
    mixed = run([mpirun, "--oversubscribe", "-np", "1", ncsmac, "run", *sweep, "--db", other, "--quiet",
                 ":", "-np", "1", ncsmac, "run", *sweep, "--set", "run.seed=9", "--quiet"])
    if mixed.returncode == 0 or "MPI rank 1 differs from rank 0" not in mixed.stderr:
        fail(f"a rank of another scenario: status {mixed.returncode}: {mixed.stderr}")
    if count(other) != 0:
        fail("a rank of another scenario: repetitions were stored")
    print("a rank with another --set list is refused; all MPI checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
