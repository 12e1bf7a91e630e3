#!/usr/bin/env python3
"""`ncsmac testbed --radio gnuradio` end to end (docs/radios.md, "The testbed over GNU Radio").

  qa_testbed_radio.py NCSMAC SCENARIO WORKDIR

Runs the testbed with the virtual_air flowgraph in place of its air, gateway and radios
(N = 4, round robin, 4 s in real time, one repetition, the gmsk preset) and `ncsmac run` of
the same scenario (20 repetitions), both into result stores, and checks from the stores:
  - the testbed's store has the repetition and one loop_results row per loop, and every loop
    got deliveries: at least 40 % of the simulator's mean per loop;
  - the flowgraph's counters are stored (air.mixer_bursts > 0, gateway.updates_delivered
    equal to the deliveries in the repetition's row);
  - Ctrl-C (SIGINT) during a run ends it with status 130 and leaves no process of it;
  - the mean AoI lies within 40 % of the simulator's, the mean MSE within 60 % and the mean
    LQG cost within 80 %.
Why these bands: one repetition of 330 evaluated steps spreads by about 3 % (AoI) and 12 %
(LQG cost) in the simulator; the sample-level channel adds real-time effects the gmsk
preset does not model (message-port and scheduler latency of 2(N + 1) PHY blocks, late
beacons that shift a node's slots into a neighbour's: docs/radios.md measured 7–27 CRC
failures a run at the gateway under load), which cost RR up to a third of its deliveries
on the loaded machine, and MSE and LQG cost grow faster than the AoI. The bands are
about those gaps and still fail for a broken run: a controller without updates has an AoI
of about 330 (60 times the simulator's), one that gets every other update about twice.
A run that did not keep real time and misses a band is run again, at most three runs; when
all three lag, the test is skipped, never passed. Not keeping real time: the mixer's max lag
over one slot (10 ms: beyond it a node's slots start in its neighbour's; quiet runs lag
under 4 ms, docs/radios.md), or any process's timer fired more than a sampling period late
(the testbed's own overload verdict, the `*.overloaded_timers` counters).
"""
import os
import signal
import sqlite3
import subprocess
import sys
import time

ncsmac, scenario, workdir = sys.argv[1:4]
os.makedirs(workdir, exist_ok=True)
N = 4
SLOT_US = 10_000  # the gmsk preset's slot
common = ["--set", f"network.loops={N}", "--set", "protocol.name=round_robin",
          "--set", "medium.preset=gmsk", "--set", "run.duration_s=4",
          "--set", "run.evaluation_first_step=51", "--set", "run.evaluation_last_step=380"]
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


def per_loop_deliveries(db):
    rows = sqlite3.connect(db).execute(
        "SELECT loop, AVG(deliveries) FROM loop_results GROUP BY loop ORDER BY loop").fetchall()
    return dict(rows)


def attempt():
    if os.path.exists(testbed_db):
        os.remove(testbed_db)
    subprocess.run([ncsmac, "testbed", scenario, *common, "--set", "run.repetitions=1",
                    "--radio", "gnuradio", "--db", testbed_db, "--quiet"], check=True)
    subprocess.run([ncsmac, "report", testbed_db], check=True, stdout=subprocess.DEVNULL)
    testbed, sim = means(testbed_db), means(sim_db)
    failed = []
    store = sqlite3.connect(testbed_db)
    rows = store.execute("SELECT COUNT(*) FROM repetitions").fetchone()[0]
    loop_rows = store.execute("SELECT COUNT(*) FROM loop_results").fetchone()[0]
    print(f"store: {rows} repetition row(s), {loop_rows} loop_results rows")
    if rows != 1 or loop_rows != N:
        failed.append("store rows")
    got, want = per_loop_deliveries(testbed_db), per_loop_deliveries(sim_db)
    for loop in range(1, N + 1):
        print(f"loop {loop}: deliveries testbed {got.get(loop, 0):.0f}, "
              f"simulator {want[loop]:.1f}")
        if not got.get(loop, 0) >= 0.4 * want[loop]:
            failed.append(f"deliveries of loop {loop}")
    counters = dict(store.execute("SELECT counter, value FROM testbed_counters").fetchall())
    print(f"flowgraph: {counters.get('air.mixer_bursts', 0)} bursts, "
          f"{counters.get('air.gateway_crc_failed', 0)} CRC failures at the gateway, "
          f"max mixer lag {counters.get('air.mixer_max_lag_us', 0) / 1e3:.1f} ms")
    if not counters.get("air.mixer_bursts", 0) > 0:
        failed.append("air.mixer_bursts")
    if counters.get("gateway.updates_delivered") != testbed["deliveries"]:
        failed.append("gateway.updates_delivered")
    for kpi, band in (("mean_aoi", 0.40), ("mean_mse", 0.60), ("mean_lqg_cost", 0.80)):
        ratio = testbed[kpi] / sim[kpi]
        print(f"{kpi}: testbed {testbed[kpi]:.4g}, simulator {sim[kpi]:.4g} "
              f"(ratio {ratio:.3f}, band ±{band:.0%})")
        if abs(ratio - 1) > band:
            failed.append(kpi)
    overloaded = sum(value for counter, value in counters.items()
                     if counter.endswith(".overloaded_timers"))
    lagged = counters.get("air.mixer_max_lag_us", 0) > SLOT_US or overloaded > 0
    if lagged:
        print(f"did not keep real time: {overloaded} overloaded timer(s)")
    return failed, lagged


def interrupt_stops_everything():
    """Ctrl-C during a run: exit status 130, and no process of the run (the flowgraph's
    command line names the run's work directory) is left."""
    work = os.path.join(workdir, "interrupt")
    os.makedirs(work, exist_ok=True)
    run = subprocess.Popen([ncsmac, "testbed", scenario, *common, "--set", "run.repetitions=1",
                            "--radio", "gnuradio", "--work-dir", work, "--quiet"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(4.0)  # the flowgraph is building or running (its start margin: 4 s at N = 4)
    run.send_signal(signal.SIGINT)
    _, err = run.communicate(timeout=30)
    left = []
    for pid in os.listdir("/proc"):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                if work.encode() in f.read():
                    left.append(pid)
        except OSError:
            pass
    print(f"interrupted: status {run.returncode}, {len(left)} process(es) left; {err.strip()}")
    return run.returncode == 130 and not left and "interrupted" in err


if not interrupt_stops_everything():
    sys.exit("FAILED: Ctrl-C did not stop every process of the run with status 130")

for run in range(3):
    failed, lagged = attempt()
    if not failed:
        print("the testbed over GNU Radio agrees with the simulator")
        sys.exit(0)
    if not lagged:
        sys.exit("FAILED: " + ", ".join(failed))
    print(f"run {run + 1} lagged the wall clock and failed {failed}; again")
print("SKIPPED: the flowgraph could not keep real time in three runs")
