#!/usr/bin/env python3
"""The exact optimum of the scheduling problem the lower bound relaxes (docs/bound.md), for
small N: relative value iteration of the average-cost problem over the loops' ages.

Model (the bound's): one reliable delivery per slot; a loop's age is 1 in the slot after its
delivery and grows by one per slot; in a slot at age d loop i pays f_i(d), here the MSE of a
scalar loop x' = a x + w, Var w = 1 (paper eq. MSEage): f(d) = sum_{j<d} a^{2j}. Ages are
capped at CAP with the metric constant beyond, which is exactly how the bound extends a table
that ends at CAP, so the bound printed beside (computed here by the same dual as
src/theory/scheduling_bound.cpp, on the same tables) is a lower bound on the optimum printed.

It also runs the policies on the same model, uncapped, from ages 1..N over a long window: the
bound-rate policy (x_i * age), pMEF on an ideal channel (the largest f(age)), the Whittle index
of theory::whittle_index at p = 1 (age * f(age + 1) - S(age)) and max-weight
((age+1) f(age+1) - f(1)).

    /usr/bin/python3 tools/bound/exact_optimum.py [--max-loops 5] [--cap 12]

Prints a Markdown table: N, classes, bound, optimum, bound/optimum, each policy over the
optimum.
"""
import argparse

import numpy as np

CLASSES = {"easy": 1.0, "mid": 1.1, "hard": 1.2}
ORDER = ["easy", "mid", "hard"]


def mse_table(a, ages):
    powers = a ** (2.0 * np.arange(ages))
    return np.cumsum(powers)


def bound(tables):
    """max over p of (1/N)(sum_i min_k (S_i(k) + p)/k  or f_i(K) - p), bisection on p."""
    cumulative = [np.concatenate([[0.0], np.cumsum(f)]) for f in tables]

    def at(price):
        value, attempts = -price, 0.0
        for f, s in zip(tables, cumulative):
            k = np.arange(1, len(f) + 1)
            phi = (s[1:] + price) / k
            j = int(np.argmin(phi))
            if phi[j] < f[-1]:
                value += phi[j]
                attempts += 1.0 / (j + 1)
            else:
                value += f[-1]
        return value, attempts

    lo, hi = 0.0, 1.0
    while at(hi)[1] > 1.0:
        lo, hi = hi, 2.0 * hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if at(mid)[1] > 1.0:
            lo = mid
        else:
            hi = mid
    return max(at(lo)[0], at(hi)[0]) / len(tables)


def optimum(tables, cap, tolerance=1e-11, max_iterations=100000):
    """Average cost per slot and loop of the optimal schedule, ages capped at `cap`."""
    n = len(tables)
    shape = (cap,) * n
    ages = np.indices(shape).reshape(n, -1) + 1  # age of loop i in each state, 1..cap
    cost = sum(tables[i][ages[i] - 1] for i in range(n))
    older = np.minimum(ages + 1, cap)
    successors = []
    for j in range(n):
        nxt = older.copy()
        nxt[j] = 1
        successors.append(np.ravel_multi_index(tuple(nxt - 1), shape))
    h = np.zeros(cost.shape)
    gain = 0.0
    for _ in range(max_iterations):
        best = np.min([h[s] for s in successors], axis=0)
        updated = cost + best
        # Damped (aperiodic) relative value iteration: the deterministic chain may be periodic.
        updated = 0.5 * h + 0.5 * updated
        lower = np.min(updated - h)
        upper = np.max(updated - h)
        h = updated - updated[0]
        if upper - lower < tolerance * max(1.0, abs(upper)):
            gain = 0.5 * (upper + lower)
            break
    else:
        raise RuntimeError("relative value iteration did not converge")
    return 2.0 * gain / n  # undo the damping's halving of the per-step gain


def simulate(tables, score, slots, warmup):
    n = len(tables)
    ages = np.arange(1, n + 1)[::-1].copy()
    total = 0.0
    idx = np.arange(n)
    for t in range(warmup + slots):
        j = int(np.argmax(score(ages)))
        if t >= warmup:
            total += tables_at(tables, ages, idx)
        ages += 1
        ages[j] = 1
    return total / slots / n


def tables_at(tables, ages, idx):
    return sum(tables[i][min(ages[i], len(tables[i])) - 1] for i in idx)


def policies(tables, rates):
    logf = [np.log(f) for f in tables]
    cum = [np.cumsum(f) for f in tables]
    n = len(tables)

    def pmef(ages):
        return np.array([logf[i][ages[i] - 1] for i in range(n)])

    def whittle(ages):
        return np.array([ages[i] * tables[i][ages[i]] - cum[i][ages[i] - 1] for i in range(n)])

    def max_weight(ages):
        return np.array([(ages[i] + 1) * tables[i][ages[i]] - tables[i][0] for i in range(n)])

    def bound_rate(ages):
        return rates * ages

    return {"bound_rate": bound_rate, "pmef": pmef, "whittle": whittle,
            "max_weight": max_weight}


def relaxed_rates(tables):
    """The relaxation's rates, as theory::scheduling_lower_bound mixes them."""
    cumulative = [np.concatenate([[0.0], np.cumsum(f)]) for f in tables]

    def choice(price):
        rates = []
        for f, s in zip(tables, cumulative):
            k = np.arange(1, len(f) + 1)
            phi = (s[1:] + price) / k
            j = int(np.argmin(phi))
            rates.append(1.0 / (j + 1) if phi[j] < f[-1] else 0.0)
        return np.array(rates)

    lo, hi = 0.0, 1.0
    while choice(hi).sum() > 1.0:
        lo, hi = hi, 2.0 * hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if choice(mid).sum() > 1.0:
            lo = mid
        else:
            hi = mid
    low, high = choice(lo), choice(hi)
    theta = (1.0 - high.sum()) / (low.sum() - high.sum()) if low.sum() != high.sum() else 0.0
    return theta * low + (1.0 - theta) * high


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--max-loops", type=int, default=5)
    parser.add_argument("--cap", type=int, default=12)
    args = parser.parse_args()
    print("| N | classes | bound | optimum | bound / optimum | bound_rate | pMEF | Whittle | "
          "max-weight |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n in range(2, args.max_loops + 1):
        names = [ORDER[i % 3] for i in range(n)]
        capped = [mse_table(CLASSES[c], args.cap) for c in names]
        best = optimum(capped, args.cap)
        low = bound(capped)
        # The policies run uncapped (tables long enough never to be read past their end).
        long_tables = [mse_table(CLASSES[c], 400) for c in names]
        rates = relaxed_rates(long_tables)
        ratios = []
        for name, score in policies(long_tables, rates).items():
            mean = simulate(long_tables, score, slots=600 * n, warmup=60 * n)
            ratios.append(f"{mean / best:.4f}")
        print(f"| {n} | {', '.join(names)} | {low:.4f} | {best:.4f} | {low / best:.4f} | "
              + " | ".join(ratios) + " |", flush=True)


if __name__ == "__main__":
    main()
