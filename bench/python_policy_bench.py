"""How much slower a scheduling policy written in Python runs than the same policy in C++.

Runs pMEF (polling: one call per poll) and MEF (beacon schedule: one call per slot) at N = 15
on the lab preset, 4 repetitions of 30 s on one thread, the C++ policy and its Python copy in
turn, ROUNDS times each, and prints the best times and their ratio. The two must give the same
KPIs bit for bit (tests/python/test_ncsmac.py checks that too).

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_policy_bench.py [ROUNDS]
"""
import os
import sys
import time

import numpy as np

import ncsmac

SCENARIO = os.path.join(os.path.dirname(__file__), "..", "experiments", "paper",
                        "contention_free.toml")
ROUNDS = int(sys.argv[1]) if len(sys.argv) > 1 else 5


def pmef(views):
    return int(views["loop"][np.argmax(views["reliability"] * views["nmse"])])


def mef(views):
    return int(views["loop"][np.argmax(views["nmse"])])


def main():
    print(f"{'policy':<6} {'C++ s':>8} {'Python s':>9} {'ratio':>6} {'calls':>7} {'us/call':>8}")
    for protocol, function in (("pmef", pmef), ("mef", mef)):
        point = {"network.loops": 15, "protocol.name": protocol}
        calls = [0]

        def counted(views):
            calls[0] += 1
            return function(views)

        cpp, python = [], []
        for _ in range(ROUNDS):
            start = time.perf_counter()
            reference = ncsmac.run(SCENARIO, point, repetitions=4, threads=1)
            cpp.append(time.perf_counter() - start)
            calls[0] = 0
            start = time.perf_counter()
            ours = ncsmac.run(SCENARIO, point, repetitions=4, threads=1, policy=counted)
            python.append(time.perf_counter() - start)
            assert np.array_equal(reference["network"]["mean_mse"], ours["network"]["mean_mse"])
        extra_us = (min(python) - min(cpp)) / calls[0] * 1e6
        print(f"{protocol:<6} {min(cpp):>8.3f} {min(python):>9.3f} {min(python) / min(cpp):>6.1f} "
              f"{calls[0]:>7} {extra_us:>8.1f}")


if __name__ == "__main__":
    main()
