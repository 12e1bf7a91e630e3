#!/usr/bin/python3
"""One SIGINT or SIGTERM stops `ncsmac run --db` promptly, as issue 18 asks:

    check_signal_stop.py NCSMAC SCENARIO WORKDIR

SCENARIO (data/stop_sweep.toml) has four short points, then one long repetition, on one
thread. The signal is sent START_WAIT_S after the four short rows are stored, so it reaches
a repetition that has just started (sent at once, it could reach the worker between handing
over the fourth result and taking the fifth: then nothing runs and nothing is abandoned). Checked for each signal: the exit status (130 / 143)
within BOUND_S of the signal; the message says what was kept; the store holds exactly the
four finished repetitions, equal to an uninterrupted run's, and nothing of the abandoned one
(no repetition, loop or trace row, its point still pending); a resume completes the sweep
to the uninterrupted run's store, row for row.

BOUND_S: the stop reaches the running simulation within one sampling period of simulated
time (microseconds), and the rest is the process's exit (0.01 s measured); 1 s, what a user
expects of Ctrl-C, leaves room for a loaded 2-core host. The long repetition must take at
least twice as long in the reference run, or the test could not tell a prompt stop from a
run that finished: then it is skipped (77).

The third case sends SIGINT the way timeout(1) does, to the process and again to its group,
here TWIN_GAP_S apart: long enough that the first has been handled, shorter than the stop
takes. That is one request, stopped the same way; a handler that ends the process at any
second signal fails it with status 130 and no message.
"""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time

BOUND_S = 1.0
START_WAIT_S = 0.3
TWIN_GAP_S = 0.0003
SHORT_POINTS = 4
SKIPPED = 77


def fail(message: str) -> None:
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def query(db: str, sql: str):
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5) as connection:
            return connection.execute(sql).fetchall()
    except sqlite3.Error:
        return None  # not made yet


def count(db: str, table: str, where: str = "1") -> int:
    rows = query(db, f"select count(*) from {table} where {where}")
    return rows[0][0] if rows else 0


def rows(db: str, table: str, where: str = "1"):
    return query(db, f"select * from {table} where {where} order by 1, 2, 3")


def main() -> int:
    ncsmac, scenario, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    reference = os.path.join(work, "uninterrupted.sqlite")
    for stale in os.listdir(work):
        os.remove(os.path.join(work, stale))
    started = time.monotonic()
    subprocess.run([ncsmac, "run", scenario, "--db", reference, "--quiet"], check=True,
                   stdout=subprocess.DEVNULL)
    whole_s = time.monotonic() - started
    if whole_s < 2 * BOUND_S + START_WAIT_S:
        print(f"skipped: the sweep took {whole_s:.2f} s here, too short to tell a prompt stop")
        return SKIPPED

    for signum, sends in ((signal.SIGINT, 1), (signal.SIGTERM, 1), (signal.SIGINT, 2)):
        name = signal.Signals(signum).name
        case = name if sends == 1 else f"{name} sent twice"
        db = os.path.join(work, f"stopped_{name}{'' if sends == 1 else '_twice'}.sqlite")
        process = subprocess.Popen([ncsmac, "run", scenario, "--db", db],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 60
        while count(db, "repetitions") < SHORT_POINTS:
            if process.poll() is not None or time.monotonic() > deadline:
                fail(f"{case}: the short points were not stored (status {process.poll()})")
            time.sleep(0.01)
        # The worker hands over the fourth result and only then takes the long repetition;
        # a signal in between would stop the run with nothing running, the other path. The
        # long repetition runs for seconds (at least BOUND_S, checked above), so a short wait
        # puts the signal inside it on any host that is not stalled for that long.
        time.sleep(START_WAIT_S)
        sent = time.monotonic()
        process.send_signal(signum)
        for _ in range(sends - 1):
            time.sleep(TWIN_GAP_S)
            process.send_signal(signum)
        try:
            _, err = process.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            process.kill()
            fail(f"{case}: ncsmac still ran 60 s after the signal")
        took_s = time.monotonic() - sent
        if process.returncode != 128 + signum:
            fail(f"{case}: exit status {process.returncode}, expected {128 + signum}: {err}")
        if took_s > BOUND_S:
            fail(f"{case}: exited {took_s:.2f} s after the signal (bound {BOUND_S} s; the "
                 f"uninterrupted sweep took {whole_s:.2f} s)")
        expected = (f"stopped by {name}: {SHORT_POINTS} of {SHORT_POINTS + 1} repetitions "
                    f"finished and are stored in {db}; 1 running repetition was abandoned")
        if expected not in err or "Run the same command again to resume" not in err:
            fail(f"{case}: the message does not say what was kept (or the long repetition had "
                 f"not started {START_WAIT_S} s after the fourth row was stored): {err!r}")
        long_point = SHORT_POINTS
        for table in ("repetitions", "loop_results", "traces"):
            if count(db, table, f"point_id = {long_point}"):
                fail(f"{case}: {table} holds rows of the abandoned repetition")
            kept = rows(db, table)
            if kept != rows(reference, table, f"point_id < {long_point}"):
                fail(f"{case}: the kept {table} rows differ from the uninterrupted run's")
        status = query(db, f"select status from points where point_id = {long_point}")
        if status != [("pending",)]:
            fail(f"{case}: the abandoned point is {status}, expected pending")
        print(f"{case}: exit {process.returncode} {took_s:.2f} s after the signal, "
              f"{count(db, 'repetitions')} repetitions kept")

    db = os.path.join(work, "stopped_SIGINT.sqlite")
    resumed = subprocess.run([ncsmac, "run", scenario, "--db", db], stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
    if resumed.returncode != 0 or f"resuming; {SHORT_POINTS} repetitions are stored, 1 to run" \
            not in resumed.stderr:
        fail(f"resume: status {resumed.returncode}: {resumed.stderr}")
    for table in ("points", "repetitions", "loop_results", "traces"):
        if rows(db, table) != rows(reference, table):
            fail(f"resume: table {table} differs from the uninterrupted run's")
    print("resumed store identical to the uninterrupted one; all signal checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
