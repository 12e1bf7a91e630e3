#!/usr/bin/env python3
"""Delivery through the sample-level virtual air (phy_tx → channel_mixer → phy_rx) of two
overlapping data frames, against the power difference and the overlap, beside what the
simulator's packet-level medium decides for the same pair (docs/medium.md: the stronger frame
survives iff it is ≥ 6 dB stronger and starts first or within the other's preamble; nothing
else survives an overlap). Prints a Markdown table (docs/calibration.md, "Capture").

    PYTHONPATH=build/release/gnuradio/python GR_CONF_LOG_LOG_LEVEL=info \\
        /usr/bin/python3 tools/radio/capture_sweep.py [--trials 40] [--seed 1] \\
        [--sample-rate-hz 200e3] [--samples-per-symbol 4]

Both frames are 4-state data frames (59 bytes, 77 with the PHY's framing: 12.3 ms at 200 kS/s
and 4 samples per symbol, by default). `overlap` is the fraction of a frame's airtime both are on the air;
the later frame starts (1 − overlap) of a burst after the earlier. Each cell is `--trials`
pairs with fresh carrier phases and noise (amplitude 0.05 against the stronger frame's 1:
26 dB SNR, so losses are the collision's, not the noise's).
"""

import argparse
import os
import sys

import numpy as np

from gnuradio import ncsmac

# The QA tests' frame builders, written from docs/wire-format.md's tables.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "gnuradio", "python", "ncsmac"))
import qa_support as qa  # noqa: E402

THRESHOLD_DB = 6.0  # the medium's capture_threshold_db
DIFFS_DB = [0, 3, 6, 8, 10, 15, 20]
OVERLAPS = [1.0, 0.95, 0.85, 0.75, 0.5, 0.25, 0.05]


def frames(loop, count, tag):
    """count distinct 4-state data frames of a loop (update sequence = tag · 10^5 + k)."""
    return [qa.data_frame(loop, tag * 100000 + k, k, [1.0, 2.0, 3.0, 4.0]) for k in range(count)]


def cell(diff_db, overlap, stronger_first, trials, seed, tag, rate_hz, sps):
    strong, weak = frames(1, trials, tag), frames(2, trials, tag)
    bursts = ncsmac.air_trial.modulate(strong + weak, rate_hz, sps)
    length = len(bursts[0])
    offset = int(round((1.0 - overlap) * length))
    gains = np.full((3, 3), -200.0)
    gains[1, 0], gains[2, 0] = 0.0, -diff_db
    spacing = 3 * length + 2000
    placements = []
    for k in range(trials):
        base = 1000 + k * spacing
        first, second = (1, bursts[k]), (2, bursts[trials + k])
        if not stronger_first:
            first, second = second, first
        placements += [(first[0], first[1], base), (second[0], second[1], base + offset)]
    result = ncsmac.air_trial.receive(3, placements, 1000 + trials * spacing, [0],
                                      gain_db=gains, noise_amplitude=0.05, seed=seed,
                                      sample_rate_hz=rate_hz, samples_per_symbol=sps)
    got = set(result[0][0])
    return (sum(f in got for f in strong) / trials, sum(f in got for f in weak) / trials,
            offset, length)


def medium_rule(diff_db, offset_samples, stronger_first, preamble_samples):
    """What the packet-level medium decides for (stronger, weaker)."""
    captures = diff_db >= THRESHOLD_DB - 1e-9 and (
        stronger_first or offset_samples <= preamble_samples)
    return (1.0 if captures else 0.0), 0.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=40)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--sample-rate-hz", type=float, default=200e3)
    parser.add_argument("--samples-per-symbol", type=int, default=4)
    args = parser.parse_args()
    rate, sps = args.sample_rate_hz, args.samples_per_symbol
    preamble = int(round(ncsmac.phy_format.preamble_s(rate, sps) * rate))
    print("| stronger starts | overlap | ΔP (dB) | stronger delivered | weaker delivered "
          "| medium (stronger, weaker) |")
    print("|---|---:|---:|---:|---:|---|")
    tag = 0
    for stronger_first in (True, False):
        for overlap in OVERLAPS:
            for diff in DIFFS_DB:
                tag += 1
                s, w, offset, _ = cell(diff, overlap, stronger_first, args.trials,
                                       args.seed + tag, tag, rate, sps)
                ms, mw = medium_rule(diff, offset, stronger_first, preamble)
                print("| %s | %.2f | %d | %.2f | %.2f | %.0f, %.0f |" % (
                    "first" if stronger_first else "second", overlap, diff, s, w, ms, mw),
                    flush=True)


if __name__ == "__main__":
    main()
