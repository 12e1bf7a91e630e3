"""The testbed's application protocol, version 1 (docs/app-protocol.md), in the standard library:
pack and unpack one datagram, and the sampling instants of a loop.

A message is (type, loop, sequence, step, sent_ns, values); types: 1 sample (plant -> radio),
2 truth (plant -> controller), 3 update (gateway -> controller), 4 input (controller -> plant).
"""
import struct
import time

SAMPLE, TRUTH, UPDATE, INPUT = 1, 2, 3, 4
_HEADER = struct.Struct("<4sBBHIqqH")  # magic, version, type, loop, sequence, step, sent_ns, count


def pack(kind, loop, sequence, step, sent_ns, values):
    return _HEADER.pack(b"NCAP", 1, kind, loop, sequence, step, sent_ns, len(values)) + struct.pack(
        f"<{len(values)}d", *values)


def unpack(datagram):
    """The message in `datagram`, or None when it is not exactly one message of version 1."""
    if len(datagram) < _HEADER.size:
        return None
    magic, version, kind, loop, sequence, step, sent_ns, count = _HEADER.unpack_from(datagram)
    if magic != b"NCAP" or version != 1 or kind not in (1, 2, 3, 4) or loop in (0, 0xFFFF):
        return None
    if not 1 <= count <= 16 or len(datagram) != _HEADER.size + 8 * count:
        return None
    values = list(struct.unpack_from(f"<{count}d", datagram, _HEADER.size))
    return kind, loop, sequence, step, sent_ns, values


class ScenarioClock:
    """Scenario time: ns since the orchestrator's epoch (a CLOCK_MONOTONIC reading, which is
    what time.monotonic_ns() reads on Linux), time_scale times faster than real time."""

    def __init__(self, epoch_ns, time_scale=1.0):
        self.epoch_ns, self.scale = epoch_ns, time_scale

    def now(self):
        return int((time.monotonic_ns() - self.epoch_ns) * self.scale)

    def sleep_until(self, scenario_ns):
        real = self.epoch_ns + scenario_ns / self.scale
        delay = (real - time.monotonic_ns()) / 1e9
        if delay > 0:
            time.sleep(delay)


def ports(base, loops, loop):
    """The port layout of include/ncsmac/testbed/port_layout.hpp."""
    return {"air": base, "gateway": base + 1, "radio": base + 1 + loop,
            "plant": base + 1 + loops + loop, "controller": base + 1 + 2 * loops + loop}
