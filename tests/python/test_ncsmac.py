"""The Python module against the command line and the simulator's definitions.

Run by CTest (tests/python/CMakeLists.txt) with PYTHONPATH at the build's python folder:
    PYTHONPATH=build/release/python python3 -m pytest tests/python
"""
import json
import os
import subprocess

import numpy as np
import pytest

import ncsmac

ROOT = os.environ.get("NCSMAC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
NCSMAC = os.environ.get("NCSMAC_CLI", "")
CONTENTION_FREE = os.path.join(ROOT, "experiments", "paper", "contention_free.toml")
SMALL = {"network.loops": 4, "run.duration_s": 8, "run.evaluation_first_step": 100,
         "run.evaluation_last_step": 700}


def test_run_matches_the_command_line_bit_for_bit():
    overrides = dict(SMALL, **{"protocol.name": "pmef"})
    result = ncsmac.run(CONTENTION_FREE, overrides, repetitions=3)
    assert result["protocol"] == "pmef"
    assert result["repetitions"] == 3
    assert result["network"]["mean_mse"].shape == (3,)
    assert result["loops"]["mean_aoi"].shape == (3, 4)
    assert result["network"]["deliveries"].dtype == np.int64
    if not NCSMAC:
        pytest.skip("NCSMAC_CLI not set")
    sets = [arg for key, value in overrides.items()
            for arg in ("--set", f"{key}={json.dumps(value)}")]
    cli = json.loads(subprocess.run(
        [NCSMAC, "run", CONTENTION_FREE, *sets, "--set", "run.repetitions=3", "--json", "--quiet"],
        check=True, capture_output=True, text=True).stdout)
    # The CLI reports the mean over repetitions; the module's per-repetition values give it.
    for kpi in ("mean_aoi", "mean_mse", "mean_lqg_cost"):
        assert np.mean(result["network"][kpi]) == pytest.approx(cli["network"][kpi]["mean"], rel=1e-12)


def test_same_seed_same_results_different_seed_different():
    a = ncsmac.run(CONTENTION_FREE, SMALL, repetitions=2, seed=7)
    b = ncsmac.run(CONTENTION_FREE, SMALL, repetitions=2, seed=7, threads=1)
    c = ncsmac.run(CONTENTION_FREE, SMALL, repetitions=2, seed=8)
    np.testing.assert_array_equal(a["network"]["mean_lqg_cost"], b["network"]["mean_lqg_cost"])
    assert not np.array_equal(a["network"]["mean_lqg_cost"], c["network"]["mean_lqg_cost"])


def test_traces_hold_every_step_of_the_loops_asked_for():
    result = ncsmac.run(CONTENTION_FREE, SMALL, repetitions=2, trace=[2])
    trace = result["trace"][2]
    steps = 800  # 8 s at 10 ms
    assert trace["state"].shape == (2 * steps, 1)
    assert trace["step"][:3].tolist() == [0, 1, 2]
    assert set(trace["repetition"].tolist()) == {0, 1}
    assert (trace["age"] >= 0).all()
    with pytest.raises(ValueError, match="loops 1..4"):
        ncsmac.run(CONTENTION_FREE, SMALL, repetitions=1, trace=[9])


def test_overrides_as_a_dict_or_as_the_command_lines_strings():
    as_dict = ncsmac.run(CONTENTION_FREE, dict(SMALL, **{"protocol.name": "mef"}), repetitions=1)
    as_list = ncsmac.run(CONTENTION_FREE, [f"{k}={json.dumps(v)}" for k, v in SMALL.items()]
                         + ['protocol.name="mef"'], repetitions=1)
    np.testing.assert_array_equal(as_dict["network"]["mean_aoi"], as_list["network"]["mean_aoi"])


def test_scenario_errors_name_the_file_and_the_key():
    with pytest.raises(ncsmac.ConfigError, match=r"contention_free.toml.*protocol.name"):
        ncsmac.run(CONTENTION_FREE, {"protocol.name": "nope"}, repetitions=1)
    with pytest.raises(TypeError):
        ncsmac.run(CONTENTION_FREE, {"network.loops": object()}, repetitions=1)


def test_inspect_gives_the_matrices_and_the_mse_table():
    classes = {c["name"]: c for c in ncsmac.inspect(CONTENTION_FREE, max_age=5)}
    hard = classes["hard"]
    a = hard["A"][0, 0]
    # MSE(Δ) = Σ_{d<Δ} a^{2d} σ² for a scalar loop (paper eq. MSEage).
    sigma = hard["sigma"][0, 0]
    expected = [sigma * sum(a ** (2 * d) for d in range(age)) for age in range(1, 6)]
    np.testing.assert_allclose(hard["mse"], expected, rtol=1e-12)
    assert hard["closed_loop_spectral_radius"] < 1.0


def test_bound_is_below_every_simulated_scheduler_on_the_ideal_preset():
    ideal = dict(SMALL, **{"medium.preset": "ideal", "network.loops": 6})
    bound = ncsmac.bound(CONTENTION_FREE, ideal)
    assert bound["delivery_rates"].shape == (6,)
    for protocol in ("round_robin", "mef", "pmef"):
        mse = ncsmac.run(CONTENTION_FREE, dict(ideal, **{"protocol.name": protocol}),
                         repetitions=1)["network"]["mean_mse"][0]
        assert mse >= bound["value"] * 0.995, protocol
    # The LQG cost's bound is tr(PΣ) plus the control cost's (docs/bound.md): above it, and
    # the metric names are checked.
    lqg = ncsmac.bound(CONTENTION_FREE, ideal, metric="lqg_cost")["value"]
    assert lqg > ncsmac.bound(CONTENTION_FREE, ideal, metric="control_cost")["value"] > 0
    with pytest.raises(ValueError, match="lqg_cost"):
        ncsmac.bound(CONTENTION_FREE, ideal, metric="cost")


def test_protocols_and_sweep_points():
    names = [p["name"] for p in ncsmac.protocols()]
    assert names[:2] == ["aloha", "slotted_aloha"] and "pmef" in names
    points = ncsmac.sweep(CONTENTION_FREE)
    assert len(points) == 4 * 14
    assert points[0]["overrides"] == ['protocol.name="round_robin"', "network.loops=2"]


def max_age_policy(views):
    return int(views["loop"][np.argmax(views["age"])])  # ties: the lowest id, as LoopArgmax


def mef_policy(views):
    return int(views["loop"][np.argmax(views["nmse"])])


@pytest.mark.parametrize("protocol", ["round_robin", "pmef"])  # beacon schedule, polling
def test_a_python_policy_runs_on_either_mechanism_as_the_same_policy_in_cpp(protocol):
    # The paper's classes at N = 6 on the lab preset: a Python max_age and MEF (nMSE) give the
    # registered policies' results bit for bit (np.argmax breaks ties to the first, lowest id).
    point = dict(SMALL, **{"protocol.name": protocol, "network.loops": 6})
    for function, registered in ((max_age_policy, "max_age"), (mef_policy, "mef")):
        ours = ncsmac.run(CONTENTION_FREE, point, repetitions=2, policy=function)
        theirs = ncsmac.run(CONTENTION_FREE, dict(point, **{"protocol.policy": registered}),
                            repetitions=2)
        for kpi, values in theirs["network"].items():
            np.testing.assert_array_equal(ours["network"][kpi], values, err_msg=kpi)


def test_a_python_policy_sees_the_views_and_is_checked():
    seen = []

    def first(views):
        seen.append(views)
        return int(views["loop"][0])

    ncsmac.run(CONTENTION_FREE, dict(SMALL, **{"protocol.name": "mef", "network.loops": 3}),
               repetitions=1, policy=first)
    views = seen[-1]
    assert list(views["loop"]) == [1, 2, 3]
    assert views["grant"] == len(seen) - 1 + seen[0]["grant"]
    assert np.all(views["age"] >= 0) and np.all(views["reliability"] > 0)
    assert set(views) == {"loop", "age", "reliability", "mse", "nmse", "control_cost", "time_s", "grant"}
    with pytest.raises(RuntimeError, match="returned 7; it must return one of"):
        ncsmac.run(CONTENTION_FREE, dict(SMALL, **{"protocol.name": "pmef"}), repetitions=1,
                   policy=lambda views: 7)
    with pytest.raises(RuntimeError, match="raised ZeroDivisionError"):
        ncsmac.run(CONTENTION_FREE, dict(SMALL, **{"protocol.name": "pmef"}), repetitions=1,
                   policy=lambda views: 1 // 0)
    with pytest.raises(ValueError, match="random access"):
        ncsmac.run(CONTENTION_FREE, dict(SMALL, **{"protocol.name": "aloha"}), repetitions=1,
                   policy=first)
    with pytest.raises(TypeError, match="policy must be a function"):
        ncsmac.run(CONTENTION_FREE, SMALL, repetitions=1, policy=3)

