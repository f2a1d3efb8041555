"""Which stage produced how much of a variant's change (issue 13): for every metric of
:data:`METRICS`, a variant's change against the baseline split into the tree side (everything
before its first dynamic stage: the tree, its hooks, the tracking) and each dynamic stage (the
change of the kept plan across the stage, from the core's stage reports), with the rest (the
difference between the sum of the parts and the total, zero up to float noise when the tree side
is measured against the same baseline). With the ``--ablation`` ladders the tree side is split
further, rung by rung (each rung adds one layer to the one before).

Shares are percent of the total change; a part against the direction of the total has a
negative share.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from freefloat.compare.metrics import STAGES

#: A :class:`freefloat.compare.run.Comparison` (not imported: run imports this module).
Comparison = Any

#: The stage-by-stage ladders of ``--ablation``, by their top rung: each rung adds one layer to
#: the one before.
LADDERS: dict[str, tuple[str, ...]] = {
    "paper": ("unoptimized", "paper-hook", "paper-hook-eq12", "paper-tree", "paper"),
    "multi-layer": ("unoptimized", "rounding-only", "rounding-energy", "multi-layer"),
}

#: (metric key of the stage reports, metric key of the compare table or None, label, unit).
METRICS = (
    ("peak_tau_nm", None, "peak |τ| (largest joint)", "N m"),
    ("torque_squared_integral_n2m2s", "tau_sq_integral_n2m2s", "∫‖τ‖² dt", "N² m² s"),
    ("peak_base_omega_rad_s", "peak_base_omega_rad_s", "peak |ω0|", "rad/s"),
    ("objective", "executed_objective", "executed objective J", "–"),
)

#: The label of the part before the first dynamic stage.
TREE_PART = "tree side (tree, hooks, tracking)"


@dataclasses.dataclass(frozen=True)
class Part:
    """One contributor to a variant's change: its change per metric (candidate − before)."""

    name: str
    """A stage's key (``energy_layer``), the tree side or a ladder rung; metrics.json uses it."""
    deltas: dict[str, float]
    kept: bool = True

    @property
    def label(self) -> str:
        """The name shown in tables and figures (a stage's label, not its key)."""
        return dict(STAGES).get(self.name, self.name)


@dataclasses.dataclass(frozen=True)
class Attribution:
    """A variant's change against the baseline and its parts."""

    variant: str
    baseline: dict[str, float]
    final: dict[str, float]
    parts: list[Part]

    def total(self, key: str) -> float:
        return self.final[key] - self.baseline[key]

    def rest(self, key: str) -> float:
        return self.total(key) - sum(p.deltas[key] for p in self.parts)

    def share(self, part: Part, key: str) -> float:
        """Percent of the total change (NaN when the total is 0 or missing)."""
        t = self.total(key)
        return 100.0 * part.deltas[key] / t if t != 0 and math.isfinite(t) else math.nan


def run_value(c: Comparison, name: str, key: str) -> float:
    """A metric of :data:`METRICS` from a variant's table values (NaN without a plan)."""
    table_key = next(t for k, t, _, _ in METRICS if k == key)
    if table_key is not None:
        return c.value(name, table_key)
    peaks = [v for k, v in c.runs[name].metrics.items() if k.startswith("peak_tau") and k.endswith("_nm")]
    return max(peaks) if peaks else math.nan


def _values(c: Comparison, name: str) -> dict[str, float]:
    return {k: run_value(c, name, k) for k, _, _, _ in METRICS}


def _report_metrics(d: dict[str, Any] | None) -> dict[str, float]:
    d = d or {}
    return {k: float(d[k]) if d.get(k) is not None else math.nan for k, _, _, _ in METRICS}


def attribution(c: Comparison, name: str) -> Attribution | None:
    """The attribution of variant ``name`` against the baseline (None when one of them has no
    plan)."""
    base = c.runs.get(c.baseline)
    run = c.runs.get(name)
    if base is None or run is None or not (base.solved and run.solved) or run.result is None:
        return None
    b, f = _values(c, c.baseline), _values(c, name)
    reports = list(run.result.stages)
    start = _report_metrics(reports[0].get("metrics_before")) if reports else f
    parts = [Part(TREE_PART, {k: start[k] - b[k] for k in b})]
    for r in reports:
        before, after = _report_metrics(r.get("metrics_before")), _report_metrics(r.get("metrics_after"))
        parts.append(Part(str(r["name"]), {k: after[k] - before[k] for k in b}, bool(r["kept"])))
    return Attribution(name, b, f, parts)


def ladder_attribution(c: Comparison, ladder: tuple[str, ...]) -> Attribution | None:
    """The ladder's top rung against its first, one part per rung (its change from the rung
    before); None unless every rung ran with a plan."""
    if not all(n in c.runs and c.runs[n].solved for n in ladder):
        return None
    vals = [_values(c, n) for n in ladder]
    parts = [Part(f"+ {c.runs[n].variant.label}", {k: vals[i + 1][k] - vals[i][k] for k in vals[0]})
             for i, n in enumerate(ladder[1:])]
    return Attribution(ladder[-1], vals[0], vals[-1], parts)


def attributions(c: Comparison) -> dict[str, Attribution]:
    """Per optimizing variant with a plan, its attribution."""
    out = {}
    for n in c.optimizing():
        if (a := attribution(c, n)) is not None:
            out[n] = a
    return out


def ladders(c: Comparison) -> dict[str, Attribution]:
    """The ablation ladders that ran whole (``--ablation``), by their top rung."""
    out = {}
    for top, ladder in LADDERS.items():
        if ladder[0] == c.baseline and (a := ladder_attribution(c, ladder)) is not None:
            out[top] = a
    return out


def _num(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{x:.4g}"


def _share(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{x + 0.0:+.0f} %"  # + 0.0: no "-0 %"


def table_cells(a: Attribution) -> tuple[list[str], list[list[str]]]:
    """One table as plain text: the header and, per part, its change and share of the total per
    metric; then the rest (when the parts do not add up) and the totals."""
    head = ["part", *(f"{label} ({unit}): change, share" for _, _, label, unit in METRICS)]
    keys = [k for k, _, _, _ in METRICS]

    def row(name: str, p: Part) -> list[str]:
        return [name, *(f"{_num(p.deltas[k])}, {_share(a.share(p, k))}" for k in keys)]

    rows = [row(p.label + ("" if p.kept else " (not kept)"), p) for p in a.parts]
    rest = Part("rest (sum of parts vs total)", {k: a.rest(k) for k in keys})
    if any(abs(rest.deltas[k]) > 1e-9 * max(1.0, abs(a.baseline[k])) for k in keys if math.isfinite(rest.deltas[k])):
        rows.append(row(rest.name, rest))
    rows.append(["total", *(f"{_num(a.baseline[k])} → {_num(a.final[k])} ({_num(a.total(k))})" for k in keys)])
    return head, rows


def tables(c: Comparison) -> list[tuple[str, Attribution]]:
    """(title, attribution) of every optimizing variant, then of the ablation ladders."""
    out = [(f"{n} against {c.baseline}: each part's change and share of the total", a) for n, a in attributions(c).items()]
    out += [(f"ablation ladder to {top} (each rung adds one layer to the one before)", a) for top, a in ladders(c).items()]
    return out


def table_markdown(a: Attribution, title: str) -> str:
    """One table in Markdown (metrics.md)."""
    head, rows = table_cells(a)
    rows[-1][0] = "**total**"

    def line(cells: list[str]) -> str:
        return "| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |"

    return "\n".join([f"**{title}**", "", line(head), "|" + "---|" * len(head), *map(line, rows)]) + "\n"


def markdown(c: Comparison) -> str:
    """Every optimizing variant's attribution table and the ladders' (empty without any)."""
    return "\n".join(table_markdown(a, title) for title, a in tables(c))


def attribution_dict(c: Comparison) -> dict[str, Any]:
    """metrics.json's ``attribution``: per variant (and per ladder) each part's change and share
    per metric, and the totals (NaN → null)."""

    def js(x: float) -> float | None:
        return float(x) if math.isfinite(x) else None

    def one(a: Attribution) -> dict[str, Any]:
        keys = [k for k, _, _, _ in METRICS]
        return {"baseline": {k: js(a.baseline[k]) for k in keys}, "final": {k: js(a.final[k]) for k in keys},
                "parts": [{"part": p.name, "kept": p.kept, "change": {k: js(p.deltas[k]) for k in keys},
                           "share_pct": {k: js(a.share(p, k)) for k in keys}} for p in a.parts],
                "rest": {k: js(a.rest(k)) for k in keys}}

    return {"variants": {n: one(a) for n, a in attributions(c).items()},
            "ladders": {n: one(a) for n, a in ladders(c).items()}}
