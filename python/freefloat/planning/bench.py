"""The planner benchmark (`freefloat bench planners`): seeded runs of every planner on one
scenario, one CSV row per run, a summary (median, interquartile range, success rate), and the
figures (box plots like Fig. 5, trees like Fig. 4, best cost over time).

Runs are sequential so that wall times are not disturbed by each other; seeds are 0..runs-1,
and the runs are interleaved (for each seed every planner in turn), so a change of machine load
touches every planner alike. ``peers=("ompl",)`` adds OMPL's planners (:mod:`freefloat.planning.ompl_peer`)
on the same world; ``max_iterations`` adds iteration-limited runs next to the time-limited ones.
Besides the CSV and summary, the runs are written as an OMPL benchmark log and the database
Planner Arena opens (:mod:`freefloat.planning.planner_arena`).
"""

from __future__ import annotations

import csv
import time
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from freefloat.json_output import strict_json
from freefloat.planning.planner import PLANNERS, PlanResult, plan_scenario, shortest_path, shortest_to_goal_region
from freefloat.planning.scenario import Scenario

#: The improved RRT*'s strategies: the paper's (a)–(c) and our (e)–(k) (docs/decisions.md).
STRATEGIES = ("goal_sampling", "fast_growing", "steer_library", "adaptive_goal_bias", "informed", "prune", "adaptive_sigma", "bidirectional", "tighten", "restarts")

#: Ablation variants of the improved RRT*: each strategy switched off in turn (the others at
#: the defaults), and the paper's planner ((e)–(k) off), so the benchmark shows what each
#: contributes (`freefloat bench planners --ablation`).
VARIANTS: dict[str, tuple[str, dict[str, bool]]] = {
    **{f"improved_rrt_star-no_{key}": ("improved_rrt_star", {key: False}) for key in STRATEGIES},
    "improved_rrt_star-paper": ("improved_rrt_star", {key: False for key in STRATEGIES[3:]}),
}

#: Planners that keep improving until the time limit.
ANYTIME = ("rrt_star", "improved_rrt_star")


def resolve(label: str) -> tuple[str, dict[str, bool]]:
    """A benchmark label -> (planner name, options). Labels are planner names or VARIANTS keys."""
    if label in VARIANTS:
        return VARIANTS[label]
    if label in PLANNERS:
        return label, {}
    from freefloat.errors import UnknownPlannerError

    raise UnknownPlannerError(f"unknown planner `{label}`; known: {', '.join(list(PLANNERS) + list(VARIANTS))}")


#: CSV columns, in order (``limit``: ``time`` or ``iterations``, the kind of limit of the run).
COLUMNS = [
    "planner", "seed", "status", "time", "time_first_solution", "first_solution_length", "iterations",
    "iterations_first_solution", "graph_states", "graph_motions", "path_states", "solution_length",
    "simplified_solution_length", "solution_clearance", "motion_validity_checks",
    "nearest_neighbor_queries", "length_ratio", "first_length_ratio", "cost_at_0.25s", "cost_at_1s", "limit",
]

#: The metrics the summary reports.
SUMMARY_METRICS = ["time", "time_first_solution", "solution_length", "length_ratio", "first_length_ratio", "path_states", "graph_states", "cost_at_0.25s", "cost_at_1s"]

#: Peers `run_benchmark` knows.
PEERS = ("ompl",)


def cost_at(trace: np.ndarray, t: float) -> float | None:
    """Best path length (m) reached by time ``t`` (s) in a best-cost trace, None if unsolved."""
    if len(trace) == 0:
        return None
    idx = int(np.searchsorted(trace[:, 0], t, side="right")) - 1
    return float(trace[idx, 2]) if idx >= 0 else None


def stats_row(label: str, seed: int, status: str, stats: dict[str, Any], trace: np.ndarray, shortest: float | None, time_limit_s: float | None) -> dict[str, Any]:
    """One CSV row from a run's statistics (freefloat's names) and best-cost trace, for
    freefloat's planners and for peers alike. The ``cost_at_<t>`` columns stay empty when the
    run's ``time_limit_s`` is below ``t``: the run never reached that time, so its final cost is
    not a cost at ``t``."""
    row = {k: stats.get(k) for k in COLUMNS if k in stats}
    row["planner"] = label
    row["seed"] = seed
    row["status"] = status
    row["length_ratio"] = (stats["solution_length"] / shortest) if (shortest and status == "exact") else None
    fl = stats.get("first_solution_length")
    row["first_length_ratio"] = fl / shortest if (shortest and fl is not None) else None
    for key, t in (("cost_at_0.25s", 0.25), ("cost_at_1s", 1.0)):
        reached = time_limit_s is None or time_limit_s >= t
        row[key] = cost_at(trace, t) if reached else None
    return row


def run_row(result: PlanResult, shortest: float | None, label: str | None = None, time_limit_s: float | None = None) -> dict[str, Any]:
    """One CSV row of a freefloat run (``label`` names ablation variants; default: the planner's
    name); see :func:`stats_row`."""
    return stats_row(label or result.planner, result.seed, result.status, result.stats, result.best_cost_trace, shortest, time_limit_s)


def summarize(rows: list[dict[str, Any]], planners: Sequence[str]) -> dict[str, dict[str, Any]]:
    """Per planner: success rate and median / Q1 / Q3 of each metric over successful runs."""
    out: dict[str, dict[str, Any]] = {}
    for p in planners:
        mine = [r for r in rows if r["planner"] == p]
        ok = [r for r in mine if r["status"] == "exact"]
        entry: dict[str, Any] = {"runs": len(mine), "success_rate": len(ok) / len(mine) if mine else 0.0}
        for m in SUMMARY_METRICS:
            vals = np.array([float(r[m]) for r in ok if r.get(m) is not None], dtype=float)
            if len(vals):
                q1, med, q3 = np.percentile(vals, [25, 50, 75])
                entry[m] = {"median": float(med), "q1": float(q1), "q3": float(q3), "iqr": float(q3 - q1), "n": int(len(vals))}
            else:
                entry[m] = None
        out[p] = entry
    return out


def run_benchmark(
    scenario: Scenario,
    runs: int,
    planners: Sequence[str] = PLANNERS,
    time_limit_s: float = 1.0,
    out_dir: str | Path = "out/bench",
    progress: Callable[[str, int], None] | None = None,
    figures: bool = True,
    *,
    peers: Sequence[str] = (),
    max_iterations: int | None = None,
    peer_binary: str | Path | None = None,
    stage: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Runs ``runs`` seeds of every planner with a time limit (anytime planners use all of it;
    the others stop at their first solution), and with ``max_iterations`` the same again with
    that iteration limit instead. ``peers`` (``"ompl"``) adds OMPL's planners. Writes
    ``runs.csv``, ``summary.json``, ``ompl_benchmark_<limit>.log``, ``benchmark.db`` and the figures
    into ``out_dir`` and returns the summary. A missing peer raises PeerError before any run.
    ``progress(planner, seed)`` is called after each run, ``stage(label)`` before the figures."""
    from freefloat.planning import ompl_peer
    from freefloat.planning import planner_arena

    out = Path(out_dir)
    unknown = [p for p in peers if p not in PEERS]
    if unknown:
        from freefloat.errors import InvalidParameterError

        raise InvalidParameterError(f"invalid value for `peers`: {', '.join(unknown)}; allowed: {', '.join(PEERS)}")
    binary = ompl_peer.find_binary(peer_binary) if peers else None
    out.mkdir(parents=True, exist_ok=True)
    world = scenario.world()
    start, goal = scenario.problem.start, scenario.problem.goal
    sp = shortest_path(world, start, goal)
    # Paths may end anywhere in the goal disc: compare with the shortest path into the disc.
    shortest = shortest_to_goal_region(world, start, goal, scenario.problem.goal_tolerance)
    specs = {p: resolve(p) for p in planners}
    peer_labels = ompl_peer.labels() if peers else []
    labels = list(planners) + peer_labels
    world_file = out / "ompl_world.txt"
    if binary is not None:
        world_file.write_text(ompl_peer.world_text(scenario))
    step = ompl_peer.step_of(scenario)
    # (kind, time limit s, iteration limit): the time-limited runs, then the iteration-limited.
    limits: list[tuple[str, float | None, int | None]] = [("time", time_limit_s, None)]
    if max_iterations is not None:
        limits.append(("iterations", None, max_iterations))
    rows: list[dict[str, Any]] = []
    traces: dict[tuple[str, str], list[np.ndarray]] = {}
    wall: dict[str, float] = {kind: 0.0 for kind, _, _ in limits}
    ompl_version = None
    for seed in range(runs):
        for kind, t_limit, n_limit in limits:
            for label in labels:
                t0 = time.perf_counter()
                if label in specs:
                    name, options = specs[label]
                    res = plan_scenario(scenario, planner=name, seed=seed, time_limit_s=t_limit, max_iterations=n_limit, first_solution=False, cost_threshold=None, **options)
                    if res.status == "exact" and not world.is_path_valid(res.path):
                        from freefloat.errors import PlannerBugError

                        raise PlannerBugError(f"{label} seed {seed}: returned path fails the exact check; a freefloat bug, please report")
                    row, trace = run_row(res, shortest, label, t_limit), res.best_cost_trace
                else:
                    peer = label[len(ompl_peer.LABEL_PREFIX):]
                    got = ompl_peer.run(binary, world_file, peer, seed, t_limit, n_limit, step)  # type: ignore[arg-type]
                    _check_peer_path(world, scenario, label, seed, got)
                    ompl_version = got["ompl_version"]
                    trace = got["best_cost_trace"]
                    row = stats_row(label, seed, got["status"], ompl_peer.row_stats(got), trace, shortest, t_limit)
                wall[kind] += time.perf_counter() - t0
                row["limit"] = kind
                rows.append(row)
                traces.setdefault((kind, label), []).append(trace)
                if progress:
                    progress(label, seed)
    with open(out / "runs.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r[k]) for k in COLUMNS})
    summary = {
        "scenario": scenario.name,
        "runs": runs,
        "time_limit_s": time_limit_s,
        "max_iterations": max_iterations,
        "shortest_length": shortest,
        "shortest_length_to_goal_point": sp.length if sp else None,
        "ompl_version": ompl_version,
        "planners": summarize([r for r in rows if r["limit"] == "time"], labels),
    }
    if max_iterations is not None:
        summary["planners_iteration_limited"] = summarize([r for r in rows if r["limit"] == "iterations"], labels)
    (out / "summary.json").write_text(strict_json(summary))
    experiments = _arena_experiments(scenario, runs, labels, specs, limits, rows, traces, wall, shortest, step, ompl_version)
    for exp, (kind, _, _) in zip(experiments, limits):
        planner_arena.write_log(out / f"ompl_benchmark_{kind}.log", exp)
    planner_arena.write_database(out / "benchmark.db", experiments)
    if figures:
        if stage is not None:  # the runs are all done: say what the remaining seconds are for
            stage("drawing the figures (box plots, trees, best cost)")
        _figures(scenario, out, rows, labels, specs, {lab: traces[("time", lab)] for lab in labels}, shortest, sp, time_limit_s)
    return summary


def _check_peer_path(world: Any, scenario: Scenario, label: str, seed: int, got: dict[str, Any]) -> None:
    """Every path a peer returns is checked exactly by freefloat's core, and an exact one must
    end in the goal disc; a failure means the peer's checker disagrees with the core's."""
    from freefloat.errors import PeerError

    path = got["path"]
    if len(path) and not world.is_path_valid(path):
        raise PeerError(f"{label} seed {seed}: the OMPL peer's path fails freefloat's exact check (the peer's validity checker disagrees with the core's)")
    if got["status"] == "exact":
        miss = float(np.hypot(*(path[-1] - np.asarray(scenario.problem.goal))))
        if miss > scenario.problem.goal_tolerance:
            raise PeerError(f"{label} seed {seed}: the OMPL peer's exact path ends {miss:.6g} m from the goal (tolerance {scenario.problem.goal_tolerance} m)")


def _arena_experiments(scenario, runs, labels, specs, limits, rows, traces, wall, shortest, step, ompl_version):  # type: ignore[no-untyped-def]
    """The runs as Planner Arena experiments, one per kind of limit."""
    from freefloat._core import __version__
    from freefloat.planning import ompl_peer
    from freefloat.planning.planner_arena import Experiment, PlannerRuns

    out = []
    for kind, t_limit, n_limit in limits:
        planners = []
        for label in labels:
            mine = [r for r in rows if r["limit"] == kind and r["planner"] == label]
            if label in specs:
                name, options = specs[label]
                settings = {"implementation": f"freefloat {__version__}", "planner": name, **{f"option {k}": str(v) for k, v in {**scenario.planner.options.get(name, {}), **options}.items()}}
                anytime = name in ANYTIME
            else:
                peer = label[len(ompl_peer.LABEL_PREFIX):]
                settings = {"implementation": f"OMPL {ompl_version}", "planner": peer, "range": "default (batch planner)" if peer == "BITstar" else repr(step)}
                anytime = peer in ompl_peer.ANYTIME
            planners.append(PlannerRuns(label, settings, mine, traces[(kind, label)] if anytime else None))
        limit_text = f"{t_limit} s" if kind == "time" else f"{n_limit} iterations"
        props: dict[str, Any] = {"scenario VARCHAR(512)": scenario.name, "limit_kind VARCHAR(16)": kind, "shortest_length REAL": shortest,
                                 "max_iterations INTEGER": n_limit, "ompl_version VARCHAR(128)": ompl_version}
        props = {k: v for k, v in props.items() if v is not None}  # absent, not empty (OMPL's script stores '' for empty)
        setup = (
            f"freefloat bench planners on scenario {scenario.name}: {scenario.description}\n"
            f"{runs} runs per planner, seeds 0..{runs - 1}, interleaved; limit {limit_text}; step / range {step} m\n"
            "times: the planner's own clock, setup and simplification excluded; every path checked exactly\n"
        )
        out.append(Experiment(
            name=f"{scenario.name}_{limit_text.replace(' ', '_')}", time_limit_s=float(t_limit or 0.0), run_count=runs, total_time_s=wall[kind],
            setup=setup, planners=planners, properties=props, version=f"freefloat {__version__}",
        ))
    return out


def _figures(scenario, out, rows, labels, specs, traces, shortest, sp, time_limit_s):  # type: ignore[no-untyped-def]
    """Box plots of the time-limited runs, trees like the paper's Fig. 4 (freefloat's planners)
    and best cost over time of the anytime planners."""
    from freefloat.planning import ompl_peer
    from freefloat.planning import plots as plotting

    world = scenario.world()
    start, goal = scenario.problem.start, scenario.problem.goal
    plotting.plot_boxes(out / "boxplots.png", [r for r in rows if r["limit"] == "time"], labels)
    # Trees as in the paper's Fig. 4, seed 0: the anytime planners after 1000 iterations (a
    # 1 s RRT* tree has ~10^5 states and paints the whole world), the others at their first
    # solution.
    examples: dict[str, PlanResult] = {}
    for p, (name, options) in specs.items():
        anytime_planner = name in ANYTIME
        examples[p] = plan_scenario(
            scenario,
            planner=name,
            seed=0,
            # The run's time limit bounds a goal no planner reaches (a walled-off goal:
            # 10^6 RRT iterations took minutes); solvable worlds stop earlier.
            time_limit_s=time_limit_s,
            max_iterations=1000 if anytime_planner else 1_000_000,
            first_solution=not anytime_planner,
            cost_threshold=None,
            **options,
        )
    when = {p: ("at 1000 iterations" if specs[p][0] in ANYTIME else "at its first solution") for p in examples}
    if examples:
        plotting.plot_trees(out / "trees.png", world, examples, start, goal, sp.path if sp else None, when)
    anytime = {p: traces[p] for p in labels if (specs[p][0] in ANYTIME if p in specs else p[len(ompl_peer.LABEL_PREFIX):] in ompl_peer.ANYTIME)}
    if anytime:
        plotting.plot_best_cost(out / "best_cost.png", anytime, shortest, time_limit_s)
