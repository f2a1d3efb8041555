"""The planning commands of the ``freefloat`` CLI: ``plan``, ``generate`` and ``bench planners``.
Registered on the app in :mod:`freefloat.cli`."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from freefloat.cli.util import DPI_HELP, FORMAT_HELP, TITLES_HELP, fail, figure_options, guarded
from freefloat._outputs import check_dir_path, check_file_path, staged_dir, write_text_atomic
from freefloat._progress import Progress
from freefloat.errors import FreefloatError
from freefloat.json_output import strict_json
from freefloat.planning.planner import PLANNERS


def plan_command(
    scenario: Path = typer.Argument(..., metavar="SCENARIO", help="Scenario TOML file (docs/scenario-format.md)."),
    planner: Optional[str] = typer.Option(None, "--planner", metavar="NAME", help=f"Planner (default: the scenario's): {', '.join(PLANNERS)}."),
    seed: Optional[int] = typer.Option(None, "--seed", help="Random seed (default: the scenario's)."),
    time_limit: Optional[float] = typer.Option(None, "--time-limit", help="Time limit in s (default: the scenario's)."),
    max_iterations: Optional[int] = typer.Option(None, "--max-iterations", help="Iteration limit (reproducible runs)."),
    first_solution: bool = typer.Option(False, "--first-solution", help="Stop at the first solution."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write the result as JSON (docs/plan-json.md)."),
    plot: Optional[Path] = typer.Option(None, "--plot", help="Write a figure of world, tree and path (2D scenarios; format from the suffix, or --format)."),
    out: Optional[Path] = typer.Option(None, "--out", help="Directory for plan.json and plan.png (capture scenarios: trajectory.csv, summary.json, figures, GIF)."),
    figures: bool = typer.Option(True, "--figures/--no-figures", help="Capture scenarios: write the figures (Figs. 11-15, 23a/b) into --out."),
    gif: bool = typer.Option(True, "--gif/--no-gif", help="Capture scenarios: write the animated GIF into --out."),
    whole_arm: Optional[bool] = typer.Option(None, "--whole-arm-checking/--no-whole-arm-checking",
                                              help="Capture scenarios: check every body (default: the scenario's) or only the end effector (Fig. 23b)."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out folder that is not a previous `plan` output (docs/errors.md)."),
    formats: Optional[List[str]] = typer.Option(None, "--format", metavar="png|svg|pdf", help=FORMAT_HELP),
    dpi: Optional[int] = typer.Option(None, "--dpi", help=DPI_HELP),
    titles: bool = typer.Option(True, "--titles/--no-titles", help=TITLES_HELP),
) -> None:
    """Plan on a scenario and print a short summary. A 2D scenario plans a point path; a capture
    scenario (one that names a robot, docs/scenario-format.md) plans the free-floating arm."""
    from freefloat.capture.planner import is_capture_scenario
    from freefloat.planning.planner import plan_scenario, shortest_path, shortest_to_goal_region
    from freefloat.figure_style import options as style_options
    from freefloat.planning.scenario import load_scenario

    fig_opts = figure_options(formats if formats or plot is None else [plot.suffix.lstrip(".") or "png"], dpi, titles)
    if is_capture_scenario(scenario):
        from freefloat.cli import capture as _capture_cli

        if first_solution or plot is not None:
            fail(ValueError("`--first-solution` and `--plot` are for 2D scenarios; a capture scenario writes its figures with `--out`"))
        with style_options(fig_opts):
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
        with Progress(f"planning {sc.name}") as bar:
            bar.step(planner or sc.planner.name)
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
            from freefloat.planning import plots as plotting

            with style_options(fig_opts):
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
    scenario: Path = typer.Argument(..., metavar="SCENARIO", help="Scenario TOML file."),
    runs: int = typer.Option(100, "--runs", min=1, help="Seeded runs per planner (seeds 0..runs-1)."),
    planners: Optional[List[str]] = typer.Option(None, "--planners", metavar="NAMES", help=f"Planners to run (repeat or comma-separate; default all): {', '.join(PLANNERS)}."),
    time_limit: float = typer.Option(1.0, "--time-limit", help="Time limit per run (s); anytime planners use all of it."),
    out: Path = typer.Option(Path("out/bench/planners"), "--out", help="Output directory."),
    ablation: bool = typer.Option(False, "--ablation", help="Add the improved RRT* with each of its strategies ((a)-(c), (e)-(k)) switched off in turn, and the paper's planner."),
    formats: Optional[List[str]] = typer.Option(None, "--format", metavar="png|svg|pdf", help=FORMAT_HELP),
    dpi: Optional[int] = typer.Option(None, "--dpi", help=DPI_HELP),
    titles: bool = typer.Option(True, "--titles/--no-titles", help=TITLES_HELP),
    peers: Optional[List[str]] = typer.Option(None, "--peers", help="Peer libraries run on the same world, interleaved: `ompl` (OMPL's RRT, RRTConnect, LazyRRT, RRTstar, InformedRRTstar, BITstar; build with `make ompl-peer`)."),
    max_iterations: Optional[int] = typer.Option(None, "--max-iterations", help="Also run every planner with this iteration limit (no time limit), next to the time-limited runs."),
    ompl_peer: Optional[Path] = typer.Option(None, "--ompl-peer", help="The OMPL peer program (default: $FREEFLOAT_OMPL_PEER, else benches/ompl_peer/build/ompl_peer)."),
    figures: bool = typer.Option(True, "--figures/--no-figures", help="Write the box plots, trees and best-cost figures."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out folder that is not a previous `bench planners` output (docs/errors.md)."),
) -> None:
    """Benchmark the planners on one scenario: CSV, summary, OMPL benchmark log, Planner Arena
    database (benchmark.db), box plots, tree plots, best cost."""
    from rich.console import Console
    from rich.table import Table

    from freefloat.planning.bench import PEERS, VARIANTS, run_benchmark
    from freefloat.figure_style import options as style_options
    from freefloat.planning.scenario import load_scenario

    fig_opts = figure_options(formats, dpi, titles)

    names = [n for item in (planners or list(PLANNERS)) for n in item.split(",") if n]
    if ablation:
        names += [v for v in VARIANTS if v not in names]
    unknown = [n for n in names if n not in PLANNERS and n not in VARIANTS]
    if unknown:
        fail(ValueError(f"unknown planner(s) {', '.join(unknown)}; known planners: {', '.join(list(PLANNERS) + list(VARIANTS))}"))
    if not (time_limit > 0 and time_limit < float("inf")):
        fail(ValueError(f"invalid value for `--time-limit`: {time_limit}; allowed: a finite time > 0 s"))
    if max_iterations is not None and not (1 <= max_iterations <= 10**12):
        fail(ValueError(f"invalid value for `--max-iterations`: {max_iterations}; allowed: an integer from 1 to 10^12"))
    peer_names = [n for item in (peers or []) for n in item.split(",") if n]
    bad_peers = [n for n in peer_names if n not in PEERS]
    if bad_peers:
        fail(ValueError(f"invalid value for `--peers`: {', '.join(bad_peers)}; allowed: {', '.join(PEERS)}"))
    try:
        sc = load_scenario(scenario)
        if peer_names:
            from freefloat.planning.ompl_peer import find_binary

            find_binary(ompl_peer)  # a missing peer is reported before any run
    except FreefloatError as err:
        fail(err)
    check_dir_path(out, "--out", "bench planners", force)  # before the runs
    from freefloat.planning.ompl_peer import labels as peer_labels

    all_labels = names + (peer_labels() if peer_names else [])
    kinds = 2 if max_iterations is not None else 1
    with Progress(f"bench {sc.name}", total=runs * len(all_labels) * kinds) as bar, style_options(fig_opts):

        def tick(planner_name: str, seed: int) -> None:
            bar.advance(f"{planner_name} seed {seed}")

        try:
            # Staged: the folder appears whole when every run and figure is written.
            with staged_dir(out, "bench planners", force) as tmp:
                summary = run_benchmark(sc, runs, names, time_limit, tmp, progress=tick, figures=figures, peers=peer_names,
                                        max_iterations=max_iterations, peer_binary=ompl_peer, stage=bar.step)
        except FreefloatError as err:  # e.g. a PlannerBugError in one run
            bar.close(failed=True)
            fail(err)
    shortest = summary["shortest_length"]
    reach = f"shortest to the goal region {shortest:.3f} m" if shortest is not None else "the goal is unreachable"
    tables = [("planners", f"time limit {time_limit} s")]
    if max_iterations is not None:
        tables.append(("planners_iteration_limited", f"{max_iterations} iterations"))
    for key, limit_text in tables:
        table = Table(title=f"{sc.name}: {runs} runs per planner, {limit_text}, {reach}")
        table.add_column("planner", no_wrap=True)
        table.add_column("success")
        cols = [("time", "time ms", 1e3), ("time_first_solution", "first sol. ms", 1e3), ("solution_length", "length m", 1), ("first_length_ratio", "first/shortest", 1), ("length_ratio", "length/shortest", 1), ("graph_states", "graph states", 1)]
        for _, label, _ in cols:
            table.add_column(f"{label} median [IQR]")
        for p in all_labels:
            e = summary[key][p]
            cells = []
            for metric, _, scale in cols:
                m = e[metric]
                cells.append("-" if m is None else f"{m['median'] * scale:.4g} [{m['iqr'] * scale:.3g}]")
            table.add_row(p, f"{e['success_rate'] * 100:.0f} %", *cells)
        Console(width=max(160, Console().width)).print(table)
    written = "runs.csv, summary.json, ompl_benchmark_*.log, benchmark.db (Planner Arena)"
    exts = "/".join(fig_opts.formats)
    figs = f", boxplots.{exts}, trees.{exts}, best_cost.{exts} (captions in .txt)" if figures else ""
    typer.echo(f"wrote {out}/{written}{figs}")


def _param(text: str) -> tuple[str, int | float]:
    """``key=value`` with a number value (an integer when it is written as one)."""
    key, sep, value = text.partition("=")
    try:
        if not sep or not key:
            raise ValueError
        return key, int(value) if value.strip().lstrip("+-").isdigit() else float(value)
    except ValueError:
        fail(ValueError(f"invalid value for `--param`: {text!r}; allowed: KEY=NUMBER, e.g. walls=5"))


def generate_command(
    family: str = typer.Argument(..., metavar="FAMILY", help="World family: slalom, bug_trap, narrow_passage, clutter, open_field."),
    seed: int = typer.Option(0, "--seed", min=0, help="Seed of the generator."),
    param: Optional[List[str]] = typer.Option(None, "--param", help="Family parameter KEY=NUMBER (repeatable; docs/world-families.md)."),
    out: Optional[Path] = typer.Option(None, "--out", help="Scenario file to write (default: print it)."),
    force: bool = typer.Option(False, "--force", help="Overwrite an existing --out file."),
) -> None:
    """Generate a seeded 2D planning problem and write it as a scenario file (replay it with
    `freefloat plan FILE`)."""
    from freefloat.planning.worlds import generate_world

    params = dict(_param(p) for p in (param or []))
    out = check_file_path(out, "--out")  # before any work (docs/errors.md, "Outputs")
    if out is not None and out.exists() and not force:
        fail(ValueError(f"`--out` {out} exists; pass --force to overwrite it"))
    try:
        g = generate_world(family, seed, **params)
    except FreefloatError as err:
        fail(err)
    if out is None:
        typer.echo(g.toml, nl=False)
        return
    # Whole or not at all: the old file, or the whole new one (an OSError is one line, by `guarded`).
    write_text_atomic(out, g.toml)
    typer.echo(f"wrote {out} ({g.family}, seed {g.seed}, {len(g.scenario.obstacles)} obstacles)")


def register(app: typer.Typer, bench_app: typer.Typer) -> None:
    """Adds ``plan`` and ``generate`` to ``app`` and ``planners`` to the ``bench`` sub-app."""
    app.command("plan")(guarded(plan_command))
    app.command("generate")(guarded(generate_command))
    bench_app.command("planners")(guarded(bench_planners))
