#!/usr/bin/env python3
"""The Python plant and controller of examples/ interoperate with the C++ processes.

  check_python_examples.py NCSMAC SCENARIO EXAMPLES_DIR WORKDIR

One scalar "easy" loop (a = b = sigma = 1, LQR gain 0.990195 as `ncsmac inspect` prints it)
under round robin, aligned phases, 3 s: the C++ air, gateway and radio, then
  A. examples/plant.py with the C++ controller,
  B. the C++ plant with examples/controller.py.
Each run must deliver an update in at least half of the 300 steps, apply at least 80 % of
the inputs, and keep the mean AoI at most 3 steps. Why so loose: the loop owns every slot and
the simulator gives it an AoI of 1.0, but only with about 2 ms to spare (a data frame ends
about 8 ms after its sample, the next instant comes at 10 ms), so on the loaded 2-core machine
(measured: timer lateness p99 up to 14 ms while other builds run) the all-C++ testbed itself
gives 1.5 and misses a few inputs; a broken example (no estimate, no updates, wrong ports)
gives no updates and an AoI in the hundreds.
"""
import json
import os
import signal
import sqlite3
import subprocess
import sys
import time

from free_ports import free_base

ncsmac, scenario, examples, workdir = sys.argv[1:5]
os.makedirs(workdir, exist_ok=True)
STEPS, FIRST, LAST = 300, 51, 280
sets = ["--set", "network.loops=1", "--set", "network.classes=[\"easy\"]", "--set", "protocol.name=round_robin",
        "--set", "timing.phases=aligned", "--set", "run.duration_s=3",
        "--set", f"run.evaluation_first_step={FIRST}", "--set", f"run.evaluation_last_step={LAST}"]
model = ["--a", "1", "--b", "1", "--sample-period-ms", "10", "--steps", str(STEPS)]


def run_case(name, python_role):
    base = free_base(5, 33000)
    epoch = time.monotonic_ns() + 600_000_000
    common = ["--epoch-ns", str(epoch), "--base-port", str(base)]
    servers = []
    for role in ("air", "gateway", "radio"):
        args = [ncsmac, role, scenario, *sets, *common, "--report", os.path.join(workdir, f"{name}-{role}.json")]
        if role == "radio":
            args += ["--loop", "1"]
        servers.append(subprocess.Popen(args))
    cxx_role = "controller" if python_role == "plant" else "plant"
    cxx_report = os.path.join(workdir, f"{name}-{cxx_role}.json")
    cxx = subprocess.Popen([ncsmac, cxx_role, scenario, *sets, *common, "--loop", "1", "--report", cxx_report])
    extra = ["--sigma", "1"] if python_role == "plant" else ["--gain", "0.990195", "--first", str(FIRST),
                                                             "--last", str(LAST)]
    python = subprocess.run([sys.executable, os.path.join(examples, f"{python_role}.py"), "--epoch-ns", str(epoch),
                             "--base-port", str(base), "--loops", "1", "--loop", "1", *model, *extra],
                            capture_output=True, text=True, timeout=30, check=True)
    cxx.wait(timeout=15)
    for s in servers:
        s.send_signal(signal.SIGTERM)
        s.wait(timeout=10)
    return json.loads(python.stdout), json.load(open(cxx_report))


sim_db = os.path.join(workdir, "sim.sqlite")
if os.path.exists(sim_db):
    os.remove(sim_db)
subprocess.run([ncsmac, "run", scenario, *sets, "--set", "run.repetitions=20", "--db", sim_db, "--quiet"],
               check=True, stdout=subprocess.DEVNULL)
sim_aoi = sqlite3.connect(sim_db).execute("SELECT avg(mean_aoi) FROM repetitions").fetchone()[0]
failures = []

py_plant, cxx_controller = run_case("A", "plant")
aoi = cxx_controller["kpis"]["mean_aoi"]
applied = py_plant["counters"]["inputs_applied"]
print(f"A: plant.py + C++ controller: mean AoI {aoi:.3f} (simulator {sim_aoi:.3f}), "
      f"updates {cxx_controller['counters']['updates']}, inputs applied {applied}/{STEPS - 1}")
if not (aoi <= 3 and cxx_controller["counters"]["updates"] >= STEPS / 2 and applied >= 0.8 * (STEPS - 1)):
    failures.append("A")

py_controller, cxx_plant = run_case("B", "controller")
aoi = py_controller["mean_aoi"]
applied = cxx_plant["counters"]["inputs_applied"]
print(f"B: C++ plant + controller.py: mean AoI {aoi:.3f} (simulator {sim_aoi:.3f}), "
      f"updates {py_controller['counters']['updates']}, inputs applied {applied}/{STEPS - 1}")
if not (aoi is not None and aoi <= 3 and py_controller["counters"]["updates"] >= STEPS / 2
        and applied >= 0.8 * (STEPS - 1)):
    failures.append("B")

if failures:
    print("FAILED:", ", ".join(failures))
    sys.exit(1)
print("the Python examples interoperate with the C++ processes")
