"""One style for every figure freefloat draws (planner plots, capture figures, compare figures):
sizes, fonts, the paper's colours, and how a figure is saved — in the formats and at the dpi
asked for, with its caption in a sidecar text file instead of baked into the image.

A figure function is decorated with :func:`styled` (it draws under :data:`RC`) and ends with
:func:`save`. The output options come from :func:`options` (a context, so that the writers of a
run pass them down without every figure function taking them as a parameter):

>>> import freefloat as ff
>>> with ff.figure_options(formats=("svg", "pdf"), dpi=300, titles=False):  # doctest: +SKIP
...     result.write("out/capture")

Text stays text in SVG and PDF (``svg.fonttype = none``, TrueType in PDF), so a figure can be
edited in a paper's toolchain and tests can read its labels.
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import functools
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, TypeVar

from freefloat.errors import InvalidParameterError

#: Formats a figure can be written in.
FORMATS = ("png", "svg", "pdf")
#: Allowed dpi (raster output; SVG/PDF are vector and ignore it except for images inside).
DPI_RANGE = (50, 1200)
DEFAULT_DPI = 150

# ---- the paper's colours (before blue, after red) and the other roles ----
BEFORE = "tab:blue"
"""The unoptimized / baseline plan (the paper draws it blue)."""
AFTER = "tab:red"
"""The optimized plan (the paper draws it red)."""
TREE = "tab:blue"
PATH = "tab:green"
START = "tab:orange"
GOAL = "tab:purple"
BASE_TRACE = "tab:brown"
OBSTACLE = {"facecolor": "0.55", "edgecolor": "0.25", "linewidth": 0.6, "zorder": 2}

# ---- sizes (inches): a journal's full text width and a single column ----
FULL_WIDTH = 7.0
COLUMN_WIDTH = 3.5

#: rcParams every figure is drawn under.
RC: dict[str, Any] = {
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "legend.fontsize": 8,
    "figure.titlesize": 10,
    "axes.grid": False,
    # Constrained layout keeps colorbars, outside legends and labels from overlapping.
    "figure.constrained_layout.use": True,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.05,
    "svg.fonttype": "none",
    "pdf.fonttype": 42,
    "ps.fonttype": 42,
    "svg.hashsalt": "freefloat",  # same figure, same SVG bytes
}


@dataclasses.dataclass(frozen=True)
class FigureOptions:
    """How figures are written: ``formats`` (one file per format), ``dpi`` (raster) and
    ``titles`` (short titles in the image; the caption always goes to the sidecar text)."""

    formats: tuple[str, ...] = ("png",)
    dpi: int = DEFAULT_DPI
    titles: bool = True

    def __post_init__(self) -> None:
        formats = tuple(dict.fromkeys(str(f).lower().lstrip(".") for f in self.formats))
        bad = [f for f in formats if f not in FORMATS]
        if not formats or bad:
            raise InvalidParameterError(f"invalid value for `format`: {', '.join(bad) or 'none'}; allowed: one or more of {', '.join(FORMATS)}")
        if isinstance(self.dpi, bool) or not isinstance(self.dpi, int) or not DPI_RANGE[0] <= self.dpi <= DPI_RANGE[1]:
            raise InvalidParameterError(f"invalid value for `dpi`: {self.dpi!r}; allowed: an integer from {DPI_RANGE[0]} to {DPI_RANGE[1]}")
        object.__setattr__(self, "formats", formats)


def parse_formats(items: Sequence[str] | str | None) -> tuple[str, ...]:
    """``["png,svg", "pdf"]`` or ``"png,svg"`` → ``("png", "svg", "pdf")`` (validated by
    :class:`FigureOptions`)."""
    if items is None:
        return ("png",)
    parts = [items] if isinstance(items, str) else list(items)
    out = tuple(p.strip() for item in parts for p in item.split(",") if p.strip())
    return FigureOptions(formats=out).formats


_CURRENT: contextvars.ContextVar[FigureOptions] = contextvars.ContextVar("figure_options", default=FigureOptions())


def current() -> FigureOptions:
    """The options figures are written with right now."""
    return _CURRENT.get()


@contextlib.contextmanager
def options(opts: FigureOptions | None = None, **kwargs: Any) -> Iterator[FigureOptions]:
    """Within the block, figures are written with ``opts`` (or ``FigureOptions(**kwargs)``)."""
    value = opts if opts is not None else FigureOptions(**kwargs)
    token = _CURRENT.set(value)
    try:
        yield value
    finally:
        _CURRENT.reset(token)


F = TypeVar("F", bound=Callable[..., Any])


def styled(fn: F) -> F:
    """Draws ``fn``'s figure under :data:`RC` (the rcParams are restored afterwards, so a
    notebook's own style is left alone)."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        import matplotlib

        with matplotlib.rc_context(RC):
            return fn(*args, **kwargs)

    return wrapper  # type: ignore[return-value]


def pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend (imported lazily: importing freefloat stays fast)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def preload_pyplot() -> Any:
    """Starts importing :func:`pyplot` in a background thread and returns the thread (join it
    before drawing). The commands start it before planning: the core plans without the GIL, so
    the import (about 0.35 s) costs no wall time."""
    import threading

    thread = threading.Thread(target=pyplot, name="freefloat-import-pyplot", daemon=True)
    thread.start()
    return thread


def title(target: Any, text: str, **kwargs: Any) -> None:
    """A short title on an Axes or a Figure (suptitle), only when titles are on."""
    if not current().titles:
        return
    if hasattr(target, "suptitle"):
        target.suptitle(text, **kwargs)
    else:
        target.set_title(text, **kwargs)


def caption_path(path: Path) -> Path:
    """The sidecar caption of a figure file: ``fig19_joint_velocities.txt``."""
    return path.with_suffix(".txt")


def save(fig: Any, path: str | Path, caption: str) -> Path:
    """Writes ``fig`` once per format of :func:`current` (``path``'s suffix is replaced) and the
    caption beside it; closes the figure. Returns the file of the first format."""
    opts = current()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    written = []
    for fmt in opts.formats:
        target = path.with_suffix(f".{fmt}")
        metadata = {"Creator": "freefloat"} if fmt in ("svg", "pdf") else {"Software": "freefloat"}
        if fmt == "svg":
            metadata["Date"] = None  # reproducible bytes
        elif fmt == "pdf":
            metadata["CreationDate"] = None
        fig.savefig(target, dpi=opts.dpi, format=fmt, metadata=metadata)
        written.append(target)
    caption_path(path).write_text(caption.strip() + "\n", encoding="utf-8")
    pyplot().close(fig)
    return written[0]


def read_caption(path: Path) -> str | None:
    """The caption written beside a figure by :func:`save`, None if there is none."""
    p = caption_path(path)
    return p.read_text(encoding="utf-8").strip() if p.is_file() else None


def written_files(path: Path) -> list[Path]:
    """Every file :func:`save` wrote for the figure whose first file is ``path`` (each format
    and the caption)."""
    return [path.with_suffix(f".{f}") for f in current().formats] + [caption_path(path)]
