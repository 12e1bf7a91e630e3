#!/usr/bin/env python3
"""A gateway_mac block and N = 4 node_mac blocks over an ideal message "channel" (the
gateway's phy_out to every node's phy_in, every node's phy_out to the gateway's phy_in),
with a Python stand-in for the plants posting app-protocol samples every T_s: updates reach
the controllers' side (app_out) for every loop.

Message ports are asynchronous and real time is not reproducible, so the assertions have
margins (stated at each), against what the protocol would give on an ideal channel.
"""

import os
import sys
import threading
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import pmt  # noqa: E402
from gnuradio import blocks, gr  # noqa: E402
from gnuradio import ncsmac  # noqa: E402

import qa_support as qa  # noqa: E402

N = 4
T_S_NS = 10_000_000
RUN_S = 2.0


def run_network(protocol):
    epoch = time.monotonic_ns() + 200_000_000  # 0.2 s to start every block
    tb = gr.top_block()
    gateway = ncsmac.gateway_mac(protocol, "", N, ["easy"], epoch_steady_ns=epoch)
    nodes = [ncsmac.node_mac(protocol, "", N, i, epoch_steady_ns=epoch) for i in range(1, N + 1)]
    app = blocks.message_debug()
    tb.msg_connect((gateway, "app_out"), (app, "store"))
    for node in nodes:
        tb.msg_connect((gateway, "phy_out"), (node, "phy_in"))
        tb.msg_connect((node, "phy_out"), (gateway, "phy_in"))
    tb.start()

    # The plants: loop i samples step t at epoch + t·T_s + 1 ms.
    steps = int(RUN_S * 1e9 / T_S_NS)
    def plants():
        for t in range(steps):
            wait_ns = epoch + t * T_S_NS + 1_000_000 - time.monotonic_ns()
            if wait_ns > 0:
                time.sleep(wait_ns / 1e9)
            for i, node in enumerate(nodes, start=1):
                node.to_basic_block()._post(
                    pmt.intern("app_in"), qa.pdu(qa.app_message(qa.SAMPLE, i, t, t, [t, -t])))
    thread = threading.Thread(target=plants)
    thread.start()
    thread.join()
    tb.stop()
    tb.wait()
    updates = [qa.parse_app_message(qa.pdu_data(app.get_message(k)))
               for k in range(app.num_messages())]
    return updates, qa.stats(gateway), [qa.stats(node) for node in nodes]


class MacLoopTest(unittest.TestCase):
    def check_updates(self, updates, node_stats):
        for loop in range(1, N + 1):
            mine = [u for u in updates if u["loop"] == loop]
            self.assertEqual([u["sequence"] for u in mine], list(range(len(mine))))
            # LCFS and an ideal channel: no update older than the one before (a node polled
            # twice within T_s answers twice with its one freshest sample).
            steps = [u["step"] for u in mine]
            self.assertEqual(steps, sorted(steps), loop)
            for u in mine:
                self.assertEqual(u["values"], (float(u["step"]), float(-u["step"])))
        for s in node_stats:
            self.assertEqual(s["app_rejected"] + s["phy_rejected"] + s["not_pdus"], 0)
        return [sum(1 for u in updates if u["loop"] == loop) for loop in range(1, N + 1)]

    def test_round_robin_delivers_the_loops_slots(self):
        updates, gateway, nodes = run_network("round_robin")
        per_loop = self.check_updates(updates, nodes)
        # 2 s = 10 frames of 20 slots; RR gives each loop 5 slots a frame: at most 50 updates,
        # fewer only for slots a message-port delay pushes past the run's end or before a
        # loop's first sample. Margin: 80 % (40), far above what a lost beacon would leave.
        for count in per_loop:
            self.assertLessEqual(count, 50, per_loop)
            self.assertGreaterEqual(count, 40, per_loop)
        self.assertGreaterEqual(gateway["mac_beacons_sent"], 10)
        self.assertEqual(gateway["mac_frames_rejected"], 0)

    def test_pmef_polls_every_loop(self):
        updates, gateway, nodes = run_network("pmef")
        per_loop = self.check_updates(updates, nodes)
        # A poll exchange here takes two message-port hops (tens of µs to a few ms on a loaded
        # machine), so 2 s allow thousands; require only that every loop is polled and answered
        # often (≥ 100 each: one per 20 ms) and that nearly every poll is answered in time.
        for count in per_loop:
            self.assertGreaterEqual(count, 100, per_loop)
        self.assertGreaterEqual(gateway["mac_poll_round_trips"],
                                0.95 * gateway["mac_polls_sent"] - 1, gateway)


if __name__ == "__main__":
    unittest.main()
