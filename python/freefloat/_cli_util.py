"""Helpers shared by the CLI modules (:mod:`freefloat._planning_cli`, :mod:`freefloat._robot_cli`)."""

from __future__ import annotations

from typing import NoReturn

import typer


def fail(err: Exception) -> NoReturn:
    """Prints ``error: <err>`` as one line on stderr and exits with status 2 (bad input or a
    freefloat error: never a traceback)."""
    typer.echo(f"error: {err}", err=True)
    raise typer.Exit(code=2)
