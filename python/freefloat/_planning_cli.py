"""The planning commands of the ``freefloat`` CLI: ``plan`` and ``bench planners``.
Registered on the app in :mod:`freefloat.cli`."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Optional

import typer

from freefloat._cli_util import fail, guarded
from freefloat._outputs import check_dir_path, check_file_path, staged_dir, write_text_atomic
from freefloat.errors import FreefloatError
from freefloat.json_output import strict_json


def plan_command(
    scenario: Path = typer.Argument(..., help="Scenario TOML file (docs/scenario-format.md)."),
    planner: Optional[str] = typer.Option(None, "--planner", help="Planner name (default: the scenario's)."),
    seed: Optional[int] = typer.Option(None, "--seed", help="Random seed (default: the scenario's)."),
    time_limit: Optional[float] = typer.Option(None, "--time-limit", help="Time limit in s (default: the scenario's)."),
    max_iterations: Optional[int] = typer.Option(None, "--max-iterations", help="Iteration limit (reproducible runs)."),
    first_solution: bool = typer.Option(False, "--first-solution", help="Stop at the first solution."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write the result as JSON (docs/plan-json.md)."),
    plot: Optional[Path] = typer.Option(None, "--plot", help="Write a PNG of world, tree and path."),
    out: Optional[Path] = typer.Option(None, "--out", help="Directory for plan.json and plan.png (capture scenarios: trajectory.csv, summary.json, figures, GIF)."),
    figures: bool = typer.Option(True, "--figures/--no-figures", help="Capture scenarios: write the figures (Figs. 11-15, 23a/b) into --out."),
    gif: bool = typer.Option(True, "--gif/--no-gif", help="Capture scenarios: write the animated GIF into --out."),
    whole_arm: Optional[bool] = typer.Option(None, "--whole-arm-checking/--no-whole-arm-checking",
                                              help="Capture scenarios: check every body (default: the scenario's) or only the end effector (Fig. 23b)."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out folder that is not a previous `plan` output (docs/errors.md)."),
) -> None:
    """Plan on a scenario and print a short summary. A 2D scenario plans a point path; a capture
    scenario (one that names a robot, docs/scenario-format.md) plans the free-floating arm."""
    from freefloat.capture import is_capture_scenario
    from freefloat.planning import plan_scenario, shortest_path, shortest_to_goal_region
    from freefloat.scenario import load_scenario

    if is_capture_scenario(scenario):
        from freefloat import _capture_cli

        if first_solution or plot is not None:
            fail(ValueError("`--first-solution` and `--plot` are for 2D scenarios; a capture scenario writes its figures with `--out`"))
        _capture_cli.run(scenario, out=out, seed=seed, planner=planner, time_limit=time_limit, max_iterations=max_iterations,
                         json_out=json_out, figures=figures, gif=gif, whole_arm_checking=whole_arm, force=force)
        return

    # Output paths are checked before planning; --out is staged and moved into place whole.
    json_out = check_file_path(json_out, "--json")
    plot = check_file_path(plot, "--plot")
    if out is not None:
        check_dir_path(out, "--out", "plan", force)
    try:
        sc = load_scenario(scenario)
        overrides = {}
        if time_limit is not None:
            overrides["time_limit_s"] = time_limit
        if max_iterations is not None:
            overrides["max_iterations"] = max_iterations
        if first_solution:
            overrides["first_solution"] = True
        result = plan_scenario(sc, planner=planner, seed=seed, **overrides)
        world = sc.world()
        sp = shortest_path(world, sc.problem.start, sc.problem.goal)
        region = shortest_to_goal_region(world, sc.problem.start, sc.problem.goal, sc.problem.goal_tolerance)
    except FreefloatError as err:  # bad input, or a PlannerBugError: one line, never a traceback
        fail(err)
    data = result.to_dict()
    data["scenario"] = sc.name
    data["shortest_length"] = sp.length if sp else None
    data["shortest_length_to_goal_region"] = region

    def write(json_path: Path | None, plot_path: Path | None) -> None:
        if json_path is not None:
            write_text_atomic(json_path, strict_json(data))
        if plot_path is not None:
            from freefloat import plotting

            plotting.plot_plan(plot_path, world, result, sc.problem.start, sc.problem.goal, sp.path if sp else None)

    if out is not None:
        with staged_dir(out, "plan", force) as tmp:
            write(None if json_out else tmp / "plan.json", None if plot else tmp / "plan.png")
    write(json_out, plot)
    s = result.stats
    if result.status in ("invalid_start", "invalid_goal"):
        typer.echo(f"{result.planner}: {result.status}: {result.message}")
        raise typer.Exit(code=1)
    length = f"{result.length:.3f} m" if result.length is not None else "-"
    ratio = f" ({result.length / region:.4f} × the shortest into the goal region, {region:.3f} m)" if (region and result.length) else ""
    first = f", first solution {s['time_first_solution'] * 1e3:.2f} ms" if s["time_first_solution"] is not None else ""
    typer.echo(f"{result.planner} seed {result.seed}: {result.status}, length {length}{ratio}, {s['path_states']} path states, {s['graph_states']} graph states, {s['iterations']} iterations, {s['time'] * 1e3:.2f} ms{first}")
    if result.status != "exact":
        raise typer.Exit(code=1)


def bench_planners(
    scenario: Path = typer.Argument(..., help="Scenario TOML file."),
    runs: int = typer.Option(100, "--runs", min=1, help="Seeded runs per planner (seeds 0..runs-1)."),
    planners: Optional[List[str]] = typer.Option(None, "--planners", help="Planners to run (repeat or comma-separate; default all)."),
    time_limit: float = typer.Option(1.0, "--time-limit", help="Time limit per run (s); anytime planners use all of it."),
    out: Path = typer.Option(Path("out/bench/planners"), "--out", help="Output directory."),
    ablation: bool = typer.Option(False, "--ablation", help="Add the improved RRT* with each of its strategies (a)-(c) switched off."),
) -> None:
    """Benchmark the planners on one scenario: CSV, summary, box plots, tree plots, best cost."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
    from rich.table import Table

    from freefloat.bench import VARIANTS, run_benchmark
    from freefloat.planning import PLANNERS
    from freefloat.scenario import load_scenario

    names = [n for item in (planners or list(PLANNERS)) for n in item.split(",") if n]
    if ablation:
        names += [v for v in VARIANTS if v not in names]
    unknown = [n for n in names if n not in PLANNERS and n not in VARIANTS]
    if unknown:
        fail(ValueError(f"unknown planner(s) {', '.join(unknown)}; known planners: {', '.join(list(PLANNERS) + list(VARIANTS))}"))
    if not (time_limit > 0 and time_limit < float("inf")):
        fail(ValueError(f"invalid value for `--time-limit`: {time_limit}; allowed: a finite time > 0 s"))
    try:
        sc = load_scenario(scenario)
    except FreefloatError as err:
        fail(err)
    console = Console(file=sys.stderr)
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(), console=console) as bar:
        task = bar.add_task("planning", total=runs * len(names))

        def tick(planner_name: str, seed: int) -> None:
            bar.update(task, advance=1, description=f"{planner_name} seed {seed}")

        try:
            summary = run_benchmark(sc, runs, names, time_limit, out, progress=tick)
        except FreefloatError as err:  # e.g. a PlannerBugError in one run
            bar.stop()
            fail(err)
    table = Table(title=f"{sc.name}: {runs} runs per planner, time limit {time_limit} s, shortest to the goal region {summary['shortest_length']:.3f} m")
    table.add_column("planner", no_wrap=True)
    table.add_column("success")
    cols = [("time", "time ms", 1e3), ("time_first_solution", "first sol. ms", 1e3), ("solution_length", "length m", 1), ("length_ratio", "length/shortest", 1), ("path_states", "path states", 1), ("graph_states", "graph states", 1)]
    for _, label, _ in cols:
        table.add_column(f"{label} median [IQR]")
    for p in names:
        e = summary["planners"][p]
        cells = []
        for key, _, scale in cols:
            m = e[key]
            cells.append("-" if m is None else f"{m['median'] * scale:.4g} [{m['iqr'] * scale:.3g}]")
        table.add_row(p, f"{e['success_rate'] * 100:.0f} %", *cells)
    Console(width=max(160, Console().width)).print(table)
    typer.echo(f"wrote {out}/runs.csv, summary.json, boxplots.png, trees.png, best_cost.png")


def register(app: typer.Typer, bench_app: typer.Typer) -> None:
    """Adds ``plan`` to ``app`` and ``planners`` to the ``bench`` sub-app."""
    app.command("plan")(guarded(plan_command))
    bench_app.command("planners")(guarded(bench_planners))
