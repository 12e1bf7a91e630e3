#!/usr/bin/env python3
"""Bad input, Ctrl-C and killed processes in the testbed (issue 14, "Faults and bad input").

  check_process_faults.py NCSMAC SCENARIO WORKDIR [CASE]

CASE (one CTest test each): bad_datagrams (the default: 1 and 2 below), or restart_radio,
restart_gateway, restart_air (3 below).

1. Every process (air, gateway, radio, plant, controller) is started by hand on loopback and
   sent malformed datagrams: random bytes (seeded), an empty one, truncated and cut messages,
   a valid message of a type the process does not take, and one for another loop. Each must
   keep running, count every one in its report's datagrams_rejected, and stop cleanly on
   SIGTERM.
2. `ncsmac testbed` is interrupted by SIGINT (Ctrl-C) during a run: it must exit with status
   130 within a few seconds, leaving no testbed process behind.
3. A whole testbed (N = 3) is started by hand as the orchestrator starts it, one shared
   epoch; 1.2 s into the run a radio (loop 2), the gateway or the air is killed with SIGKILL
   and restarted 0.3 s later with the same arguments. See restart() for what is asserted.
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
case = sys.argv[4] if len(sys.argv) > 4 else "bad_datagrams"
os.makedirs(workdir, exist_ok=True)
LOOPS = 2
sets = ["--set", f"network.loops={LOOPS}", "--set", "protocol.name=round_robin",
        "--set", "run.duration_s=3", "--set", "run.evaluation_first_step=1",
        "--set", "run.evaluation_last_step=100"]


def app_message(kind, loop, step, values, sequence=0):
    return (b"NCAP" + struct.pack("<BBHIqqH", 1, kind, loop, sequence, step, 0, len(values))
            + b"".join(struct.pack("<d", v) for v in values))


def crc16_kermit(data):
    crc = 0
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = (crc >> 1) ^ 0x8408 if crc & 1 else crc >> 1
    return crc


def wire_frame(kind, source, destination, payload):
    """A frame in the wire format (docs/wire-format.md)."""
    body = struct.pack("<BBHHHH", 1, kind, 0, source, destination, len(payload)) + payload
    return body + struct.pack("<H", crc16_kermit(body))


def data_frame(loop):
    return wire_frame(3, loop, 0, struct.pack("<HIqB", loop, 0, 1, 1) + struct.pack("<d", 0.5))


BEACON = wire_frame(1, 0, 0xFFFF, struct.pack("<HIQH", 20, 10000, 0, 0))


def envelope(direction, radio, frame, sequence=0):
    return (b"NCAR" + struct.pack("<BBHIqqqH", 2, direction, radio, sequence, 1_000_000, 0, 0,
                                  len(frame)) + frame)


def cmdline(pid):
    """A process's command line, or b"" for one that ended while /proc was read."""
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read()
    except OSError:
        return b""


def bad_datagrams():
    """Cases 1 and 2: the failed checks."""
    rng = random.Random(14)
    good_sample = app_message(1, 1, 5, [0.5])
    bad = [b"", b"\x00", good_sample[:29], good_sample[:-1], good_sample + b"\x00",
           b"NCAR" + bytes(40), b"NCAR" + struct.pack("<BBHIqqqH", 2, 2, 0, 0, 1000, 0, 0, 4) + b"\x01\x03\x00\x00"]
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
    # Well-formed datagrams in sequence 10, 11, 13, then 12 (reordered) and 13 (duplicated):
    # each role must drop and count the last two.
    def sequenced(make):
        return [make(k) for k in (10, 11, 13, 12, 13)]
    in_sequence = {
        "air": sequenced(lambda k: envelope(1, 1, data_frame(1), k)),
        "gateway": sequenced(lambda k: envelope(2, 0, data_frame(1), k)),
        "radio": sequenced(lambda k: app_message(1, 1, 2, [0.5], k)),
        "plant": sequenced(lambda k: app_message(4, 1, 2, [0.5], k)),
        "controller": sequenced(lambda k: app_message(3, 1, 2, [0.5], k))}
    # Frames from unknown sources: to the air, a radio the run does not have and a frame whose
    # source is not its sender; to the gateway, a frame delivered to node 1 and one from a node
    # the run does not have; to the radio, a frame for node 2 and one not from the gateway.
    unknown = {"air": [envelope(1, 9, data_frame(9), 20), envelope(1, 1, data_frame(2), 21)],
               "gateway": [envelope(2, 1, data_frame(1), 20), envelope(2, 0, data_frame(7), 21)],
               "radio": [envelope(2, 2, BEACON, 20), envelope(2, 1, data_frame(2), 21)],
               "plant": [], "controller": []}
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
        for d in datagrams + in_sequence[role] + unknown[role]:
            sender.sendto(d, ("127.0.0.1", port))
            time.sleep(0.001)  # in this order
        time.sleep(0.3)
        alive = process.poll() is None
        process.send_signal(signal.SIGTERM)
        status = process.wait(timeout=10)
        counters = json.load(open(report))["counters"] if os.path.exists(report) else {}
        rejected = counters.get("datagrams_rejected", -1)
        print(f"{role}: sent {len(datagrams)} bad datagrams, rejected {rejected}, alive {alive}, exit {status}")
        if not alive or status != 0 or rejected != len(datagrams):
            failures.append(role)
        seen = (counters.get("datagrams_reordered"), counters.get("datagrams_duplicated"),
                counters.get("unknown_sources", 0))
        print(f"{role}: reordered, duplicated, unknown sources: {seen}")
        if seen != (1, 1, len(unknown[role])):
            failures.append(f"{role} sequence or source")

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
    left = [p for p in os.listdir("/proc") if p.isdigit() and marker.encode() in cmdline(p)]
    print(f"testbed after SIGINT: exit {status}, processes left {len(left)}")
    if status != 130 or left:
        failures.append("interrupt")
    return failures


# Case 3: what is killed, under which protocol, and the loops it cuts off. RR's recovery is
# bounded by a beacon frame, pMEF's by a poll timeout (the issue: "back within one beacon
# frame or poll timeout").
RESTART_CASES = {"restart_radio": ("radio", 2, "round_robin", [2]),
                 "restart_gateway": ("gateway", 0, "round_robin", [1, 2, 3]),
                 "restart_air": ("air", 0, "pmef", [1, 2, 3])}
RESTART_LOOPS = 3
T_S_NS = 10_000_000               # the scenario's sampling period (easy/mid/hard: 10 ms)
FRAME_NS = 20 * 10_000_000        # a beacon frame: 20 slots of 10 ms (mac/protocol_spec.hpp)
SLOT_NS = 10_000_000
POLL_TIMEOUT_NS = 12_000_000      # mac/protocol_spec.hpp's default
# Real-time slack on top of a bound: docs/testbed.md measured timer lateness up to 14 ms (max)
# with other builds running; 50 ms is three and a half times that.
SLACK_NS = 50_000_000


def bound_port(port):
    """Whether a UDP socket is bound to 127.0.0.1:port now (/proc/net/udp)."""
    with open("/proc/net/udp") as table:
        return any(line.split()[1] == f"0100007F:{port:04X}" for line in list(table)[1:])


def restart(case):
    """Case 3. Asserted, for every loop the killed process cut off (`cut`):
      - the outage is there: the controller's longest interval between two updates is at
        least the time the process was down (kill to the restarted one's socket bound,
        less 5 ms for an update already on its way);
      - the network is back within its bound: that interval less the down time is at most
        one beacon frame plus the loop's turn (N slots) for RR, one poll timeout for pMEF,
        plus the loop's own usual interval (its last update may have come that long before
        the kill: its p99 interval outside the outage) plus SLACK_NS;
      - the controller kept running: it controlled every step, and its AoI grew through the
        outage (max AoI at least the down time in sampling periods, less one);
    and that the restarted process worked (sent or forwarded frames), every process but the
    killed one exited 0, and the reports of every plant and controller are there."""
    role, loop, protocol, cut = RESTART_CASES[case]
    run_sets = ["--set", f"network.loops={RESTART_LOOPS}", "--set", f"protocol.name={protocol}",
                "--set", "run.duration_s=3", "--set", "run.evaluation_first_step=1",
                "--set", "run.evaluation_last_step=299"]
    base = free_base(2 + 3 * RESTART_LOOPS)
    epoch = time.monotonic_ns() + 800_000_000  # the same clock as std::chrono::steady_clock
    reports = os.path.join(workdir, case)
    os.makedirs(reports, exist_ok=True)
    for name in os.listdir(reports):
        os.remove(os.path.join(reports, name))

    def spawn(r, i, tag=""):
        args = [ncsmac, r, scenario, *run_sets, "--epoch-ns", str(epoch), "--base-port", str(base),
                "--report", os.path.join(reports, f"{r}{i or ''}{tag}.json")]
        return subprocess.Popen(args + (["--loop", str(i)] if i else []))

    processes = {("air", 0): spawn("air", 0), ("gateway", 0): spawn("gateway", 0)}
    for r in ("radio", "controller", "plant"):
        for i in range(1, RESTART_LOOPS + 1):
            processes[(r, i)] = spawn(r, i)
    time.sleep(max(0.0, (epoch + 1_200_000_000 - time.monotonic_ns()) * 1e-9))
    killed = processes[(role, loop)]
    killed.kill()  # SIGKILL
    killed_at = time.monotonic_ns()
    killed.wait()
    time.sleep(0.3)
    port = base + (0 if role == "air" else 1 if role == "gateway" else 1 + loop)
    restarted = spawn(role, loop, "-restarted")
    while not bound_port(port) and restarted.poll() is None:
        time.sleep(0.002)
    up_at = time.monotonic_ns()
    down_ns = up_at - killed_at
    failures = []
    for (r, i), process in processes.items():
        if r in ("plant", "controller"):
            try:
                process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                failures.append(f"{r} {i} did not end")
    statuses = {}
    for key, process in list(processes.items()) + [(("restarted", 0), restarted)]:
        if process is not killed and process.poll() is None:
            process.send_signal(signal.SIGTERM)
        try:
            statuses[key] = process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()
            statuses[key] = "hung"
    print(f"{case}: {role} {loop or ''} killed 1.2 s into the run, its socket bound again "
          f"{down_ns / 1e6:.1f} ms later")
    for key, status in statuses.items():
        if key != (role, loop) and status != 0:
            failures.append(f"{key[0]} {key[1] or ''} exited {status}")

    def load(name):
        path = os.path.join(reports, name)
        return json.load(open(path)) if os.path.exists(path) else None

    again = load(f"{role}{loop or ''}-restarted.json")
    worked = again and {"radio": "mac_data_frames_sent", "gateway": "updates_forwarded",
                        "air": "frames_heard"}[role]
    if not again or again["counters"].get(worked, 0) == 0:
        failures.append(f"the restarted {role} did nothing")
    else:
        print(f"{case}: the restarted {role}: {worked} {again['counters'][worked]}")
    bound_ns = (FRAME_NS + RESTART_LOOPS * SLOT_NS) if protocol == "round_robin" else POLL_TIMEOUT_NS
    for i in range(1, RESTART_LOOPS + 1):
        controller = load(f"controller{i}.json")
        if controller is None or load(f"plant{i}.json") is None:
            failures.append(f"loop {i}: a report is missing")
            continue
        intervals = sorted(controller["timings"]["update_interval"])
        steps = controller["counters"]["steps_controlled"]
        if steps != 300:
            failures.append(f"controller {i} controlled {steps} of 300 steps")
        if i not in cut or not intervals:
            continue
        gap = intervals[-1]
        usual = intervals[min(len(intervals) - 2, int(0.99 * (len(intervals) - 1)))]
        back_ns = gap - down_ns
        max_aoi = controller["kpis"]["max_aoi"]
        print(f"loop {i}: longest update interval {gap / 1e6:.1f} ms, back {back_ns / 1e6:.1f} ms "
              f"after the restart (bound {bound_ns / 1e6:.0f} + usual {usual / 1e6:.1f} + slack "
              f"{SLACK_NS / 1e6:.0f} ms), max AoI {max_aoi}")
        if gap < down_ns - 5_000_000:
            failures.append(f"loop {i}: no outage seen")
        if back_ns > bound_ns + usual + SLACK_NS:
            failures.append(f"loop {i}: back after {back_ns / 1e6:.1f} ms")
        if max_aoi < down_ns // T_S_NS - 1:
            failures.append(f"loop {i}: max AoI {max_aoi} did not grow through the outage")
    return failures


failures = bad_datagrams() if case == "bad_datagrams" else restart(case)
if failures:
    print("FAILED:", ", ".join(failures))
    sys.exit(1)
print("every process rejected bad datagrams and stopped cleanly" if case == "bad_datagrams"
      else f"{case}: the network came back and the controllers ran through the outage")
