#!/usr/bin/env python3
"""The ncsmac Python module in a few lines: run the paper's contention-free scenario for each
scheduled protocol at N = 15, compare each with the lower bound no scheduler can beat, try a
scheduling policy written in Python, and plot one loop's estimation error over time.

    cmake --build build/release --target _ncsmac
    PYTHONPATH=build/release/python /usr/bin/python3 examples/python_api.py [--plot FILE.png]
"""
import argparse
import os

import numpy as np

import ncsmac

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
SCENARIO = os.path.join(ROOT, "experiments", "paper", "contention_free.toml")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", help="write a PNG of loop 3's error |x - x_hat| under each protocol")
    parser.add_argument("--repetitions", type=int, default=4)
    args = parser.parse_args()

    network = {"network.loops": 15, "medium.preset": "ideal"}
    bound = ncsmac.bound(SCENARIO, network)["value"]
    print(f"lower bound on the mean MSE, any scheduler: {bound:.3f}")
    traces = {}
    for protocol in ("round_robin", "mef", "wifresh", "pmef"):
        result = ncsmac.run(SCENARIO, dict(network, **{"protocol.name": protocol}),
                            repetitions=args.repetitions, trace=[3])
        mse = result["network"]["mean_mse"]
        print(f"{protocol:>12}: mean MSE {mse.mean():8.3f}  ({mse.mean() / bound:.3f} x bound), "
              f"mean AoI {result['network']['mean_aoi'].mean():6.2f}")
        traces[protocol] = result["trace"][3]

    def costliest_first(views):
        # A policy of one's own: poll the loop whose stale estimate costs the controller most
        # per unit of channel, r^ch · C(Δ̃) (docs/control.md), ties to the lowest id.
        return int(views["loop"][np.argmax(views["reliability"] * views["control_cost"])])

    result = ncsmac.run(SCENARIO, dict(network, **{"protocol.name": "pmef"}),
                        repetitions=args.repetitions, policy=costliest_first)
    mse = result["network"]["mean_mse"]
    print(f"{'python policy':>12}: mean MSE {mse.mean():8.3f}  ({mse.mean() / bound:.3f} x bound), "
          f"mean AoI {result['network']['mean_aoi'].mean():6.2f}")
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        figure, axes = plt.subplots(figsize=(8, 3.5))
        for protocol, trace in traces.items():
            first = trace["repetition"] == 0
            error = np.abs(trace["state"][first, 0] - trace["estimate"][first, 0])
            axes.plot(trace["step"][first][:300], error[:300], label=protocol, linewidth=0.8)
        axes.set_xlabel("step")
        axes.set_ylabel("|x - x_hat| of loop 3 (hard)")
        axes.legend()
        figure.tight_layout()
        figure.savefig(args.plot, dpi=120)
        print(f"plot: {args.plot}")


if __name__ == "__main__":
    main()
