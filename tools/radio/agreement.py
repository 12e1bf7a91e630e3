#!/usr/bin/env python3
"""KPIs through the GNU Radio virtual air against the testbed's virtual air and the simulator
(issue 15, docs/radios.md "Agreement").

  tools/radio/agreement.py [--ncsmac build/release/apps/ncsmac/ncsmac] [--loops 4 15]
      [--protocols round_robin,pmef] [--duration-s 10] [--repetitions 1]
      [--sim-repetitions 20] [--markdown docs/radios.md] [--json OUT.json] [--from-json IN]

For each protocol and N, experiments/paper/contention_free.toml with the gmsk medium preset
(the GMSK stack's airtimes and measured capture rule, docs/calibration.md) runs
  - in the simulator: `ncsmac run --json`, its mean and 99 % interval over --sim-repetitions;
  - on the testbed with its own virtual air (`ncsmac testbed`, packet-level medium with the
    same preset) and with the GNU Radio flowgraph (`ncsmac testbed --radio gnuradio`:
    sample-level channel, GMSK PHY), --repetitions each, in real time, read from their stores.
The evaluation window cuts the first and last sixth of the run (the paper's proportions).
Beside the KPIs: deliveries and collisions (data frames sent and not decoded), poll round
trips and their mean, and for the flowgraph the gateway's CRC failures, the mixer's largest
lag behind the wall clock and the timer lateness of the gateway's and nodes' blocks; the load
average around each run. With --markdown the table replaces the part of that file between
the markers <!-- radio-agreement --> and <!-- /radio-agreement -->. Debian's /usr/bin/python3.
"""
import argparse
import json
import os
import re
import sqlite3
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENARIO = os.path.join(ROOT, "experiments", "paper", "contention_free.toml")
LABELS = {"round_robin": "RR", "mef": "MEF", "wifresh": "WiFresh", "pmef": "pMEF"}
COLUMNS = ("mean_aoi", "mean_mse", "mean_lqg_cost", "deliveries", "collisions",
           "poll_round_trips", "mean_poll_round_trip_ms")
BEGIN, END = "<!-- radio-agreement -->", "<!-- /radio-agreement -->"


def scenario_sets(protocol, loops, duration_s):
    steps = int(round(duration_s * 100))  # T_s = 10 ms in every loop class here
    cut = steps // 6
    return ["--set", f"network.loops={loops}", "--set", f"protocol.name={protocol}",
            "--set", "medium.preset=gmsk", "--set", f"run.duration_s={duration_s:g}",
            "--set", f"run.evaluation_first_step={cut + 1}",
            "--set", f"run.evaluation_last_step={steps - cut}"]


def simulate(ncsmac, sets, repetitions):
    out = subprocess.run([ncsmac, "run", SCENARIO, *sets, "--set", f"run.repetitions={repetitions}",
                          "--json", "--quiet"], check=True, capture_output=True, text=True).stdout
    network = json.loads(out)["network"]
    return {k: network[k]["mean"] for k in COLUMNS if k in network}


def testbed(ncsmac, sets, repetitions, radio, db):
    if os.path.exists(db):
        os.remove(db)
    load_before = os.getloadavg()[0]
    subprocess.run([ncsmac, "testbed", SCENARIO, *sets, "--set", f"run.repetitions={repetitions}",
                    "--radio", radio, "--db", db, "--quiet"], check=True, stdout=subprocess.DEVNULL)
    store = sqlite3.connect(db)
    rows = store.execute(f"SELECT {', '.join(COLUMNS)} FROM repetitions").fetchall()
    result = {c: sum(r[i] or 0 for r in rows) / len(rows) for i, c in enumerate(COLUMNS)}
    counters = dict(store.execute(
        "SELECT counter, sum(value) FROM testbed_counters GROUP BY counter").fetchall())
    reps = len(rows)
    result["crc_failed"] = counters.get("air.gateway_crc_failed", 0) / reps
    result["max_lag_ms"] = counters.get("air.mixer_max_lag_us", 0) / 1e3 / reps
    result["gateway_late_ms"] = counters.get("gateway.timer_lateness_max_us", 0) / 1e3 / reps
    result["node_late_ms"] = counters.get("air.node_timer_lateness_max_us", 0) / 1e3 / reps
    result["overloaded"] = sum(v for k, v in counters.items() if k.endswith(".overloaded_timers"))
    result["load"] = (load_before, os.getloadavg()[0])
    return result


def gap(value, reference):
    """The testbed's value against the simulator's: a per-cent gap, or a factor from 2× on."""
    if not reference:
        return "—"
    ratio = value / reference
    return f"{100.0 * (ratio - 1):+.0f} %" if ratio < 2 else f"×{ratio:.3g}"


def command_arguments():
    """This run's arguments as the command that measured the table (without --from-json)."""
    out, skip = [], False
    for a in sys.argv[1:]:
        if skip or a == "--from-json" or a.startswith("--from-json="):
            skip = a == "--from-json"
            continue
        out.append(a)
    return out


def markdown(results, args):
    lines = [f"N loops, {args.duration_s:g} s in real time, {args.repetitions} repetition(s) "
             f"per testbed row, the simulator's mean of {args.sim_repetitions}; medium preset "
             "`gmsk` everywhere; gaps against the simulator. Command: `/usr/bin/python3 "
             "tools/radio/agreement.py " + " ".join(command_arguments()) + "`.", "",
             "| protocol | N | run | mean AoI | mean MSE | mean LQG cost | deliveries | collisions "
             "| poll round trips (mean ms) | gateway CRC failures | max mixer lag (ms) "
             "| timer lateness max GW / nodes (ms) | load |",
             "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in results:
        sim = r["simulator"]
        for name, row in (("simulator", sim), ("testbed, virtual air", r["virtual"]),
                          ("testbed, GNU Radio", r["gnuradio"])):
            is_sim = name == "simulator"
            kpis = " | ".join(f"{row[k]:.3g}" + ("" if is_sim else f" ({gap(row[k], sim[k])})")
                              for k in ("mean_aoi", "mean_mse", "mean_lqg_cost"))
            polls = (f"{row['poll_round_trips']:.0f} ({row['mean_poll_round_trip_ms']:.2f})"
                     if row.get("poll_round_trips") else "—")
            radio = (f"{row['crc_failed']:.0f} | {row['max_lag_ms']:.1f} | "
                     f"{row['gateway_late_ms']:.1f} / {row['node_late_ms']:.1f}"
                     if name.endswith("GNU Radio") else "— | — | —")
            load = "" if is_sim else "%.1f–%.1f" % tuple(row["load"])
            lines.append(f"| {LABELS.get(r['protocol'], r['protocol'])} | {r['loops']} | {name} "
                         f"| {kpis} | {row['deliveries']:.0f} | {row.get('collisions', 0):.0f} "
                         f"| {polls} | {radio} | {load} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ncsmac", default=os.path.join(ROOT, "build", "release", "apps",
                                                          "ncsmac", "ncsmac"))
    parser.add_argument("--loops", type=int, nargs="+", default=[4, 15])
    parser.add_argument("--protocols", default="round_robin,pmef")
    parser.add_argument("--duration-s", type=float, default=10.0)
    parser.add_argument("--repetitions", type=int, default=1)
    parser.add_argument("--sim-repetitions", type=int, default=20)
    parser.add_argument("--markdown", default="")
    parser.add_argument("--json", default="")
    parser.add_argument("--from-json", default="",
                        help="write the table of an earlier run's --json file, running nothing")
    args = parser.parse_args()
    results = []
    if args.from_json:
        with open(args.from_json) as f:
            results = json.load(f)
    with tempfile.TemporaryDirectory(prefix="radio-agreement-") as work:
        for loops in [] if args.from_json else args.loops:
            for protocol in args.protocols.split(","):
                sets = scenario_sets(protocol, loops, args.duration_s)
                r = {"protocol": protocol, "loops": loops,
                     "simulator": simulate(args.ncsmac, sets, args.sim_repetitions)}
                for radio in ("virtual", "gnuradio"):
                    r[radio] = testbed(args.ncsmac, sets, args.repetitions, radio,
                                       os.path.join(work, f"{protocol}-{loops}-{radio}.sqlite"))
                results.append(r)
                print(json.dumps(r), flush=True)
    table = markdown(results, args)
    print(table)
    if args.json and not args.from_json:
        with open(args.json, "w") as out:
            json.dump(results, out, indent=1)
    if args.markdown:
        text = open(args.markdown).read()
        if BEGIN not in text or END not in text:
            sys.exit(f"{args.markdown}: no {BEGIN} ... {END} markers to replace")
        text = re.sub(re.escape(BEGIN) + ".*?" + re.escape(END),
                      lambda _: BEGIN + "\n" + table + "\n" + END, text, flags=re.S)
        with open(args.markdown, "w") as out:
            out.write(text)


if __name__ == "__main__":
    main()
