"""Helpers shared by the CLI modules (:mod:`freefloat.cli.planning`, :mod:`freefloat.cli.robot`,
:mod:`freefloat.cli.compare`): the one error path from an exception to the user.

Exit codes (docs/errors.md): 0 success (``exact`` for a plan), 1 a planner status other than
``exact``, 2 bad input (a :class:`freefloat.InvalidInputError`, an unreadable file, an output
path that cannot be written), 3 an internal error (any other :class:`freefloat.FreefloatError`,
e.g. ``PlannerBugError``), 130 interrupted. Every error is one line on stderr, never a traceback.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, NoReturn, TypeVar

import typer
import typer.core

from freefloat.errors import FreefloatError, InvalidInputError, PeerError

#: Exit code of bad input.
EXIT_INPUT = 2
#: Exit code of an internal error (a freefloat bug or a numerical breakdown).
EXIT_INTERNAL = 3
#: Exit code after Ctrl-C (128 + SIGINT, the shell's convention).
EXIT_INTERRUPTED = 130

F = TypeVar("F", bound=Callable[..., Any])


def fail(err: Exception) -> NoReturn:
    """Prints ``error: <err>`` as one line on stderr and exits with status 2 (bad input), or 3 for
    a freefloat error that is not about the input (never a traceback)."""
    # A peer program (``--ompl-peer``) missing or failing is the user's setup, not a freefloat bug.
    code = EXIT_INPUT if isinstance(err, (InvalidInputError, PeerError)) or not isinstance(err, FreefloatError) else EXIT_INTERNAL
    message = " ".join(str(err).split("\n")) or type(err).__name__
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code=code)


def guarded(command: F) -> F:
    """Wraps a command function so that every error reaches the user as one line and an exit
    code: freefloat errors and bad values (``ValueError``) as input errors, file-system errors
    (``OSError``: a folder that cannot be created, a disk full, ...) naming the path, Ctrl-C as
    exit 130, anything else as an internal error (exit 3). ``typer.Exit`` and click's own usage
    errors pass through unchanged."""

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except (typer.Exit, typer.Abort):
            raise
        except FreefloatError as err:
            fail(err)
        except OSError as err:
            where = f" `{err.filename}`" if err.filename else ""
            typer.echo(f"error: cannot access{where}: {err.strerror or err}", err=True)
            raise typer.Exit(code=EXIT_INPUT) from None
        except ValueError as err:
            # Input the commands pass on unchecked (a value the API rejects with a plain error).
            fail(err)
        except KeyboardInterrupt:
            typer.echo("interrupted: no output was moved into place", err=True)
            raise typer.Exit(code=EXIT_INTERRUPTED) from None
        except Exception as err:  # a bug: still one line, with its class, and the internal code
            message = " ".join(str(err).split("\n"))
            typer.echo(f"error: internal error: {type(err).__name__}: {message} (a freefloat bug, please report)", err=True)
            raise typer.Exit(code=EXIT_INTERNAL) from None

    return wrapper  # type: ignore[return-value]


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
    from freefloat.figure_style import DEFAULT_DPI, FigureOptions, parse_formats

    try:
        return FigureOptions(formats=parse_formats(formats), dpi=DEFAULT_DPI if dpi is None else dpi, titles=titles)
    except FreefloatError as err:
        fail(ValueError(str(err).replace("`format`", "`--format`").replace("`dpi`", "`--dpi`")))


#: Help texts of the figure options shared by the commands that draw.
FORMAT_HELP = "Figure formats: png, svg, pdf (repeat or comma-separate; default png). Captions go to <figure>.txt."
DPI_HELP = "Resolution of raster figures, 50-1200 dots per inch (default 150)."
TITLES_HELP = "Short titles in the figures (--no-titles: none; the captions are in the .txt files)."
