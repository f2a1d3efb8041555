"""``report.html`` of ``freefloat compare``: one self-contained page (figures and the GIF inlined
as base64 data URIs, CSS inline, no network) with the scenario, the variants and their statuses,
the metrics table, the metrics that did not improve (in words), every figure, the animation, the
per-layer timings and the command that regenerates the page. Every text is HTML-escaped.
"""

from __future__ import annotations

import base64
import datetime
import json
import math
from html import escape
from pathlib import Path
from typing import TYPE_CHECKING, Any

from freefloat import __version__

if TYPE_CHECKING:
    from freefloat.compare import Comparison

CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1200px; color: #222; line-height: 1.4; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 1.6em; }
table { border-collapse: collapse; font-size: .85em; margin: .6em 0; }
th, td { border: 1px solid #ccc; padding: .25em .5em; text-align: right; }
th:first-child, td:first-child, td.text { text-align: left; }
thead th { background: #f0f0f0; text-align: left; }
td.improved { color: #17631c; } td.not-improved { color: #b00020; font-weight: bold; }
td.bad-status { color: #b00020; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: .9em; color: #555; }
pre { background: #f6f6f6; padding: .6em; overflow-x: auto; }
.warning { background: #fff3f3; border-left: 4px solid #b00020; padding: .4em .8em; }
"""

#: Test hook, not needed to read the page: after load it writes how many images decoded
#: (``naturalWidth > 0``) into ``<body data-loaded="n/N">``. Only script can read naturalWidth,
#: and headless Chromium's ``--dump-dom`` shows the DOM after it ran (tests/test_compare_report.py).
IMAGE_CHECK = ("window.addEventListener('load', function () { var im = document.images, n = 0;"
               " for (var i = 0; i < im.length; i++) { if (im[i].complete && im[i].naturalWidth > 0) n++; }"
               " document.body.setAttribute('data-loaded', n + '/' + im.length); });")

CAPTIONS = {
    "fig19_joint_velocities.png": "Fig. 19 — joint angular velocities q̇ (rad/s) per joint",
    "fig20_joint_accelerations.png": "Fig. 20 — joint angular accelerations q̈ (rad/s²) per joint",
    "fig21_joint_torques.png": "Fig. 21 — joint torques τ (N m) of the free-floating inverse dynamics",
    "fig22_base_velocity.png": "Fig. 22 — disturbance to the base: angular velocity ω0 and linear velocity v0 (inertial)",
    "metrics_bars.png": "Main metrics per variant",
    "fig16_energy_map.png": "Fig. 16 — energy distribution (T_min per unit EE speed at the start base pose) with the path before and after the dynamic layers",
    "fig17_dynamic_path.png": "Fig. 17 — end-effector path of the tree and kinematic layers and after the dynamic layers",
}


def data_uri(path: Path) -> str:
    mime = {".png": "image/png", ".gif": "image/gif"}[path.suffix.lower()]
    return f"data:{mime};base64,{base64.b64encode(path.read_bytes()).decode('ascii')}"


def _fmt(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{x:.4g}"


def _table(head: list[str], rows: list[list[tuple[str, str]]]) -> str:
    """A table from already-escaped cells ``(html, css class)``."""
    h = "".join(f"<th>{c}</th>" for c in head)
    body = "".join("<tr>" + "".join(f'<td class="{cls}">{html}</td>' if cls else f"<td>{html}</td>" for html, cls in r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{h}</tr></thead><tbody>{body}</tbody></table>"


def _obstacle(o: Any) -> str:
    if o.kind == "circle":
        return f"circle at ({o.center[0]:g}, {o.center[1]:g}) m, radius {o.radius:g} m"
    if o.kind == "rect":
        return f"rectangle ({o.min[0]:g}, {o.min[1]:g})–({o.max[0]:g}, {o.max[1]:g}) m"
    if o.kind == "rotated_rect":
        return f"rotated rectangle at ({o.center[0]:g}, {o.center[1]:g}) m, half extents {list(o.half_extents)} m, {o.angle_rad:g} rad"
    return f"polygon of {len(o.vertices)} vertices"


def _scenario(c: Comparison) -> str:
    sc, f = c.scenario, c.scenario.file
    items = [
        ("name", sc.name), ("description", f.description or "–"), ("file", sc.source),
        ("robot", f"{sc.robot.name} ({sc.robot.n_joints} joints, {sc.robot.total_mass:g} kg)"),
        ("start q0", "[" + ", ".join(f"{x:g}" for x in sc.q0) + "] (m, rad)"),
        ("grasp point", f"({sc.grasp_point[0]:g}, {sc.grasp_point[1]:g}) m, inertial"),
        ("seed", str(c.seed)),
    ]
    groups = (("obstacles (inertial)", f.obstacles), ("obstacles (base frame)", f.base_obstacles), ("keep-out zones", f.keep_out))
    for label, obs in groups:
        items.append((label, "; ".join(f"{i + 1}: {_obstacle(o)}" for i, o in enumerate(obs)) or "none"))
    return _table(["", ""], [[(escape(k), ""), (escape(v), "text")] for k, v in items])


def _variants(c: Comparison) -> str:
    rows = []
    for name, r in c.runs.items():
        v = r.variant
        rows.append([(escape(name), ""), (escape(v.description), "text"), (escape(json.dumps(v.overrides)), "text"),
                     (escape(r.status), "" if r.solved else "bad-status"), (escape(r.message or "–"), "text"),
                     (f"{r.wall_time_s:.2f}", "")])
    return _table(["variant", "what it does", "plan_capture overrides", "status", "message", "wall time (s)"], rows)


def _metrics(c: Comparison) -> str:
    ch = c.changes()
    names = list(c.runs)
    rows = []
    for m in c.metrics:
        x = ch.get(m.key)
        if x is None or x.improved is None:
            verdict = ("n/a", "")
        else:
            pct = f"{x.change_pct:+.1f} % " if math.isfinite(x.change_pct) else ""
            verdict = (escape(pct + x.verdict), "improved" if x.improved else "not-improved")
        better = {"lower": "lower", "higher": "higher", None: "–"}[m.direction]
        rows.append([(escape(m.label), ""), (escape(m.unit), "text"), (better, "text"),
                     *((escape(_fmt(c.value(n, m.key))), "") for n in names), verdict])
    return _table(["metric", "unit", "better", *map(escape, names), escape(c.change_header)], rows)


def _not_improved(c: Comparison) -> str:
    reason = c.comparable()
    parts = []
    failed = [r for r in c.runs.values() if not r.solved]
    if failed:
        parts.append('<p class="warning">Variants without a solved plan (their metrics are empty): ' + "; ".join(
            f"<b>{escape(r.variant.name)}</b>: status <code>{escape(r.status)}</code>" + (f" — {escape(r.message)}" if r.message else "")
            for r in failed) + ".</p>")
    if reason is not None:
        parts.append(f'<p class="warning">No verdict of <b>{escape(c.candidate)}</b> against <b>{escape(c.baseline)}</b>: '
                     f"{escape(reason)}.</p>")
        return "".join(parts)
    bad = c.not_improved()
    if not bad:
        parts.append(f"<p>Every metric that has a better direction improved with <b>{escape(c.candidate)}</b> "
                     f"against <b>{escape(c.baseline)}</b>.</p>")
        return "".join(parts)
    items = []
    for m, x in bad:
        worse = "equal to" if x.candidate == x.baseline else ("higher than" if x.candidate > x.baseline else "lower than")
        pct = f" ({x.change_pct:+.1f} %)" if math.isfinite(x.change_pct) else ""
        goal = "lower" if m.direction == "lower" else "higher"
        items.append(f"<li><b>{escape(m.label)}</b> did not improve: {escape(_fmt(x.candidate))} {escape(m.unit)} with "
                     f"{escape(c.candidate)} is {worse} {escape(_fmt(x.baseline))} {escape(m.unit)} with {escape(c.baseline)}"
                     f"{escape(pct)}; {goal} is better.</li>")
    parts.append(f"<p>{len(bad)} metric(s) did <b>not</b> improve with <b>{escape(c.candidate)}</b> against "
                 f"<b>{escape(c.baseline)}</b>:</p><ul>{''.join(items)}</ul>")
    why = "".join(f"<li>{escape(e)}</li>" for e in c.explanations())
    if why:
        parts.append(f'<p>Why:</p><ul class="why">{why}</ul>')
    return "".join(parts)


def _stages(c: Comparison) -> str:
    stages = c.stages()
    if not stages:
        return "<p>No optimizing variant has a plan.</p>"
    parts = ["<p>Each dynamic stage's plan is tracked, timed and sampled like the final trajectory and kept only when it "
             "lowers the executed objective ∫(w_E T + w_τ‖τ‖²) dt of the plan so far (docs/decisions.md).</p>"]
    for n, ds in stages.items():
        rows = [[(escape(d.label), ""), (escape(_fmt(d.objective_before)), ""), (escape(_fmt(d.objective)), ""),
                 (escape(d.verdict), "improved" if d.kept else "not-improved"), (escape(d.detail), "text")] for d in ds]
        parts.append(f"<h3>{escape(n)}</h3>" + _table(["stage", "objective before", "objective of its plan", "decision", "detail"], rows))
    return "".join(parts)


def _timings(c: Comparison) -> str:
    names = [n for n, r in c.runs.items() if r.result is not None]
    keys: dict[str, None] = {}
    for n in names:
        keys.update(dict.fromkeys(c.runs[n].result.timings_s))
    if not names or not keys:
        return "<p>No variant was planned, so no layer was timed.</p>"
    rows = [[(escape(k), ""), *((escape(_fmt(c.runs[n].result.timings_s.get(k, math.nan) * 1e3)), "") for n in names)] for k in keys]
    return _table(["layer (ms)", *map(escape, names)], rows)


def _roles(c: Comparison) -> str:
    """Which curve is which (colours belong to the variants, docs/compare.md)."""
    colours = ", ".join(f"{r.variant.name} {r.variant.color_name}" for r in c.runs.values())
    return f"Curves: {colours}. The verdict column judges {c.candidate} against {c.baseline}."


def write_report(c: Comparison, path: Path, *, figures: list[Path], gif: Path | None, command: str) -> Path:
    """Writes the page; ``figures`` and ``gif`` are the image files to inline (in order)."""
    from freefloat.compare_output import animated

    figs = "".join(f'<figure><img alt="{escape(p.name)}" src="{data_uri(p)}"><figcaption>{escape(CAPTIONS.get(p.name, p.name))}'
                   f" ({escape(p.name)})</figcaption></figure>" for p in figures) or "<p>Figures were not written (<code>--no-figures</code> or no solved variant).</p>"
    anim = animated(c)
    if gif is not None and anim is not None:
        animation = (f'<figure><img alt="{escape(gif.name)}" src="{data_uri(gif)}"><figcaption>The arm and the drifting base, '
                     f"variant {escape(anim.variant.name)} ({escape(anim.variant.label)})</figcaption></figure>")
    else:
        why = "no variant has a trajectory" if anim is None else "not written (--no-gif)"
        animation = f"<p>No animation: {escape(why)}.</p>"
    title = f"freefloat compare: {c.scenario.name}"
    stamp = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    body = f"""<h1>{escape(title)}</h1>
<p>Variants of the same capture (same scenario, goal, seed and time law), freefloat {escape(__version__)}, {escape(stamp)}.
{escape(_roles(c))}</p>
<h2>Scenario</h2>{_scenario(c)}
<h2>Variants</h2>{_variants(c)}
<h2>Metrics</h2>{_metrics(c)}
<h2>Metrics that did not improve</h2>{_not_improved(c)}
<h2>What the dynamic layers did</h2>{_stages(c)}
<h2>Figures</h2>{figs}
<h2>Animation</h2>{animation}
<h2>Time per layer</h2>{_timings(c)}
<h2>Regenerate</h2><pre>{escape(command)}</pre>
<p>Tables: metrics.md, metrics.csv, metrics.json; each variant's trajectory.csv and summary.json in its own folder (docs/compare.md).</p>"""
    page = (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{escape(title)}</title>'
            f"<style>{CSS}</style><script>{IMAGE_CHECK}</script></head>\n<body>\n{body}\n</body></html>\n")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(page, encoding="utf-8")
    return path
