"""Campaigns on Dask (``freefloat campaign SPEC.toml --out DIR``): the runs of a campaign file
(:mod:`freefloat.campaign.spec`) on a Dask distributed cluster — a LocalCluster of one process
per worker by default, or the scheduler at an address — with every finished run stored at once
(:mod:`freefloat.campaign.store`), so an interrupted campaign resumes where it stopped.

Workers read the scenario files at the paths of the campaign (a LocalCluster always can; the
workers of a remote cluster need the same files at the same paths) and refuse a file whose
content changed since the campaign was expanded.
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import hashlib
import json
import os
import socket
import uuid
from pathlib import Path
from typing import Any, Callable

import numpy as np

from freefloat.campaign.interrupt import interrupt_between_runs
from freefloat.campaign.spec import Run, capture_planner_section, load_campaign
from freefloat.campaign.store import Store
from freefloat.errors import FreefloatError

#: The store's file name in the output directory.
STORE_NAME = "results.sqlite"


class CampaignError(FreefloatError):
    """A campaign could not run (Dask missing, a scheduler unreachable, a world file changed)."""


@functools.lru_cache(maxsize=64)
def _scenario(path: str, digest: str) -> Any:
    """A worker's parsed 2D scenario and its shortest path into the goal disc, once per file."""
    from freefloat.planning.planner import shortest_to_goal_region
    from freefloat.planning.scenario import load_scenario

    _check_digest(path, digest)
    sc = load_scenario(path)
    return sc, shortest_to_goal_region(sc.world(), sc.problem.start, sc.problem.goal, sc.problem.goal_tolerance)


def _check_digest(path: str, digest: str) -> None:
    if hashlib.sha256(Path(path).read_bytes()).hexdigest() != digest:
        raise CampaignError(f"`{path}` changed since the campaign was expanded; its runs would not be the runs of the store's keys")


def execute(run_dict: dict[str, Any]) -> dict[str, Any]:
    """One run, on a worker: the result columns of the store plus ``details``. Planner
    outcomes are statuses; every exact 2D path is checked exactly before it counts."""
    from freefloat.campaign.spec import LIMIT_KEYS
    from freefloat.errors import PlannerBugError

    run = Run(**run_dict)
    worker = f"{socket.gethostname()}:{os.getpid()}"
    if run.world_kind == "2d":
        from freefloat.planning.planner import plan_scenario

        sc, shortest = _scenario(run.scenario_path, run.scenario_sha256)
        limits = {k: v for k, v in run.options.items() if k in LIMIT_KEYS}
        options = {k: v for k, v in run.options.items() if k not in LIMIT_KEYS}
        res = plan_scenario(sc, planner=run.planner, seed=run.seed, **limits, **options)
        if res.status == "exact" and not sc.world().is_path_valid(res.path):
            raise PlannerBugError(f"{run.label} seed {run.seed} on {run.world}: the returned path fails the exact check")
        s = res.stats
        exact = res.status == "exact"
        first = s.get("first_solution_length")
        return {
            "status": res.status, "time": s["time"], "time_first_solution": s.get("time_first_solution"),
            "solution_length": s["solution_length"], "first_solution_length": first,
            "length_ratio": s["solution_length"] / shortest if (exact and shortest) else None,
            "first_length_ratio": first / shortest if (first is not None and shortest) else None,
            "iterations": s["iterations"], "graph_states": s["graph_states"],
            "details": {"shortest_length": shortest, "path_states": s["path_states"]},
            "worker": worker,
        }
    from freefloat.capture.planner import plan_capture

    _check_digest(run.scenario_path, run.scenario_sha256)
    cap = plan_capture(run.scenario_path, seed=run.seed, planner=capture_planner_section(run))
    return {
        "status": cap.status, "time": float(sum(cap.timings_s.values())),
        "details": {"message": cap.message, "summary": _plain(cap.summary), "timings_s": dict(cap.timings_s)},
        "worker": worker,
    }


def _plain(x: Any) -> Any:
    """numpy values -> JSON-ready Python values."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    return x


@dataclasses.dataclass
class CampaignOutcome:
    """What a campaign call did: runs in the grid, already stored before, run now, failed
    (exceptions, not statuses: a failed run is not stored, so a resume retries it), and the
    summary rows."""

    total: int
    already_done: int
    ran: int
    failures: list[str]
    summary: list[dict[str, Any]]
    store: Path


def _client(scheduler: str | None, workers: int | None) -> tuple[Any, Any]:
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise CampaignError("campaigns need Dask distributed: install freefloat with the `campaign` extra (pip install 'freefloat[campaign]')") from None
    if scheduler is not None:
        try:
            return Client(scheduler, timeout="10s"), None
        except (OSError, TimeoutError) as err:
            raise CampaignError(f"cannot reach the Dask scheduler at `{scheduler}`: {err}") from None
    n = workers or os.cpu_count() or 1
    # One single-threaded process per worker: runs do not share a GIL, and a run's planner
    # clock is not disturbed by a second thread of its own process.
    # The dashboard on a free loopback port: the default (8787, also for None) collides with any
    # other cluster on the machine, and Dask's "port in use" warning then fails the start.
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0")
    return Client(cluster), cluster


def run_campaign(
    spec_path: str | Path,
    out_dir: str | Path,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: Callable[[int, int, int], None] | None = None,
) -> CampaignOutcome:
    """Runs the campaign's runs that the store in ``out_dir`` does not hold yet; returns what
    it did and the summary of every run of the grid. ``progress(done, total, failed)`` is
    called once before the first run and after each. Ctrl-C (SIGINT, in the main thread) raises
    KeyboardInterrupt after the run that finishes next is stored; a second one at once."""
    out = Path(out_dir)
    spec, runs = load_campaign(spec_path, worlds_dir=out / "worlds")
    out.mkdir(parents=True, exist_ok=True)
    failures: list[str] = []
    with Store(out / STORE_NAME) as store:
        done = store.done_keys()
        todo = [r for r in runs if r.key not in done]
        already = len(runs) - len(todo)
        ran = 0
        if progress:
            progress(already, len(runs), 0)
        if todo:
            from dask.distributed import as_completed

            session = uuid.uuid4().hex
            client, cluster = _client(scheduler, workers)
            try:
                by_key = {f"freefloat-run-{r.key}": r for r in todo}
                futures = client.map(execute, [r.model_dump() for r in todo], key=list(by_key), pure=False)
                with interrupt_between_runs() as check_interrupt:
                    ran, failures = _collect(as_completed(futures), by_key, store, session, already, len(runs), progress,
                                             check_interrupt)
            finally:
                client.close()
                if cluster is not None:
                    cluster.close()
        summary = summarize(store.rows(r.key for r in runs))
    write_summary_csv(out / "summary.csv", summary)
    return CampaignOutcome(len(runs), already, ran, failures, summary, out / STORE_NAME)


def _collect(finished: Any, by_key: dict[str, Run], store: Store, session: str, already: int, total: int,
             progress: Callable[[int, int, int], None] | None, check_interrupt: Callable[[], None]) -> tuple[int, list[str]]:
    """Stores each run as its future finishes; returns the runs stored and the failures. An
    interruption (``check_interrupt`` raises) is taken after a run is stored."""
    ran, failures = 0, []
    for fut in finished:
        run = by_key[fut.key]
        try:
            result = fut.result()
        except Exception as err:  # noqa: BLE001 - any worker error is that run's failure, reported, not a traceback
            failures.append(f"{run.label} seed {run.seed} on {run.world}: {type(err).__name__}: {err}")
        else:
            store.add(run, result, session, result.get("worker"))
            ran += 1
        if progress:
            progress(already + ran, total, len(failures))
        check_interrupt()
    return ran, failures


#: Summary metrics: (store column, name in the summary).
SUMMARY_METRICS = (("time", "time_s"), ("time_first_solution", "time_first_solution_s"), ("first_length_ratio", "first_length_ratio"), ("length_ratio", "length_ratio"))


def summarize(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per world × label × option set: runs, exact share, and median / IQR of each metric
    over the exact runs."""
    groups: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault((r["world"], r["label"], r["options"]), []).append(r)
    out = []
    for (world, label, options), mine in groups.items():
        exact = [r for r in mine if r["status"] == "exact"]
        entry: dict[str, Any] = {"world": world, "planner": label, "options": options, "runs": len(mine), "exact": len(exact)}
        for col, name in SUMMARY_METRICS:
            vals = np.array([r[col] for r in exact if r[col] is not None], dtype=float)
            if len(vals):
                q1, med, q3 = np.percentile(vals, [25, 50, 75])
                entry[f"{name}_median"], entry[f"{name}_iqr"] = float(med), float(q3 - q1)
            else:
                entry[f"{name}_median"] = entry[f"{name}_iqr"] = None
        out.append(entry)
    return out


def write_summary_csv(path: Path, summary: list[dict[str, Any]]) -> None:
    fields = ["world", "planner", "options", "runs", "exact"] + [f"{n}_{s}" for _, n in SUMMARY_METRICS for s in ("median", "iqr")]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for e in summary:
            w.writerow({k: ("" if e.get(k) is None else e[k]) for k in fields})


def options_text(options_json: str) -> str:
    """``{"step": 1.5}`` -> ``step=1.5`` for tables."""
    opts = json.loads(options_json)
    return ", ".join(f"{k}={v}" for k, v in opts.items()) or "-"
