"""`ncsmac report --json` divides each point's KPIs by the lower bound of docs/bound.md.

Identical loops on the ideal preset are the case where the bound is exact (docs/bound.md):
round robin's mean MSE equals it, up to the evaluation window ending part way through a
round (at most one round's share of 2000 steps: 5/2000 = 0.25 %, so 0.5 % is allowed). The
LQG cost's ratio is an empirical mean over 20 repetitions, so it must only lie within its 99 %
interval of 1 (relative to the bound), with 2 % for rounding. Every point's bound must
equal `ncsmac bound` on the same network.

usage: check_report_bound.py NCSMAC SCENARIO STORE
"""
import json
import os
import subprocess
import sys

ncsmac, scenario, store = sys.argv[1:4]
overrides = ["--set", "medium.preset=ideal", "--set", "network.loops=5",
             "--set", "network.classes=[\"easy\"]", "--set", "run.repetitions=20"]
if os.path.exists(store):
    os.remove(store)
subprocess.run([ncsmac, "run", scenario, *overrides, "--set", "protocol.name=round_robin",
                "--db", store, "--quiet"], check=True, stdout=subprocess.DEVNULL)
report = json.loads(subprocess.run([ncsmac, "report", store, "--json"], check=True,
                                   capture_output=True, text=True).stdout)
bound = json.loads(subprocess.run([ncsmac, "bound", scenario, *overrides, "--json", "--max-age",
                                   "2000"], check=True, capture_output=True, text=True).stdout)
failures = []
(point,) = report["points"]
b = point["bound"]
if b["deliveries_per_sample_period"] != 1.0:
    failures.append(f"round robin's budget is {b['deliveries_per_sample_period']}, not 1")
for column, metric in (("mean_mse", "mse"), ("mean_nmse", "nmse"), ("mean_lqg_cost", "lqg_cost")):
    expected = bound["points"][0]["metrics"][metric]["bound"]
    if abs(b[column]["bound"] - expected) > 1e-12 * expected:
        failures.append(f"{column}: report's bound {b[column]['bound']} != ncsmac bound's {expected}")
    mean = point["network"][column]["mean"]
    if abs(b[column]["ratio"] - mean / b[column]["bound"]) > 1e-12:
        failures.append(f"{column}: ratio {b[column]['ratio']} is not mean/bound")
mse_ratio = b["mean_mse"]["ratio"]
if not 0.995 <= mse_ratio <= 1.005:
    failures.append(f"round robin of identical loops: MSE/bound {mse_ratio}, not 1 ± 0.5 %")
lqg = point["network"]["mean_lqg_cost"]
slack = lqg["ci99_half_width"] / b["mean_lqg_cost"]["bound"] + 0.02
if abs(b["mean_lqg_cost"]["ratio"] - 1.0) > slack:
    failures.append(f"LQG/bound {b['mean_lqg_cost']['ratio']} is not 1 within {slack}")
print(f"MSE/bound {mse_ratio:.5f}, LQG/bound {b['mean_lqg_cost']['ratio']:.4f} (±{slack:.4f})")
for failure in failures:
    print("FAIL:", failure)
sys.exit(1 if failures else 0)
