#!/usr/bin/env python3
"""How many nodes the GNU Radio virtual air runs in real time (docs/radios.md, "Node count").

For each N: virtual_air (gnuradio/flowgraphs) with N round-robin nodes and the gateway, the
plants' samples posted every 10 ms, for --duration-s. The channel mixer paces itself to the
wall clock; when the receivers behind it cannot keep up, their buffers fill and the mixer
falls behind. Real time holds when the mixer's output lags the wall clock by less than 50 ms
at the end (a flowgraph that cannot keep up falls further behind every second). Also printed:
the process's CPU time per wall second (2.0 = both cores) and per second of air the mixer
made (the same as the cores while it keeps up; a run that falls behind makes its air in
larger steps, so there it is below what real time takes), the updates the gateway delivered against RR's ideal, and the CPU
split by part of the stack (per thread: GNU Radio runs each block on its own).

--offline: the signal path alone (mixer and N + 1 receivers) over round robin's air as fast
as it runs, in CPU seconds per air second and split the same way; it depends much less on
the other load on the machine.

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
    threads0 = thread_cpu_s()
    steps = int(duration_s * 1e9 / T_S_NS)
    for t in range(steps):
        wait_ns = epoch + t * T_S_NS + 1_000_000 - time.monotonic_ns()
        if wait_ns > 0:
            time.sleep(wait_ns / 1e9)
        for i in range(1, loops + 1):
            tb.post_sample(i, qa.app_message(qa.SAMPLE, i, t, t, [float(t)]))
    wall = time.monotonic() - wall0
    counts = tb.mixer.counts()
    parts = split(threads0, thread_cpu_s())
    tb.stop()
    tb.wait()
    cpu1 = os.times()
    cpu = (cpu1.user - cpu0.user) + (cpu1.system - cpu0.system)
    # RR gives every slot of a 20-slot frame to a loop; the first 0.3 s are before the epoch.
    ideal = int((wall - start_delay_ns / 1e9) * 100)
    return {"loops": loops, "lag_s": counts["lag_s"], "max_lag_s": counts["max_lag_s"],
            "cpu": cpu / wall, "cpu_per_air_s": cpu / (counts["samples"] / sample_rate_hz),
            "updates": len(tb.updates()), "ideal": ideal,
            "crc_failed_gateway": tb.rx[0].crc_failed(),
            "parts": {k: v / wall for k, v in parts.items()}}


# The block threads by part of the radio stack, for the CPU split. GNU Radio names each
# thread after its block and unique id, which Linux cuts to 15 characters: 12-character
# prefixes hold up to block id 999. The MAC blocks' timer threads are "ncsmac_wakeup".
PARTS = [
    ("mixer", ("ncsmac_chann",)),
    ("rx: channel filter", ("fir_filter_b",)),
    ("rx: gmsk_demod", ("quadrature_d", "symbol_sync", "binary_slice")),
    ("rx: access code, crc", ("correlate_ac", "repack_bits", "crc_check", "ncsmac_pdu_c")),
    ("rx+tx: tagged streams", ("tagged_strea",)),
    ("tx: framing, gmsk_mod", ("protocol_for", "pdu_lambda", "pdu_to_tagge", "packed_to_un",
                               "chunks_to_sy", "interp_fir_f", "frequency_mo", "ncsmac_pdu_g")),
    ("MAC blocks", ("node_mac", "gateway_mac", "ncsmac_wakeup")),
]


def thread_cpu_s():
    """CPU seconds of each live thread of this process so far, by (thread id, name): the
    scheduler's own count in nanoseconds (schedstat), not stat's clock ticks, which round
    away most of what a thread that runs for microseconds at a time uses."""
    totals = {}
    for tid in os.listdir("/proc/self/task"):
        try:
            with open("/proc/self/task/%s/comm" % tid) as comm, \
                    open("/proc/self/task/%s/schedstat" % tid) as schedstat:
                name, cpu_ns = comm.read().strip(), int(schedstat.read().split()[0])
        except OSError:
            continue  # the thread ended meanwhile
        totals[(tid, name)] = cpu_ns / 1e9
    return totals


def split(before, after):
    """CPU seconds between two thread_cpu_s() readings, summed by PARTS (the rest: "other",
    which holds the Python main thread: the script's own work)."""
    parts = {name: 0.0 for name, _ in PARTS}
    parts["other"] = 0.0
    for key, cpu in after.items():
        used = cpu - before.get(key, 0.0)
        name = key[1]
        part = next((p for p, prefixes in PARTS if name.startswith(prefixes)), "other")
        parts[part] += used
    return parts


def rr_traffic(mixer, loops, sample_rate_hz, samples_per_symbol, air_s):
    """Schedules round robin's air on the mixer: the gateway's beacon (20-slot schedule) at
    the start of every 20-slot frame of 10 ms slots and a scalar loop's data frame from the
    slot's node in every slot, so each receiver hears what it would in virtual_air."""
    from gnuradio import ncsmac
    frames = [qa.beacon_frame(20, 10_000, 0, [1 + k % loops for k in range(20)])]
    frames += [qa.data_frame(i, 0, 0, [0.5]) for i in range(1, loops + 1)]
    beacon, *data = ncsmac.air_trial.modulate(frames, sample_rate_hz, samples_per_symbol)
    slot = int(0.010 * sample_rate_hz)
    for k in range(int(air_s / 0.010)):
        if k % 20 == 0:
            mixer.schedule(0, beacon, k * slot)
        node = k % loops
        mixer.schedule(node + 1, data[node], k * slot + len(beacon) + slot // 10)


def cpu_per_air_second(loops, sample_rate_hz, samples_per_symbol, air_s=2.0):
    """CPU seconds the air's signal path (mixer + N + 1 receivers, round robin's bursts on
    the air) takes per second of air when run as fast as it goes, and its split by part:
    independent of the other load on the machine as far as CPU time is (cache and frequency
    effects aside); real time needs it below the cores there are."""
    from gnuradio import gr, ncsmac
    tb = gr.top_block()
    mixer = ncsmac.channel_mixer(loops + 1, sample_rate_hz=sample_rate_hz, noise_amplitude=0.05,
                                 flush_samples=ncsmac.phy_format.flush_samples(samples_per_symbol))
    rr_traffic(mixer, loops, sample_rate_hz, samples_per_symbol, air_s + 0.5)
    receivers = [ncsmac.phy_rx(sample_rate_hz, samples_per_symbol) for _ in range(loops + 1)]
    for radio, rx in enumerate(receivers):
        tb.connect((mixer, radio), rx)
    # The mixer runs unbounded; the reading is taken once it has made air_s of air (the
    # receivers' buffers behind it hold a few ms more or less), before any thread ends.
    tb.start()
    threads0, cpu0, produced0 = thread_cpu_s(), os.times(), mixer.counts()["samples"]
    while mixer.counts()["samples"] - produced0 < air_s * sample_rate_hz:
        time.sleep(0.01)
    threads1, cpu1 = thread_cpu_s(), os.times()
    air = (mixer.counts()["samples"] - produced0) / sample_rate_hz
    frames = sum(rx.frames_passed() for rx in receivers)
    tb.stop()
    tb.wait()
    cpu = (cpu1.user - cpu0.user) + (cpu1.system - cpu0.system)
    return cpu / air, {k: v / air for k, v in split(threads0, threads1).items()}, frames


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
    print("load average at start: %.2f %.2f %.2f" % os.getloadavg())
    names = [name for name, _ in PARTS] + ["other"]
    if args.offline:
        print("| N | CPU s per air s (mixer + N + 1 phy_rx) | frames decoded | %s |"
              % " | ".join(names))
        print("|---:|---:|---:|%s" % ("---:|" * len(names)))
        for loops in args.loops:
            cpu, parts, frames = cpu_per_air_second(loops, args.sample_rate_hz,
                                                    args.samples_per_symbol)
            print("| %d | %.2f | %d | %s |" % (loops, cpu, frames, " | ".join(
                "%.2f" % parts[name] for name in names)), flush=True)
    else:
        print("| N | mixer lag at end (ms) | max lag (ms) | CPU (cores) | CPU s per air s "
              "| updates delivered / RR ideal | gateway CRC failures | real time |")
        print("|---:|---:|---:|---:|---:|---:|---:|---|")
        splits = []
        for loops in args.loops:
            r = measure(loops, args.sample_rate_hz, args.samples_per_symbol, args.duration_s,
                        args.chunk_s)
            splits.append((loops, r["parts"]))
            print("| %d | %.1f | %.1f | %.2f | %.2f | %d / %d | %d | %s |" % (
                loops, 1e3 * r["lag_s"], 1e3 * r["max_lag_s"], r["cpu"], r["cpu_per_air_s"],
                r["updates"],
                r["ideal"], r["crc_failed_gateway"], "yes" if r["lag_s"] < 0.05 else "no"),
                flush=True)
        print("\nCPU (cores) by part of the stack:\n")
        print("| N | %s |" % " | ".join(names))
        print("|---:|%s" % ("---:|" * len(names)))
        for loops, parts in splits:
            print("| %d | %s |" % (loops, " | ".join("%.2f" % parts[name] for name in names)))
    print("load average at end: %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
