"""``freefloat bench capture``: the capture benchmark on generated problems
(:mod:`freefloat.compare.capture_bench`). A progress bar on a terminal, a line every 10 % otherwise."""

from __future__ import annotations

import sys
from pathlib import Path

import typer

from freefloat.errors import InvalidInputError


def bench_capture(
    problems: int = typer.Option(200, "--problems", help="Number of generated problems (1 to 100000)."),
    seed: int = typer.Option(0, "--seed", help="Generator seed: problem i is drawn from default_rng([seed, i])."),
    robot: Path = typer.Option(None, "--robot", help="Planar robot file (default robots/paper_3link.toml)."),
    variants: str = typer.Option("unoptimized", "--variants", help="Comma-separated variants of `freefloat compare` "
                                 "(unoptimized, resolved-rate, multi-layer, multi-layer-dp)."),
    out: Path = typer.Option(Path("out/bench/capture"), "--out", help="Output folder: problems/, results.csv, summary.json."),
    time_limit: float = typer.Option(None, "--time-limit", help="Planner wall-clock limit per attempt, s (default: the "
                                     "scenario's, none: the tree is bounded by its iteration budget only)."),
    moving: float = typer.Option(None, "--moving", help="Moving-target problems (issue 14) spinning up to this rate, deg/s "
                                 "(e.g. 5); absent: the fixed-grasp problems."),
) -> None:
    """Plan generated capture problems with default options and check every result exactly."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    from freefloat.compare import capture_bench
    from freefloat.capture.generator import DEFAULT_ROBOT

    console = Console(file=sys.stderr)
    robot_path = robot if robot is not None else DEFAULT_ROBOT
    try:
        if console.is_terminal:
            with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(), TimeRemainingColumn(),
                          console=console, transient=True) as bar:
                task = bar.add_task("generating problems", total=None)

                def tick(done: int, total: int, label: str) -> None:
                    bar.update(task, completed=done, total=total, description=label)

                summary = capture_bench.run(problems, seed, out, robot_path, variants, progress=tick, time_limit_s=time_limit,
                                             moving_max_spin_deg_s=moving)
        else:
            step = [0]

            def line(done: int, total: int, label: str) -> None:
                if done >= step[0] or done == total:
                    typer.echo(f"[bench capture] {done}/{total} {label}", err=True)
                    step[0] = done + max(1, total // 10)

            summary = capture_bench.run(problems, seed, out, robot_path, variants, progress=line, time_limit_s=time_limit,
                                         moving_max_spin_deg_s=moving)
    except InvalidInputError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2) from None
    for v, r in summary["results"].items():
        lo, hi = r["exact_rate_wilson95"]
        t = r["time_s"]["total"]
        ol = r["open_loop_goal_error_m"]
        typer.echo(f"{v}: {r['exact']}/{r['problems']} exact ({100 * r['exact_rate']:.1f} %, 95 % CI {100 * lo:.1f}–{100 * hi:.1f} %), "
                   f"{r['exact_passing_checks']} pass every check; core time median {t['median']:.3f} s, p95 {t['p95']:.3f} s "
                   f"(CPU median {r['cpu_s']['median']:.3f} s); "
                   f"open-loop goal error median {1e3 * (ol['median'] or float('nan')):.4f} mm, max {1e3 * (ol['max'] or float('nan')):.4f} mm")
        for reason, count in r["failures"].items():
            typer.echo(f"  {count} × {reason}")
    typer.echo(f"wrote {out / 'results.csv'} and {out / 'summary.json'}")


def register(bench_app: typer.Typer) -> None:
    """Adds ``capture`` to the ``bench`` sub-app."""
    bench_app.command("capture")(bench_capture)
