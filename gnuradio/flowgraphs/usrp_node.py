#!/usr/bin/env python3
"""usrp_node: loop i's node MAC on a USRP B200mini (docs/radios.md, "On hardware").

    plant ─UDP→ socket_pdu ─→ node_mac ─phy_out→ phy_tx ─(tx_sob/tx_eob)→ USRP TX @ uplink
                              node_mac ←phy_in─ phy_rx ←─────────────────  USRP RX @ downlink

The plant sends its `sample` datagrams (docs/app-protocol.md) to app_port. The node sends on
the uplink frequency and listens on the downlink (the paper's lab: 2.47 and 2.48 GHz).
--dry-run replaces the USRP with a null sink and a throttled null source.

    PYTHONPATH=build/release/gnuradio/python GR_CONF_LOG_LOG_LEVEL=info /usr/bin/python3 \\
        gnuradio/flowgraphs/usrp_node.py --loop 1 --loops 4 --serial 31XXXXX --app-port 47002
"""

import os
import sys

from gnuradio import gr, network
from gnuradio import ncsmac

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from flowgraph_cli import epoch, mac_arguments, radio_arguments, run  # noqa: E402
from usrp_front_end import connect_front_end, front_end  # noqa: E402


class usrp_node(gr.top_block):
    def __init__(self, protocol="round_robin", options="", loop_count=4, loop=1,
                 uplink_freq_hz=2.47e9, downlink_freq_hz=2.48e9, tx_gain_db=60.0,
                 rx_gain_db=40.0, serial="", sample_rate_hz=1e6, samples_per_symbol=4,
                 app_address="127.0.0.1", app_port=0, sample_period_ms=10.0, seed=1,
                 repetition=0, epoch_steady_ns=0, stats_period_s=0.0, dry_run=False):
        gr.top_block.__init__(self, "ncsmac_usrp_node", catch_exceptions=True)
        self.mac = ncsmac.node_mac(protocol, options, loop_count, loop, sample_period_ms, seed,
                                   repetition, epoch_steady_ns, stats_period_s)
        self.tx = ncsmac.phy_tx(sample_rate_hz, samples_per_symbol, stream_output=True)
        self.rx = ncsmac.phy_rx(sample_rate_hz, samples_per_symbol)
        self.front = front_end(serial, sample_rate_hz, uplink_freq_hz, downlink_freq_hz,
                               tx_gain_db, rx_gain_db, dry_run)
        connect_front_end(self, self.tx, self.rx, self.front)
        self.msg_connect(self.mac, "phy_out", self.tx, "pdus")
        self.msg_connect(self.rx, "pdus", self.mac, "phy_in")
        if app_port:
            self.plant = network.socket_pdu("UDP_SERVER", app_address, str(app_port), 10000,
                                            False)
            self.msg_connect(self.plant, "pdus", self.mac, "app_in")


def main():
    parser = radio_arguments(mac_arguments("loop i's node MAC on a USRP"))
    parser.add_argument("--loop", type=int, default=1)
    parser.add_argument("--app-port", type=int, default=0, help="the plant's datagrams")
    args = parser.parse_args()
    tb = usrp_node(args.protocol, args.options, args.loops, args.loop, args.uplink_freq_hz,
                   args.downlink_freq_hz, args.tx_gain_db, args.rx_gain_db, args.serial,
                   args.sample_rate_hz, app_port=args.app_port, epoch_steady_ns=epoch(args),
                   stats_period_s=1.0, dry_run=args.dry_run)
    run(tb, args.duration_s)


if __name__ == "__main__":
    main()
