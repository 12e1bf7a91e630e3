#!/usr/bin/env python3
"""Re-checks the lab preset's processing jitter (docs/calibration.md).

Runs `ncsmac run` on the paper's scenarios at N = 15 for each protocol and each jitter value
given, and prints one Markdown table: the network means of AoI, MSE and LQG cost with their
99 % half widths, and the frames lost to half-duplex (a node sending while the GW sends,
summed over the loops, per repetition). The paper's measured order is MEF below RR in MSE, and
the random-access protocols far above both.

  tools/calibration/jitter_check.py build/release/apps/ncsmac/ncsmac --jitter-ms 1 3
"""
import argparse
import json
import subprocess
import sys

SCENARIOS = {
    "round_robin": "experiments/paper/contention_free.toml",
    "mef": "experiments/paper/contention_free.toml",
    "pmef": "experiments/paper/contention_free.toml",
    "slotted_aloha": "experiments/paper/random_access.toml",
    "adra": "experiments/paper/random_access.toml",
}


def run(ncsmac, scenario, protocol, jitter_ms, repetitions):
    command = [ncsmac, "run", scenario, "--json", "--quiet",
               "--set", "network.loops=15", "--set", f"protocol.name={protocol}",
               "--set", f"timing.processing_jitter_ms={jitter_ms}",
               "--set", f"run.repetitions={repetitions}"]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"jitter_check: {' '.join(command)} failed:\n{result.stderr}")
    return json.loads(result.stdout)


def cell(kpi):
    return f"{kpi['mean']:.4g} ± {kpi['ci99_half_width']:.2g}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("ncsmac", help="the ncsmac binary")
    parser.add_argument("--jitter-ms", type=float, nargs="+", default=[1.0, 3.0])
    parser.add_argument("--protocols", nargs="+", default=list(SCENARIOS))
    parser.add_argument("--repetitions", type=int, default=20)
    args = parser.parse_args()
    print("| jitter (ms) | protocol | mean AoI | MSE | LQG cost | half-duplex losses |")
    print("|---|---|---|---|---|---|")
    for jitter in args.jitter_ms:
        for protocol in args.protocols:
            if protocol not in SCENARIOS:
                sys.exit(f"jitter_check: unknown protocol {protocol}; allowed: {', '.join(SCENARIOS)}")
            result = run(args.ncsmac, SCENARIOS[protocol], protocol, jitter, args.repetitions)
            network = result["network"]
            half_duplex = sum(loop["half_duplex_losses"]["mean"] for loop in result["per_loop"])
            print(f"| {jitter:g} | {protocol} | {cell(network['mean_aoi'])} | "
                  f"{cell(network['mean_mse'])} | {cell(network['mean_lqg_cost'])} | "
                  f"{half_duplex:.1f} |", flush=True)


if __name__ == "__main__":
    main()
