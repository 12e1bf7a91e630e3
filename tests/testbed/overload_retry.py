"""The real-time script tests' verdict, for runs on a shared machine."""
import sqlite3
import sys


def overloaded_timers(db):
    """Timers of every role that fired a sampling period or more late, from a testbed store."""
    return sqlite3.connect(db).execute(
        "SELECT coalesce(sum(value), 0) FROM testbed_counters "
        "WHERE counter LIKE '%.overloaded_timers'").fetchone()[0]


def verdict(attempt, passed_message, runs=3):
    """Runs `attempt()` (-> failed checks, overloaded timers) and exits with the verdict.

    A run that did not keep real time (the machine is shared) says so in its overload
    counters; only such a run is tried again, `runs` runs in all. A run that kept real time
    must pass. When every run overloads the test is skipped (the caller's ctest
    SKIP_REGULAR_EXPRESSION matches "SKIPPED"), never passed.
    """
    for run in range(runs):
        failures, overloaded = attempt()
        if not failures or overloaded == 0:
            break
        print(f"run {run + 1}: {overloaded} timers more than one sampling period late "
              f"(overload); failed: {'; '.join(failures)}; trying again")
    if failures and overloaded > 0:
        # Not a verdict on the testbed: the machine did not let it run in real time.
        print(f"SKIPPED: the testbed could not keep real time on this machine in {runs} runs")
        sys.exit(0)
    if failures:
        print("FAILED:", "; ".join(failures))
        sys.exit(1)
    print(passed_message)
