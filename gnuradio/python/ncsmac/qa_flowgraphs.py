#!/usr/bin/env python3
"""The flowgraphs of gnuradio/flowgraphs: usrp_node and usrp_gateway build, load gr-uhd and
run dry (the USRP replaced by a null sink and a throttled null source): the node takes its
plant's datagrams on its UDP port, the gateway sends its beacons. virtual_air runs N = 4
loops under round robin for 2.5 s over the channel mixer with the plants and controllers on
UDP as the testbed attaches them: every loop's updates reach its controller, in order.

Real time on a shared machine: the assertions have margins (stated at each).
"""

import os
import socket
import sys
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "flowgraphs"))

import qa_support as qa  # noqa: E402
from usrp_gateway import usrp_gateway  # noqa: E402
from usrp_node import usrp_node  # noqa: E402
from virtual_air import virtual_air  # noqa: E402

N = 4


def free_port_run(count):
    """A first port of `count` consecutive free UDP ports on 127.0.0.1."""
    for _ in range(50):
        probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        probe.bind(("127.0.0.1", 0))
        first = probe.getsockname()[1]
        probe.close()
        sockets = []
        try:
            for port in range(first, first + count):
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                sockets.append(s)
                s.bind(("127.0.0.1", port))
            return first
        except OSError:
            continue
        finally:
            for s in sockets:
                s.close()
    raise RuntimeError("no run of %d free UDP ports" % count)


class FlowgraphTest(unittest.TestCase):
    def test_gr_uhd_loads(self):
        from gnuradio import uhd
        self.assertTrue(hasattr(uhd, "usrp_sink") and hasattr(uhd, "usrp_source"))

    def test_usrp_node_dry_run_takes_its_plant_on_udp(self):
        port = free_port_run(1)
        tb = usrp_node("round_robin", "", N, 2, app_port=port, dry_run=True)
        tb.start()
        plant = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        for t in range(5):
            plant.sendto(qa.app_message(qa.SAMPLE, 2, t, t, [1.0]), ("127.0.0.1", port))
        ok = qa.wait_until(lambda: qa.stats(tb.mac)["app_received"] == 5, 5)
        tb.stop()
        tb.wait()
        plant.close()
        self.assertTrue(ok, qa.stats(tb.mac))
        self.assertEqual(qa.stats(tb.mac)["app_rejected"], 0)

    def test_usrp_gateway_dry_run_sends_beacons(self):
        tb = usrp_gateway("round_robin", "", N, ["easy"], controller_base_port=free_port_run(N + 1),
                          dry_run=True)
        tb.start()
        # RR: a beacon at each frame's start, 20 slots of 10 ms: 3 within 0.5 s (margin: ≥ 2).
        time.sleep(0.5)
        tb.stop()
        tb.wait()
        self.assertGreaterEqual(qa.stats(tb.mac)["mac_beacons_sent"], 2)

    def test_virtual_air_delivers_every_loop_to_its_controller(self):
        base = free_port_run(2 + 3 * N)
        controllers = []
        for i in range(1, N + 1):
            s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            s.bind(("127.0.0.1", base + 1 + 2 * N + i))
            s.settimeout(0.01)
            controllers.append(s)
        plant = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        epoch = time.monotonic_ns() + 300_000_000
        tb = virtual_air("round_robin", "", N, ["easy"], epoch_steady_ns=epoch,
                         udp_base_port=base)
        tb.start()
        steps = 250  # 2.5 s of 10 ms sampling periods
        for t in range(steps):
            wait_ns = epoch + t * 10_000_000 + 1_000_000 - time.monotonic_ns()
            if wait_ns > 0:
                time.sleep(wait_ns / 1e9)
            for i in range(1, N + 1):
                plant.sendto(qa.app_message(qa.SAMPLE, i, t, t, [t, -t]),
                             ("127.0.0.1", base + 1 + i))
        time.sleep(0.1)
        tb.stop()
        tb.wait()
        plant.close()
        per_loop = []
        for i, s in enumerate(controllers, start=1):
            updates = []
            while True:
                try:
                    updates.append(qa.parse_app_message(s.recv(65536)))
                except socket.timeout:
                    break
            s.close()
            self.assertTrue(all(u["loop"] == i for u in updates))
            self.assertEqual([u["sequence"] for u in updates], list(range(len(updates))))
            for u in updates:
                self.assertEqual(u["values"], (float(u["step"]), float(-u["step"])))
            per_loop.append(len(updates))
        # 2.2 s after the epoch: 11 frames of 20 slots, 5 slots per loop each, at most 55
        # updates a loop on a perfect channel. Measured at load average 16–23 (other
        # engineers' builds): 20..54 a loop, the losses collisions of nodes whose beacons the
        # loaded scheduler delivered late (the gateway counts CRC failures). Margin: ≥ 3 a loop.
        self.assertTrue(all(count >= 3 for count in per_loop), per_loop)
        print("updates per loop", per_loop, file=sys.stderr)


if __name__ == "__main__":
    unittest.main()
