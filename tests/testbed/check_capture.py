#!/usr/bin/env python3
"""`ncsmac testbed --pcap` and the Wireshark dissector, read back by Debian's tshark.

  check_capture.py NCSMAC SCENARIO DISSECTOR WORKDIR

One short testbed run of two sweep points, ADRA (beacons without a schedule, data,
ACKs, collisions) and pMEF (polls, data), N = 3, 2 s of scenario time at --time-scale 2, each
repetition's capture in its own file. tshark dissects every capture with
tools/wireshark/ncsmac.lua; the test asserts, per point:
  - the frames per (type, outcome) that tshark reads equal the air's own counters
    (testbed_counters: air.frames.TYPE.OUTCOME), exactly;
  - every frame's CRC checks (the dissector computes CRC-16/KERMIT) and none is malformed;
  - the captured data frames delivered and collided equal the store's deliveries and
    collisions (the air's per-loop counters, counted apart from the capture), and the
    captured frames are the air's transmissions less at most the N + 1 frames still on the
    air when it was stopped;
  - every frame type the protocol uses is there (both points together: all four).
Exact counts, no tolerance: the capture and the counters see the same frames. tshark is in
scripts/apt-packages.txt; without it the test fails, saying so.
"""
import collections
import os
import shutil
import sqlite3
import subprocess
import sys

ncsmac, scenario, dissector, workdir = sys.argv[1:5]
tshark = shutil.which("tshark")
if tshark is None:
    print("FAILED: tshark not found; it is in scripts/apt-packages.txt (scripts/bootstrap "
          "installs it: apt-get install tshark)")
    sys.exit(1)
os.makedirs(workdir, exist_ok=True)
LOOPS = 3
PROTOCOLS = ["adra", "pmef"]
TYPES = {1: "beacon", 2: "poll", 3: "data", 4: "ack"}
OUTCOMES = {1: "delivered", 2: "partly_delivered", 3: "collided", 4: "link_loss", 5: "half_duplex"}
store_path = os.path.join(workdir, "capture.sqlite")
capture = os.path.join(workdir, "air.pcap")
for name in os.listdir(workdir):
    os.remove(os.path.join(workdir, name))

subprocess.run([ncsmac, "testbed", scenario, "--set", f"network.loops={LOOPS}",
                "--set", "sweep.protocol.name=[" + ", ".join(f'"{p}"' for p in PROTOCOLS) + "]",
                "--set", "run.duration_s=2", "--set", "run.evaluation_first_step=21",
                "--set", "run.evaluation_last_step=180", "--set", "run.repetitions=1",
                "--time-scale", "2", "--db", store_path, "--pcap", capture, "--quiet"],
               check=True, stdout=subprocess.DEVNULL)

store = sqlite3.connect(store_path)
failures = []
seen_types = set()
for point, protocol in enumerate(PROTOCOLS):
    pcap = os.path.join(workdir, f"air-p{point}-r0.pcap")
    fields = subprocess.run(
        [tshark, "-X", f"lua_script:{dissector}", "-r", pcap, "-T", "fields",
         "-e", "ncsmac.type", "-e", "ncsmac_air.outcome", "-e", "ncsmac.crc_ok",
         "-e", "_ws.expert.group"],
        check=True, capture_output=True, text=True).stdout.splitlines()
    read = collections.Counter()
    bad = 0
    for line in fields:
        kind, outcome, crc_ok, expert = (line.split("\t") + ["", "", "", ""])[:4]
        if not kind or not outcome or crc_ok not in ("1", "True") or expert:
            bad += 1
            continue
        read[(TYPES[int(kind)], OUTCOMES[int(outcome)])] += 1
        seen_types.add(TYPES[int(kind)])
    counters = dict(store.execute(
        "SELECT counter, value FROM testbed_counters WHERE point_id = ? AND repetition = 0",
        (point,)).fetchall())
    own = {(t, o): counters.get(f"air.frames.{t}.{o}", -1)
           for t in TYPES.values() for o in OUTCOMES.values()}
    mismatched = {k: (read.get(k, 0), v) for k, v in own.items() if read.get(k, 0) != v}
    deliveries, collisions, transmissions = store.execute(
        "SELECT deliveries, collisions, transmissions FROM repetitions WHERE point_id = ?",
        (point,)).fetchone()
    captured = sum(read.values())
    print(f"{protocol}: {len(fields)} frames in the capture, {bad} bad; by type and outcome: "
          + ", ".join(f"{t}.{o} {n}" for (t, o), n in sorted(read.items())))
    print(f"{protocol}: air counters agree except {mismatched or 'nowhere'}; "
          f"deliveries {deliveries}, collisions {collisions}, transmissions {transmissions}")
    if bad or mismatched or captured == 0:
        failures.append(f"{protocol}: capture against counters")
    if read[("data", "delivered")] != deliveries or read[("data", "collided")] != collisions:
        failures.append(f"{protocol}: data frames against the store's deliveries and collisions")
    if not transmissions - (LOOPS + 1) <= captured <= transmissions:
        failures.append(f"{protocol}: {captured} captured of {transmissions} transmissions")
    if counters.get("air.captured_frames") != captured:
        failures.append(f"{protocol}: air.captured_frames {counters.get('air.captured_frames')}")
if seen_types != set(TYPES.values()):
    failures.append(f"frame types seen: {sorted(seen_types)}")
if failures:
    print("FAILED:", "; ".join(failures))
    sys.exit(1)
print("the capture matches the air's counters")
