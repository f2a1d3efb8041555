"""Helpers shared by the CLI modules (:mod:`freefloat._planning_cli`, :mod:`freefloat._robot_cli`)."""

from __future__ import annotations

import inspect
import typing
from typing import Any, NoReturn

import typer
from typer.models import OptionInfo


def fail(err: Exception) -> NoReturn:
    """Prints ``error: <err>`` as one line on stderr and exits with status 2 (bad input or a
    freefloat error: never a traceback)."""
    typer.echo(f"error: {err}", err=True)
    raise typer.Exit(code=2)


def _callbacks(app: typer.Typer) -> list[Any]:
    out = [c.callback for c in app.registered_commands]
    if app.registered_callback is not None:
        out.append(app.registered_callback.callback)
    for group in app.registered_groups:
        out += _callbacks(group.typer_instance)
    return out


def hide_flag_metavars(app: typer.Typer) -> None:
    """Gives every on/off flag of ``app`` (a ``bool`` option) an empty metavar: typer would show
    ``<bool>`` beside it in ``--help`` although the flag takes no value."""
    for fn in filter(None, _callbacks(app)):
        hints = typing.get_type_hints(fn)
        for name, param in inspect.signature(fn).parameters.items():
            kind = hints.get(name)
            if kind in (bool, typing.Optional[bool]) and isinstance(param.default, OptionInfo) and param.default.metavar is None:
                param.default.metavar = ""


def figure_options(formats: list[str] | None, dpi: int | None, titles: bool) -> Any:
    """The :class:`freefloat.FigureOptions` of the ``--format``, ``--dpi`` and ``--titles``
    options; bad values exit with status 2 and a line naming the option."""
    from freefloat.errors import FreefloatError
    from freefloat.figure_style import DEFAULT_DPI, FigureOptions, parse_formats

    try:
        return FigureOptions(formats=parse_formats(formats), dpi=DEFAULT_DPI if dpi is None else dpi, titles=titles)
    except FreefloatError as err:
        fail(ValueError(str(err).replace("`format`", "`--format`").replace("`dpi`", "`--dpi`")))


#: Help texts of the figure options shared by the commands that draw.
FORMAT_HELP = "Figure formats: png, svg, pdf (repeat or comma-separate; default png). Captions go to <figure>.txt."
DPI_HELP = "Resolution of raster figures, 50-1200 dots per inch (default 150)."
TITLES_HELP = "Short titles in the figures (--no-titles: none; the captions are in the .txt files)."
