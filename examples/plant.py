#!/usr/bin/env python3
"""A scalar plant in Python that takes the C++ plant's place in the testbed (docs/testbed.md):
x[t+1] = a x[t] + b u[t] + w[t], w ~ N(0, sigma), x[0] = 0. At each sampling instant t·T_s
(aligned phases: run the scenario with timing.phases = "aligned") it applies the input u[t-1]
the controller sent (the last applied one when it did not come: the C++ plant's rule), sends
the sample (t, x[t]) to its radio and the truth to its controller. Standard library only.

  plant.py --epoch-ns E --base-port B --loops N --loop I --a 1 --b 1 --sigma 1 \
           --sample-period-ms 10 --steps 300 [--time-scale S] [--seed 1]
"""
import argparse
import json
import random
import select
import socket
import time

from ncsmac_app import INPUT, SAMPLE, TRUTH, ScenarioClock, pack, ports, unpack

p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
for name, kind in (("epoch-ns", int), ("base-port", int), ("loops", int), ("loop", int),
                   ("a", float), ("b", float), ("sigma", float), ("sample-period-ms", float),
                   ("steps", int)):
    p.add_argument(f"--{name}", type=kind, required=True)
p.add_argument("--time-scale", type=float, default=1.0)
p.add_argument("--seed", type=int, default=1)
args = p.parse_args()

clock = ScenarioClock(args.epoch_ns, args.time_scale)
where = ports(args.base_port, args.loops, args.loop)
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sock.bind(("127.0.0.1", where["plant"]))
noise = random.Random(args.seed * 1000 + args.loop)
period_ns = int(args.sample_period_ms * 1e6)
x, applied, inputs = 0.0, 0.0, {}
counts = {"inputs_applied": 0, "inputs_missed": 0, "datagrams_rejected": 0}
for t in range(args.steps):
    instant = t * period_ns
    # Read inputs until the instant.
    while True:
        wait = (args.epoch_ns + instant / args.time_scale - time.monotonic_ns()) / 1e9
        ready, _, _ = select.select([sock], [], [], max(wait, 0))
        if not ready:
            break
        message = unpack(sock.recv(65536))
        if message is None or message[0] != INPUT or message[1] != args.loop or len(message[5]) != 1:
            counts["datagrams_rejected"] += 1
            continue
        inputs[message[3]] = message[5][0]
    if t > 0:
        if t - 1 in inputs:
            applied = inputs.pop(t - 1)
            counts["inputs_applied"] += 1
        else:
            counts["inputs_missed"] += 1
        x = args.a * x + args.b * applied + noise.gauss(0.0, args.sigma ** 0.5)
    now = clock.now()
    sock.sendto(pack(SAMPLE, args.loop, t, t, now, [x]), ("127.0.0.1", where["radio"]))
    sock.sendto(pack(TRUTH, args.loop, t, t, now, [x]), ("127.0.0.1", where["controller"]))
print(json.dumps({"role": "plant.py", "loop": args.loop, "counters": counts}))
