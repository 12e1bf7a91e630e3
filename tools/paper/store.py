"""Read-only access to one ncsmac result store (SQLite, docs/results-store.md, schema 3).

The figures (figures.py) and the report (report.py) read the simulator's output only through
these helpers, so the store contract is interpreted in one place:

* `Store.open(path)` opens a store read-only (StoreSchemaError for another schema version);
  `Store.find(results_dir, experiment)` returns None (with no exception) when
  `<results_dir>/<experiment>.sqlite` does not exist.
* `Store.kpis(table)` are the KPIs of `repetitions` or `loop_results` as the store's `kpis`
  table defines them (written by ncsmac from its one definition of the KPIs): the columns
  `repetition_column` and `loop_column` accept, with their units and meanings.
* `Store.points()` lists the sweep points with their swept parameters.
* `Store.repetition_column(point_id, column)` and `summarise(values)` give per-point means
  with 99 % Student-t confidence half-widths (the paper's "vertical bars illustrate 99 %
  confidence intervals").
* `Store.traces(point_id)` returns the stored traces as numpy arrays.

SQLite keeps +-inf as REAL and NaN as NULL (schema doc); both are mapped to float here
(NULL -> nan) so callers can filter with numpy.isfinite.

Divergence has one definition, the simulator's (docs/divergence.md): a repetition diverged
when its `diverged` flag is 1 (a state's |x|^2 passed the point's `divergence_threshold`);
its state-dependent KPIs (STATE_KPIS) are then those of an uncontrolled loop (and cover only
the steps until its state overflowed) and are read as +inf: never averaged as if the loop
had been controlled. Its AoI and frame counts stay meaningful: the run goes on.
"""

from __future__ import annotations

import math
import os
import re
import sqlite3
from dataclasses import dataclass, field

import numpy as np

from confidence import student_t_quantile

CONFIDENCE_LEVEL = 0.99  # the paper draws 99 % confidence intervals everywhere
SUPPORTED_SCHEMA_VERSION = "3"
# KPIs that follow the plant's state (LQG cost, eq. simLQG; estimation error): a diverged
# repetition's values of these are +inf (the module's docstring).
STATE_KPIS = ("mean_lqg_cost", "mean_estimation_error_sq")
# The simulator's divergence text: "loop 3 (hard) diverged at step 1234: |x|^2 = 1.2e+10".
DIVERGENCE_TEXT = re.compile(r"^loop (\d+) \((.*)\) diverged at step (\d+)")


class StoreSchemaError(Exception):
    """A store of a schema version these tools do not read."""


def results_dir_problem(path: str) -> str | None:
    """Why `path` cannot be a directory of result stores (missing, a file, unreadable), or
    None. A directory without stores is fine: its figures and claims are skipped."""
    if not os.path.exists(path):
        return f"{path}: --results: no such directory"
    if not os.path.isdir(path):
        return f"{path}: --results: is a file, not a directory of <experiment>.sqlite stores"
    if not os.access(path, os.R_OK | os.X_OK):
        return f"{path}: --results: cannot be read (permission denied)"
    return None


def as_float(value) -> float:
    """A REAL/NULL column value as float; NULL (the store's NaN) becomes nan."""
    return float("nan") if value is None else float(value)


@dataclass
class Point:
    """One sweep point (table `points` plus its `point_parameters`)."""

    point_id: int
    label: str
    protocol: str
    metric: str
    loops: int
    preset: str
    repetitions: int
    status: str
    error: str | None
    parameters: dict[str, str] = field(default_factory=dict)
    # run.divergence_threshold of the point (nan for a point that failed before it ran).
    divergence_threshold: float = float("nan")

    def parameter(self, key: str, default=None):
        """A swept parameter as text (e.g. "protocol.age_threshold"), or `default`."""
        return self.parameters.get(key, default)

    @property
    def done(self) -> bool:
        return self.status == "done"


@dataclass
class Summary:
    """Mean and 99 % Student-t half-width of one KPI over the repetitions of a point.

    `mean` and `half_width` are over the finite values only; `n_nonfinite` counts the
    repetitions whose value was inf or NULL (a diverged loop drives the LQG cost to inf),
    so a figure can mark the point as diverged instead of plotting a misleading mean.
    """

    mean: float
    half_width: float
    n_finite: int
    n_nonfinite: int
    maximum: float  # largest value, inf included (nan when there are no values)

    @property
    def n_total(self) -> int:
        return self.n_finite + self.n_nonfinite


def summarise(values, level: float = CONFIDENCE_LEVEL) -> Summary:
    """Mean and two-sided Student-t confidence half-width t_{(1+level)/2, n-1} * s / sqrt(n)."""
    array = np.asarray([as_float(v) for v in values], dtype=float)
    finite = array[np.isfinite(array)]
    n_nonfinite = int(array.size - finite.size)
    non_nan = array[~np.isnan(array)]
    maximum = float(non_nan.max()) if non_nan.size else float("nan")
    if finite.size == 0:
        return Summary(float("nan"), float("nan"), 0, n_nonfinite, maximum)
    mean = float(finite.mean())
    if finite.size < 2:
        return Summary(mean, float("nan"), int(finite.size), n_nonfinite, maximum)
    # sample standard deviation (ddof=1); np.std overflows to inf for values near 1e308,
    # which then correctly yields an infinite half-width.
    with np.errstate(over="ignore", invalid="ignore"):
        std = float(finite.std(ddof=1))
    t = student_t_quantile((1.0 + level) / 2.0, finite.size - 1)
    return Summary(mean, t * std / math.sqrt(finite.size), int(finite.size), n_nonfinite, maximum)


@dataclass
class Trace:
    """One traced loop of one repetition (table `traces`), as numpy arrays.

    Row k of every array is simulation step `first_step + k`.
    """

    point_id: int
    repetition: int
    loop: int
    loop_class: str | None  # from loop_results; None if that row is missing
    first_step: int
    age: np.ndarray       # (steps,)             AoI in steps
    state: np.ndarray     # (steps, state_dim)   x
    estimate: np.ndarray  # (steps, state_dim)   x-hat at the controller
    input: np.ndarray     # (steps, input_dim)   u

    @property
    def steps(self) -> np.ndarray:
        return self.first_step + np.arange(self.age.size)


def _blob_matrix(blob, rows: int, columns: int) -> np.ndarray:
    """A row-major little-endian float64 BLOB as a (rows, columns) array."""
    if blob is None:
        return np.full((rows, columns), np.nan)
    return np.frombuffer(blob, "<f8").reshape(rows, columns)


class Store:
    """One experiment's result store, opened read-only."""

    def __init__(self, path: str, connection: sqlite3.Connection):
        self.path = path
        self.db = connection
        self._kpis: dict[str, dict[str, tuple[str, str]]] = {}
        self._protocols: dict[str, dict] | None = None

    # ----------------------------------------------------------------- opening
    @classmethod
    def open(cls, path: str) -> "Store":
        # mode=ro: the plots must never alter (or create) a store the simulator owns.
        connection = sqlite3.connect(f"file:{os.path.abspath(path)}?mode=ro", uri=True)
        connection.row_factory = sqlite3.Row
        store = cls(path, connection)
        version = store.meta().get("schema_version")
        if version != SUPPORTED_SCHEMA_VERSION:
            connection.close()
            raise StoreSchemaError(
                f"{path}: result store schema version {version!r}; tools/paper reads version "
                f"{SUPPORTED_SCHEMA_VERSION} (docs/results-store.md): run the experiment again "
                "with this ncsmac into a new --db file")
        return store

    @classmethod
    def find(cls, results_dir: str, experiment: str) -> "Store | None":
        """`<results_dir>/<experiment>.sqlite` opened, or None if it is absent or unreadable."""
        path = os.path.join(results_dir, f"{experiment}.sqlite")
        if not os.path.isfile(path):
            return None
        try:
            store = cls.open(path)
            store.db.execute("select 1 from points limit 1").fetchall()
            return store
        except sqlite3.Error:
            return None

    def close(self) -> None:
        self.db.close()

    def has_table(self, table: str) -> bool:
        row = self.db.execute(
            "select 1 from sqlite_master where type='table' and name=?", (table,)).fetchone()
        return row is not None

    # ---------------------------------------------------------- metadata
    def meta(self) -> dict[str, str]:
        if not self.has_table("meta"):
            return {}
        return {r["key"]: r["value"] for r in self.db.execute("select key, value from meta")}

    def experiment(self) -> dict:
        """The single `experiment` row as a dict (empty if missing)."""
        if not self.has_table("experiment"):
            return {}
        row = self.db.execute("select * from experiment limit 1").fetchone()
        return dict(row) if row else {}

    def protocols(self) -> dict[str, dict]:
        """Every protocol the ncsmac that made the store knows, name -> its `protocols` row
        (label, mechanism, scheduled, policy, description), in the registry's order."""
        if self._protocols is None:
            self._protocols = {r["name"]: dict(r) for r in self.db.execute(
                "select * from protocols order by rowid")}
        return self._protocols

    def protocols_run(self, *, scheduled: bool) -> list[str]:
        """The scheduled (or random-access) protocols of this store's points, in the
        registry's order."""
        run = {p.protocol for p in self.points()}
        return [name for name, row in self.protocols().items()
                if name in run and bool(row["scheduled"]) == scheduled]

    # ---------------------------------------------------------- points
    def points(self, *, done_only: bool = False, **where) -> list[Point]:
        """Sweep points in point_id order, optionally filtered by column, e.g. protocol="mef"."""
        parameters: dict[int, dict[str, str]] = {}
        if self.has_table("point_parameters"):
            for r in self.db.execute("select point_id, key, value from point_parameters"):
                parameters.setdefault(r["point_id"], {})[r["key"]] = r["value"]
        result = []
        for r in self.db.execute("select * from points order by point_id"):
            point = Point(point_id=r["point_id"], label=r["label"] or "", protocol=r["protocol"],
                          metric=r["metric"], loops=int(r["loops"]), preset=r["preset"],
                          repetitions=int(r["repetitions"]), status=r["status"],
                          error=r["error"], parameters=parameters.get(r["point_id"], {}),
                          divergence_threshold=as_float(r["divergence_threshold"]))
            if done_only and not point.done:
                continue
            if all(getattr(point, k) == v for k, v in where.items()):
                result.append(point)
        return result

    def status_counts(self) -> dict[str, int]:
        return {r[0]: r[1] for r in
                self.db.execute("select status, count(*) from points group by status")}

    # ---------------------------------------------------------- KPIs
    def kpis(self, table: str) -> dict[str, tuple[str, str]]:
        """{name: (unit, meaning)} of the KPI columns of `repetitions` or `loop_results`, in
        column order, from the store's `kpis` table."""
        if table not in self._kpis:
            self._kpis[table] = {r["name"]: (r["unit"], r["meaning"]) for r in self.db.execute(
                "select name, unit, meaning from kpis where table_name=? order by rowid",
                (table,))}
        return self._kpis[table]

    def _check_kpi(self, table: str, column: str) -> None:
        if column not in self.kpis(table):  # columns cannot be bound as parameters
            raise ValueError(f"{self.path}: {table} has no KPI column {column!r}; its KPIs: "
                             + ", ".join(self.kpis(table)))

    def repetition_column(self, point_id: int, column: str) -> np.ndarray:
        """One network-wide KPI of every finished repetition of a point (NULL -> nan; a
        STATE_KPIS column of a diverged repetition -> inf)."""
        self._check_kpi("repetitions", column)
        rows = self.db.execute(
            f"select {column}, diverged from repetitions where point_id=? order by repetition",
            (point_id,)).fetchall()
        return np.array([math.inf if column in STATE_KPIS and r[1] == 1 else as_float(r[0])
                         for r in rows], dtype=float)

    def divergences(self, point_id: int) -> dict[int, tuple[int, str, int]]:
        """{repetition: (loop, class, step)} of the point's diverged repetitions: the loop
        whose state passed the threshold first, and when."""
        result = {}
        for r in self.db.execute("select repetition, divergence from repetitions "
                                 "where point_id=? and diverged=1", (point_id,)):
            match = DIVERGENCE_TEXT.match(r["divergence"] or "")
            result[r["repetition"]] = ((int(match[1]), match[2], int(match[3])) if match
                                       else (0, "", 0))
        return result

    def summary(self, point_id: int, column: str) -> Summary:
        return summarise(self.repetition_column(point_id, column))

    def loop_column(self, point_id: int, column: str) -> list[tuple[int, int, str, float]]:
        """(repetition, loop, class, value) of one per-loop KPI for every loop and repetition;
        a STATE_KPIS column of the loop that diverged is inf."""
        self._check_kpi("loop_results", column)
        rows = self.db.execute(
            f"select repetition, loop, class, {column} from loop_results where point_id=? "
            "order by repetition, loop", (point_id,)).fetchall()
        diverged = self.divergences(point_id) if column in STATE_KPIS else {}
        return [(r[0], r[1], r[2],
                 math.inf if diverged.get(r[0], (None,))[0] == r[1] else as_float(r[3]))
                for r in rows]

    def series(self, column: str, **where) -> list[tuple[int, Summary, Point]]:
        """(N, summary of `column`, point) for the done points matching `where`, by N.

        The usual "KPI against the number of loops" curve of one protocol (figs. ra_*, sch_*).
        """
        result = [(p.loops, self.summary(p.point_id, column), p)
                  for p in self.points(done_only=True, **where)]
        return sorted(result, key=lambda item: item[0])

    def class_share(self, point_id: int) -> dict[str, Summary]:
        """Share of all deliveries per loop class (paper fig. fractions): per repetition the
        sum of the class's `delivery_share` (those sum to 1 over loops), summarised over
        repetitions."""
        per_repetition: dict[int, dict[str, float]] = {}
        for repetition, _loop, loop_class, share in self.loop_column(point_id, "delivery_share"):
            shares = per_repetition.setdefault(repetition, {})
            if math.isfinite(share):
                shares[loop_class] = shares.get(loop_class, 0.0) + share
        classes = sorted({c for shares in per_repetition.values() for c in shares})
        return {c: summarise([s.get(c, 0.0) for s in per_repetition.values()]) for c in classes}

    # ---------------------------------------------------------- references and models
    def theory(self, point_id: int) -> dict[str, float]:
        if not self.has_table("theory"):
            return {}
        return {r[0]: as_float(r[1]) for r in self.db.execute(
            "select quantity, value from theory where point_id=?", (point_id,))}

    def error_model(self, point_id: int | None = None) -> dict[str, dict[str, np.ndarray]]:
        """{class: {"age", "mse", "nmse"}} (arrays over Δ) of one point, or of the first point
        that has each class when point_id is None (the models do not depend on the point)."""
        if not self.has_table("error_model"):
            return {}
        query = "select point_id, class, age, mse, nmse from error_model"
        arguments: tuple = ()
        if point_id is not None:
            query += " where point_id=?"
            arguments = (point_id,)
        rows: dict[str, dict[int, list]] = {}
        for r in self.db.execute(query + " order by point_id, class, age", arguments):
            per_point = rows.setdefault(r["class"], {})
            per_point.setdefault(r["point_id"], []).append(
                (r["age"], as_float(r["mse"]), as_float(r["nmse"])))
        result = {}
        for loop_class, per_point in rows.items():
            first = per_point[min(per_point)]
            result[loop_class] = {
                "age": np.array([a for a, _, _ in first], dtype=float),
                "mse": np.array([m for _, m, _ in first], dtype=float),
                "nmse": np.array([n for _, _, n in first], dtype=float)}
        return result

    def loop_classes(self, point_id: int) -> dict[str, dict]:
        if not self.has_table("loop_classes"):
            return {}
        return {r["class"]: dict(r) for r in self.db.execute(
            "select * from loop_classes where point_id=?", (point_id,))}

    # ---------------------------------------------------------- traces
    def traces(self, point_id: int, loops=None) -> list[Trace]:
        """Every stored trace of a point (optionally only the given loop numbers)."""
        if not self.has_table("traces"):
            return []
        classes = {(r[0], r[1]): r[2] for r in self.db.execute(
            "select repetition, loop, class from loop_results where point_id=?", (point_id,))}
        result = []
        for r in self.db.execute("select * from traces where point_id=? order by repetition, loop",
                                 (point_id,)):
            if loops is not None and r["loop"] not in loops:
                continue
            steps, n_x, n_u = int(r["steps"]), int(r["state_dimension"]), int(r["input_dimension"])
            age = np.frombuffer(r["age"], "<f8") if r["age"] is not None else np.full(steps, np.nan)
            result.append(Trace(
                point_id=point_id, repetition=r["repetition"], loop=r["loop"],
                loop_class=classes.get((r["repetition"], r["loop"])),
                first_step=int(r["first_step"]), age=age,
                state=_blob_matrix(r["state"], steps, n_x),
                estimate=_blob_matrix(r["estimate"], steps, n_x),
                input=_blob_matrix(r["input"], steps, n_u)))
        return result
