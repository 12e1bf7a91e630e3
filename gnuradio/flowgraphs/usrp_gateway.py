#!/usr/bin/env python3
"""usrp_gateway: the gateway MAC on a USRP B200mini (docs/radios.md, "On hardware").

    gateway_mac ─phy_out→ phy_tx ─(tx_sob/tx_eob)→ USRP TX @ downlink
    gateway_mac ←phy_in── phy_rx ←──────────────── USRP RX @ uplink
    gateway_mac ─app_out→ pdu_filter(loop = i) → socket_pdu → controller i at controller_base_port + i

--dry-run replaces the USRP with a null sink and a throttled null source.

    PYTHONPATH=build/release/gnuradio/python GR_CONF_LOG_LOG_LEVEL=info /usr/bin/python3 \\
        gnuradio/flowgraphs/usrp_gateway.py --loops 4 --serial 31YYYYY --controller-base-port 47009
"""

import os
import sys

import pmt
from gnuradio import gr, network, pdu
from gnuradio import ncsmac

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from usrp_front_end import connect_front_end, front_end  # noqa: E402
from flowgraph_cli import epoch, mac_arguments, radio_arguments, run  # noqa: E402


class usrp_gateway(gr.top_block):
    def __init__(self, protocol="round_robin", options="", loop_count=4, loop_classes=("easy",),
                 uplink_freq_hz=2.47e9, downlink_freq_hz=2.48e9, tx_gain_db=60.0,
                 rx_gain_db=40.0, serial="", sample_rate_hz=1e6, samples_per_symbol=4,
                 controller_address="127.0.0.1", controller_base_port=0,
                 sample_period_ms=10.0, seed=1, repetition=0, epoch_steady_ns=0,
                 stats_period_s=0.0, dry_run=False):
        gr.top_block.__init__(self, "ncsmac_usrp_gateway", catch_exceptions=True)
        self.mac = ncsmac.gateway_mac(protocol, options, loop_count, list(loop_classes),
                                      sample_period_ms, seed, repetition, epoch_steady_ns,
                                      stats_period_s)
        self.tx = ncsmac.phy_tx(sample_rate_hz, samples_per_symbol, stream_output=True)
        self.rx = ncsmac.phy_rx(sample_rate_hz, samples_per_symbol)
        self.front = front_end(serial, sample_rate_hz, downlink_freq_hz, uplink_freq_hz,
                               tx_gain_db, rx_gain_db, dry_run)
        connect_front_end(self, self.tx, self.rx, self.front)
        self.msg_connect(self.mac, "phy_out", self.tx, "pdus")
        self.msg_connect(self.rx, "pdus", self.mac, "phy_in")
        self.controllers = []
        if controller_base_port:
            for i in range(1, loop_count + 1):
                only_i = pdu.pdu_filter(pmt.intern("loop"), pmt.from_long(i), False)
                controller = network.socket_pdu("UDP_CLIENT", controller_address,
                                                str(controller_base_port + i), 10000, False)
                self.msg_connect(self.mac, "app_out", only_i, "pdus")
                self.msg_connect(only_i, "pdus", controller, "pdus")
                self.controllers += [only_i, controller]


def main():
    parser = radio_arguments(mac_arguments("the gateway MAC on a USRP"))
    parser.add_argument("--loop-class", action="append", default=None)
    parser.add_argument("--controller-base-port", type=int, default=0,
                        help="loop i's updates go to this + i")
    args = parser.parse_args()
    tb = usrp_gateway(args.protocol, args.options, args.loops, args.loop_class or ["easy"],
                      args.uplink_freq_hz, args.downlink_freq_hz, args.tx_gain_db,
                      args.rx_gain_db, args.serial, args.sample_rate_hz,
                      controller_base_port=args.controller_base_port,
                      epoch_steady_ns=epoch(args), stats_period_s=1.0, dry_run=args.dry_run)
    run(tb, args.duration_s)


if __name__ == "__main__":
    main()
