"""The command line the flowgraphs share: the MAC's arguments, the USRP's, and running a
top block until its duration ends or Ctrl-C."""

import argparse
import time


def mac_arguments(description):
    """A parser with the arguments every flowgraph's MAC blocks take."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--protocol", default="round_robin", help="a name of `ncsmac protocols`")
    parser.add_argument("--options", default="", help="the scenario's [protocol] keys, key=value")
    parser.add_argument("--loops", type=int, default=4)
    parser.add_argument("--epoch-steady-ns", type=int, default=0,
                        help="scenario time 0 on CLOCK_MONOTONIC, shared by a run's flowgraphs "
                        "(0: 0.3 s after the start)")
    parser.add_argument("--duration-s", type=float, default=0.0, help="0: until Ctrl-C")
    return parser


def radio_arguments(parser):
    """The USRP's arguments (usrp_node, usrp_gateway)."""
    parser.add_argument("--uplink-freq-hz", type=float, default=2.47e9)
    parser.add_argument("--downlink-freq-hz", type=float, default=2.48e9)
    parser.add_argument("--tx-gain-db", type=float, default=60.0)
    parser.add_argument("--rx-gain-db", type=float, default=40.0)
    parser.add_argument("--serial", default="", help="the USRP's serial (uhd_find_devices)")
    parser.add_argument("--sample-rate-hz", type=float, default=1e6)
    parser.add_argument("--dry-run", action="store_true",
                        help="a null sink and a throttled null source in place of the USRP")
    return parser


def epoch(args):
    return args.epoch_steady_ns or time.monotonic_ns() + 300_000_000


def run(tb, duration_s):
    """Runs a top block for duration_s (0: until Ctrl-C) and stops it."""
    tb.start()
    deadline = time.monotonic() + duration_s
    try:
        while duration_s <= 0 or time.monotonic() < deadline:
            time.sleep(min(0.2, max(0.0, deadline - time.monotonic())) if duration_s > 0 else 0.2)
    except KeyboardInterrupt:
        pass
    tb.stop()
    tb.wait()
