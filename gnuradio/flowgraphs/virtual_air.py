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
"""

import os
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
                                          realtime=True, chunk_s=chunk_s)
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


def main():
    parser = mac_arguments("N nodes and a gateway over the channel mixer")
    parser.add_argument("--loop-class", action="append", default=None)
    parser.add_argument("--sample-rate-hz", type=float, default=500e3)
    parser.add_argument("--samples-per-symbol", type=int, default=2)
    parser.add_argument("--udp-base-port", type=int, default=0)
    parser.add_argument("--stats-period-s", type=float, default=1.0)
    args = parser.parse_args()
    tb = virtual_air(args.protocol, args.options, args.loops, args.loop_class or ["easy"],
                     epoch_steady_ns=epoch(args), sample_rate_hz=args.sample_rate_hz,
                     samples_per_symbol=args.samples_per_symbol,
                     udp_base_port=args.udp_base_port, stats_period_s=args.stats_period_s)
    run(tb, args.duration_s)


if __name__ == "__main__":
    main()
