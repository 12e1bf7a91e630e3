#!/usr/bin/env python3
"""virtual_air: N nodes and the gateway on one machine over the sample-level channel mixer,
headless (docs/radios.md, "Flowgraphs").

    node_mac i ─phy_out→ phy_tx i ─bursts→ ┐                ┌→ phy_rx i → node_mac i phy_in
    gateway_mac ─phy_out→ phy_tx 0 ─bursts→ channel_mixer ──┤
                                                            └→ phy_rx 0 → gateway_mac phy_in

The PHY runs at 500 kS/s and 2 samples per symbol by default: 250 kbit/s, the simulator's
bit rate, so that a data frame (2.5 ms) fits a 10 ms slot as in the paper, at the lowest
sample rate that gives it (CPU per receiver grows with the rate: bench/radio_nodes.py).

The plants and controllers attach by UDP as in the testbed (docs/testbed.md): loop i's node
takes the plant's `sample` datagrams on udp_base_port + 1 + i (a socket_pdu UDP server) and the
gateway sends loop i's `update` datagrams to udp_base_port + 1 + 2N + i; with udp_base_port 0
nothing is bound and a script posts samples with post_sample() and reads app_out itself.

    PYTHONPATH=build/release/gnuradio/python GR_CONF_LOG_LOG_LEVEL=info /usr/bin/python3 \\
        gnuradio/flowgraphs/virtual_air.py --protocol round_robin --loops 4 --udp-base-port 47000

`ncsmac testbed FILE.toml --radio gnuradio` starts this flowgraph in place of the testbed's
air, gateway and radio processes, with --report FILE: at the end (its duration, SIGINT or
SIGTERM) it writes the testbed reports of an "air" and a "gateway" process (testbed_reports()),
so that the orchestrator stores the repetition as it stores one over its own virtual air.
"""

import json
import os
import signal
import sys

import numpy as np
import pmt
from gnuradio import blocks, gr, network, pdu
from gnuradio import ncsmac

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from flowgraph_cli import epoch, mac_arguments, run  # noqa: E402


class virtual_air(gr.top_block):
    def __init__(self, protocol="round_robin", options="", loop_count=4, loop_classes=("easy",),
                 sample_period_ms=10.0, seed=1, repetition=0, epoch_steady_ns=0,
                 sample_rate_hz=500e3, samples_per_symbol=2, uplink_gain_db=None,
                 noise_amplitude=0.05, udp_base_port=0, udp_address="127.0.0.1",
                 stats_period_s=0.0, chunk_s=0.002):
        gr.top_block.__init__(self, "ncsmac_virtual_air", catch_exceptions=True)
        n = loop_count
        self.gateway = ncsmac.gateway_mac(protocol, options, n, list(loop_classes),
                                          sample_period_ms, seed, repetition, epoch_steady_ns,
                                          stats_period_s)
        self.nodes = [ncsmac.node_mac(protocol, options, n, i, sample_period_ms, seed,
                                      repetition, epoch_steady_ns, stats_period_s)
                      for i in range(1, n + 1)]
        # Received powers: every link at 0 dB unless uplink_gain_db gives node i → gateway
        # (the lab's nodes at different distances from the gateway).
        gains = np.zeros((n + 1, n + 1))
        if uplink_gain_db is not None:
            gains[1:, 0] = uplink_gain_db
        self.mixer = ncsmac.channel_mixer(n + 1, gain_db=gains, noise_amplitude=noise_amplitude,
                                          seed=seed, sample_rate_hz=sample_rate_hz,
                                          realtime=True, chunk_s=chunk_s,
                                          flush_samples=ncsmac.phy_format.flush_samples(
                                              samples_per_symbol))
        self.tx = [ncsmac.phy_tx(sample_rate_hz, samples_per_symbol) for _ in range(n + 1)]
        self.rx = [ncsmac.phy_rx(sample_rate_hz, samples_per_symbol) for _ in range(n + 1)]
        macs = [self.gateway] + self.nodes
        for radio, mac in enumerate(macs):
            self.msg_connect(mac, "phy_out", self.tx[radio], "pdus")
            self.msg_connect(self.tx[radio], "bursts", self.mixer, "bursts")
            self.connect((self.mixer, radio), self.rx[radio])
            self.msg_connect(self.rx[radio], "pdus", mac, "phy_in")
        self.app_out = blocks.message_debug()
        self.msg_connect(self.gateway, "app_out", self.app_out, "store")
        self.udp = []
        if udp_base_port:
            for i, node in enumerate(self.nodes, start=1):
                plant = network.socket_pdu("UDP_SERVER", udp_address,
                                           str(udp_base_port + 1 + i), 10000, False)
                self.msg_connect(plant, "pdus", node, "app_in")
                self.udp.append(plant)
            for i in range(1, n + 1):
                only_i = pdu.pdu_filter(pmt.intern("loop"), pmt.from_long(i), False)
                controller = network.socket_pdu("UDP_CLIENT", udp_address,
                                                str(udp_base_port + 1 + 2 * n + i), 10000, False)
                self.msg_connect(self.gateway, "app_out", only_i, "pdus")
                self.msg_connect(only_i, "pdus", controller, "pdus")
                self.udp += [only_i, controller]

    def post_sample(self, loop, datagram):
        """Hands loop's node one app-protocol datagram as if its plant had sent it."""
        self.nodes[loop - 1].to_basic_block()._post(
            pmt.intern("app_in"),
            pmt.cons(pmt.make_dict(), pmt.init_u8vector(len(datagram), list(datagram))))

    def updates(self):
        """The update datagrams the gateway delivered so far (bytes)."""
        return [bytes(pmt.u8vector_elements(pmt.cdr(self.app_out.get_message(k))))
                for k in range(self.app_out.num_messages())]


def testbed_reports(tb):
    """The run as the testbed's processes report it (docs/testbed.md; the orchestrator reads
    them as it reads its own air's and gateway's): the "air" counts each loop's data frames
    as the testbed's air does at the gateway — transmissions (the node's data frames sent),
    deliveries (decoded at the gateway and delivered: one update each) and collisions (sent
    but not decoded: in this channel overlaps, as the noise alone decodes every frame) — and
    the signal path's own counters; the "gateway" its poll counters. The blocks keep timer
    lateness as a summary, not samples, so it goes into counters (µs), not timings."""
    n = len(tb.nodes)
    gateway = pmt.to_python(tb.gateway.stats())
    delivered = [0] * (n + 1)
    for k in range(tb.app_out.num_messages()):
        loop = pmt.to_python(pmt.car(tb.app_out.get_message(k))).get("loop", 0)
        if 1 <= loop <= n:
            delivered[loop] += 1
    air = {"transmissions": 0}
    for i, node in enumerate(tb.nodes, start=1):
        stats = pmt.to_python(node.stats())
        sent = int(stats["mac_data_frames_sent"])
        air["loop%d.transmissions" % i] = sent
        air["loop%d.deliveries" % i] = delivered[i]
        air["loop%d.collisions" % i] = max(0, sent - delivered[i])
        air["transmissions"] += int(stats["phy_sent"])
        air["node_timer_lateness_max_us"] = max(air.get("node_timer_lateness_max_us", 0),
                                                int(stats["timer_lateness_max_us"]))
    air["transmissions"] += int(gateway["phy_sent"])
    counts = tb.mixer.counts()
    air["mixer_bursts"] = counts["bursts"]
    air["mixer_max_lag_us"] = int(1e6 * counts["max_lag_s"])
    air["gateway_headers_found"] = tb.rx[0].headers_found()
    air["gateway_crc_failed"] = tb.rx[0].crc_failed()
    air["nodes_crc_failed"] = sum(rx.crc_failed() for rx in tb.rx[1:])
    round_trips = int(gateway["mac_poll_round_trips"])
    gateway_counters = {
        "poll_round_trips": round_trips,
        "poll_timeouts": int(gateway["mac_poll_timeouts"]),
        "late_poll_answers": int(gateway["mac_late_poll_answers"]),
        "poll_round_trip_total_ns": int(round(gateway["mac_mean_poll_round_trip_us"] * 1e3 *
                                              round_trips)),
        "poll_round_trip_max_ns": int(round(gateway["mac_poll_round_trip_max_us"] * 1e3)),
        "timer_lateness_p50_us": int(gateway["timer_lateness_p50_us"]),
        "timer_lateness_p99_us": int(gateway["timer_lateness_p99_us"]),
        "timer_lateness_max_us": int(gateway["timer_lateness_max_us"]),
        "updates_delivered": sum(delivered),
    }
    return [{"role": "air", "loop": 0, "timings": {}, "counters": air},
            {"role": "gateway", "loop": 0, "timings": {}, "counters": gateway_counters}]


def write_reports(tb, path):
    """testbed_reports() as a JSON array, written beside and renamed: never half a file."""
    with open(path + ".part", "w") as out:
        json.dump(testbed_reports(tb), out)
    os.replace(path + ".part", path)


def main():
    parser = mac_arguments("N nodes and a gateway over the channel mixer")
    parser.add_argument("--loop-class", action="append", default=None,
                        help="a built-in loop class per loop, or one for all (default easy)")
    parser.add_argument("--sample-period-ms", type=float, default=10.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--repetition", type=int, default=0)
    parser.add_argument("--sample-rate-hz", type=float, default=500e3)
    parser.add_argument("--samples-per-symbol", type=int, default=2)
    parser.add_argument("--udp-base-port", type=int, default=0)
    parser.add_argument("--udp-address", default="127.0.0.1")
    parser.add_argument("--stats-period-s", type=float, default=1.0)
    parser.add_argument("--report", default="",
                        help="write the testbed's air and gateway reports (JSON) here at the end")
    args = parser.parse_args()
    try:
        tb = virtual_air(args.protocol, args.options, args.loops, args.loop_class or ["easy"],
                         sample_period_ms=args.sample_period_ms, seed=args.seed,
                         repetition=args.repetition, epoch_steady_ns=epoch(args),
                         sample_rate_hz=args.sample_rate_hz,
                         samples_per_symbol=args.samples_per_symbol,
                         udp_base_port=args.udp_base_port, udp_address=args.udp_address,
                         stats_period_s=args.stats_period_s)
    except ValueError as error:
        sys.exit("virtual_air: %s" % error)
    # SIGTERM (the orchestrator's stop) ends the run as Ctrl-C does, so the report is written.
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    run(tb, args.duration_s)
    if args.report:
        write_reports(tb, args.report)


if __name__ == "__main__":
    main()
