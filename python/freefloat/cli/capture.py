"""``freefloat plan`` on a capture scenario (a scenario that names a robot): plan, print a short
summary and write trajectory.csv, summary.json, the figures and the GIF (docs/capture-outputs.md).
Called from the ``plan`` command of :mod:`freefloat.cli.planning`, which dispatches on the kind
of scenario. Exit codes: 0 exact, 1 another planner status, 2 bad input."""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

import numpy as np
import typer

from freefloat._outputs import check_dir_path, check_file_path, write_text_atomic
from freefloat._parallel import default_workers
from freefloat.errors import InvalidInputError
from freefloat.json_output import strict_json


def run(scenario: Path, *, out: Path | None, seed: int | None, planner: str | None, time_limit: float | None,
        max_iterations: int | None, json_out: Path | None, figures: bool, gif: bool, whole_arm_checking: bool | None = None,
        force: bool = False) -> None:
    from freefloat._progress import Progress
    from freefloat.capture.planner import LAYERS, load_capture_scenario, plan_capture

    # Output paths are checked before the (long) planning, not after.
    json_out = check_file_path(json_out, "--json")
    if out is not None:
        check_dir_path(out, "--out", "plan", force)
    planner_over: dict[str, Any] = {}
    if planner is not None:
        planner_over["name"] = planner
    if time_limit is not None:
        planner_over["time_limit_s"] = time_limit
    if max_iterations is not None:
        planner_over["max_iterations"] = max_iterations
    preload = None
    if out is not None and (figures or gif):
        from freefloat.figure_style import preload_pyplot

        preload = preload_pyplot()
    try:
        sc = load_capture_scenario(scenario)
        with Progress(f"planning {sc.name}") as bar:
            bar.step("tree, layers, tracking, time law, dynamics, simulation")
            result = plan_capture(sc, seed=seed, whole_arm_checking=whole_arm_checking, **({"planner": planner_over} if planner_over else {}))
    except InvalidInputError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2) from None
    written: list[Path] = []
    if preload is not None:
        preload.join()
    if out is not None:
        from freefloat.capture.plots import optimized

        solved_figures = 7 + (2 if result.solved and optimized(result) else 0)
        n_files = 2 + ((solved_figures if result.solved else 4) if figures and len(result.tree.nodes) else 0) + (1 if gif and result.solved else 0)
        with Progress("writing", total=n_files) as bar:
            first = [True]

            def tick(label: str) -> None:
                if not first[0]:
                    bar.advance()
                first[0] = False
                bar.step(label)

            ablation = None
            if figures and result.solved:
                from freefloat.capture.planner import plan_ablation

                # Planned by the worker that draws Fig. 23b, while the others draw theirs.
                ablation = functools.partial(plan_ablation, result)
            written = result.write(out, figures=figures, gif=gif, progress=tick, ablation=ablation, force=force,
                                   workers=default_workers())
            bar.advance(bar.label)
    if json_out is not None:
        write_text_atomic(json_out, strict_json(result.to_dict()))
        written.append(json_out)
    _print_summary(result, LAYERS)
    if written:
        where = sorted({str(p.parent) for p in written})
        typer.echo(f"wrote {', '.join(p.name for p in written)} to {', '.join(where)}")
    if result.status != "exact":
        raise typer.Exit(1)


def _print_summary(result: Any, layers: tuple[str, ...]) -> None:
    s = result.summary
    head = f"{result.scenario_name} seed {result.seed}: {result.status}"
    if result.message:
        head += f": {result.message}"
    typer.echo(head)
    t = result.timings_s
    if t:
        parts = ", ".join(f"{k} {t[k] * 1e3:.1f}" for k in layers if k in t)
        typer.echo(f"  time (ms): {parts}; total {t.get('total', float('nan')) * 1e3:.1f}")
    if result.solved:
        typer.echo(f"  goal error {s['goal_error_m'] * 1e3:.4f} mm, min clearance {s['min_clearance_m'] * 1e3:.1f} mm, "
                   f"{s.get('iterations', '-')} iterations, {len(result.trajectory.t)} samples over {result.trajectory.t[-1]:.2f} s")
        typer.echo(f"  peak joint rate {_fmt(s['peak_joint_rate_rad_s'])} rad/s, peak torque {_fmt(s['peak_tau_nm'])} N m")
        typer.echo(f"  base: moved {s['base_displacement_m'] * 1e3:.2f} mm, turned {np.degrees(s['base_attitude_change_rad']):.3f}°, "
                   f"peak speed {s['peak_base_speed_m_s'] * 1e3:.2f} mm/s, peak rate {s['peak_base_omega_rad_s']:.4f} rad/s")
        typer.echo(f"  ∫‖τ‖² dt {s['torque_squared_integral_n2m2s']:.4g} N² m² s, rms torque {_fmt(s['rms_tau_nm'])} N m")


def _fmt(x: Any) -> str:
    arr = np.atleast_1d(np.asarray(x, dtype=float))
    return "[" + ", ".join(f"{v:.3g}" for v in arr) + "]" if arr.size > 1 else f"{arr[0]:.3g}"
