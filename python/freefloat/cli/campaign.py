"""The ``freefloat campaign`` command: a campaign file's grid of runs on Dask, results in one
SQLite store that a rerun resumes (:mod:`freefloat.campaign.run`). Registered in :mod:`freefloat.cli`."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Callable, Optional

import typer

from freefloat.cli.util import fail, guarded
from freefloat.errors import FreefloatError

#: Without a terminal, a progress line at most this often (s), and at the end.
LINE_INTERVAL_S = 10.0


def _line_progress() -> Callable[[int, int, int], None]:
    last = [0.0]
    t0 = time.monotonic()

    def report(done: int, total: int, failed: int) -> None:
        now = time.monotonic()
        if now - last[0] >= LINE_INTERVAL_S or done + failed >= total:
            last[0] = now
            typer.echo(f"campaign: {done}/{total} runs stored, {failed} failed, {now - t0:.0f} s", err=True)

    return report


def _claim_out(out: Path, force: bool) -> None:
    """The output-path rules of docs/errors.md for a folder that is filled run by run (so it is
    not staged and moved: a rerun resumes it). Checked before any run; the marker is written at
    once, so a rerun of an interrupted campaign finds its own folder. A folder holding a store
    written before markers existed is a previous campaign too."""
    import json

    from freefloat import _outputs
    from freefloat.campaign.run import STORE_NAME

    ours = (out / STORE_NAME).is_file() and not (out / _outputs.MARKER).exists()
    _outputs.check_dir_path(out, "--out", "campaign", force or ours)
    out.mkdir(parents=True, exist_ok=True)
    if _outputs.previous_command(out) != "campaign":
        _outputs.write_text_atomic(out / _outputs.MARKER, json.dumps({"command": "campaign"}) + "\n")


def campaign_command(
    spec: Path = typer.Argument(..., metavar="SPEC", help="Campaign file (docs/campaigns.md)."),
    out: Path = typer.Option(..., "--out", help="Output directory: results.sqlite (the store, resumed by a rerun) and summary.csv."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Address of a running Dask scheduler (default: a LocalCluster on this machine)."),
    workers: Optional[int] = typer.Option(None, "--workers", min=1, max=1024, help="LocalCluster worker processes (default: the number of CPUs)."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out folder that is not a previous `campaign` output (docs/errors.md)."),
) -> None:
    """Run a campaign: every world × planner × option set × seed of SPEC on Dask, each finished
    run stored at once, so rerunning the same command after an interruption runs only the rest."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn
    from rich.table import Table

    from freefloat.campaign.run import options_text, run_campaign

    if scheduler is not None and workers is not None:
        fail(ValueError("`--workers` sizes the LocalCluster; with `--scheduler` the cluster's own workers run the campaign"))
    _claim_out(out, force)
    console = Console(file=sys.stderr)
    try:
        if sys.stderr.isatty():
            with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(), TimeRemainingColumn(), console=console) as bar:
                task = bar.add_task("runs", total=None)

                def tick(done: int, total: int, failed: int) -> None:
                    bar.update(task, completed=done, total=total, description=f"runs ({failed} failed)" if failed else "runs")

                outcome = run_campaign(spec, out, scheduler=scheduler, workers=workers, progress=tick)
        else:
            outcome = run_campaign(spec, out, scheduler=scheduler, workers=workers, progress=_line_progress())
    except FreefloatError as err:
        fail(err)
    except KeyboardInterrupt:
        typer.echo(f"interrupted: the finished runs are in {out}/results.sqlite; rerun the same command to resume", err=True)
        raise typer.Exit(code=130) from None
    table = Table(title=f"{spec.name}: {outcome.total} runs ({outcome.already_done} stored before, {outcome.ran} run now)")
    for col in ("world", "planner", "options", "exact"):
        table.add_column(col)
    for col in ("time ms", "first sol. ms", "first/shortest", "final/shortest"):
        table.add_column(f"{col} median [IQR]")

    def cell(e: dict, name: str, scale: float) -> str:
        m = e[f"{name}_median"]
        return "-" if m is None else f"{m * scale:.4g} [{e[f'{name}_iqr'] * scale:.3g}]"

    for e in outcome.summary:
        table.add_row(e["world"], e["planner"], options_text(e["options"]), f"{e['exact']}/{e['runs']}",
                      cell(e, "time_s", 1e3), cell(e, "time_first_solution_s", 1e3), cell(e, "first_length_ratio", 1), cell(e, "length_ratio", 1))
    Console(width=max(160, Console().width)).print(table)
    for f in outcome.failures:
        typer.echo(f"failed: {f}", err=True)
    typer.echo(f"wrote {outcome.store} and {out}/summary.csv")
    if outcome.failures:
        raise typer.Exit(code=1)


def register(app: typer.Typer) -> None:
    """Adds ``campaign`` to ``app``."""
    app.command("campaign")(guarded(campaign_command))
