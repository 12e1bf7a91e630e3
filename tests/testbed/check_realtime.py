#!/usr/bin/env python3
"""A short real-time testbed run against the simulator (issue 14's CI test).

  check_realtime.py NCSMAC SCENARIO PROTOCOL WORKDIR

Runs `ncsmac testbed` (N = 4, 4 s of scenario time at --time-scale 2: 2 s of real time, one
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
time costs 0.1-1 ms of UDP and scheduling latency on the shared 2-core machine, twice as
much against the scenario's durations at time scale 2 (measured: pMEF completes 14 % fewer
polls than simulated and its mean AoI is 12 % higher; RR, whose slots do not wait for
answers, agrees within 2 %). The bands are about twice those gaps, for a loaded machine, and
narrow enough to fail for a broken runtime (a controller that never gets updates has an AoI
of about 330; one that gets every other update, about twice the simulator's).
"""
import os
import sqlite3
import subprocess
import sys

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

subprocess.run([ncsmac, "testbed", scenario, *common, "--set", "run.repetitions=1",
                "--time-scale", "2", "--db", testbed_db, "--quiet"], check=True)
subprocess.run([ncsmac, "run", scenario, *common, "--set", "run.repetitions=20",
                "--db", sim_db, "--quiet"], check=True, stdout=subprocess.DEVNULL)
# `ncsmac report` reads the testbed's store unchanged.
subprocess.run([ncsmac, "report", testbed_db], check=True, stdout=subprocess.DEVNULL)

KPIS = ("mean_aoi", "mean_mse", "mean_lqg_cost", "deliveries")


def means(db):
    rows = sqlite3.connect(db).execute(f"SELECT {', '.join(KPIS)} FROM repetitions").fetchall()
    assert rows, f"{db}: no repetitions"
    return {k: sum(r[i] for r in rows) / len(rows) for i, k in enumerate(KPIS)}


testbed, sim = means(testbed_db), means(sim_db)
failures = []
for kpi, band in (("mean_aoi", 0.30), ("mean_mse", 0.40), ("mean_lqg_cost", 0.50)):
    ratio = testbed[kpi] / sim[kpi]
    print(f"{kpi}: testbed {testbed[kpi]:.4g}, simulator {sim[kpi]:.4g} (ratio {ratio:.3f}, band ±{band:.0%})")
    if abs(ratio - 1) > band:
        failures.append(kpi)
print(f"deliveries: testbed {testbed['deliveries']:.0f}, simulator {sim['deliveries']:.1f}")
if not testbed["deliveries"] >= 0.65 * sim["deliveries"]:
    failures.append("deliveries")

timing = dict(sqlite3.connect(testbed_db).execute(
    "SELECT quantity, count FROM testbed_timing").fetchall())
wanted = ["air.timer_lateness", "plant.timer_lateness", "controller.timer_lateness",
          "controller.sample_to_controller",
          "gateway.poll_round_trip" if protocol in ("wifresh", "pmef") else "air.slot_start_error"]
for quantity in wanted:
    print(f"timing {quantity}: {timing.get(quantity, 0)} samples")
    if timing.get(quantity, 0) == 0:
        failures.append(quantity)

if failures:
    print("FAILED:", ", ".join(failures))
    sys.exit(1)
print("testbed agrees with the simulator")
