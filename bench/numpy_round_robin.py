#!/usr/bin/python3
"""The ideal slotted round-robin model of N scalar loops, vectorised with numpy over a batch of
repetitions × loops: the baseline bench/compare_numpy measures the simulator against.

The model (the paper's sections "System Model" and "Contention-free Protocols" on an ideal
channel, what `sim::simulate` runs with the `ideal` preset and round robin): N scalar loops
x[t+1] = a x[t] + b u[t] + w[t], w ~ N(0, σ²), classes easy, mid, hard (a = 1.0, 1.1, 1.2;
b = σ = 1, Q = 100, R = 1) repeating; one slot per sampling period, slot t carries loop
t mod N's sample x[t], which reaches its controller before step t + 1 (Δ = 1 then). The
controller estimates x̂[t] = a x̂[t−1] + b u[t−1] (or from the fresh sample), applies
u = −L x̂ with the LQR gain, and the KPIs over the evaluation window are the simulator's:
mean AoI, mean MSE(Δ) (eq. MSEage), mean ‖x − x̂‖², mean LQG stage cost.

Written as a researcher would: arrays of shape (repetitions, N), one standard normal draw per
loop-step from numpy's default generator, a table lookup for MSE(Δ). Only Debian's numpy and
scipy (python3-numpy, python3-scipy).

    bench/numpy_round_robin.py [--loops N] [--repetitions R] [--steps T] [--seed S]

prints the KPIs and the loop-steps per second (CPU time of the time-step loop).
"""
import argparse
import sys
import time

import numpy as np
import scipy.linalg

CLASS_A = (1.0, 1.1, 1.2)  # easy, mid, hard (control/loop_catalogue.cpp)
B, SIGMA2, Q, R = 1.0, 1.0, 100.0, 1.0


def lqr_gain(a):
    p = scipy.linalg.solve_discrete_are([[a]], [[B]], [[Q]], [[R]])[0, 0]
    return B * p * a / (R + B * p * B)


def simulate(loops, repetitions, steps, seed, first=None, last=None):
    """One batch: `repetitions` independent runs of `loops` loops for `steps` steps. Returns
    the network means over steps first..last (the paper's 501..2500 of 3000, scaled)."""
    first = steps // 6 if first is None else first
    last = steps * 5 // 6 - 1 if last is None else last
    rng = np.random.default_rng(seed)
    a = np.array([CLASS_A[i % 3] for i in range(loops)])
    gain = np.array([lqr_gain(x) for x in a])
    noise_sd = np.sqrt(SIGMA2)
    # MSE(Δ) = Σ_{d=1..Δ} a^{2(d−1)} σ², Δ up to N (round robin's largest age).
    ages = np.arange(loops + 2)
    terms = np.where(ages[None, :] > 0, a[:, None] ** (2 * np.maximum(ages[None, :] - 1, 0)), 0.0)
    mse_table = np.cumsum(terms * SIGMA2, axis=1)  # row i: MSE_i(0), MSE_i(1), ...
    columns = np.arange(loops)

    x = np.zeros((repetitions, loops))
    xhat = np.zeros((repetitions, loops))
    # Δ[0] = 0: the controller knows x[0]. No loss, so every repetition has the same ages.
    age = np.zeros(loops, dtype=np.int64)
    sums = dict(aoi=0.0, mse=0.0, error=0.0, lqg=0.0)
    counted = 0
    start = time.process_time()  # CPU time, as sim_bench counts (the host is shared)
    for t in range(steps):
        u = -gain * xhat
        if first <= t <= last:
            sums["aoi"] += repetitions * age.sum()
            sums["mse"] += repetitions * mse_table[columns, age].sum()
            sums["error"] += np.square(x - xhat).sum()
            sums["lqg"] += (Q * np.square(x) + R * np.square(u)).sum()
            counted += 1
        z = rng.standard_normal((repetitions, loops))
        sent = t % loops  # slot t carries loop t mod N's sample x[t]
        fresh = x[:, sent].copy()
        xhat = a * xhat + B * u
        xhat[:, sent] = a[sent] * fresh + B * u[:, sent]
        age += 1
        age[sent] = 1
        x = a * x + B * u + noise_sd * z
    seconds = time.process_time() - start
    per = counted * repetitions * loops
    means = {k: v / per for k, v in sums.items()}
    return means, repetitions * loops * steps / seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--loops", type=int, default=15)
    parser.add_argument("--repetitions", type=int, default=2000)
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    for name in ("loops", "repetitions", "steps"):
        if getattr(args, name) < 1:
            sys.exit(f"numpy_round_robin.py: --{name} must be at least 1, got {getattr(args, name)}")
    means, rate = simulate(args.loops, args.repetitions, args.steps, args.seed)
    print(" ".join(f"mean_{k}={v:.6g}" for k, v in means.items()))
    print(f"{rate / 1e6:.2f} M loop-steps/s")


if __name__ == "__main__":
    main()
