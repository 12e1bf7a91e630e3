#!/usr/bin/python3
"""Draw the paper's figures from the result stores (docs/results-store.md).

    figures.py [--results DIR] [--out DIR] [--only NAME ...]

For every figure whose inputs exist, writes OUT/<name>.png and OUT/<name>.svg, where <name>
is the paper's figure label without "fig:" (ra_mean_aoi, adra, ra_lqg_cost, sch_mean_aoi,
sch_mse, sch_lqg_cost, fractions, error_distr, state_evol, norm_mse, angle_traj, pos_traj,
mses_pend). A figure whose store or data is missing is skipped with a one-line warning.
Exit status: 0, or 1 if a figure failed for an unexpected reason (a traceback is printed and
the other figures are still drawn).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stopping  # noqa: E402

stopping.install("figures")  # before the slow imports: Ctrl-C during them exits quietly
import matplotlib  # noqa: E402

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from store import Store, Summary, results_dir_problem  # noqa: E402

DEFAULT_RESULTS_DIR = os.path.join("results", "paper")

# Colours and markers of the paper's protocols; a protocol without one (a new registry entry)
# takes the next of EXTRA_STYLES by its name, so that it keeps its look from figure to figure.
PROTOCOL_STYLE = {"slotted_aloha": ("tab:blue", "o"), "adra": ("tab:orange", "s"),
                  "aloha": ("tab:gray", "v"), "round_robin": ("tab:blue", "o"),
                  "mef": ("tab:orange", "s"), "wifresh": ("tab:green", "^"),
                  "pmef": ("tab:red", "D")}
EXTRA_STYLES = [("tab:purple", "P"), ("tab:brown", "X"), ("tab:pink", "*"),
                ("tab:olive", "h"), ("tab:cyan", "p")]


def protocol_label(store: Store, protocol: str) -> str:
    """The protocol's label as the paper writes it (pMEF), from the store's protocols table."""
    return store.protocols().get(protocol, {}).get("label", protocol)


def protocol_style(protocol: str) -> tuple[str, str]:
    if protocol in PROTOCOL_STYLE:
        return PROTOCOL_STYLE[protocol]
    return EXTRA_STYLES[sum(protocol.encode()) % len(EXTRA_STYLES)]


def contention_based(store: Store) -> list[str]:
    """The store's random-access protocols but pure ALOHA, which the paper's contention-based
    figures leave out (fig. ra_mean_aoi)."""
    return [p for p in store.protocols_run(scheduled=False)
            if store.protocols()[p]["mechanism"] != "pure_aloha"]


CLASS_LABEL = {"easy": r"$\mathcal{I}_{easy}$", "mid": r"$\mathcal{I}_{mid}$",
               "hard": r"$\mathcal{I}_{hard}$", "pendulum": "IP"}
CLASS_COLOUR = {"easy": "tab:green", "mid": "tab:blue", "hard": "tab:red",
                "pendulum": "tab:purple"}

# Fig. ra_lqg_cost: "y-axis has been limited for presentation purposes". Means above this,
# and points with an infinite (diverged) repetition, are drawn as open triangles at the limit.
RA_LQG_Y_LIMIT = 1e17
# The pendulum state x = [cart position ξ (m), ξ̇ (m/s), angle φ (rad), φ̇ (rad/s)].
PENDULUM_POSITION_INDEX = 0
PENDULUM_ANGLE_INDEX = 2
PENDULUM_STEPS = (500, 2500)  # figs. angle_traj, pos_traj: t ∈ [500, 2500]
# Fig. error_distr: AoI values drawn and the fewest traced samples a histogram needs.
ERROR_DISTR_AGES = range(1, 9)
ERROR_DISTR_MIN_SAMPLES = 200
STATE_EVOL_WINDOW_STEPS = 60
EXAMPLE_TRACE_SEED = 2024  # the "randomly selected" example loop/run of fig. angle_traj


class MissingInput(Exception):
    """A figure's store or data is absent: skip the figure with a warning."""


class Stores:
    """Opens `<results>/<experiment>.sqlite` on first use; `get` raises MissingInput."""

    def __init__(self, results_dir: str):
        self.results_dir = results_dir
        self._open: dict[str, Store | None] = {}

    def get(self, experiment: str) -> Store:
        if experiment not in self._open:
            self._open[experiment] = Store.find(self.results_dir, experiment)
        store = self._open[experiment]
        if store is None:
            raise MissingInput(f"store {experiment}.sqlite not found in {self.results_dir}")
        return store

    def optional(self, experiment: str) -> Store | None:
        try:
            return self.get(experiment)
        except MissingInput:
            return None

    def close(self) -> None:
        for store in self._open.values():
            if store is not None:
                store.close()


# ------------------------------------------------------------------------------ helpers
def log_safe_yerr(means: np.ndarray, half_widths: np.ndarray) -> np.ndarray:
    """Asymmetric error bars that stay positive on a log axis (lower bar ≤ 99.9 % of mean)."""
    half_widths = np.nan_to_num(half_widths, nan=0.0, posinf=0.0)
    lower = np.minimum(half_widths, 0.999 * np.abs(means))
    return np.vstack([lower, half_widths])


def plot_series(ax, store: Store, protocol: str, column: str, *, log: bool,
                label: str | None = None) -> list[tuple[int, Summary]]:
    """One protocol's KPI against N with 99 % CI bars; returns what it drew."""
    series = store.series(column, protocol=protocol)
    if not series:
        return []
    loops = np.array([n for n, _, _ in series], dtype=float)
    means = np.array([s.mean for _, s, _ in series])
    half_widths = np.array([s.half_width for _, s, _ in series])
    colour, marker = protocol_style(protocol)
    yerr = log_safe_yerr(means, half_widths) if log else np.nan_to_num(half_widths)
    ax.errorbar(loops, means, yerr=yerr, color=colour, marker=marker, capsize=3,
                label=label or protocol_label(store, protocol))
    # A point with an inf/NULL repetition shows the mean of its finite ones: ring it.
    partial = [(n, s.mean) for n, s, _ in series if s.n_nonfinite and math.isfinite(s.mean)]
    if partial:
        ax.plot(*zip(*partial), linestyle="none", marker="o", markersize=12,
                markerfacecolor="none", color=colour,
                label=f"{protocol_label(store, protocol)}: diverged repetitions left out")
    return [(n, s) for n, s, _ in series]


def require(condition, message: str) -> None:
    if not condition:
        raise MissingInput(message)


def loops_axis(ax) -> None:
    ax.set_xlabel("number of control loops $N$")
    ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax.grid(True, which="major", alpha=0.3)


# ------------------------------------------------------------------------------ figures
def fig_ra_mean_aoi(stores: Stores):
    """Fig. ra_mean_aoi: measured mean AoI of SA and ADRA (99 % CIs) against N, with their
    closed forms (SA eq. AoISA at p = 1/N; ADRA eq. adrathreshold at the point's δ, p)."""
    store = stores.get("random_access")
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    drawn = False
    for protocol in contention_based(store):
        if not plot_series(ax, store, protocol, "mean_aoi", log=False,
                           label=f"{protocol_label(store, protocol)} (measured)"):
            continue
        drawn = True
        theory = [(p.loops, store.theory(p.point_id).get("mean_aoi", math.nan))
                  for p in store.points(done_only=True, protocol=protocol)]
        theory = sorted((n, v) for n, v in theory if math.isfinite(v))
        if theory:
            colour, _ = protocol_style(protocol)
            ax.plot(*zip(*theory), color=colour, linestyle="--",
                    label=rf"$\bar{{\Delta}}_{{{protocol_label(store, protocol)}}}$ (theory)")
    require(drawn, "random_access has no done SA or ADRA points")
    loops_axis(ax)
    ax.set_ylabel(r"mean AoI $\bar{\Delta}$ (steps of 10 ms)")
    ax.legend()
    return fig


def fig_adra(stores: Stores):
    """Fig. adra: ADRA's mean AoI (theory line, measured markers) against the age threshold δ
    for N = 3, 5, 7; horizontal lines: SA's minimum at p* = 1/N. δ is the formula's
    convention (`age_threshold_theory`, node δ − 1). Log y (see below)."""
    store = stores.get("adra_threshold")
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    colours = {3: "tab:blue", 5: "tab:orange", 7: "tab:green"}
    drawn = False
    for n, colour in colours.items():
        points = store.points(done_only=True, loops=n, protocol="adra")
        rows = []
        for point in points:
            theory = store.theory(point.point_id)
            delta = theory.get("age_threshold_theory")
            if delta is None and point.parameter("protocol.age_threshold") is not None:
                delta = float(point.parameter("protocol.age_threshold")) - 1
            if delta is None:
                continue
            rows.append((delta, theory.get("mean_aoi", math.nan),
                         store.summary(point.point_id, "mean_aoi"),
                         theory.get("access_probability", math.nan),
                         theory.get("sa_optimal_mean_aoi", math.nan)))
        if not rows:
            continue
        drawn = True
        rows.sort(key=lambda r: r[0])
        deltas = np.array([r[0] for r in rows])
        probabilities = np.array([r[3] for r in rows])
        p_text = (f"p = {probabilities[0]:.2f}" if np.allclose(probabilities, probabilities[0])
                  else "p optimised per δ")
        ax.plot(deltas, [r[1] for r in rows], color=colour, label=f"ADRA N={n} (theory, {p_text})")
        means = np.array([r[2].mean for r in rows])
        half_widths = np.nan_to_num([r[2].half_width for r in rows])
        # Log y: the lower bar stops short of zero.
        lower = np.minimum(half_widths, 0.9 * means)
        ax.errorbar(deltas, means, yerr=[lower, half_widths], color=colour,
                    marker="o", linestyle="none", markersize=4, capsize=2,
                    label=f"ADRA N={n} (measured)")
        sa_optimum = np.nanmean([r[4] for r in rows])
        if math.isfinite(sa_optimum):
            ax.axhline(sa_optimum, color=colour, linestyle=":",
                       label=f"SA N={n}, p* = 1/{n}")
    require(drawn, "adra_threshold has no done ADRA points for N = 3, 5, 7")
    # Log y: beyond δ ≈ 2N the simulated network jams (several nodes above the threshold
    # collide for good; docs/theory.md) and the measured AoI leaves the formula by orders of
    # magnitude, while the theory lines stay near SA's optimum.
    ax.set_yscale("log")
    ax.set_xlabel(r"age threshold $\delta$ (steps)")
    ax.set_ylabel(r"mean AoI $\bar{\Delta}$ (steps)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return fig


def fig_ra_lqg_cost(stores: Stores):
    """Fig. ra_lqg_cost: LQG cost F̄ (eq. simLQG) of SA and ADRA against N, log y, limited
    at RA_LQG_Y_LIMIT; diverged points (an infinite repetition or a mean above the limit)
    are open triangles at the limit."""
    store = stores.get("random_access")
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    drawn = False
    diverged_labelled = False
    for protocol in contention_based(store):
        series = store.series("mean_lqg_cost", protocol=protocol)
        if not series:
            continue
        drawn = True
        colour, marker = protocol_style(protocol)
        bounded = [(n, s) for n, s, _ in series
                   if s.n_nonfinite == 0 and math.isfinite(s.mean) and s.mean <= RA_LQG_Y_LIMIT]
        if bounded:
            loops = np.array([n for n, _ in bounded], dtype=float)
            means = np.array([s.mean for _, s in bounded])
            yerr = log_safe_yerr(means, np.array([s.half_width for _, s in bounded]))
            ax.errorbar(loops, means, yerr=yerr, color=colour, marker=marker, capsize=3,
                        label=protocol_label(store, protocol))
        clipped = [n for n, s, _ in series if (n, s) not in bounded]
        if clipped:
            ax.plot(clipped, [RA_LQG_Y_LIMIT] * len(clipped), linestyle="none", marker="^",
                    markerfacecolor="none", color=colour, markersize=9,
                    label=(f"{protocol_label(store, protocol)} diverged / above limit"))
            diverged_labelled = True
    require(drawn, "random_access has no done SA or ADRA points")
    ax.set_yscale("log")
    ax.set_ylim(top=RA_LQG_Y_LIMIT * 3)
    loops_axis(ax)
    ax.set_ylabel(r"LQG cost $\overline{F}$")
    title = "y-axis limited" + (" (triangles: diverged)" if diverged_labelled else "")
    ax.set_title(title, fontsize="small")
    ax.legend()
    return fig


def contention_free_figure(stores: Stores, column: str, ylabel: str, with_rr_theory=False):
    """Figs. sch_mean_aoi / sch_mse / sch_lqg_cost: RR, MEF, WiFresh, pMEF against N with
    99 % CIs on a log y-axis."""
    store = stores.get("contention_free")
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    drawn = [p for p in store.protocols_run(scheduled=True)
             if plot_series(ax, store, p, column, log=True)]
    require(drawn, "contention_free has no done points")
    if with_rr_theory:  # eq. roundrobin_aoi: (N+1)/2
        loops = sorted({p.loops for p in store.points(done_only=True)})
        ax.plot(loops, [(n + 1) / 2 for n in loops], color="black", linestyle=":",
                label=r"RR theory $(N+1)/2$")
    ax.set_yscale("log")
    loops_axis(ax)
    ax.set_ylabel(ylabel)
    ax.legend()
    return fig


def fig_sch_mean_aoi(stores: Stores):
    return contention_free_figure(stores, "mean_aoi", r"mean AoI $\bar{\Delta}$ (steps)",
                                  with_rr_theory=True)


def fig_sch_mse(stores: Stores):
    return contention_free_figure(stores, "mean_mse", r"$\overline{MSE}$ (eq. simMSE)")


def fig_sch_lqg_cost(stores: Stores):
    return contention_free_figure(stores, "mean_lqg_cost", r"LQG cost $\overline{F}$")


def fig_fractions(stores: Stores):
    """Fig. fractions: share of deliveries per loop class (I_easy, I_mid, I_hard) for each
    contention-free protocol at N = 15 (the largest done N if 15 is missing)."""
    store = stores.get("contention_free")
    bars = []
    for protocol in store.protocols_run(scheduled=True):
        points = store.points(done_only=True, protocol=protocol)
        if points:
            point = max(points, key=lambda p: p.loops)
            bars.append((protocol, point.loops, store.class_share(point.point_id)))
    bars = [b for b in bars if b[2]]
    require(bars, "contention_free has no delivery shares")
    classes = [c for c in ("easy", "mid", "hard", "pendulum") if any(c in b[2] for b in bars)]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    width = 0.8 / len(classes)
    x = np.arange(len(bars))
    for k, loop_class in enumerate(classes):
        shares = [b[2].get(loop_class) for b in bars]
        ax.bar(x + (k - (len(classes) - 1) / 2) * width,
               [s.mean if s else 0.0 for s in shares], width,
               yerr=[np.nan_to_num(s.half_width) if s else 0.0 for s in shares], capsize=3,
               color=CLASS_COLOUR[loop_class], label=CLASS_LABEL[loop_class])
    ax.set_xticks(x, [f"{protocol_label(store, p)}\n(N={n})" for p, n, _ in bars])
    ax.set_ylabel("share of deliveries")
    ax.axhline(1 / len(classes), color="black", linestyle=":", linewidth=1, label="equal share")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend()
    return fig


def gaussian_pdf(e: np.ndarray, variance: float) -> np.ndarray:
    return np.exp(-0.5 * e**2 / variance) / math.sqrt(2 * math.pi * variance)


def fig_error_distr(stores: Stores):
    """Fig. error_distr: pdf of the estimation error e ~ N(0, Σ_e(Δ)) for Δ = 1..8, Σ_e from
    error_model.mse, for A = 1.0 (top) and A = 1.2 (bottom); histograms of the traced x − x̂
    grouped by the traced AoI where at least ERROR_DISTR_MIN_SAMPLES samples exist."""
    store = stores.get("estimation_error")
    points = store.points(done_only=True)
    require(points, "estimation_error has no done point")
    point = points[0]
    models = store.error_model(point.point_id)
    classes = [c for c in ("a10", "a12") if c in models] or sorted(models)[:2]
    require(classes, "estimation_error has no error_model rows")
    descriptions = store.loop_classes(point.point_id)
    traces = store.traces(point.point_id)
    fig, axes = plt.subplots(len(classes), 1, figsize=(6.4, 3.0 * len(classes)), squeeze=False)
    colours = plt.cm.viridis(np.linspace(0, 0.9, len(ERROR_DISTR_AGES)))
    for ax, loop_class in zip(axes[:, 0], classes):
        model = models[loop_class]
        variance_by_age = dict(zip(model["age"].astype(int), model["mse"]))
        ages = [a for a in ERROR_DISTR_AGES if a in variance_by_age]
        largest_sigma = math.sqrt(max(variance_by_age[a] for a in ages))
        e = np.linspace(-4 * largest_sigma, 4 * largest_sigma, 400)
        errors = np.concatenate([t.state[:, 0] - t.estimate[:, 0] for t in traces
                                 if t.loop_class == loop_class] or [np.empty(0)])
        traced_ages = np.concatenate([t.age for t in traces if t.loop_class == loop_class]
                                     or [np.empty(0)])
        for age, colour in zip(ages, colours):
            ax.plot(e, gaussian_pdf(e, variance_by_age[age]), color=colour, label=f"Δ = {age}")
            samples = errors[traced_ages == age]
            samples = samples[np.isfinite(samples)]
            if samples.size >= ERROR_DISTR_MIN_SAMPLES:
                ax.hist(samples, bins=40, range=(e[0], e[-1]), density=True, histtype="step",
                        color=colour, alpha=0.6, linestyle="--")
        info = descriptions.get(loop_class, {})
        title = f"class {loop_class}"
        if info:
            title = (f"A = {info['spectral_radius']:.1f}, "
                     f"Σ = {info['noise_trace']:g}")
        ax.set_title(title + "  (lines: model, dashed steps: traced x − x̂)", fontsize="small")
        ax.set_xlabel(r"estimation error $e_i[t] = x_i[t] - \hat{x}_i[t]$")
        ax.set_ylabel(r"pdf $f(e_i[t])$")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="x-small", ncol=2)
    fig.tight_layout()
    return fig


def longest_excursion(trace) -> tuple[int, int]:
    """(start row, peak row) of the trace's largest AoI run: the peak is the max AoI and the
    run began `age - 1` rows earlier (AoI grows by one per step without a delivery)."""
    ages = np.nan_to_num(trace.age, nan=0.0)
    peak = int(np.argmax(ages))
    return max(0, peak - int(ages[peak]) + 1), peak


def fig_state_evol(stores: Stores):
    """Fig. state_evol: a ~60-step snapshot of x, x̂ (top), u (middle) and AoI (bottom) of one
    traced loop, around the longest AoI excursion over all traces of estimation_error."""
    store = stores.get("estimation_error")
    traces = [t for p in store.points(done_only=True) for t in store.traces(p.point_id)]
    traces = [t for t in traces if t.age.size >= 2]
    require(traces, "estimation_error has no traces")
    trace = max(traces, key=lambda t: np.nanmax(t.age))
    start, peak = longest_excursion(trace)
    # Show some steps before the excursion and the recovery after it.
    first = max(0, min(start - 10, peak + 10 - STATE_EVOL_WINDOW_STEPS))
    last = min(trace.age.size, first + STATE_EVOL_WINDOW_STEPS)
    rows = slice(first, last)
    steps = trace.steps[rows]
    fig, (ax_x, ax_u, ax_age) = plt.subplots(3, 1, sharex=True, figsize=(9, 6.5))
    for k in range(trace.state.shape[1]):
        suffix = f"[{k}]" if trace.state.shape[1] > 1 else ""
        ax_x.plot(steps, trace.state[rows, k], marker=".", label=rf"state $x_i{suffix}[t]$")
        ax_x.plot(steps, trace.estimate[rows, k], marker="x", linestyle="--",
                  label=rf"estimate $\hat{{x}}_i{suffix}[t]$")
    ax_x.axhline(0, color="black", linewidth=0.8)
    ax_x.set_ylabel("state (model units)")
    ax_x.legend(fontsize="small")
    for k in range(trace.input.shape[1]):
        ax_u.step(steps, trace.input[rows, k], where="post", color="tab:green",
                  label=r"control input $u_i[t]$")
    ax_u.set_ylabel("input (model units)")
    ax_u.legend(fontsize="small")
    ax_age.plot(steps, trace.age[rows], marker="o", linestyle=":", color="tab:red")
    ax_age.set_ylabel(r"AoI $\Delta_i[t]$ (steps)")
    ax_age.set_xlabel("time step $t$ (10 ms)")
    for ax in (ax_x, ax_u, ax_age):
        ax.grid(True, alpha=0.3)
    ax_x.set_title(f"loop {trace.loop} (class {trace.loop_class}), repetition "
                   f"{trace.repetition}", fontsize="small")
    fig.tight_layout()
    return fig


def class_models(stores: Stores) -> dict[str, dict]:
    """Each loop class's error_model, first from the pendulum store, then any other store
    (I_mid is not in the pendulum network; contention_free has it)."""
    models: dict[str, dict] = {}
    for experiment in ("pendulum", "pendulum_trajectories", "contention_free",
                       "random_access", "pendulum_raw_mse"):
        store = stores.optional(experiment)
        if store is not None:
            for loop_class, model in store.error_model().items():
                models.setdefault(loop_class, model)
    return models


def fig_norm_mse(stores: Stores):
    """Fig. norm_mse: nMSE (eq. normalizedMSE) against AoI for IP, I_easy, I_mid, I_hard,
    plus the IP's raw MSE (eq. mse) to show why normalisation is needed; log y."""
    models = class_models(stores)
    require("pendulum" in models, "no store has an error_model for class pendulum")
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for loop_class in ("pendulum", "easy", "mid", "hard"):
        if loop_class in models:
            model = models[loop_class]
            ax.plot(model["age"], model["nmse"], color=CLASS_COLOUR[loop_class], marker=".",
                    label=CLASS_LABEL[loop_class] + " (nMSE)")
    pendulum = models["pendulum"]
    ax.plot(pendulum["age"], pendulum["mse"], color=CLASS_COLOUR["pendulum"], linestyle="--",
            label=r"IP$_{MSE}$ (raw MSE)")
    ax.set_yscale("log")
    ax.set_xlabel(r"AoI $\Delta$ (steps)")
    ax.set_ylabel("nMSE (dimensionless) / raw MSE")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return fig


def pendulum_traces(store: Store, protocol: str) -> list:
    """Traces of the pendulum loops of `protocol`'s points in pendulum_trajectories."""
    traces = []
    for point in store.points(done_only=True, protocol=protocol):
        traces += [t for t in store.traces(point.point_id)
                   if t.loop_class in (None, "pendulum")]
    return traces


def trajectory_window(trace, component: int, scale: float):
    """(steps, values·scale) of one state component within PENDULUM_STEPS."""
    steps = trace.steps
    keep = (steps >= PENDULUM_STEPS[0]) & (steps <= PENDULUM_STEPS[1])
    return steps[keep], trace.state[keep, component] * scale


def min_max_band(traces, component: int, scale: float):
    """Per-step min and max of a component over all traces, on the steps they all share."""
    windows = [trajectory_window(t, component, scale) for t in traces]
    common = windows[0][0]
    for steps, _ in windows[1:]:
        common = np.intersect1d(common, steps)
    require(common.size, "pendulum traces share no steps")
    stacked = np.vstack([values[np.isin(steps, common)] for steps, values in windows])
    return common, np.nanmin(stacked, axis=0), np.nanmax(stacked, axis=0)


def pendulum_trajectory_figure(stores: Stores, component: int, scale: float, ylabel: str,
                               bound: float | None):
    """Figs. angle_traj / pos_traj: an example pendulum trajectory under pMEF (a randomly but
    reproducibly chosen loop and repetition) and the per-step min/max over all pendulums and
    repetitions for MEF and pMEF."""
    store = stores.get("pendulum_trajectories")
    by_protocol = {p: pendulum_traces(store, p) for p in ("mef", "pmef")}
    by_protocol = {p: t for p, t in by_protocol.items() if t}
    require(by_protocol, "pendulum_trajectories has no pendulum traces for MEF or pMEF")
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for protocol, traces in by_protocol.items():
        steps, low, high = min_max_band(traces, component, scale)
        colour, _ = protocol_style(protocol)
        ax.fill_between(steps, low, high, color=colour, alpha=0.25, linewidth=0,
                        label=f"{protocol_label(store, protocol)} min/max ({len(traces)} traces)")
    example_pool = by_protocol.get("pmef") or next(iter(by_protocol.values()))
    example = example_pool[np.random.default_rng(EXAMPLE_TRACE_SEED).integers(len(example_pool))]
    steps, values = trajectory_window(example, component, scale)
    ax.plot(steps, values, color="black", linewidth=0.8,
            label=f"example: loop {example.loop}, repetition {example.repetition}")
    if bound is not None:
        for sign in (-1, 1):
            ax.axhline(sign * bound, color="gray", linestyle=":", linewidth=1)
    ax.set_xlabel("time step $t$ (10 ms)")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return fig


def fig_angle_traj(stores: Stores):
    return pendulum_trajectory_figure(stores, PENDULUM_ANGLE_INDEX, 180 / math.pi,
                                      r"pendulum angle $\phi$ (deg)", bound=5.0)


def fig_pos_traj(stores: Stores):
    return pendulum_trajectory_figure(stores, PENDULUM_POSITION_INDEX, 1.0,
                                      r"cart position $\xi$ (m)", bound=None)


def fig_mses_pend(stores: Stores):
    """Fig. mses_pend: box plots of the per-loop, per-repetition mean nMSE for each class
    (I_easy, IP, I_hard) × protocol (RR, MEF, WiFresh, pMEF) in the pendulum network; log y.
    Non-finite values (diverged loops) are left out."""
    store = stores.get("pendulum")
    data: dict[tuple[str, str], list[float]] = {}
    for protocol in store.protocols_run(scheduled=True):
        for point in store.points(done_only=True, protocol=protocol):
            for _rep, _loop, loop_class, value in store.loop_column(point.point_id, "mean_nmse"):
                if math.isfinite(value) and value > 0:
                    data.setdefault((loop_class, protocol), []).append(value)
    require(data, "pendulum has no finite per-loop nMSE")
    classes = [c for c in ("easy", "pendulum", "mid", "hard") if any(k[0] == c for k in data)]
    protocols = [p for p in store.protocols_run(scheduled=True) if any(k[1] == p for k in data)]
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    width = 0.8 / len(protocols)
    for k, protocol in enumerate(protocols):
        positions = [i + (k - (len(protocols) - 1) / 2) * width for i in range(len(classes))]
        values = [data.get((c, protocol), [math.nan]) for c in classes]
        boxes = ax.boxplot(values, positions=positions, widths=width * 0.9, patch_artist=True,
                           manage_ticks=False, medianprops={"color": "black"})
        colour, _ = protocol_style(protocol)
        for patch in boxes["boxes"]:
            patch.set_facecolor(colour)
            patch.set_alpha(0.6)
        ax.plot([], [], color=colour, linewidth=8, alpha=0.6, label=protocol_label(store, protocol))
    ax.set_xticks(range(len(classes)), [CLASS_LABEL[c] for c in classes])
    ax.set_yscale("log")
    ax.set_ylabel("mean nMSE per loop and repetition")
    ax.grid(True, axis="y", which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return fig


# Every figure: paper label (file name) -> drawing function, in the paper's order.
FIGURES = {
    "error_distr": fig_error_distr,
    "state_evol": fig_state_evol,
    "adra": fig_adra,
    "ra_mean_aoi": fig_ra_mean_aoi,
    "ra_lqg_cost": fig_ra_lqg_cost,
    "sch_mean_aoi": fig_sch_mean_aoi,
    "fractions": fig_fractions,
    "sch_mse": fig_sch_mse,
    "sch_lqg_cost": fig_sch_lqg_cost,
    "norm_mse": fig_norm_mse,
    "angle_traj": fig_angle_traj,
    "pos_traj": fig_pos_traj,
    "mses_pend": fig_mses_pend,
}


def draw_all(results_dir: str, out_dir: str, only=None) -> tuple[list[str], list[str], list[str]]:
    """Draw the figures; returns (written names, skipped names, failed names)."""
    os.makedirs(out_dir, exist_ok=True)
    stores = Stores(results_dir)
    written, skipped, failed = [], [], []
    try:
        for name, draw in FIGURES.items():
            if only and name not in only:
                continue
            try:
                fig = draw(stores)
            except MissingInput as missing:
                print(f"figures: skipping {name}: {missing}", file=sys.stderr)
                skipped.append(name)
                continue
            except Exception:  # noqa: BLE001 — one broken figure must not stop the others
                print(f"figures: {name} failed:", file=sys.stderr)
                traceback.print_exc()
                failed.append(name)
                plt.close("all")
                continue
            for extension in ("png", "svg"):
                stopping.write_atomically(
                    os.path.join(out_dir, f"{name}.{extension}"),
                    lambda path, extension=extension: fig.savefig(
                        path, format=extension, dpi=150, bbox_inches="tight"))
            plt.close(fig)
            written.append(name)
    finally:
        stores.close()
    return written, skipped, failed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Draw the paper's figures from result stores.")
    parser.add_argument("--results", default=DEFAULT_RESULTS_DIR,
                        help="directory with <experiment>.sqlite (default results/paper)")
    parser.add_argument("--out", default=os.path.join(DEFAULT_RESULTS_DIR, "figures"),
                        help="directory for <figure>.png and .svg (default results/paper/figures)")
    parser.add_argument("--only", nargs="*", choices=list(FIGURES), help="draw only these")
    args = parser.parse_args(argv)
    problem = results_dir_problem(args.results) or (
        f"{args.out}: --out: is a file, not a directory" if os.path.isfile(args.out) else None)
    if problem:
        print(f"figures: error: {problem}", file=sys.stderr)
        return 2
    written, skipped, failed = draw_all(args.results, args.out, args.only)
    print(f"figures: wrote {len(written)} ({', '.join(written)}) to {args.out}; "
          f"skipped {len(skipped)}; failed {len(failed)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(stopping.run(main, "the figures written before it are complete"))
