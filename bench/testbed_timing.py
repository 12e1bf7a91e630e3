#!/usr/bin/env python3
"""Real-time figures of the testbed (issue 14's targets), from `ncsmac testbed`'s own store.

  bench/testbed_timing.py [--ncsmac build/release/apps/ncsmac/ncsmac] [--duration-s 10]
                          [--protocol round_robin] [--label TEXT] [--json OUT.json]
                          [-- EXTRA TESTBED OPTIONS...]

Runs two configurations of experiments/paper/contention_free.toml in real time
(--time-scale 1), one repetition each:
  - N = 15, one process per plant, controller and radio (the paper's lab);
  - N = 100, grouped (--loops-per-process 25: four processes per role).
and prints, for each, p50 / p99 / max of the slot-start error (the air's measure of a node's
data-frame start against the gateway's beacon grid), of the sampling-instant lateness (the
plants' timers) and of every process's timer lateness, the sampling instants missed (a plant
timer that fired one sampling period or more late: its sample went out after the next
instant was due) and the inputs the plants missed, with the load average before and after
each run, and the frames that reached the air after their timed start (late: begun on
arrival). Targets: N = 15 p99 slot-start error < 0.5 ms and no sampling instant missed;
N = 100 grouped p99 < 1 ms. Options after `--` go to `ncsmac testbed` unchanged (e.g.
`-- --rt-priority 10`), so a lever can be measured against the run without it.

The figures depend on what else the machine runs: record them with the load average, and
take only figures from a quiet machine (load average well below the core count) as the
testbed's own.
"""
import argparse
import json
import os
import sqlite3
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIO = os.path.join(ROOT, "experiments", "paper", "contention_free.toml")
CONFIGS = (("N = 15, one process per loop", 15, 1), ("N = 100, grouped by 25", 100, 25))
QUANTITIES = (("slot-start error", "air.slot_start_error"),
              ("frame start lateness at the air", "air.start_lateness"),
              ("sampling-instant lateness", "plant.timer_lateness"),
              ("radio timer lateness", "radio.timer_lateness"),
              ("air timer lateness", "air.timer_lateness"),
              ("gateway timer lateness", "gateway.timer_lateness"),
              ("sampling to controller", "controller.sample_to_controller"))


def run(ncsmac, loops, group, duration_s, protocol, extra):
    """One real-time repetition; its timing rows, counters and the load averages around it."""
    steps = int(round(duration_s * 100))
    with tempfile.TemporaryDirectory() as tmp:
        db = os.path.join(tmp, "timing.sqlite")
        load_before = os.getloadavg()
        started = time.monotonic()
        subprocess.run(
            [ncsmac, "testbed", SCENARIO, "--set", f"network.loops={loops}",
             "--set", f"protocol.name={protocol}", "--set", f"run.duration_s={duration_s}",
             "--set", f"run.evaluation_first_step={steps // 10 + 1}",
             "--set", f"run.evaluation_last_step={steps - steps // 10}",
             "--set", "run.repetitions=1", "--time-scale", "1",
             "--loops-per-process", str(group), "--db", db, "--quiet", *extra],
            check=True, stdout=subprocess.DEVNULL)
        wall_s = time.monotonic() - started
        load_after = os.getloadavg()
        store = sqlite3.connect(db)
        timing = {q: {"count": c, "p50_us": p50, "p99_us": p99, "max_us": mx}
                  for q, c, p50, p99, mx in store.execute(
                      "SELECT quantity, count, p50_us, p99_us, max_us FROM testbed_timing")}
        counters = dict(store.execute("SELECT counter, value FROM testbed_counters"))
        aoi = store.execute("SELECT mean_aoi FROM repetitions").fetchone()[0]
    return {"loops": loops, "loops_per_process": group, "duration_s": duration_s,
            "protocol": protocol, "extra_options": extra, "wall_s": round(wall_s, 1),
            "load_before": [round(x, 2) for x in load_before],
            "load_after": [round(x, 2) for x in load_after], "timing": timing,
            "missed_sampling_instants": counters.get("plant.overloaded_timers", 0),
            "inputs_missed": counters.get("plant.inputs_missed", 0),
            "late_starts": counters.get("air.late_starts", 0),
            "frames_heard": counters.get("air.frames_heard", 0),
            "overloaded_timers": {k: v for k, v in counters.items()
                                  if k.endswith(".overloaded_timers")},
            "mean_aoi": aoi}


def fmt_row(t):
    if not t or not t["count"]:
        return "—"
    return f"{t['p50_us'] / 1e3:.3f} / {t['p99_us'] / 1e3:.3f} / {t['max_us'] / 1e3:.3f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ncsmac", default=os.path.join(ROOT, "build/release/apps/ncsmac/ncsmac"))
    parser.add_argument("--duration-s", type=float, default=10.0,
                        help="scenario (= real) seconds per run (default 10)")
    parser.add_argument("--protocol", default="round_robin",
                        help="a beacon protocol, so that slot starts exist (default round_robin)")
    parser.add_argument("--label", default="", help="a name for this measurement in the output")
    parser.add_argument("--json", help="also write every figure here")
    parser.add_argument("extra", nargs="*", help="options for `ncsmac testbed` (after --)")
    args = parser.parse_args()
    results = [dict(run(args.ncsmac, loops, group, args.duration_s, args.protocol, args.extra),
                    name=name) for name, loops, group in CONFIGS]
    print(f"## {args.label or 'testbed timing'}: {args.protocol}, {args.duration_s:g} s each, "
          f"options {' '.join(args.extra) or '(none)'}\n")
    print("ms, p50 / p99 / max | " + " | ".join(r["name"] for r in results))
    print("|---|" + "---|" * len(results))
    for label, quantity in QUANTITIES:
        print(f"| {label} | " + " | ".join(fmt_row(r["timing"].get(quantity)) for r in results) + " |")
    print("| sampling instants missed | " +
          " | ".join(str(r["missed_sampling_instants"]) for r in results) + " |")
    print("| plant inputs missed | " + " | ".join(str(r["inputs_missed"]) for r in results) + " |")
    print("| frames late at the air (of all heard) | " +
          " | ".join(f"{r['late_starts']} of {r['frames_heard']}" for r in results) + " |")
    print("| load average before → after (1 min) | " +
          " | ".join(f"{r['load_before'][0]:.2f} → {r['load_after'][0]:.2f}" for r in results) + " |")
    print("| mean AoI | " + " | ".join(f"{r['mean_aoi']:.2f}" for r in results) + " |")
    if args.json:
        with open(args.json, "w") as out:
            json.dump({"label": args.label, "nproc": os.cpu_count(), "runs": results}, out, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
