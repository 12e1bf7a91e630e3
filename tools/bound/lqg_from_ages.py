#!/usr/bin/python3
"""The LQG cost a store's schedules imply, from the ages alone (docs/bound.md, "The LQG cost
beyond N = 15").

With certainty-equivalent control the LQG stage cost at an estimation error e is, in
expectation over the plant noise, tr(P Sigma_w) + e' M e plus terms that telescope
(M = L'(B'PB + R)L); at age D the error's covariance is Sigma(D), so a loop whose schedule left
it at ages D_1..D_T pays tr(P Sigma_w) + tr(M Sigma(D_t)) per step on average. For a scalar
loop Sigma(D) is the MSE table itself, so the mean is tr(P Sigma_w) + M * mean_mse: what the
simulator's mean_lqg_cost estimates, without its plant noise and without the rounding that
drops the plant noise once |x| passes 2^53 noise standard deviations (a hard loop served every
~510 periods at N = 1000).

Usage: lqg_from_ages.py SCENARIO.toml STORE.sqlite
Prints, per point and repetition, the simulated mean LQG cost and the one from the ages.
Scalar loop classes only (the MSE is then Sigma(D)); the scenario gives the classes' models
(through the ncsmac Python module's inspect, built in build/release/python).
"""
import argparse
import sqlite3
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "build/release/python"))
import ncsmac  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("store")
    args = parser.parse_args()
    classes = ncsmac.inspect(args.scenario, max_age=1)
    weights = {}
    for entry in classes:
        name = entry["name"]
        a, b, p, l, r = (entry[k] for k in ("A", "B", "P", "L", "R"))
        if a.shape != (1, 1):
            sys.exit(f"{args.scenario}: class {name} is not scalar; its MSE is not Sigma(D)")
        sigma = entry["sigma"][0, 0]
        m = l[0, 0] ** 2 * (b[0, 0] ** 2 * p[0, 0] + r[0, 0])
        weights[name] = (p[0, 0] * sigma, m)
    db = sqlite3.connect(args.store)
    rows = db.execute(
        "select p.point_id, p.label, r.repetition, r.mean_lqg_cost from repetitions r "
        "join points p using (point_id) order by p.point_id, r.repetition").fetchall()
    for point, label, repetition, simulated in rows:
        loops = db.execute(
            "select class, mean_mse from loop_results where point_id = ? and repetition = ?",
            (point, repetition)).fetchall()
        expected = sum(weights[c][0] + weights[c][1] * mse for c, mse in loops) / len(loops)
        print(f"{point}\t{label}\t{repetition}\tsimulated {simulated:.6g}\tfrom ages {expected:.6g}")


if __name__ == "__main__":
    main()
