"""Files of ``freefloat compare`` (docs/compare.md): the metrics tables, each variant's usual
capture outputs in ``DIR/<variant>/``, the comparison figures, the animation and report.html."""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from freefloat import figure_style

if TYPE_CHECKING:
    from freefloat.compare.run import Comparison

TABLES = ("metrics.md", "metrics.csv", "metrics.json")
REPORT = "report.html"
#: The before/after animation: the baseline and the candidate side by side (frame k at the same
#: fraction of each motion's duration).
GIF = "before_after.gif"


def steps(c: Comparison, *, figures: bool, gif: bool, report: bool) -> list[str]:
    """What :func:`write_all` writes, one label per step, in order."""
    from freefloat.compare.plots import PLOTS, animated

    out = [f"{n}/ trajectory.csv, summary.json" for n, r in c.runs.items() if r.result is not None]
    out.append("metrics tables")
    if figures and any(r.solved for r in c.runs.values()):
        out += list(PLOTS)
    if gif and animated(c):
        out.append(GIF)
    if report:
        out.append(REPORT)
    return out


def _stages_section(c: Comparison) -> str:
    from freefloat.compare import attribution as compare_attribution

    md = c.stages_markdown()
    out = f"\n## What the dynamic layers did\n\n{md}" if md else ""
    att = compare_attribution.markdown(c)
    return out + (f"\n## Which stage produced how much of the change\n\n{att}" if att else "")


def _report_formats(opts: figure_style.FigureOptions, report: bool) -> figure_style.FigureOptions:
    """The report shows each figure inline, which a browser can do for PNG and SVG but not PDF:
    with only PDF asked for, the comparison's figures are written as SVG too (vector, like the
    PDF), so that the report still leads with the picture."""
    if not report or {"png", "svg"} & set(opts.formats):
        return opts
    return dataclasses.replace(opts, formats=(*opts.formats, "svg"))


def write_all(c: Comparison, out: Path, *, figures: bool, gif: bool, report: bool, variant_figures: bool,
              progress: Callable[[str], None] | None, final_dir: Path | None = None, workers: int = 1) -> list[Path]:
    """``final_dir``: where the staged ``out`` is moved when complete (the report names it).
    ``workers > 1``: every variant's files, each figure and the animation are written in that many
    forked processes at once (:mod:`freefloat._parallel`; the same files as in series), the
    tables and the report here."""
    from freefloat import _parallel
    from freefloat.capture import animation as capture_animation
    from freefloat.capture import output as capture_output
    from freefloat.compare import plots as compare_plots
    from freefloat.compare import report as compare_report

    labels = iter(steps(c, figures=figures, gif=gif, report=report))

    def step() -> None:
        label = next(labels)
        if progress is not None:
            progress(label)

    out.mkdir(parents=True, exist_ok=True)
    opts = _report_formats(figure_style.current(), report)
    # (kind, cost in CPU seconds on paper_capture, job); each job returns the paths it wrote.
    jobs: list[tuple[str, float, Callable[[], list[Path]]]] = []
    for name, run in c.runs.items():
        if run.result is not None:
            # Unstaged: the whole compare output is staged by Comparison.write.
            jobs.append(("variant", 0.2, functools.partial(capture_output.write_all, run.result, out / name,
                                                           figures=variant_figures, gif=False)))
    if figures and any(r.solved for r in c.runs.values()):
        for name, plot in compare_plots.PLOTS.items():
            def figure(plot: Callable[..., Path | None] = plot, name: str = name) -> list[Path]:
                with figure_style.options(opts):
                    written_path = plot(c, out / name)  # Figs. 16–17 need an optimized variant
                    return [] if written_path is None else [written_path]
            jobs.append(("figure", 0.5, figure))
    anim = compare_plots.animated(c)
    if gif and anim:
        before_after = [(f"{'before' if r.variant.name == c.baseline else 'after'}: {r.variant.label}", r.result) for r in anim]
        jobs.append(("gif", 0.7, lambda: [capture_animation.write_gif(before_after, out / GIF)]))
    if workers > 1 and len(jobs) > 1:
        figure_style.pyplot()  # imported once here, inherited by every worker
    kinds = [kind for kind, _, _ in jobs]
    results = _parallel.run_ordered([job for _, _, job in jobs], workers, costs=[cost for _, cost, _ in jobs])
    written: list[Path] = []
    figure_paths: list[Path] = []
    gif_path = None
    # The labels in the order of the steps: each variant, the tables, each figure, the animation.
    tables_done = False
    for kind in kinds:
        if kind != "variant" and not tables_done:
            written += _write_tables(c, out, step)
            tables_done = True
        step()
        paths = next(results)
        if kind == "figure":
            figure_paths += paths
        elif kind == "gif":
            gif_path = paths[0]
        else:
            written += paths
    if not tables_done:
        written += _write_tables(c, out, step)
    with figure_style.options(opts):
        written += [f for p in figure_paths for f in figure_style.written_files(p)]
    if gif_path is not None:
        written.append(gif_path)
    if report:
        step()
        written.append(compare_report.write_report(c, out / REPORT, figures=figure_paths, gif=gif_path,
                                                   command=c.command(final_dir or out, figures=figures, gif=gif)))
    return written


def _write_tables(c: Comparison, out: Path, step: Callable[[], None]) -> list[Path]:
    step()
    written = []
    for name, text in zip(TABLES, (c.to_markdown() + _stages_section(c), c.to_csv(), c.to_json())):
        (out / name).write_text(text, encoding="utf-8")
        written.append(out / name)
    return written
