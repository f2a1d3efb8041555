"""Benchmark output that OMPL's tools read: OMPL's benchmark log format and the SQLite database
that OMPL's ``ompl_benchmark_statistics.py`` builds from such logs (tables ``experiments``,
``plannerConfigs``, ``enums``, ``runs``, ``progress`` and the views
``bestPlannerConfigsPerExperiment`` and ``bestPlannerConfigs``), which Planner Arena opens.

Both files are written from one :class:`Experiment` list, so they hold the same data. Property
names follow OMPL's (``time REAL``, ``solved BOOLEAN``, ``status ENUM``, ``graph states
INTEGER``, ...); freefloat's own statistics are added under the same naming. One deliberate
difference (docs/decisions.md): ``solved`` means an *exact* solution here, while OMPL also
counts approximate ones; ``approximate solution`` is its own column.
"""

from __future__ import annotations

import dataclasses
import datetime
import math
import platform
import socket
import sqlite3
from pathlib import Path
from typing import Any, Sequence

#: OMPL 1.5's PlannerStatus names, in enum order (the ``enums`` table and the ``status`` column).
STATUS_NAMES = (
    "Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
    "Approximate solution", "Exact solution", "Crash", "Unknown status",
)

#: freefloat's statuses -> the index in :data:`STATUS_NAMES`.
STATUS_VALUE = {"invalid_start": 1, "invalid_goal": 2, "timeout": 4, "approximate": 5, "exact": 6, "crash": 7}

#: The per-run properties: (OMPL-style name with its SQL type, benchmark row key or a function).
RUN_PROPERTIES: tuple[tuple[str, str], ...] = (
    ("time REAL", "time"),
    ("solved BOOLEAN", "_solved"),
    ("status ENUM", "_status"),
    ("approximate solution BOOLEAN", "_approximate"),
    ("solution length REAL", "solution_length"),
    ("solution segments INTEGER", "_segments"),
    ("graph states INTEGER", "graph_states"),
    ("graph motions INTEGER", "graph_motions"),
    ("iterations INTEGER", "iterations"),
    ("seed INTEGER", "seed"),
    ("time first solution REAL", "time_first_solution"),
    ("first solution length REAL", "first_solution_length"),
    ("iterations first solution INTEGER", "iterations_first_solution"),
    ("length ratio REAL", "length_ratio"),
    ("first length ratio REAL", "first_length_ratio"),
    ("state validity checks INTEGER", "state_validity_checks"),
    ("motion validity checks INTEGER", "motion_validity_checks"),
)

#: Progress properties of anytime planners, one sample per improvement of the best path.
PROGRESS_PROPERTIES = ("time REAL", "best cost REAL", "iterations INTEGER")


@dataclasses.dataclass
class PlannerRuns:
    """One planner's runs in one experiment: ``rows`` are benchmark rows (freefloat.planning.bench
    COLUMNS), ``traces`` their best-cost traces ((m, 3): time s, iteration, length m) or None
    for planners without progress data."""

    name: str
    settings: dict[str, str]
    rows: list[dict[str, Any]]
    traces: list[Any] | None = None


@dataclasses.dataclass
class Experiment:
    """One OMPL experiment: a world, a limit, the planners' runs. ``name`` has no spaces
    (OMPL's script reads the name as the last word of its line)."""

    name: str
    time_limit_s: float
    run_count: int
    total_time_s: float
    setup: str
    planners: list[PlannerRuns]
    #: Extra experiment columns: ``name TYPE`` -> value (names without spaces).
    properties: dict[str, Any] = dataclasses.field(default_factory=dict)
    seed: int = 0
    version: str = "freefloat 0.0.0"
    host: str = dataclasses.field(default_factory=socket.gethostname)
    date: str = dataclasses.field(default_factory=lambda: datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%b-%d %H:%M:%S.%f"))
    cpuinfo: str = dataclasses.field(default_factory=lambda: _cpuinfo())


def _cpuinfo() -> str:
    try:
        names = [ln.split(":", 1)[1].strip() for ln in Path("/proc/cpuinfo").read_text().splitlines() if ln.startswith("model name")]
    except OSError:
        names = []
    return f"{len(names)} × {names[0]}\n" if names else f"{platform.processor() or platform.machine()}\n"


def _run_values(row: dict[str, Any]) -> list[Any]:
    derived = {
        "_solved": int(row["status"] == "exact"),
        "_status": STATUS_VALUE.get(row["status"], 0),
        "_approximate": int(row["status"] == "approximate"),
        "_segments": (row["path_states"] - 1) if row.get("path_states") else None,
    }
    out = []
    for _, key in RUN_PROPERTIES:
        v = derived[key] if key in derived else row.get(key)
        if isinstance(v, float) and not math.isfinite(v):
            v = None
        out.append(v)
    return out


def _progress_samples(trace: Any) -> list[tuple[float, float, int]]:
    return [(float(t), float(c), int(i)) for t, i, c in trace]


def _text(v: Any) -> str:
    """A value as OMPL's log writes it (empty when missing)."""
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    return str(v)


def write_log(path: str | Path, experiment: Experiment) -> Path:
    """Writes one experiment as an OMPL benchmark log (readable by ompl_benchmark_statistics.py)."""
    name, _, number = experiment.version.partition(" ")
    lines = [f"{name} version {number}", f"Experiment {experiment.name}", f"{len(experiment.properties)} experiment properties"]
    lines += [f"{k} = {_text(v)}" for k, v in sorted(experiment.properties.items())]
    lines += [f"Running on {experiment.host}", f"Starting at {experiment.date}", "<<<|", experiment.setup.rstrip("\n"), "|>>>", "<<<|", experiment.cpuinfo.rstrip("\n"), "|>>>"]
    lines += [
        f"{experiment.seed} is the random seed",
        f"{experiment.time_limit_s!r} seconds per run",
        "0 MB per run",
        f"{experiment.run_count} runs per planner",
        f"{experiment.total_time_s!r} seconds spent to collect the data",
        "1 enum type",
        "|".join(("status",) + STATUS_NAMES),
        f"{len(experiment.planners)} planners",
    ]
    for p in experiment.planners:
        lines.append(p.name)
        lines.append(f"{len(p.settings)} common properties")
        lines += [f"{k} = {v}" for k, v in sorted(p.settings.items())]
        lines.append(f"{len(RUN_PROPERTIES)} properties for each run")
        lines += [name for name, _ in RUN_PROPERTIES]
        lines.append(f"{len(p.rows)} runs")
        lines += ["".join(f"{_text(v)}; " for v in _run_values(r)) for r in p.rows]
        if p.traces is not None:
            lines.append(f"{len(PROGRESS_PROPERTIES)} progress properties for each run")
            lines += list(PROGRESS_PROPERTIES)
            lines.append(f"{len(p.traces)} runs")
            lines += ["".join(f"{t!r},{c!r},{i},;" for t, c, i in _progress_samples(tr)) for tr in p.traces]
        lines.append(".")
    out = Path(path)
    out.write_text("\n".join(lines) + "\n")
    return out


def _column(name_and_type: str) -> tuple[str, str]:
    """``graph states INTEGER`` -> (``graph_states``, ``INTEGER``), as OMPL's script names columns."""
    *words, kind = name_and_type.split(" ")
    return "_".join(words), kind


_SCHEMA = """
CREATE TABLE IF NOT EXISTS experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512),
    totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER, version VARCHAR(128),
    hostname VARCHAR(1024), cpuinfo TEXT, date DATETIME, seed VARCHAR(24), setup TEXT);
CREATE TABLE IF NOT EXISTS plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT,
    name VARCHAR(512) NOT NULL, settings TEXT);
CREATE TABLE IF NOT EXISTS enums (name VARCHAR(512), value INTEGER, description TEXT,
    PRIMARY KEY (name, value));
CREATE TABLE IF NOT EXISTS runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER,
    plannerid INTEGER,
    FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
    FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS progress (runid INTEGER, time REAL, PRIMARY KEY (runid, time),
    FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
"""

# The per-run total time of the best-configuration views: `time` (no simplification time is
# recorded: the benchmark's times exclude simplification for every planner).
_RUN_TOTALS = """SELECT plannerid, plannerConfigs.name AS plannerName, experimentid, solved, time AS total_time
    FROM plannerConfigs INNER JOIN experiments INNER JOIN runs
    ON plannerConfigs.id = runs.plannerid AND experiments.id = runs.experimentid"""


def _columns(cur: sqlite3.Cursor, table: str) -> set[str]:
    return {row[1] for row in cur.execute(f"PRAGMA table_info({table})")}


def write_database(path: str | Path, experiments: Sequence[Experiment], append: bool = False) -> Path:
    """Writes the experiments into the SQLite database Planner Arena opens (replaced unless
    ``append``); columns are added for every property, as OMPL's script does."""
    db = Path(path)
    if db.exists() and not append:
        db.unlink()
    con = sqlite3.connect(db)
    try:
        cur = con.cursor()
        cur.execute("PRAGMA foreign_keys = ON")
        cur.executescript(_SCHEMA)
        if cur.execute("SELECT COUNT(*) FROM enums WHERE name = 'status'").fetchone()[0] == 0:
            cur.executemany("INSERT INTO enums VALUES (?, ?, ?)", [("status", i, d) for i, d in enumerate(STATUS_NAMES)])
        for exp in experiments:
            extra = {}
            for key, value in sorted(exp.properties.items()):  # OMPL's script adds them sorted
                col, kind = _column(key)
                if col not in _columns(cur, "experiments"):
                    cur.execute(f"ALTER TABLE experiments ADD {col} {kind}")
                extra[col] = value
            cols = ["name", "totaltime", "timelimit", "memorylimit", "runcount", "version", "hostname", "cpuinfo", "date", "seed", "setup", *extra]
            vals = [exp.name, exp.total_time_s, exp.time_limit_s, 0.0, exp.run_count, exp.version, exp.host, exp.cpuinfo, exp.date, str(exp.seed), exp.setup, *extra.values()]
            cur.execute(f"INSERT INTO experiments ({', '.join(cols)}) VALUES ({', '.join('?' * len(vals))})", vals)
            exp_id = cur.lastrowid
            run_cols = [_column(n) for n, _ in RUN_PROPERTIES]
            have = _columns(cur, "runs")
            for col, kind in run_cols:
                if col not in have:
                    cur.execute(f"ALTER TABLE runs ADD {col} {kind}")
            have = _columns(cur, "progress")
            for col, kind in (_column(n) for n in PROGRESS_PROPERTIES[1:]):
                if col not in have:
                    cur.execute(f"ALTER TABLE progress ADD {col} {kind}")
            for p in exp.planners:
                # OMPL's script joins each setting line (with its newline) and a ';'.
                settings = "".join(f"{k} = {v}\n;" for k, v in sorted(p.settings.items()))
                found = cur.execute("SELECT id FROM plannerConfigs WHERE name = ? AND settings = ?", (p.name, settings)).fetchone()
                if found:
                    planner_id = found[0]
                else:
                    cur.execute("INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)", (p.name, settings))
                    planner_id = cur.lastrowid
                insert = f"INSERT INTO runs (experimentid, plannerid, {', '.join(c for c, _ in run_cols)}) VALUES ({', '.join('?' * (len(run_cols) + 2))})"
                for i, row in enumerate(p.rows):
                    cur.execute(insert, [exp_id, planner_id, *_run_values(row)])
                    if p.traces is not None:
                        cur.executemany(
                            "INSERT OR IGNORE INTO progress (runid, time, best_cost, iterations) VALUES (?, ?, ?, ?)",
                            [(cur.lastrowid, t, c, it) for t, c, it in _progress_samples(p.traces[i])],
                        )
        per_exp = f"""SELECT plannerid, experimentid, MIN(avg_solved) AS avg_solved, avg_total_time FROM (
            SELECT plannerid, plannerName, experimentid, AVG(solved) AS avg_solved, AVG(total_time) AS avg_total_time
            FROM ({_RUN_TOTALS}) GROUP BY plannerid, experimentid)
            GROUP BY plannerName, experimentid ORDER BY avg_solved DESC, avg_total_time ASC"""
        overall = f"""SELECT plannerid, MIN(avg_solved) AS avg_solved, avg_total_time FROM (
            SELECT plannerid, plannerName, AVG(solved) AS avg_solved, AVG(total_time) AS avg_total_time
            FROM ({_RUN_TOTALS}) GROUP BY plannerid)
            GROUP BY plannerName ORDER BY avg_solved DESC, avg_total_time ASC"""
        for view, query in (("bestPlannerConfigsPerExperiment", per_exp), ("bestPlannerConfigs", overall)):
            cur.execute(f"DROP VIEW IF EXISTS {view}")
            cur.execute(f"CREATE VIEW {view} AS {query}")
        con.commit()
    finally:
        con.close()
    return db
