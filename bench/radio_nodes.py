#!/usr/bin/env python3
"""How many nodes the GNU Radio virtual air runs in real time (docs/radios.md, "Node count").

For each N: virtual_air (gnuradio/flowgraphs) with N round-robin nodes and the gateway, the
plants' samples posted every 10 ms, for --duration-s. The channel mixer paces itself to the
wall clock; when the receivers behind it cannot keep up, their buffers fill and the mixer
falls behind. Real time holds when the mixer's output lags the wall clock by less than 50 ms
at the end (a flowgraph that cannot keep up falls further behind every second). Also printed: the process's CPU time per wall second (2.0 = both cores) and
the updates the gateway delivered against RR's ideal.

    PYTHONPATH=build/release/gnuradio/python GR_CONF_LOG_LOG_LEVEL=info \\
        /usr/bin/python3 bench/radio_nodes.py --loops 2 4 8 15 [--sample-rate-hz 500e3] [--samples-per-symbol 2] [--duration-s 4] [--offline]

Record the load average with every figure: the machine is shared.
"""

import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "gnuradio", "flowgraphs"))
sys.path.insert(0, os.path.join(HERE, "..", "gnuradio", "python", "ncsmac"))

import qa_support as qa  # noqa: E402
from virtual_air import virtual_air  # noqa: E402

T_S_NS = 10_000_000


def measure(loops, sample_rate_hz, samples_per_symbol, duration_s, chunk_s):
    start_delay_ns = 300_000_000
    epoch = time.monotonic_ns() + start_delay_ns
    tb = virtual_air("round_robin", "", loops, ["easy"], epoch_steady_ns=epoch,
                     sample_rate_hz=sample_rate_hz, samples_per_symbol=samples_per_symbol,
                     chunk_s=chunk_s)
    cpu0, wall0 = os.times(), time.monotonic()
    tb.start()
    steps = int(duration_s * 1e9 / T_S_NS)
    for t in range(steps):
        wait_ns = epoch + t * T_S_NS + 1_000_000 - time.monotonic_ns()
        if wait_ns > 0:
            time.sleep(wait_ns / 1e9)
        for i in range(1, loops + 1):
            tb.post_sample(i, qa.app_message(qa.SAMPLE, i, t, t, [float(t)]))
    wall = time.monotonic() - wall0
    counts = tb.mixer.counts()
    tb.stop()
    tb.wait()
    cpu1 = os.times()
    cpu = (cpu1.user - cpu0.user) + (cpu1.system - cpu0.system)
    # RR gives every slot of a 20-slot frame to a loop; the first 0.3 s are before the epoch.
    ideal = int((wall - start_delay_ns / 1e9) * 100)
    return {"loops": loops, "lag_s": counts["lag_s"], "max_lag_s": counts["max_lag_s"],
            "cpu": cpu / wall,
            "updates": len(tb.updates()), "ideal": ideal,
            "crc_failed_gateway": tb.rx[0].crc_failed()}


def cpu_per_air_second(loops, sample_rate_hz, samples_per_symbol, air_s=2.0):
    """CPU seconds the air's signal path (mixer + N + 1 receivers, noise only) takes per
    second of air when run as fast as it goes: independent of the other load on the machine
    as far as CPU time is (cache and frequency effects aside); real time needs it below the
    cores there are."""
    from gnuradio import blocks, gr, ncsmac
    tb = gr.top_block()
    mixer = ncsmac.channel_mixer(loops + 1, sample_rate_hz=sample_rate_hz,
                                 length_samples=int(air_s * sample_rate_hz))
    receivers = [ncsmac.phy_rx(sample_rate_hz, samples_per_symbol) for _ in range(loops + 1)]
    for radio, rx in enumerate(receivers):
        tb.connect((mixer, radio), rx)
    cpu0 = os.times()
    tb.run()
    cpu1 = os.times()
    return ((cpu1.user - cpu0.user) + (cpu1.system - cpu0.system)) / air_s


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--loops", type=int, nargs="+", default=[2, 4, 8, 15])
    parser.add_argument("--sample-rate-hz", type=float, default=500e3)
    parser.add_argument("--samples-per-symbol", type=int, default=2)
    parser.add_argument("--duration-s", type=float, default=4.0)
    parser.add_argument("--chunk-s", type=float, default=0.002,
                        help="the mixer's real-time step: larger costs fewer wakeups")
    parser.add_argument("--offline", action="store_true",
                        help="CPU seconds per air second of the signal path instead")
    args = parser.parse_args()
    if args.offline:
        print("load average at start: %.2f %.2f %.2f" % os.getloadavg())
        print("| N | CPU s per air s (mixer + N + 1 phy_rx) |")
        print("|---:|---:|")
        for loops in args.loops:
            print("| %d | %.2f |" % (loops, cpu_per_air_second(
                loops, args.sample_rate_hz, args.samples_per_symbol)), flush=True)
        print("load average at end: %.2f %.2f %.2f" % os.getloadavg())
        return
    print("load average at start: %.2f %.2f %.2f" % os.getloadavg())
    print("| N | mixer lag at end (ms) | max lag (ms) | CPU (cores) | updates delivered / RR ideal "
          "| gateway CRC failures | real time |")
    print("|---:|---:|---:|---:|---:|---:|---|")
    for loops in args.loops:
        r = measure(loops, args.sample_rate_hz, args.samples_per_symbol, args.duration_s,
                    args.chunk_s)
        print("| %d | %.1f | %.1f | %.2f | %d / %d | %d | %s |" % (
            loops, 1e3 * r["lag_s"], 1e3 * r["max_lag_s"], r["cpu"], r["updates"], r["ideal"],
            r["crc_failed_gateway"], "yes" if r["lag_s"] < 0.05 else "no"), flush=True)
    print("load average at end: %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
