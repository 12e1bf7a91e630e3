#!/usr/bin/env python3
"""Bad input and Ctrl-C against the testbed's processes (issue 14, "Faults and bad input").

  check_process_faults.py NCSMAC SCENARIO WORKDIR

1. Every process (air, gateway, radio, plant, controller) is started by hand on loopback and
   sent malformed datagrams: random bytes (seeded), an empty one, truncated and cut messages,
   a valid message of a type the process does not take, and one for another loop. Each must
   keep running, count every one in its report's datagrams_rejected, and stop cleanly on
   SIGTERM.
2. `ncsmac testbed` is interrupted by SIGINT (Ctrl-C) during a run: it must exit with status
   130 within a few seconds, leaving no testbed process behind.
"""
import json
import os
import random
import signal
import socket
import struct
import subprocess
import sys
import time

from free_ports import free_base

ncsmac, scenario, workdir = sys.argv[1:4]
os.makedirs(workdir, exist_ok=True)
LOOPS = 2
sets = ["--set", f"network.loops={LOOPS}", "--set", "protocol.name=round_robin",
        "--set", "run.duration_s=3", "--set", "run.evaluation_first_step=1",
        "--set", "run.evaluation_last_step=100"]


def app_message(kind, loop, step, values):
    return (b"NCAP" + struct.pack("<BBHIqqH", 1, kind, loop, 0, step, 0, len(values))
            + b"".join(struct.pack("<d", v) for v in values))


rng = random.Random(14)
good_sample = app_message(1, 1, 5, [0.5])
bad = [b"", b"\x00", good_sample[:29], good_sample[:-1], good_sample + b"\x00",
       b"NCAR" + bytes(40), b"NCAR" + struct.pack("<BBHIqqH", 1, 2, 0, 0, 1000, 0, 4) + b"\x01\x03\x00\x00"]
bad += [bytes(rng.randrange(256) for _ in range(rng.randrange(1, 120))) for _ in range(40)]
base = free_base(2 + 3 * LOOPS)
ports = {"air": base, "gateway": base + 1, "radio": base + 2, "plant": base + 2 + LOOPS,
         "controller": base + 2 + 2 * LOOPS}
# A well-formed message each role does not take: for the air, gateway and controller a
# sample (a radio's input); for the radio an input; for the plant a sample; and, for the
# per-loop roles, a message of the other loop.
# A controller and a plant also refuse a step far beyond their next instant (nothing genuine
# comes from the future; held, it would block the estimator).
wrong = {"air": [good_sample], "gateway": [good_sample],
         "controller": [good_sample, app_message(3, 2, 1, [1.0]), app_message(3, 1, 10**6, [1.0])],
         "radio": [app_message(4, 1, 1, [1.0]), app_message(1, 2, 1, [1.0])],
         "plant": [good_sample, app_message(4, 2, 1, [1.0]), app_message(4, 1, 10**6, [1.0])]}
failures = []
for role, port in ports.items():
    report = os.path.join(workdir, f"{role}.json")
    if os.path.exists(report):
        os.remove(report)
    args = [ncsmac, role, scenario, *sets, "--base-port", str(base), "--report", report]
    if role in ("radio", "plant", "controller"):
        args += ["--loop", "1"]
    process = subprocess.Popen(args)
    time.sleep(0.6)  # bound, and past its default epoch (0.2 s after its start)
    sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    datagrams = bad + wrong[role]
    for d in datagrams:
        sender.sendto(d, ("127.0.0.1", port))
    time.sleep(0.3)
    alive = process.poll() is None
    process.send_signal(signal.SIGTERM)
    status = process.wait(timeout=10)
    counters = json.load(open(report))["counters"] if os.path.exists(report) else {}
    rejected = counters.get("datagrams_rejected", -1)
    print(f"{role}: sent {len(datagrams)} bad datagrams, rejected {rejected}, alive {alive}, exit {status}")
    if not alive or status != 0 or rejected != len(datagrams):
        failures.append(role)

# Ctrl-C during a run.
marker = os.path.join(workdir, "interrupted-run")
run = subprocess.Popen([ncsmac, "testbed", scenario, *sets, "--set", "run.duration_s=30",
                        "--work-dir", marker, "--quiet"], stdout=subprocess.DEVNULL)
time.sleep(2.5)
run.send_signal(signal.SIGINT)
try:
    status = run.wait(timeout=10)
except subprocess.TimeoutExpired:
    run.kill()
    status = "hung"
time.sleep(0.2)
left = [p for p in os.listdir("/proc") if p.isdigit() and marker.encode() in
        open(f"/proc/{p}/cmdline", "rb").read()] if os.path.isdir("/proc") else []
print(f"testbed after SIGINT: exit {status}, processes left {len(left)}")
if status != 130 or left:
    failures.append("interrupt")

if failures:
    print("FAILED:", ", ".join(failures))
    sys.exit(1)
print("every process rejected bad datagrams and stopped cleanly")
