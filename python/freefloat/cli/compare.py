"""``freefloat compare``: plan the variants of a capture, print the metrics table and write the
tables, figures, animation and report.html (docs/compare.md). Registered on the app in
:mod:`freefloat.cli`. Exit codes: 0 when the outputs were written (a variant whose plan failed is
a row of the table, not an error), 2 for bad input."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from freefloat.cli.util import DPI_HELP, FORMAT_HELP, TITLES_HELP, fail, figure_options, guarded
from freefloat._outputs import check_dir_path
from freefloat._parallel import default_workers
from freefloat.errors import FreefloatError


def compare_command(
    scenario: Path = typer.Argument(..., metavar="SCENARIO", help="Capture scenario TOML file (docs/scenario-format.md)."),
    out: Optional[Path] = typer.Option(None, "--out", help="Output directory (default: out/compare/<scenario name>)."),
    seed: Optional[int] = typer.Option(None, "--seed", help="Random seed for every variant (default: the scenario's)."),
    variants: Optional[str] = typer.Option(None, "--variants", metavar="NAMES", help="Comma-separated variants (default: "
                                           "unoptimized, resolved-rate, multi-layer, multi-layer-dp); any of those and paper, "
                                           "rounding-only, paper-hook, paper-hook-eq12, paper-tree, rounding-energy (docs/compare.md)."),
    ablation: bool = typer.Option(False, "--ablation", help="Also run the stage-by-stage ladders (each rung adds one layer to the "
                                  "one before: unoptimized → paper-hook → paper-hook-eq12 → paper-tree → paper, and unoptimized → "
                                  "rounding-only → rounding-energy → multi-layer) and attribute each change rung by rung."),
    baseline: str = typer.Option("unoptimized", "--baseline", metavar="VARIANT", help="The variant the candidate is judged against (one of --variants)."),
    candidate: str = typer.Option("multi-layer", "--candidate", metavar="VARIANT", help="The variant judged against the baseline, metric by metric (improved / unchanged / NOT improved)."),
    figures: bool = typer.Option(True, "--figures/--no-figures", help="Write Figs. 19-22 and the metric bar chart."),
    gif: bool = typer.Option(True, "--gif/--no-gif", help="Write the animation embedded in the report."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out folder that is not a previous `compare` output (docs/errors.md)."),
    formats: Optional[List[str]] = typer.Option(None, "--format", metavar="png|svg|pdf", help=FORMAT_HELP + " The report shows the PNG (or SVG)."),
    dpi: Optional[int] = typer.Option(None, "--dpi", help=DPI_HELP),
    titles: bool = typer.Option(True, "--titles/--no-titles", help=TITLES_HELP),
) -> None:
    """Plan the variants of one capture on the same seed and compare them: metrics table
    (Markdown, CSV, JSON), Figs. 19-22 before (blue) / after (red), and a self-contained report.html."""
    from rich.console import Console
    from rich.markdown import Markdown

    from freefloat._progress import Progress
    from freefloat.capture.planner import is_capture_scenario, load_capture_scenario
    from freefloat.compare.run import ALL, ablation_variants, compare, parse_variants
    from freefloat.figure_style import options as style_options

    fig_opts = figure_options(formats, dpi, titles)

    if not is_capture_scenario(scenario) and scenario.is_file():
        fail(ValueError(f"{scenario}: not a capture scenario (it names no `robot`); `freefloat compare` needs one"))
    try:
        names = parse_variants(variants) if variants is not None else ALL
        sc = load_capture_scenario(scenario)
    except FreefloatError as err:
        fail(err)
    out = out if out is not None else Path("out") / "compare" / sc.name
    check_dir_path(out, "--out", "compare", force)  # before the (long) planning
    from freefloat.figure_style import preload_pyplot

    preload = preload_pyplot() if figures or gif else None
    with Progress("compare", total=len(ablation_variants(names) if ablation else names)) as bar:
        started = [False]

        def tick(label: str) -> None:
            if started[0]:
                bar.advance()
            started[0] = True
            bar.step(label)

        try:
            comparison = compare(sc, variants=names, seed=seed, baseline=baseline, candidate=candidate, progress=tick,
                                 ablation=ablation, workers=default_workers())
        except FreefloatError as err:
            bar.close(failed=True)
            fail(err)
        bar.advance(bar.label)
    if preload is not None:
        preload.join()
    labels = comparison.output_steps(figures=figures, gif=gif)
    with Progress("writing", total=len(labels)) as bar, style_options(fig_opts):
        started[0] = False
        written = comparison.write(out, figures=figures, gif=gif, progress=tick, force=force, workers=default_workers())
        bar.advance(bar.label)
    console = Console(width=max(120, Console().width))
    console.print(Markdown(comparison.to_markdown()))
    if stages := comparison.stages_markdown():
        console.print(Markdown(stages))
    for run in comparison.runs.values():
        if not run.solved:
            typer.echo(f"{run.variant.name}: {run.status}" + (f": {run.message}" if run.message else ""))
    reason = comparison.comparable()
    if reason is not None:
        typer.echo(f"no verdict of {comparison.candidate} against {comparison.baseline}: {reason}")
    else:
        from freefloat.compare.verdict import verdict_paragraph

        bad = comparison.not_improved()
        worse = [m.label for m, x in bad if x.worse]
        same = [m.label for m, x in bad if x.unchanged]
        typer.echo(verdict_paragraph(comparison))
        typer.echo(f"{comparison.candidate} vs {comparison.baseline}: " + (
            "every metric improved" if not bad else
            "NOT improved: " + "; ".join(part for part in (f"worse {', '.join(worse)}" if worse else "",
                                                            f"unchanged (±{comparison.noise_band_pct:g} %) {', '.join(same)}" if same else "") if part)))
        for line in comparison.explanations():
            typer.echo(f"  why: {line}")
    typer.echo(f"wrote {len(written)} files to {out}")
    typer.echo(f"report: {out / 'report.html'}")


def register(app: typer.Typer) -> None:
    """Adds ``compare`` to ``app``."""
    app.command("compare")(guarded(compare_command))
