#!/usr/bin/env python3
"""The testbed against the simulator at the paper's size (issue 14, "Agreement with the
simulator").

  tools/testbed/agreement.py [--ncsmac build/release/apps/ncsmac/ncsmac]
      [--repetitions 3] [--sim-repetitions 20] [--duration-s 30] [--time-scale 1]
      [--protocols round_robin,mef,wifresh,pmef] [--loops 15]
      [--markdown docs/testbed-agreement.md] [--figure docs/figures/testbed_agreement.png]
      [--db-dir DIR [--resume]] [--json OUT.json] [-- EXTRA TESTBED OPTIONS...]

For each protocol, the scenario experiments/paper/contention_free.toml at N loops runs
  - in the simulator: `ncsmac run --json`, --sim-repetitions repetitions, whose 99 % t
    interval of the mean (the CLI's) is the reference;
  - on the testbed: `ncsmac testbed --db`, --repetitions repetitions in real time (at
    --time-scale S every scenario duration lasts 1/S in real time; the KPIs are in scenario
    time), read back from its store, with its own 99 % t interval when it has two or more.
The evaluation window is the paper's proportions (the first and last sixth of the run cut:
5 s of 30 s each side, steps 501..2500 at 30 s). The table says, per KPI (mean AoI, MSE,
LQG cost), whether the testbed's mean lies inside the simulator's interval and the gap in
per cent, and beside it what the timing explains the gaps with: deliveries, poll round
trips and their mean duration, the timing report's slot-start error, poll round trip and
sampling-to-controller delay, and the load average during the runs. The figure shows the
three KPIs per protocol, the simulator's interval as a bar and the testbed's repetitions as
points. The stores stay in --db-dir when given (`ncsmac report` reads them); with --resume
the testbed's stores there are kept and `ncsmac testbed` runs only the repetitions they lack,
for the same --repetitions (a store refuses another count: it is part of the --set list);
the simulator is always run again (it is deterministic). Run it with Debian's python3
(/usr/bin/python3: matplotlib).
"""
import argparse
import json
import math
import os
import sqlite3
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENARIO = os.path.join(ROOT, "experiments", "paper", "contention_free.toml")
KPIS = (("mean_aoi", "mean AoI"), ("mean_mse", "mean MSE"), ("mean_lqg_cost", "mean LQG cost"))
LABELS = {"round_robin": "RR", "mef": "MEF", "wifresh": "WiFresh", "pmef": "pMEF"}

# Two-sided 99 % Student t quantiles t_{0.995, dof}: the same intervals as the CLI's
# (sim/confidence_interval), for the testbed's few repetitions.
T995 = {1: 63.657, 2: 9.925, 3: 5.841, 4: 4.604, 5: 4.032, 6: 3.707, 7: 3.499, 8: 3.355,
        9: 3.250, 10: 3.169, 15: 2.947, 19: 2.861, 20: 2.845, 30: 2.750}


def t995(dof):
    return T995.get(dof) or T995[max(k for k in T995 if k <= dof)]


def interval(values):
    """Mean and 99 % half-width (None below two values)."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, None
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    return mean, t995(n - 1) * sd / math.sqrt(n)


def scenario_sets(protocol, loops, duration_s):
    steps = int(round(duration_s * 100))  # T_s = 10 ms in every loop class here
    cut = steps // 6
    return ["--set", f"network.loops={loops}", "--set", f"protocol.name={protocol}",
            "--set", f"run.duration_s={duration_s:g}",
            "--set", f"run.evaluation_first_step={cut + 1}",
            "--set", f"run.evaluation_last_step={steps - cut}"]


SIM_COLUMNS = ("mean_aoi", "mean_mse", "mean_lqg_cost", "deliveries", "poll_round_trips",
               "mean_poll_round_trip_ms", "poll_timeouts")


def simulate(ncsmac, sets, repetitions):
    """The simulator's 99 % t intervals of the mean (the CLI's), and its per-repetition KPIs:
    repetition r has the seed and random streams of the testbed's repetition r."""
    with tempfile.TemporaryDirectory() as tmp:
        db = os.path.join(tmp, "sim.sqlite")
        subprocess.run([ncsmac, "run", SCENARIO, *sets, "--set", f"run.repetitions={repetitions}",
                        "--quiet", "--db", db], check=True, stdout=subprocess.DEVNULL)
        store = sqlite3.connect(db)
        rows = store.execute(f"SELECT {', '.join(SIM_COLUMNS)} FROM repetitions "
                             "ORDER BY repetition").fetchall()
        store.close()
    # A mean poll round trip is NULL where no poll was made (the beacon protocols): 0.
    per_rep = {c: [r[i] if r[i] is not None else 0.0 for r in rows]
               for i, c in enumerate(SIM_COLUMNS)}
    result = {c: interval(values) for c, values in per_rep.items()}
    result["per_repetition"] = per_rep
    return result


def paired_gap(sim_values, tb_values):
    """Mean and 99 % half-width of the testbed's per-repetition gap (%) to the simulator's
    repetition with the same seed: the same plant noise, phases and jitter, so what is left
    is what real time changed."""
    gaps = [100.0 * (t - s) / s for s, t in zip(sim_values, tb_values)]
    return interval(gaps)


def testbed(ncsmac, sets, repetitions, time_scale, db, extra, resume):
    if os.path.exists(db) and not resume:
        os.remove(db)
    # The load average around the run, kept beside the store for a --resume that runs nothing.
    load_file = db + ".load.json"
    loads = json.load(open(load_file)) if resume and os.path.exists(load_file) else []
    load_before = os.getloadavg()[0]
    started = time.monotonic()
    subprocess.run([ncsmac, "testbed", SCENARIO, *sets, "--set", f"run.repetitions={repetitions}",
                    "--time-scale", f"{time_scale:g}", "--db", db, "--quiet", *extra],
                   check=True, stdout=subprocess.DEVNULL)
    if time.monotonic() - started > 2 or not loads:  # it ran repetitions
        loads.append([load_before, os.getloadavg()[0]])
        with open(load_file, "w") as out:
            json.dump(loads, out)
    load_before, load_after = min(l[0] for l in loads), max(l[1] for l in loads)
    store = sqlite3.connect(db)
    columns = ("mean_aoi", "mean_mse", "mean_lqg_cost", "deliveries", "poll_round_trips",
               "mean_poll_round_trip_ms", "poll_timeouts")
    rows = store.execute(f"SELECT {', '.join(columns)} FROM repetitions").fetchall()
    per_rep = {c: [r[i] for r in rows] for i, c in enumerate(columns)}
    # Timing: the repetitions' p50 / p99 averaged, the max of their max (real-time µs).
    timing = {}
    for q in ("air.slot_start_error", "gateway.poll_round_trip", "controller.sample_to_controller",
              "plant.timer_lateness"):
        got = store.execute("SELECT avg(p50_us), avg(p99_us), max(max_us) FROM testbed_timing "
                            "WHERE quantity = ? AND count > 0", (q,)).fetchone()
        if got and got[0] is not None:
            timing[q] = got
    counters = dict(store.execute("SELECT counter, sum(value) FROM testbed_counters GROUP BY counter"))
    return {"per_repetition": per_rep, "timing": timing, "load": (load_before, load_after),
            "overloaded": sum(v for k, v in counters.items() if k.endswith(".overloaded_timers")),
            "inputs_missed": counters.get("plant.inputs_missed", 0),
            "late_starts": counters.get("air.late_starts", 0),
            "frames_heard": counters.get("air.frames_heard", 0)}


def verdict(tb_mean, sim_mean, sim_half):
    gap = 100.0 * (tb_mean - sim_mean) / sim_mean
    inside = abs(tb_mean - sim_mean) <= sim_half
    return gap, inside


def markdown(results, args):
    command = " ".join(["tools/testbed/agreement.py", *sys.argv[1:]])
    lines = ["# The testbed against the simulator", "",
             f"Written by `{command}` on {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; "
             "what the gaps mean: [testbed.md](testbed.md#agreement-with-the-simulator-n--15).",
             "", "![KPIs per protocol: the simulator's 99 % interval and the testbed's "
             "repetitions](figures/testbed_agreement.png)", "",
             f"N = {args.loops}, {args.duration_s:g} s per repetition (steps "
             f"{int(args.duration_s * 100) // 6 + 1}..{int(args.duration_s * 100) - int(args.duration_s * 100) // 6}"
             f" evaluated), simulator {args.sim_repetitions} repetitions (99 % interval of the "
             f"mean), testbed {args.repetitions} repetitions at --time-scale {args.time_scale:g}"
             + (f", testbed options `{' '.join(args.extra)}`" if args.extra else "") + ".", "",
             "| protocol | KPI | simulator (99 % CI) | testbed mean (99 % CI) | gap | inside | "
             "gap to the same repetitions (99 % CI) |",
             "|---|---|---:|---:|---:|---|---:|"]
    for protocol, r in results.items():
        for key, label in KPIS:
            sim_mean, sim_half = r["sim"][key]
            tb_mean, tb_half = interval(r["testbed"]["per_repetition"][key])
            gap, inside = verdict(tb_mean, sim_mean, sim_half)
            tb_text = f"{tb_mean:.4g}" + (f" ± {tb_half:.3g}" if tb_half is not None else "")
            pair_mean, pair_half = paired_gap(r["sim"]["per_repetition"][key],
                                              r["testbed"]["per_repetition"][key])
            pair_text = f"{pair_mean:+.2f} %" + (f" ± {pair_half:.2f}" if pair_half is not None else "")
            lines.append(f"| {LABELS.get(protocol, protocol)} | {label} | {sim_mean:.4g} ± "
                         f"{sim_half:.3g} | {tb_text} | {gap:+.1f} % | {'yes' if inside else 'no'} | "
                         f"{pair_text} |")
    lines += ["", "What the timing says (testbed means over its repetitions; real-time ms, p50 / "
              "p99 of the repetitions averaged, max of all):", "",
              "| protocol | deliveries sim / testbed | poll round trips sim / testbed | mean poll round"
              " trip ms sim / testbed | slot-start error | poll round trip (real) | sampling → "
              "controller | frames late at the air | timers ≥ T_s late | inputs missed | load avg |",
              "|---|---:|---:|---:|---|---|---|---:|---:|---:|---|"]
    for protocol, r in results.items():
        tb = r["testbed"]
        pr = tb["per_repetition"]

        def mean(k):
            return sum(pr[k]) / len(pr[k])

        def timing(q):
            t = tb["timing"].get(q)
            return "—" if not t else f"{t[0] / 1e3:.2f} / {t[1] / 1e3:.2f} / {t[2] / 1e3:.2f}"

        polled = r["sim"]["poll_round_trips"][0] > 0
        lines.append(
            f"| {LABELS.get(protocol, protocol)} | {r['sim']['deliveries'][0]:.1f} / {mean('deliveries'):.1f} | "
            + (f"{r['sim']['poll_round_trips'][0]:.1f} / {mean('poll_round_trips'):.1f} | "
               f"{r['sim']['mean_poll_round_trip_ms'][0]:.2f} / {mean('mean_poll_round_trip_ms'):.2f} | "
               if polled else "— | — | ")
            + f"{timing('air.slot_start_error')} | {timing('gateway.poll_round_trip')} | "
            f"{timing('controller.sample_to_controller')} | {tb['late_starts']} of {tb['frames_heard']} | "
            f"{tb['overloaded']} | {tb['inputs_missed']} | "
            f"{tb['load'][0]:.1f} → {tb['load'][1]:.1f} |")
    return "\n".join(lines) + "\n"


def figure(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(KPIS), figsize=(4 * len(KPIS), 3.4))
    names = list(results)
    for ax, (key, label) in zip(axes, KPIS):
        for x, protocol in enumerate(names):
            sim_mean, sim_half = results[protocol]["sim"][key]
            ax.errorbar(x - 0.12, sim_mean, yerr=sim_half, fmt="s", color="tab:blue", capsize=4,
                        label="simulator (99 % CI)" if x == 0 else None)
            values = results[protocol]["testbed"]["per_repetition"][key]
            ax.plot([x + 0.12] * len(values), values, "o", color="tab:red", alpha=0.6,
                    label="testbed repetitions" if x == 0 else None)
            tb_mean, _ = interval(values)
            ax.plot([x + 0.05, x + 0.19], [tb_mean] * 2, "-", color="tab:red")
        ax.set_xticks(range(len(names)), [LABELS.get(p, p) for p in names])
        ax.set_title(label)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    fig.savefig(path, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ncsmac", default=os.path.join(ROOT, "build/release/apps/ncsmac/ncsmac"))
    parser.add_argument("--repetitions", type=int, default=3)
    parser.add_argument("--sim-repetitions", type=int, default=20)
    parser.add_argument("--duration-s", type=float, default=30.0)
    parser.add_argument("--time-scale", type=float, default=1.0)
    parser.add_argument("--loops", type=int, default=15)
    parser.add_argument("--protocols", default="round_robin,mef,wifresh,pmef")
    parser.add_argument("--markdown", help="write the tables here (default: stdout only)")
    parser.add_argument("--figure", help="write the figure here (PNG)")
    parser.add_argument("--db-dir", help="keep the testbed's stores here")
    parser.add_argument("--resume", action="store_true",
                        help="keep the testbed stores in --db-dir and run only what they lack")
    parser.add_argument("--json", help="also write every figure here")
    parser.add_argument("extra", nargs="*", help="options for `ncsmac testbed` (after --)")
    args = parser.parse_args()
    db_dir = args.db_dir or tempfile.mkdtemp(prefix="ncsmac-agreement-")
    os.makedirs(db_dir, exist_ok=True)
    results = {}
    started = time.monotonic()
    for protocol in args.protocols.split(","):
        sets = scenario_sets(protocol, args.loops, args.duration_s)
        results[protocol] = {
            "sim": simulate(args.ncsmac, sets, args.sim_repetitions),
            "testbed": testbed(args.ncsmac, sets, args.repetitions, args.time_scale,
                               os.path.join(db_dir, f"testbed_{protocol}.sqlite"), args.extra,
                               args.resume)}
        print(f"{protocol}: done after {time.monotonic() - started:.0f} s", file=sys.stderr)
    text = markdown(results, args)
    print(text)
    if args.markdown:
        with open(args.markdown, "w") as out:
            out.write(text)
    if args.json:
        with open(args.json, "w") as out:
            json.dump({k: {"sim": v["sim"], "testbed": v["testbed"]} for k, v in results.items()},
                      out, indent=1)
    if args.figure:
        figure(results, args.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main())
