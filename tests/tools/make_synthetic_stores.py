#!/usr/bin/python3
"""Write small synthetic result stores that follow docs/results-store.md (schema 2) exactly.

They exist to test tools/paper (figures.py, report.py) without running the simulator: every
table and column of the contract is present, the numbers are small and plausible (shaped like
the paper's results, not computed by ncsmac), and the stores contain the awkward cases the
tools must survive: a failed point (status "failed", no repetitions), diverged repetitions
with inf / 1e16 LQG cost, and NULL (NaN) poll round trips for protocols without polling.

    make_synthetic_stores.py OUT_DIR [--repetitions N] [--only EXPERIMENT ...]

writes OUT_DIR/<experiment>.sqlite for the experiments random_access, contention_free,
adra_threshold, estimation_error, pendulum, pendulum_trajectories and pendulum_raw_mse.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sqlite3
from dataclasses import dataclass, field

import numpy as np

# ncsmac's schema, its version and its `kpis` table (the KPI definitions), as ncsmac writes
# them (CTest tools.synthetic_store_schema_is_ncsmacs compares this file with a fresh store).
SCHEMA_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "result_store_schema.sql")

SOFTWARE_VERSION = "0.0.0-synthetic"
STEPS_SIMULATED = 3000  # 30 s at T_s = 10 ms
MAX_AGE = 30            # error_model covers Δ = 1..30
DIVERGENCE_THRESHOLD = 1e10  # run.divergence_threshold, the default (docs/divergence.md)

# Loop classes: (state dimension, input dimension, spectral radius of A, tr Σ). The scalar
# classes are the paper's (A = 1.0/1.1/1.2, Σ = 1); "pendulum" stands in for the IP with the
# paper's tr Σ̃ (6.4e-7 + 4.9e-7 + 2.742e-5 + 4.874e-5) and an nMSE growth between easy and
# hard (paper fig. norm_mse); a10/a12 are the estimation-error example (fig. error_distr).
CLASSES = {
    "easy": (1, 1, 1.0, 1.0),
    "mid": (1, 1, 1.1, 1.0),
    "hard": (1, 1, 1.2, 1.0),
    "pendulum": (4, 1, 1.15, 6.4e-7 + 4.9e-7 + 2.742e-5 + 4.874e-5),
    "a10": (1, 1, 1.0, 1.0),
    "a12": (1, 1, 1.2, 1.0),
}


def scalar_mse(spectral_radius: float, noise_trace: float, age: int) -> float:
    """tr Σ_e(Δ) = Σ_{d=1}^{Δ} A^{2(d-1)} Σ for a scalar-like class (paper eq. mse)."""
    return noise_trace * sum(spectral_radius ** (2 * (d - 1)) for d in range(1, age + 1))


def sa_mean_aoi(n_loops: int, p: float) -> float:
    """Slotted ALOHA mean AoI 1 / (p (1-p)^(N-1)) (paper eq. AoISA)."""
    return 1.0 / (p * (1.0 - p) ** (n_loops - 1))


def adra_mean_aoi(n_loops: int, delta: int, p: float) -> float:
    """ADRA mean AoI δ/2 + 1/(pq) − δ/(2(δpq + 1 − pq)) with q the largest fixed point of
    q = (1 − p/(δpq + 1 − pq))^(N−1) (protocol-notes.md, iterated from q = 1)."""
    q = 1.0
    for _ in range(500):
        q_next = (1.0 - p / (delta * p * q + 1.0 - p * q)) ** (n_loops - 1)
        if abs(q_next - q) < 1e-12:
            break
        q = q_next
    pq = p * q
    return delta / 2.0 + 1.0 / pq - delta / (2.0 * (delta * pq + 1.0 - pq))


def adra_best_p(n_loops: int, delta: int) -> float:
    """p minimising the ADRA formula at a fixed δ (grid search; plausible, not ncsmac's)."""
    grid = np.linspace(0.02, 0.98, 97)
    return float(min(grid, key=lambda p: adra_mean_aoi(n_loops, delta, p)))


class StoreWriter:
    """Creates one store and appends rows in the contract's layout."""

    def __init__(self, path: str, name: str, description: str, repetitions: int):
        if os.path.exists(path):
            os.remove(path)
        self.db = sqlite3.connect(path)
        with open(SCHEMA_FILE, encoding="utf-8") as handle:
            self.db.executescript(handle.read())
        self.repetitions = repetitions
        text = f'[scenario]\nname = "{name}"\ndescription = "{description}"\n'
        overrides = ["run.repetitions=%d" % repetitions]
        self.db.execute("insert into meta values ('software_version', ?)", (SOFTWARE_VERSION,))
        self.db.execute("insert into experiment values (1,?,?,?,?,?,?,?,?,?)", (
            name, description, f"experiments/paper/{name}.toml", text, json.dumps(overrides),
            fnv1a64_hex(text + "\n".join(overrides)), 1, SOFTWARE_VERSION,
            "2024-01-01T00:00:00Z"))
        self.next_point = 0

    def add_point(self, protocol: str, loops: int, classes: list[str], *, metric="nmse",
                  preset="lab", swept: dict[str, str], status="done", error=None) -> int:
        point_id = self.next_point
        self.next_point += 1
        label = " ".join(f"{k}={v}" for k, v in swept.items())
        self.db.execute("insert into points values (?,?,?,?,?,?,?,?,?,?)", (
            point_id, label, protocol, metric, loops, preset, self.repetitions,
            DIVERGENCE_THRESHOLD, status, error))
        self.db.executemany("insert into point_parameters values (?,?,?)",
                            [(point_id, k, v) for k, v in swept.items()])
        for loop_class in sorted(set(classes)):
            n_x, n_u, rho, noise = CLASSES[loop_class]
            self.db.execute("insert into loop_classes values (?,?,?,?,?,?)",
                            (point_id, loop_class, n_x, n_u, rho, noise))
            for age in range(1, MAX_AGE + 1):
                mse = scalar_mse(rho, noise, age)
                self.db.execute("insert into error_model values (?,?,?,?,?)",
                                (point_id, loop_class, age, mse, mse / noise))
        return point_id

    def add_theory(self, point_id: int, quantities: dict[str, float]) -> None:
        self.db.executemany("insert into theory values (?,?,?)",
                            [(point_id, q, v) for q, v in quantities.items()])

    def add_repetition(self, point_id: int, repetition: int, classes: list[str], rng, *,
                       aoi_per_loop, mse_per_loop, nmse_per_loop, lqg_per_loop, share_per_loop,
                       max_aoi: float, polling: bool, collisions: int = 0,
                       diverged_loop: int | None = None) -> None:
        """One repetition: per-loop rows and their network-wide means (paper eqs. simAoI,
        simMSE, simLQG average over loops)."""
        n = len(classes)
        deliveries_total = int(2000 * min(1.0, 0.2 + 0.05 * n))
        deliveries = [int(round(s * deliveries_total)) for s in share_per_loop]
        transmissions = [d + int(rng.integers(0, 20)) for d in deliveries]
        for loop in range(n):
            error_sq = mse_per_loop[loop] * (1.0 + 0.05 * rng.standard_normal())
            self.insert("loop_results", point_id=point_id, repetition=repetition, loop=loop + 1,
                        **{"class": classes[loop]}, mean_aoi=aoi_per_loop[loop],
                        mean_mse=mse_per_loop[loop], mean_nmse=nmse_per_loop[loop],
                        mean_estimation_error_sq=error_sq, mean_lqg_cost=lqg_per_loop[loop],
                        max_aoi=max_aoi, transmissions=transmissions[loop],
                        deliveries=deliveries[loop], collisions=collisions // max(n, 1),
                        link_losses=int(rng.integers(0, 5)), half_duplex_losses=0,
                        delivery_share=share_per_loop[loop])
        with np.errstate(over="ignore", invalid="ignore"):
            lqg = float(np.mean(lqg_per_loop))
        round_trips = sum(transmissions) if polling else 0
        divergence = None if diverged_loop is None else (
            f"loop {diverged_loop} ({classes[diverged_loop - 1]}) diverged at step 1234: "
            f"|x|^2 = {1.5 * DIVERGENCE_THRESHOLD:g}")
        self.insert("repetitions", point_id=point_id, repetition=repetition,
                    divergence=divergence, mean_aoi=float(np.mean(aoi_per_loop)),
                    mean_mse=float(np.mean(mse_per_loop)),
                    mean_nmse=float(np.mean(nmse_per_loop)),
                    mean_estimation_error_sq=float(np.mean(mse_per_loop)), mean_lqg_cost=lqg,
                    max_aoi=max_aoi,
                    transmissions=sum(transmissions) + (round_trips if polling else 150),
                    deliveries=sum(deliveries), collisions=collisions,
                    poll_round_trips=round_trips,
                    mean_poll_round_trip_ms=4.2 if polling else None,
                    max_poll_round_trip_ms=7.9 if polling else None,
                    poll_timeouts=3 if polling else 0, late_poll_answers=1 if polling else 0,
                    diverged=0 if diverged_loop is None else 1, steps_simulated=STEPS_SIMULATED)

    def replace_error_model(self, point_id: int, loop_class: str, nmse_by_age) -> None:
        """Set a class's nMSE at Δ = 1, 2, ... to `nmse_by_age` (mse = nMSE · tr Σ) in place of
        the model add_point wrote."""
        noise = CLASSES[loop_class][3]
        self.db.execute("delete from error_model where point_id=? and class=?",
                        (point_id, loop_class))
        self.db.executemany("insert into error_model values (?,?,?,?,?)",
                            [(point_id, loop_class, age, nmse * noise, nmse)
                             for age, nmse in enumerate(nmse_by_age, start=1)])

    def add_trace(self, point_id: int, repetition: int, loop: int, first_step: int,
                  age, state, estimate, control_input) -> None:
        state = np.asarray(state, dtype="<f8").reshape(len(age), -1)
        estimate = np.asarray(estimate, dtype="<f8").reshape(len(age), -1)
        control_input = np.asarray(control_input, dtype="<f8").reshape(len(age), -1)
        self.db.execute("insert into traces values (?,?,?,?,?,?,?,?,?,?,?)", (
            point_id, repetition, loop, first_step, len(age), state.shape[1],
            control_input.shape[1], np.asarray(age, dtype="<f8").tobytes(), state.tobytes(),
            estimate.tobytes(), control_input.tobytes()))

    def insert(self, table: str, **row) -> None:
        """One row by column name, so it follows the schema's column order."""
        self.db.execute(f"insert into {table} ({', '.join(row)}) "
                        f"values ({', '.join('?' * len(row))})", tuple(row.values()))

    def close(self) -> None:
        self.db.commit()
        self.db.close()


def fnv1a64_hex(text: str) -> str:
    """16 hex digits of FNV-1a 64 (the contract's scenario_hash; here of a stand-in text)."""
    h = 0xcbf29ce484222325
    for byte in text.encode():
        h = ((h ^ byte) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def repeating(names: list[str], n: int) -> list[str]:
    """Loop i (1-based) takes class names[(i-1) mod len] (paper: easy, mid, hard, easy, ...)."""
    return [names[i % len(names)] for i in range(n)]


def per_loop_from_age(classes, aoi, rng):
    """Per-loop MSE and nMSE at a loop's mean AoI from its class model (rounded down)."""
    mse, nmse = [], []
    for loop_class, age in zip(classes, aoi):
        _, _, rho, noise = CLASSES[loop_class]
        value = scalar_mse(rho, noise, max(1, int(age))) * (1.0 + 0.05 * rng.random())
        mse.append(value)
        nmse.append(value / noise)
    return mse, nmse


# ---------------------------------------------------------------------------- experiments
def write_random_access(path, repetitions, rng):
    """fig. ra_mean_aoi / ra_lqg_cost: aloha, slotted_aloha, adra × N = 2..15 (lab medium)."""
    store = StoreWriter(path, "random_access", "ALOHA, SA, ADRA with scalar loops", repetitions)
    for protocol in ("aloha", "slotted_aloha", "adra"):
        for n in range(2, 16):
            classes = repeating(["easy", "mid", "hard"], n)
            swept = {"protocol.name": protocol, "network.loops": str(n)}
            if protocol == "aloha" and n == 14:  # the failed point every store may contain
                store.add_point(protocol, n, classes, swept=swept, status="failed",
                                error="synthetic failure: medium preset rejected")
                continue
            point = store.add_point(protocol, n, classes, swept=swept)
            p = 1.0 / n
            theory = {"sa_optimal_mean_aoi": sa_mean_aoi(n, p)}
            if protocol == "slotted_aloha":
                theory.update(mean_aoi=sa_mean_aoi(n, p), access_probability=p)
            elif protocol == "adra":
                delta = max(2, int(round(1.2 * n)))
                p_adra = adra_best_p(n, delta)
                theory.update(mean_aoi=adra_mean_aoi(n, delta, p_adra),
                              access_probability=p_adra, age_threshold=delta + 1,
                              age_threshold_theory=delta)
            store.add_theory(point, theory)
            for repetition in range(repetitions):
                base = {"aloha": 3.0 * sa_mean_aoi(n, p), "slotted_aloha": 0.8 * sa_mean_aoi(n, p),
                        "adra": 0.8 * theory.get("mean_aoi", 1.0)}[protocol]
                aoi = [base * (1.0 + 0.1 * rng.standard_normal()) for _ in classes]
                aoi = [max(1.0, a) for a in aoi]
                mse, nmse = per_loop_from_age(classes, aoi, rng)
                lqg = [100.0 * m + 50.0 for m in mse]
                diverged_loop = None
                # SA diverges from N = 8 (up to 1e16, paper), ADRA at N = 15, ALOHA from N = 5.
                if ((protocol == "slotted_aloha" and n >= 8) or (protocol == "adra" and n == 15)
                        or (protocol == "aloha" and n >= 5)):
                    diverged_loop = 3
                    lqg[2] = math.inf if repetition == 0 else 1e16 * (1 + rng.random())
                max_aoi = 1900.0 if (protocol == "aloha" and n == 3 and repetition == 0) \
                    else float(int(5 * base))
                store.add_repetition(point, repetition, classes, rng, aoi_per_loop=aoi,
                                     mse_per_loop=mse, nmse_per_loop=nmse, lqg_per_loop=lqg,
                                     share_per_loop=[1.0 / n] * n, max_aoi=max_aoi,
                                     polling=False, collisions=int(300 * n),
                                     diverged_loop=diverged_loop)
    store.close()


# Shares of deliveries per class for the contention-free protocols (paper fig. fractions):
# RR and WiFresh equal, MEF and pMEF favour I_hard.
CLASS_WEIGHT = {"round_robin": {"easy": 1, "mid": 1, "hard": 1, "pendulum": 1},
                "wifresh": {"easy": 1, "mid": 1, "hard": 1, "pendulum": 1},
                "mef": {"easy": 0.6, "mid": 1.0, "hard": 1.6, "pendulum": 0.9},
                "pmef": {"easy": 0.7, "mid": 1.0, "hard": 1.5, "pendulum": 0.9}}


def contention_free_loops(protocol, n, classes, metric, rng):
    """Per-loop AoI, shares and costs shaped like paper figs. sch_*: RR (N+1)/2, MEF worse in
    AoI but better in MSE/LQG than RR, WiFresh lowest AoI, pMEF best MSE/LQG."""
    weights = np.array([CLASS_WEIGHT[protocol][c] for c in classes], dtype=float)
    if metric == "mse":  # raw MSE ranks the tiny-Σ pendulum last: it starves
        weights = np.array([0.05 if c == "pendulum" else w for c, w in zip(classes, weights)])
    shares = weights / weights.sum()
    slots_per_update = {"round_robin": 1.0, "mef": 1.5, "wifresh": 0.7, "pmef": 0.8}[protocol]
    aoi = [max(1.0, slots_per_update * (0.5 + 1.0 / (s * 2.0)) * (1 + 0.03 * rng.standard_normal()))
           for s in shares]
    if protocol == "round_robin":
        aoi = [(n + 1) / 2.0 * (1 + 0.01 * rng.standard_normal()) for _ in classes]
    mse, nmse = per_loop_from_age(classes, aoi, rng)
    # Shape like the paper (figs. sch_mse, sch_lqg_cost): control awareness lowers the error.
    awareness = {"round_robin": 1.0, "mef": 0.55, "wifresh": 0.8, "pmef": 0.62}[protocol]
    mse = [m * awareness for m in mse]
    nmse = [m * awareness for m in nmse]
    lqg = [100.0 * m + 20.0 for m in mse]
    return aoi, shares.tolist(), mse, nmse, lqg


def write_contention_free(path, repetitions, rng):
    """figs. sch_mean_aoi, sch_mse, sch_lqg_cost, fractions: RR, MEF, WiFresh, pMEF × N."""
    store = StoreWriter(path, "contention_free", "RR, MEF, WiFresh, pMEF", repetitions)
    for protocol in ("round_robin", "mef", "wifresh", "pmef"):
        for n in range(2, 16):
            classes = repeating(["easy", "mid", "hard"], n)
            swept = {"protocol.name": protocol, "network.loops": str(n)}
            if protocol == "mef" and n == 7:
                store.add_point(protocol, n, classes, swept=swept, status="failed",
                                error="synthetic failure: scheduler assertion")
                continue
            point = store.add_point(protocol, n, classes, swept=swept)
            theory = {"sa_optimal_mean_aoi": sa_mean_aoi(n, 1.0 / n)}
            if protocol == "round_robin":
                theory["mean_aoi"] = (n + 1) / 2.0
            store.add_theory(point, theory)
            for repetition in range(repetitions):
                aoi, shares, mse, nmse, lqg = contention_free_loops(protocol, n, classes,
                                                                    "nmse", rng)
                store.add_repetition(point, repetition, classes, rng, aoi_per_loop=aoi,
                                     mse_per_loop=mse, nmse_per_loop=nmse, lqg_per_loop=lqg,
                                     share_per_loop=shares, max_aoi=float(int(3 * max(aoi))),
                                     polling=protocol in ("wifresh", "pmef"))
    store.close()


def write_adra_threshold(path, repetitions, rng):
    """fig. adra: ADRA, ideal medium, N ∈ {3, 5, 7} × node δ = 2..26 (theory δ = 1..25)."""
    store = StoreWriter(path, "adra_threshold", "ADRA mean AoI against its threshold", repetitions)
    for n in (3, 5, 7):
        for node_delta in range(2, 27):
            classes = repeating(["easy", "mid", "hard"], n)
            swept = {"network.loops": str(n), "protocol.age_threshold": str(node_delta)}
            point = store.add_point("adra", n, classes, preset="ideal", swept=swept)
            delta = node_delta - 1
            p = adra_best_p(n, delta)
            theory_aoi = adra_mean_aoi(n, delta, p)
            store.add_theory(point, {"mean_aoi": theory_aoi, "access_probability": p,
                                     "age_threshold": node_delta, "age_threshold_theory": delta,
                                     "sa_optimal_mean_aoi": sa_mean_aoi(n, 1.0 / n)})
            for repetition in range(repetitions):
                aoi = [theory_aoi * (1 + 0.04 * rng.standard_normal()) for _ in classes]
                mse, nmse = per_loop_from_age(classes, aoi, rng)
                store.add_repetition(point, repetition, classes, rng, aoi_per_loop=aoi,
                                     mse_per_loop=mse, nmse_per_loop=nmse,
                                     lqg_per_loop=[100 * m for m in mse],
                                     share_per_loop=[1.0 / n] * n, max_aoi=4 * theory_aoi,
                                     polling=False, collisions=100)
    store.close()


def simulate_scalar_loop(spectral_radius, steps, success_probability, rng):
    """A scalar loop x+ = A x + u + w (Σ = 1) with an estimator that propagates its estimate
    between deliveries, so e = x − x̂ has variance Σ_{d<=Δ} A^{2(d-1)}
    (paper fig. error_distr).
    Returns age, state, estimate, input, each of length `steps`."""
    a = spectral_radius
    gain = a - 0.3  # u = −K x̂ with closed-loop pole 0.3
    x, x_hat, age = 0.0, 0.0, 1
    ages, states, estimates, inputs = [], [], [], []
    for _ in range(steps):
        u = -gain * x_hat
        ages.append(age)
        states.append(x)
        estimates.append(x_hat)
        inputs.append(u)
        w = rng.standard_normal()
        x_next = a * x + u + w
        if rng.random() < success_probability:  # the update x[t] arrives: Δ = 1 next step
            x_hat = a * x + u
            age = 1
        else:
            x_hat = a * x_hat + u
            age += 1
        x = x_next
    return ages, states, estimates, inputs


def write_estimation_error(path, repetitions, rng):
    """figs. error_distr, state_evol: 6 loops a10/a12 under slotted ALOHA, loops 1, 2 traced."""
    store = StoreWriter(path, "estimation_error", "Estimation error against AoI", repetitions)
    classes = repeating(["a10", "a12"], 6)
    point = store.add_point("slotted_aloha", 6, classes, swept={})
    store.add_theory(point, {"mean_aoi": sa_mean_aoi(6, 1 / 6), "access_probability": 1 / 6,
                             "sa_optimal_mean_aoi": sa_mean_aoi(6, 1 / 6)})
    for repetition in range(repetitions):
        aoi = [9.0 + rng.standard_normal() for _ in classes]
        mse, nmse = per_loop_from_age(classes, aoi, rng)
        store.add_repetition(point, repetition, classes, rng, aoi_per_loop=aoi,
                             mse_per_loop=mse, nmse_per_loop=nmse,
                             lqg_per_loop=[100 * m for m in mse], share_per_loop=[1 / 6] * 6,
                             max_aoi=60.0, polling=False, collisions=500)
        for loop in (1, 2):
            a = CLASSES[classes[loop - 1]][2]
            trace = simulate_scalar_loop(a, STEPS_SIMULATED, 0.4, rng)
            store.add_trace(point, repetition, loop, 1, *trace)
    store.close()


PENDULUM_LOOPS = (2, 5, 8, 11, 14)


def write_pendulum(path, repetitions, rng, *, name="pendulum", protocols=None, metric="nmse"):
    """fig. mses_pend (and the raw-MSE starvation claim): 15 loops easy, pendulum, hard."""
    protocols = protocols or ("round_robin", "mef", "wifresh", "pmef")
    store = StoreWriter(path, name, f"Inverted pendulum case study, metric {metric}", repetitions)
    classes = repeating(["easy", "pendulum", "hard"], 15)
    for protocol in protocols:
        point = store.add_point(protocol, 15, classes, metric=metric,
                                swept={"protocol.name": protocol})
        store.add_theory(point, {"sa_optimal_mean_aoi": sa_mean_aoi(15, 1 / 15)})
        for repetition in range(repetitions):
            aoi, shares, mse, nmse, lqg = contention_free_loops(protocol, 15, classes, metric, rng)
            diverged = None
            if metric == "mse":  # starved pendulums fall over
                lqg = [math.inf if c == "pendulum" else v for c, v in zip(classes, lqg)]
                diverged = 2
            store.add_repetition(point, repetition, classes, rng, aoi_per_loop=aoi,
                                 mse_per_loop=mse, nmse_per_loop=nmse, lqg_per_loop=lqg,
                                 share_per_loop=shares, max_aoi=float(int(3 * max(aoi))),
                                 polling=protocol in ("wifresh", "pmef"), diverged_loop=diverged)
    return store


def pendulum_trace(steps, band_rad, rng):
    """A plausible IP trace: AR(1) angle φ (rad) and cart position ξ (m);
    x = [ξ, ξ̇, φ, φ̇]."""
    phi = np.zeros(steps)
    xi = np.zeros(steps)
    for t in range(1, steps):
        phi[t] = 0.97 * phi[t - 1] + band_rad * 0.25 * rng.standard_normal()
        xi[t] = 0.995 * xi[t - 1] + 0.004 * rng.standard_normal()
    state = np.column_stack([xi, np.gradient(xi) * 100, phi, np.gradient(phi) * 100])
    estimate = state + 1e-3 * rng.standard_normal(state.shape)
    age = 1 + rng.geometric(0.5, steps) - 1
    control_input = (-50.0 * phi - 5.0 * xi).reshape(-1, 1)
    return age.astype(float), state, estimate, control_input


def write_pendulum_trajectories(path, repetitions, rng):
    """figs. angle_traj, pos_traj: MEF and pMEF, pendulum loops traced for steps 500..2500."""
    store = write_pendulum(path, repetitions, rng, name="pendulum_trajectories",
                           protocols=("mef", "pmef"))
    for point in (0, 1):
        band_rad = math.radians(0.8 if point == 1 else 2.0)  # pMEF tighter than MEF
        for repetition in range(repetitions):
            for loop in PENDULUM_LOOPS:
                trace = pendulum_trace(2001, band_rad, rng)
                store.add_trace(point, repetition, loop, 500, *trace)
    store.close()


# ------------------------------------------------------------------- controlled stores
# Stores whose KPI values are set by hand rather than shaped like the paper, so that a test
# knows by construction what a claim rule (tools/paper/claims.py) must decide from them
# (tests/tools/test_claims.py).

@dataclass
class KpiPoint:
    """One done point whose repetitions all carry the same KPI values, in every loop alike, so
    the point's network means are exactly these values."""

    protocol: str
    loops: int
    mean_aoi: float = 5.0
    mean_mse: float = 2.0
    mean_lqg_cost: float = 100.0
    max_aoi: float = 20.0
    classes: tuple[str, ...] = ("easy", "mid", "hard")  # loop i takes classes[(i-1) mod len]
    # Share of all deliveries per class, split evenly over the class's loops; None: every loop
    # the same share. A class left out gets no deliveries.
    class_shares: dict[str, float] | None = None
    class_nmse: dict[str, float] = field(default_factory=dict)  # per-loop nMSE; else mean_mse
    # The first `diverged` repetitions diverge: flagged, and the first loop of
    # `diverging_class` (None: loop 1) has an infinite LQG cost, so the network's is inf too.
    diverged: int = 0
    diverging_class: str | None = None
    theory: dict[str, float] = field(default_factory=dict)
    metric: str = "nmse"


def loop_shares(classes: list[str], class_shares: dict[str, float] | None) -> list[float]:
    """Per-loop delivery shares that add up to `class_shares` per class (see KpiPoint)."""
    if class_shares is None:
        return [1.0 / len(classes)] * len(classes)
    return [class_shares.get(c, 0.0) / classes.count(c) for c in classes]


def open_kpi_store(path: str, experiment: str, points: list[KpiPoint],
                   repetitions: int = 3) -> tuple[StoreWriter, list[int]]:
    """A store of `experiment` holding exactly `points`, still open (for traces or error
    models), and their point ids."""
    store = StoreWriter(path, experiment, "controlled KPI values", repetitions)
    rng = np.random.default_rng(0)  # only for columns no claim reads (transmissions, ‖e‖²)
    point_ids = []
    for spec in points:
        classes = repeating(list(spec.classes), spec.loops)
        n = len(classes)
        point_id = store.add_point(spec.protocol, spec.loops, classes, metric=spec.metric,
                                   swept={"protocol.name": spec.protocol,
                                          "network.loops": str(spec.loops)})
        if spec.theory:
            store.add_theory(point_id, spec.theory)
        nmse = [spec.class_nmse.get(c, spec.mean_mse) for c in classes]
        for repetition in range(repetitions):
            lqg = [spec.mean_lqg_cost] * n
            diverged_loop = None
            if repetition < spec.diverged:
                diverged_loop = classes.index(spec.diverging_class or classes[0]) + 1
                lqg[diverged_loop - 1] = math.inf
            store.add_repetition(point_id, repetition, classes, rng,
                                 aoi_per_loop=[spec.mean_aoi] * n,
                                 mse_per_loop=[spec.mean_mse] * n, nmse_per_loop=nmse,
                                 lqg_per_loop=lqg,
                                 share_per_loop=loop_shares(classes, spec.class_shares),
                                 max_aoi=spec.max_aoi,
                                 polling=spec.protocol in ("wifresh", "pmef"),
                                 diverged_loop=diverged_loop)
        point_ids.append(point_id)
    return store, point_ids


def write_kpi_store(path: str, experiment: str, points: list[KpiPoint],
                    repetitions: int = 3) -> None:
    """open_kpi_store, closed at once."""
    open_kpi_store(path, experiment, points, repetitions)[0].close()


def add_pendulum_trace(store: StoreWriter, point_id: int, repetition: int, loop: int, *,
                       angle_deg: float, position_m: float, first_step: int = 500,
                       steps: int = 2001, outside_angle_deg: float = 0.0) -> None:
    """A pendulum trace (x = [ξ, ξ̇, φ, φ̇]) whose |φ| peaks at exactly angle_deg and |ξ| at
    position_m within steps 500..2500 (figs. angle_traj, pos_traj); at steps outside that
    window |φ| is outside_angle_deg."""
    k = np.arange(steps)
    wave = np.sin(2 * np.pi * k / 400)  # |wave| = 1 at k = 100, 300, ...
    phi = math.radians(angle_deg) * wave
    window = (first_step + k >= 500) & (first_step + k <= 2500)
    phi[~window] = math.radians(outside_angle_deg)
    xi = position_m * wave
    state = np.column_stack([xi, np.zeros(steps), phi, np.zeros(steps)])
    store.add_trace(point_id, repetition, loop, first_step, np.ones(steps), state, state,
                    np.zeros((steps, 1)))


WRITERS = {
    "random_access": write_random_access,
    "contention_free": write_contention_free,
    "adra_threshold": write_adra_threshold,
    "estimation_error": write_estimation_error,
    "pendulum": lambda path, r, rng: write_pendulum(path, r, rng).close(),
    "pendulum_trajectories": write_pendulum_trajectories,
    "pendulum_raw_mse": lambda path, r, rng: write_pendulum(
        path, r, rng, name="pendulum_raw_mse", protocols=("mef", "pmef"), metric="mse").close(),
}


def write_all(out_dir: str, repetitions: int = 4, only=None, seed: int = 7) -> list[str]:
    os.makedirs(out_dir, exist_ok=True)
    written = []
    for experiment, writer in WRITERS.items():
        if only and experiment not in only:
            continue
        path = os.path.join(out_dir, f"{experiment}.sqlite")
        writer(path, repetitions, np.random.default_rng(seed))
        written.append(path)
    return written


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("--repetitions", type=int, default=4)
    parser.add_argument("--only", nargs="*", choices=sorted(WRITERS))
    args = parser.parse_args()
    for path in write_all(args.out_dir, args.repetitions, args.only):
        print(path)


if __name__ == "__main__":
    main()
