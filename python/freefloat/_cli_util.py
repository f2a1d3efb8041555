"""Helpers shared by the CLI modules (:mod:`freefloat._planning_cli`, :mod:`freefloat._robot_cli`)."""

from __future__ import annotations

from typing import Any, NoReturn

import typer
import typer.core


def fail(err: Exception) -> NoReturn:
    """Prints ``error: <err>`` as one line on stderr and exits with status 2 (bad input or a
    freefloat error: never a traceback)."""
    typer.echo(f"error: {err}", err=True)
    raise typer.Exit(code=2)


def hide_flag_metavars() -> None:
    """No ``<bool>`` beside on/off flags in ``--help`` (``--help`` itself included): typer's rich
    help prints the type of every option, also of flags that take no value. Patched in one place,
    on the class typer renders options with; a typer without that method is left alone."""
    option = getattr(typer.core, "TyperOption", None)
    show = getattr(option, "display_type_rich", None)
    if show is None or getattr(show, "_freefloat_flags", False):
        return

    def display_type_rich(self: Any, ctx: Any) -> Any:
        return None if getattr(self, "is_flag", False) else show(self, ctx)

    display_type_rich._freefloat_flags = True  # type: ignore[attr-defined]
    option.display_type_rich = display_type_rich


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
