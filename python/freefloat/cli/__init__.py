"""The ``freefloat`` command line.

Each capability registers its commands on :data:`app` in its own section below. Errors caused by
bad input are printed as one clear line and exit with status 2; planner outcomes are statuses.
"""

from __future__ import annotations

import typer

from freefloat._core import __version__
from freefloat.cli.util import fail, hide_flag_metavars

app = typer.Typer(
    name="freefloat",
    help="Motion planning for free-floating space robots.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


@app.callback(invoke_without_command=True)
def _main(
    version: bool = typer.Option(False, "--version", help="Print the version and exit."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress output (results and errors only)."),
    verbose: bool = typer.Option(False, "--verbose", "-v", help="Every step of a run as its own line, with its time."),
) -> None:
    from freefloat import _progress

    if quiet and verbose:
        fail(ValueError("`--quiet` and `--verbose` exclude each other; give one"))
    _progress.set_verbosity(_progress.QUIET if quiet else _progress.VERBOSE if verbose else _progress.NORMAL)
    if version:
        typer.echo(f"freefloat {__version__}")
        raise typer.Exit()


def main() -> None:
    """Entry point used by ``python -m freefloat``."""
    app()


# ---- benchmarks (`freefloat bench ...`; each capability adds its own command) ----

bench_app = typer.Typer(help="Benchmarks (results go in docs/benchmarks.md).", no_args_is_help=True)
app.add_typer(bench_app, name="bench")

# ---- each capability registers its commands (kept in its own module) ----

from freefloat.cli.capture_bench import register as _register_capture_bench  # noqa: E402
from freefloat.cli.campaign import register as _register_campaign_commands  # noqa: E402
from freefloat.cli.compare import register as _register_compare_commands  # noqa: E402
from freefloat.cli.planning import register as _register_planning_commands  # noqa: E402
from freefloat.cli.robot import register as _register_robot_commands  # noqa: E402

_register_planning_commands(app, bench_app)  # plan, bench planners
_register_robot_commands(app, bench_app)  # robot info, simulate, bench dynamics
_register_compare_commands(app)  # compare (variants of a capture, report.html)
_register_capture_bench(bench_app)  # bench capture (generated capture problems)
_register_campaign_commands(app)  # campaign (a grid of runs on Dask, resumable store)
hide_flag_metavars()  # on/off flags take no value: no `<bool>` in --help
