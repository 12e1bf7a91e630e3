#!/usr/bin/env python3
"""A short grouped testbed run (issue 14: "grouped for large N").

  check_grouped.py NCSMAC SCENARIO WORKDIR

Runs `ncsmac testbed` with N = 20 round-robin loops in four groups of five
(--loops-per-process 5), 4 s of scenario time at --time-scale 2, one repetition, and checks:
  - the processes were grouped: spdlog names a grouped process by its loops ("plant1-5"), and
    the info log must show the four groups of each of plant, controller and radio and no
    process of a single loop;
  - every loop got updates: in the store's loop_results, each of the 20 loops has deliveries
    and a mean AoI below 60. Round robin over 20 slots of 10 ms with a beacon gives each loop
    one update per frame of 21 slots, so a loop's mean AoI is about (N + 1)/2 + 1 = 11.5
    (paper eq. roundrobin_aoi); a loop whose updates never reach its controller ages to about
    200 over the window (steps 51..380), so 60 fails every broken loop while leaving a
    loaded machine five times the expected value;
  - the timing report of the grouped run is stored like an ungrouped one's: plant sampling
    lateness, the slot-start error and the sampling-to-controller delay, with samples.
A run that reports overload and fails is run again, at most three runs; when all three
overload the test is skipped, never passed (as check_realtime.py).
"""
import os
import re
import sqlite3
import subprocess
import sys

from overload_retry import overloaded_timers, verdict

ncsmac, scenario, workdir = sys.argv[1:4]
os.makedirs(workdir, exist_ok=True)
db = os.path.join(workdir, "grouped.sqlite")
LOOPS, GROUP = 20, 5


def attempt():
    """One grouped run: the checks that failed, and the timers that fired a period late."""
    if os.path.exists(db):
        os.remove(db)
    run = subprocess.run(
        [ncsmac, "testbed", scenario, "--set", f"network.loops={LOOPS}",
         "--set", "protocol.name=round_robin", "--set", "run.duration_s=4",
         "--set", "run.evaluation_first_step=51", "--set", "run.evaluation_last_step=380",
         "--set", "run.repetitions=1", "--time-scale", "2", "--loops-per-process", str(GROUP),
         "--log-level", "info", "--db", db, "--quiet"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    sys.stdout.write(run.stdout)
    if run.returncode != 0:
        sys.stderr.write(run.stderr)
        sys.exit(f"FAILED: ncsmac testbed exited {run.returncode}")
    failed = []
    names = set(re.findall(r"\[((?:plant|controller|radio)[0-9-]+)\]", run.stderr))
    expected = {f"{role}{first}-{first + GROUP - 1}" for role in ("plant", "controller", "radio")
                for first in range(1, LOOPS + 1, GROUP)}
    print(f"processes logging: {sorted(names)}")
    if names != expected:
        failed.append(f"process names {sorted(names)}, wanted {sorted(expected)}")
    store = sqlite3.connect(db)
    loops = store.execute(
        "SELECT loop, deliveries, mean_aoi FROM loop_results ORDER BY loop").fetchall()
    print(f"{len(loops)} loops; deliveries {[d for _, d, _ in loops]}")
    print(f"mean AoI per loop {[round(a, 2) for _, _, a in loops]}")
    if len(loops) != LOOPS:
        failed.append(f"{len(loops)} loops stored, wanted {LOOPS}")
    for loop, deliveries, aoi in loops:
        if not deliveries or not aoi < 60:
            failed.append(f"loop {loop}: {deliveries} deliveries, mean AoI {aoi}")
    timing = dict(store.execute("SELECT quantity, count FROM testbed_timing").fetchall())
    for quantity in ("plant.timer_lateness", "air.slot_start_error",
                     "controller.sample_to_controller"):
        print(f"timing {quantity}: {timing.get(quantity, 0)} samples")
        if not timing.get(quantity):
            failed.append(f"no {quantity} samples")
    return failed, overloaded_timers(db)


# Only a run that did not keep real time is tried again (overload_retry.py). Under load a first
# beacon late by several ms leaves every node's grid that late, and round-robin nodes
# counting on it then send over every later beacon, so no node hears one again and the loops
# of the slots that overlap it get nothing (docs/testbed.md): a failure of real time, not of
# grouping.
verdict(attempt, "the grouped testbed delivered updates to every loop")
