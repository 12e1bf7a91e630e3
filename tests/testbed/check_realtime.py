#!/usr/bin/env python3
"""A short real-time testbed run against the simulator (issue 14's CI test).

  check_realtime.py NCSMAC SCENARIO PROTOCOL WORKDIR

Runs `ncsmac testbed` (N = 4, 4 s in real time (--time-scale 1), one
repetition) and `ncsmac run` of the same scenario (20 repetitions), both into result stores,
and checks from the stores:
  - the testbed delivered updates: deliveries >= 65 % of the simulator's mean;
  - its mean AoI lies within 30 % of the simulator's mean, its mean MSE within 40 % and its
    mean LQG cost within 50 %;
  - the timing report is stored: timer lateness of every role, the sampling-to-controller
    delay, and the slot-start error (beacon protocols) or the poll round trip (polling).
Why these bands: the testbed's one repetition is compared with the simulator's mean, and one
repetition of these 330 evaluated steps spreads by about 3 % (AoI) and 12 % (LQG cost) in
the simulator (one standard deviation over 20 repetitions); on top, every exchange in real
time costs 0.1-1 ms of UDP and scheduling latency on the shared 2-core machine (measured:
pMEF completes 10 % fewer polls than simulated and its mean AoI is 12 % higher; RR, whose
slots do not wait for answers, agrees within 5 %). The bands are about twice those gaps, for a loaded machine, and
narrow enough to fail for a broken runtime (a controller that never gets updates has an AoI
of about 330; one that gets every other update, about twice the simulator's). A run that
reports overload (a timer one sampling period late: the machine did not let it keep real
time) and misses a band is run again, at most three runs in all; when all three overload,
the test is skipped (it could not be done), never passed.
"""
import os
import sqlite3
import subprocess
import sys

from overload_retry import overloaded_timers, verdict

ncsmac, scenario, protocol, workdir = sys.argv[1:5]
os.makedirs(workdir, exist_ok=True)
common = ["--set", "network.loops=4", "--set", f"protocol.name={protocol}",
          "--set", "run.duration_s=4", "--set", "run.evaluation_first_step=51",
          "--set", "run.evaluation_last_step=380"]
testbed_db = os.path.join(workdir, "testbed.sqlite")
sim_db = os.path.join(workdir, "sim.sqlite")
for f in (testbed_db, sim_db):
    if os.path.exists(f):
        os.remove(f)

subprocess.run([ncsmac, "run", scenario, *common, "--set", "run.repetitions=20",
                "--db", sim_db, "--quiet"], check=True, stdout=subprocess.DEVNULL)

KPIS = ("mean_aoi", "mean_mse", "mean_lqg_cost", "deliveries")


def means(db):
    rows = sqlite3.connect(db).execute(f"SELECT {', '.join(KPIS)} FROM repetitions").fetchall()
    assert rows, f"{db}: no repetitions"
    return {k: sum(r[i] for r in rows) / len(rows) for i, k in enumerate(KPIS)}


def attempt():
    """One testbed run: the checks that failed, and whether the run kept real time."""
    if os.path.exists(testbed_db):
        os.remove(testbed_db)
    subprocess.run([ncsmac, "testbed", scenario, *common, "--set", "run.repetitions=1",
                    "--time-scale", "1", "--db", testbed_db, "--quiet"], check=True)
    # `ncsmac report` reads the testbed's store unchanged.
    subprocess.run([ncsmac, "report", testbed_db], check=True, stdout=subprocess.DEVNULL)
    testbed, sim = means(testbed_db), means(sim_db)
    failed = []
    for kpi, band in (("mean_aoi", 0.30), ("mean_mse", 0.40), ("mean_lqg_cost", 0.50)):
        ratio = testbed[kpi] / sim[kpi]
        print(f"{kpi}: testbed {testbed[kpi]:.4g}, simulator {sim[kpi]:.4g} "
              f"(ratio {ratio:.3f}, band ±{band:.0%})")
        if abs(ratio - 1) > band:
            failed.append(kpi)
    print(f"deliveries: testbed {testbed['deliveries']:.0f}, simulator {sim['deliveries']:.1f}")
    if not testbed["deliveries"] >= 0.65 * sim["deliveries"]:
        failed.append("deliveries")
    store = sqlite3.connect(testbed_db)
    timing = dict(store.execute("SELECT quantity, count FROM testbed_timing").fetchall())
    wanted = ["air.timer_lateness", "plant.timer_lateness", "controller.timer_lateness",
              "controller.sample_to_controller",
              "gateway.poll_round_trip" if protocol in ("wifresh", "pmef") else "air.slot_start_error"]
    for quantity in wanted:
        print(f"timing {quantity}: {timing.get(quantity, 0)} samples")
        if timing.get(quantity, 0) == 0:
            failed.append(quantity)
    return failed, overloaded_timers(testbed_db)


verdict(attempt, "testbed agrees with the simulator")
