#!/usr/bin/env python3
"""A scalar controller in Python that takes the C++ controller's place in the testbed
(docs/testbed.md): at each sampling instant t·T_s (aligned phases) it estimates
x̂[t] = a^Δ x[ν] + Σ_{q=1..Δ} a^(q-1) b u[t-q] from the freshest update with ν < t (paper eq.
estimator; x[0] = 0 known), sends u[t] = -gain·x̂[t] to the plant, and reports the mean AoI
over steps first..last. Standard library only.

  controller.py --epoch-ns E --base-port B --loops N --loop I --a 1 --b 1 --gain 0.99 \
                --sample-period-ms 10 --steps 300 --first 51 --last 280 [--time-scale S]
"""
import argparse
import json
import select
import socket
import time

from ncsmac_app import INPUT, TRUTH, UPDATE, ScenarioClock, pack, ports, unpack

p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
for name, kind in (("epoch-ns", int), ("base-port", int), ("loops", int), ("loop", int),
                   ("a", float), ("b", float), ("gain", float), ("sample-period-ms", float),
                   ("steps", int), ("first", int), ("last", int)):
    p.add_argument(f"--{name}", type=kind, required=True)
p.add_argument("--time-scale", type=float, default=1.0)
args = p.parse_args()

clock = ScenarioClock(args.epoch_ns, args.time_scale)
where = ports(args.base_port, args.loops, args.loop)
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sock.bind(("127.0.0.1", where["controller"]))
period_ns = int(args.sample_period_ms * 1e6)
freshest = (0, 0.0)  # (ν, x[ν])
held = []            # updates with ν ≥ the next step to control
inputs = {}          # u[t] sent
ages = []
counts = {"updates": 0, "datagrams_rejected": 0}


def receive_until(scenario_ns):
    global freshest
    while True:
        wait = (args.epoch_ns + scenario_ns / args.time_scale - time.monotonic_ns()) / 1e9
        ready, _, _ = select.select([sock], [], [], max(wait, 0))
        if not ready:
            return
        message = unpack(sock.recv(65536))
        if message is None or message[1] != args.loop or message[0] not in (UPDATE, TRUTH):
            counts["datagrams_rejected"] += 1
            continue
        if message[0] == UPDATE:
            counts["updates"] += 1
            held.append((message[3], message[5][0]))


for t in range(args.steps):
    receive_until(t * period_ns)
    for nu, state in [h for h in held if h[0] < t]:
        if nu > freshest[0]:
            freshest = (nu, state)
    held[:] = [h for h in held if h[0] >= t]
    nu, estimate = freshest
    for s in range(nu, t):
        estimate = args.a * estimate + args.b * inputs.get(s, 0.0)
    u = -args.gain * estimate
    inputs[t] = u
    sock.sendto(pack(INPUT, args.loop, t, t, clock.now(), [u]), ("127.0.0.1", where["plant"]))
    if args.first <= t <= args.last:
        ages.append(t - nu)
print(json.dumps({"role": "controller.py", "loop": args.loop, "counters": counts,
                  "mean_aoi": sum(ages) / len(ages) if ages else None}))
