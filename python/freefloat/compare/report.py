"""``report.html`` of ``freefloat compare``: one self-contained page (figures and the GIF inlined
as data URIs, CSS inline, no network). It leads with the result: the first screen is the
scenario picture with the paths before and after and a one-paragraph verdict over every
optimizing variant; then a table of contents, the paper's claims reproduced or not, the metrics
(changes within the noise band are "unchanged", the objective defined), the metrics that did
not improve (in words), what each dynamic layer did, every figure with its caption, the
before/after animation side by side, the timings with the machine and its load, the scenario,
the variants and the command that regenerates the page. Every text is HTML-escaped.
"""

from __future__ import annotations

import base64
import datetime
import json
import math
from html import escape
from pathlib import Path
from typing import TYPE_CHECKING, Any

from freefloat._core import __version__

if TYPE_CHECKING:
    from freefloat.compare.run import Comparison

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
.lead { display: flex; gap: 1.5em; align-items: flex-start; flex-wrap: wrap; }
.lead figure { flex: 0 1 560px; margin: 0; } .lead .verdict { flex: 1 1 360px; font-size: 1.05em; }
nav ol { columns: 2; font-size: .9em; margin: .3em 0; } td.unchanged { color: #555; }
.definition { background: #f6f8ff; border-left: 4px solid #4060c0; padding: .4em .8em; font-size: .9em; }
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

#: The first picture of the page (compare_plots.plot_scenario).
SCENARIO_FIGURE = "scenario"

#: The page's sections: (anchor, heading), in order (the table of contents).
SECTIONS = (
    ("claims", "The paper's claims, reproduced or not"),
    ("metrics", "Metrics"),
    ("not-improved", "Metrics that did not improve"),
    ("stages", "What the dynamic layers did"),
    ("attribution", "Which stage produced how much of the change"),
    ("figures", "Figures"),
    ("animation", "Animation"),
    ("timings", "Time per layer"),
    ("scenario", "Scenario"),
    ("variants", "Variants"),
    ("regenerate", "Regenerate"),
)


def data_uri(path: Path) -> str:
    mime = {".png": "image/png", ".gif": "image/gif", ".svg": "image/svg+xml"}[path.suffix.lower()]
    return f"data:{mime};base64,{base64.b64encode(path.read_bytes()).decode('ascii')}"


def _shown(path: Path) -> Path | None:
    """The file of a figure a browser can show inline: its PNG, else its SVG (a PDF-only
    figure is linked by name instead)."""
    for suffix in (".png", ".svg"):
        if path.with_suffix(suffix).is_file():
            return path.with_suffix(suffix)
    return None


def _figure(path: Path) -> str:
    from freefloat.figure_style import read_caption

    caption = read_caption(path) or path.stem
    shown = _shown(path)
    if shown is None:
        return f"<figure><p>{escape(path.name)} (not shown: written as PDF only)</p><figcaption>{escape(caption)}</figcaption></figure>"
    return (f'<figure><img alt="{escape(shown.name)}" src="{data_uri(shown)}"><figcaption>{escape(caption)} '
            f"({escape(shown.name)})</figcaption></figure>")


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
    groups = [("obstacles (inertial)", f.obstacles), ("obstacles (base frame)", f.base_obstacles), ("keep-out zones", f.keep_out)]
    if f.target is not None:
        t = f.target
        items[5] = ("grasp point", f"({t.grasp_point_m[0]:g}, {t.grasp_point_m[1]:g}) m on the target (body frame), "
                                   f"({sc.grasp_point[0]:.4g}, {sc.grasp_point[1]:.4g}) m inertial at t = 0")
        items.append(("target", f"centre ({t.center_m[0]:g}, {t.center_m[1]:g}) m and attitude {t.angle_rad:g} rad at t = 0, "
                                f"velocity ({t.velocity_m_s[0]:g}, {t.velocity_m_s[1]:g}) m/s, spin {t.spin_rad_s:g} rad/s "
                                f"({math.degrees(t.spin_rad_s):.3g}°/s), grasp direction {t.grasp_direction_rad:g} rad (body frame)"))
        captures = [f"{name}: t = {r.result.summary.get('capture_time_s', float('nan')):.2f} s, relative speed "
                    f"{1e3 * r.result.summary.get('capture_relative_speed_m_s', float('nan')):.3f} mm/s"
                    for name, r in c.runs.items() if r.result is not None and r.solved]
        if captures:
            items.append(("capture", "; ".join(captures)))
        groups.append(("obstacles (target body frame, turning with it)", t.obstacles))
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
            verdict = (escape(pct + x.verdict), "improved" if x.improved else "unchanged" if x.unchanged else "not-improved")
        better = {"lower": "lower", "higher": "higher", None: "–"}[m.direction]
        rows.append([(escape(m.label), ""), (escape(m.unit), "text"), (better, "text"),
                     *((escape(_fmt(c.value(n, m.key))), "") for n in names), verdict])
    table = _table(["metric", "unit", "better", *map(escape, names), escape(c.change_header)], rows)
    return (_objective_definition(c) + table + f"<p>A change within ±{c.noise_band_pct:g} % of the larger value is "
            "<i>unchanged</i> (neither improved nor worse); equal values are unchanged. Times are in "
            '<a href="#timings">their own table</a>.</p>')


def _objective_definition(c: Comparison) -> str:
    """Where the executed objective is used, what it is (with this scenario's weights)."""
    from freefloat.capture.defaults import capture_defaults

    given, default = c.scenario.spec().get("optimization", {}), capture_defaults()["optimization"]
    w_e, w_t = (given.get(k, default[k]) for k in ("weight_energy", "weight_torque"))

    def weight(x: float, unit: str) -> str:
        return f"{x:g} {unit}"

    return ('<p class="definition"><b>Executed objective</b> J = ∫ (w_E T + w_τ ‖τ‖²) dt over the executed trajectory: '
            "T the kinetic energy of the whole system (J), τ the joint torques of the free-floating inverse dynamics (N m), "
            f"w_E = {escape(weight(w_e, '1/(J s)'))}, w_τ = {escape(weight(w_t, '1/(N² m² s)'))} "
            "(<code>optimization.weight_energy</code>, <code>weight_torque</code>). It is dimensionless, and it is what "
            "the dynamic layers lower: each layer's plan is kept only when it lowers J (docs/decisions.md).</p>")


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
        if x.unchanged:
            worse = "equal to" if x.candidate == x.baseline else f"within ±{c.noise_band_pct:g} % (unchanged) of"
        else:
            worse = "higher than" if x.candidate > x.baseline else "lower than"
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


def stage_records(c: Comparison) -> dict[str, list[dict[str, Any]]]:
    """Per optimizing variant, its dynamic stages as records ``{name, objective_before,
    objective_after, kept, detail, time_s}`` — the one place that adapts the core's summary
    (:meth:`Comparison.stages`) to the shape the page draws."""
    out = {}
    for variant, decisions in c.stages().items():
        timings = c.runs[variant].result.timings_s
        layer_time = {"energy_layer": "energy", "torque_layer": "torque"}
        out[variant] = [{"name": d.label, "objective_before": d.objective_before, "objective_after": d.objective, "kept": d.kept,
                         "detail": d.detail, "time_s": timings.get(layer_time.get(d.stage, d.stage), math.nan),
                         "decision": d.verdict, "reason": d.reason} for d in decisions]
    return out


def _decision(r: dict[str, Any]) -> str:
    if r["kept"]:
        return "kept"
    if not math.isfinite(r["objective_after"]):
        return "no candidate"
    return "not kept (raised the objective)" if r["objective_after"] > r["objective_before"] else "not kept (no gain)"


def stages_section(records: dict[str, list[dict[str, Any]]]) -> str:
    """One table per optimizing variant over its stage records (:func:`stage_records`)."""
    if not records:
        return "<p>No optimizing variant has a plan.</p>"
    parts = ["<p>Each dynamic stage's plan is tracked, timed and sampled like the final trajectory and kept only when it "
             'lowers the <a href="#metrics">executed objective</a> J = ∫(w_E T + w_τ‖τ‖²) dt of the plan so far '
             "(docs/decisions.md).</p>"]
    for variant, rows in records.items():
        cells = [[(escape(r["name"]), ""), (escape(_fmt(r["objective_before"])), ""), (escape(_fmt(r["objective_after"])), ""),
                  (escape(r.get("decision", _decision(r))), "improved" if r["kept"] else "not-improved"),
                  (escape(r.get("reason", "")), "text"), (escape(r["detail"]), "text"),
                  (escape(_fmt(r["time_s"] * 1e3)), "")] for r in rows]
        parts.append(f"<h3>{escape(variant)}</h3>" + _table(["stage", "J before", "J of its plan", "decision", "why (from its numbers)", "detail",
                                                              "time (ms)"], cells))
    return "".join(parts)


def _attribution(c: Comparison, figures: list[Path]) -> str:
    """The attribution tables (HTML, the same cells as metrics.md's) and the stacked bars."""
    from freefloat.compare import attribution as compare_attribution

    tables = compare_attribution.tables(c)
    if not tables:
        return "<p>No optimizing variant with a plan against a solved baseline.</p>"
    fig = next((p for p in figures if p.stem == "attribution"), None)
    html = ""
    for caption, a in tables:
        head, rows = compare_attribution.table_cells(a)
        html += f"<p><b>{escape(caption)}</b></p>" + _table([escape(h) for h in head], [[(escape(x), "") for x in r] for r in rows])
    return ("<p>Each optimizing variant's change against the baseline per metric, split into the tree side (tree, its hooks, "
            "tracking: everything before the first dynamic stage) and each dynamic stage (the change of the kept plan across "
            "it); with <code>--ablation</code> the ladders split it rung by rung. Shares are % of the total change.</p>"
            + html + (_figure(fig) if fig is not None else ""))


def _timings(c: Comparison) -> str:
    from freefloat.machine import describe

    names = [n for n, r in c.runs.items() if r.result is not None]
    keys = c.timing_keys
    machine = (f"<p>Measured on {escape(describe(c.machine))}, load taken when the variants were planned; on a loaded "
               "machine the times are longer (docs/benchmarks.md has medians over repeated runs).</p>") if c.machine else ""
    if not names or not keys:
        return machine + "<p>No variant was planned, so no layer was timed.</p>"
    def cell(n: str, k: str) -> str:
        owner = c.tree_grown_by(n, k)  # its tree was grown (and timed) for another variant
        return f"shared with {owner}" if owner else _fmt(c.runs[n].result.timings_s.get(k, math.nan) * 1e3)

    rows = [[(escape(k), ""), *((escape(cell(n, k)), "") for n in names)] for k in keys]
    rows.append([("wall time of the variant (plan and metrics)", ""), *((escape(_fmt(c.runs[n].wall_time_s * 1e3)), "") for n in names)])
    return machine + _table(["layer (ms)", *map(escape, names)], rows)


def _claims(c: Comparison) -> str:
    from freefloat.compare.verdict import claim_outcome, claims

    names = [n for n in c.optimizing() if c.runs[n].solved]
    if not names or not c._solved(c.baseline):
        return (f"<p>No optimizing variant with a plan to judge against {escape(c.baseline)}, so the paper's claims about the "
                "multi-layer optimization (§5.1) are not tested by this run.</p>")
    rows = []
    for claim in claims(c.scenario.robot.n_joints):
        cells = [(escape(claim.text), "text"), (escape(claim.figure), "text")]
        for n in names:
            outcome, detail = claim_outcome(c, claim, n)
            cls = {"reproduced": "improved", "partly": "unchanged", "not reproduced": "not-improved"}.get(outcome, "") + " text"
            cells.append((f"<b>{escape(outcome)}</b> ({escape(detail)})", cls))
        rows.append(cells)
    return (f"<p>The paper (§5.1) claims that the multi-layer optimization, against the plan before it, gives the effects below. "
            f"Each is <b>reproduced</b> here when every metric of it improved beyond the ±{c.noise_band_pct:g} % band against "
            f"{escape(c.baseline)}, <b>partly</b> when some did.</p>"
            + _table(["claim", "paper", *(escape(c.runs[n].variant.label) for n in names)], rows))


def _roles(c: Comparison) -> str:
    """Which curve is which (colours belong to the variants, docs/compare.md)."""
    colours = ", ".join(f"{r.variant.name} {r.variant.color_name}" for r in c.runs.values())
    return f"Curves: {colours}. The verdict column judges {c.candidate} against {c.baseline}."


def _lead(c: Comparison, figures: list[Path]) -> str:
    """The first screen: the scenario picture and the verdict paragraph."""
    from freefloat.compare.verdict import verdict_paragraph

    hero = next((p for p in figures if p.stem == SCENARIO_FIGURE), None)
    picture = _figure(hero) if hero is not None else "<p>No scenario picture (<code>--no-figures</code> or no solved variant).</p>"
    stamp = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    return (f'<div class="lead">{picture}<div class="verdict"><p id="verdict">{escape(verdict_paragraph(c))}</p>'
            f"<p>Variants of the same capture (same scenario, goal, seed {c.seed} and time law), freefloat "
            f"{escape(__version__)}, {escape(stamp)}. {escape(_roles(c))}</p></div></div>")


def _contents() -> str:
    return "<nav><b>Contents</b><ol>" + "".join(f'<li><a href="#{a}">{escape(h)}</a></li>' for a, h in SECTIONS) + "</ol></nav>"


def _animation(c: Comparison, gif: Path | None) -> str:
    from freefloat.compare.plots import animated

    runs = animated(c)
    if gif is not None and runs:
        shown = " and ".join(f"{r.variant.name} ({r.variant.label})" for r in runs)
        side = ("side by side, each frame at the same fraction of each motion's duration (the clocks in the corners)"
                if len(runs) > 1 else "alone (no other variant has a trajectory)")
        return (f'<figure><img alt="{escape(gif.name)}" src="{data_uri(gif)}"><figcaption>The arm and the drifting base, '
                f"before and after: variant {escape(shown)}, {escape(side)}.</figcaption></figure>")
    why = "no variant has a trajectory" if not runs else "not written (--no-gif)"
    return f"<p>No animation: {escape(why)}.</p>"


def write_report(c: Comparison, path: Path, *, figures: list[Path], gif: Path | None, command: str) -> Path:
    """Writes the page; ``figures`` (first file of each, its caption beside it) and ``gif`` are
    the images to inline, the scenario picture first on the page, the others in order."""
    others = [p for p in figures if p.stem not in (SCENARIO_FIGURE, "attribution")]
    figs = "".join(_figure(p) for p in others) or "<p>Figures were not written (<code>--no-figures</code> or no solved variant).</p>"
    title = f"freefloat compare: {c.scenario.name}"
    sections = {
        "claims": _claims(c), "metrics": _metrics(c), "not-improved": _not_improved(c), "stages": stages_section(stage_records(c)),
        "attribution": _attribution(c, figures),
        "figures": figs, "animation": _animation(c, gif), "timings": _timings(c), "scenario": _scenario(c),
        "variants": _variants(c), "regenerate": f"<pre>{escape(command)}</pre><p>Tables: metrics.md, metrics.csv, metrics.json; "
                                                 "each variant's trajectory.csv and summary.json in its own folder (docs/compare.md).</p>",
    }
    body = f"<h1>{escape(title)}</h1>\n{_lead(c, figures)}\n{_contents()}\n" + "\n".join(
        f'<h2 id="{a}">{escape(h)}</h2>{sections[a]}' for a, h in SECTIONS)
    page = (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{escape(title)}</title>'
            f"<style>{CSS}</style><script>{IMAGE_CHECK}</script></head>\n<body>\n{body}\n</body></html>\n")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(page, encoding="utf-8")
    return path
