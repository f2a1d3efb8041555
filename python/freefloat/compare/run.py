"""Variants of one capture plan side by side (issue 5, docs/compare.md): the same scenario, goal,
seed and time law planned without optimization, with the resolved-rate baseline and with the
multi-layer optimizer, and the metrics that show what the optimization changed.

>>> import freefloat as ff
>>> c = ff.compare("scenarios/paper_capture.toml")  # doctest: +SKIP
>>> print(c.to_markdown())  # doctest: +SKIP
>>> c.write("out/compare/paper_capture")  # tables, figures, report.html  # doctest: +SKIP

Each variant is planned with the overrides of :data:`VARIANTS`, exactly as
:func:`freefloat.plan_capture` would plan it; the variants differ only after the tree, so each
attempt's tree is grown once and every variant branches from it
(:func:`freefloat.capture.stages.plan_variants`). The metrics are :mod:`freefloat.compare.metrics`.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import io
import math
import shlex
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from freefloat import figure_style
from freefloat.json_output import strict_json
from freefloat.capture.planner import CaptureResult, CaptureScenario, load_capture_scenario, plan_capture
from freefloat.capture.stages import plan_variants
from freefloat.compare.metrics import (
    NOISE_BAND_PCT,
    SUMMARY_OBJECTIVES,
    Change,
    Metric,
    StageDecision,
    change,
    metric_specs,
    stage_decisions,
    variant_metrics,
)
from freefloat.compare.attribution import LADDERS, attribution_dict
from freefloat.errors import InvalidParameterError


@dataclasses.dataclass(frozen=True)
class Variant:
    """One way of planning the same capture."""

    name: str
    label: str
    description: str
    overrides: dict[str, Any]
    """Keyword overrides of :func:`freefloat.plan_capture` (scenario sections)."""
    color: str
    """matplotlib colour of its curves."""
    color_name: str
    """The colour in words, for figure titles."""
    linestyle: str = "-"
    optimizing: bool = True
    """It runs an optimization (dynamic stages or tree-growth hooks): the verdict judges it."""


#: The paper's tree-side layers in the `paper` variant (docs/decisions.md, "The paper's
#: multi-layer optimization"): eq. 12 as a tree cost term of this weight, and manipulability as a
#: preference within this window of the reference orientation. The weight was tuned on the 20
#: generated problems of seed 1 (0.5 / 0.2 / 0.1 / 0.05: `paper` lowers all three on 13 / 14 /
#: 15 / 15 of 17); each detour eq. 12 keeps is a corner of the path, where the torque peaks.
PAPER_REPULSION_WEIGHT = 0.1
PAPER_MANIPULABILITY_WINDOW_RAD = 0.35


def _paper_overrides(*, hook: bool = True, repulsion: bool = True, manipulability: bool = True,
                     greedy: bool = True) -> dict[str, Any]:
    """The `paper` variant's overrides, or a rung of its ablation ladder with the later layers off."""
    out: dict[str, Any] = {"tracking": {"corner_radius_m": 0.0}}
    # The gate (keep a stage only when it lowers the executed objective J) guards against the
    # orientation lattice's finite-difference model, which can disagree with the executed
    # spline (docs/decisions.md).
    out["optimization"] = ({"policy": "greedy", "stages": ["greedy_policy", "greedy_timing"], "keep_if_better": True} if greedy
                           else {"policy": "none"})
    out["optimization"]["tree_energy"] = {"enabled": hook}
    if repulsion:
        out["clearance"] = {"repulsion_weight": PAPER_REPULSION_WEIGHT}
    if manipulability:
        out["kinematic"] = {"manipulability_window_rad": PAPER_MANIPULABILITY_WINDOW_RAD}
    return out


def _variants() -> dict[str, Variant]:
    # `unoptimized` asks for policy "none" explicitly, so a change of the core's default policy
    # cannot silently turn the baseline into an optimized run.
    none = {"optimization": {"policy": "none"}}
    table = [
        Variant("unoptimized", "unoptimized", "tree, clearance and kinematic layers; first feasible configuration at each node",
                none, "tab:blue", "blue", optimizing=False),
        Variant("resolved-rate", "resolved rate", "tracking by the pseudo-inverse of the generalized Jacobian (EE position and planned orientation)",
                {**none, "tracking": {"method": "resolved_rate"}}, "0.55", "grey dashed", "--", optimizing=False),
        Variant("multi-layer", "multi-layer (greedy)", "corner rounding, post-hoc energy layer, torque layer (greedy), each kept only when it lowers J",
                {"optimization": {"policy": "greedy"}}, "tab:red", "red"),
        Variant("multi-layer-dp", "multi-layer (DP)", "corner rounding, post-hoc energy layer, torque layer (DP), each kept only when it lowers J",
                {"optimization": {"policy": "dp"}}, "tab:orange", "orange dashed", "--"),
        Variant("paper", "paper's layers", "the paper's layers in the paper's places: energy hook in tree growth, eq. 12 in the tree cost, "
                "manipulability preference near singularities, greedy policy of eqs. 15-16 on orientation and on speed; no corner rounding",
                _paper_overrides(), "tab:green", "green"),
        Variant("rounding-only", "corner rounding only", "the 0.1 m corner arcs alone (kept only when they lower J)",
                {"optimization": {"policy": "greedy", "stages": ["corner_rounding"]}}, "tab:purple", "purple dotted", ":"),
        # The rungs of the --ablation ladders (each adds one layer to the rung before).
        Variant("paper-hook", "paper: energy hook", "the paper's energy layer as a tree-growth hook only",
                _paper_overrides(repulsion=False, manipulability=False, greedy=False), "tab:olive", "olive dotted", ":"),
        Variant("paper-hook-eq12", "paper: + eq. 12 cost", "energy hook and eq. 12 as a tree cost term",
                _paper_overrides(manipulability=False, greedy=False), "tab:cyan", "cyan dotted", ":"),
        Variant("paper-tree", "paper: + manipulability", "energy hook, eq. 12 cost, manipulability preference (the paper's tree side)",
                _paper_overrides(greedy=False), "tab:brown", "brown dotted", ":"),
        Variant("rounding-energy", "rounding + energy layer", "corner rounding and the post-hoc energy layer",
                {"optimization": {"policy": "greedy", "stages": ["corner_rounding", "energy_layer"]}}, "tab:pink", "pink dotted", ":"),
    ]
    return {v.name: v for v in table}


#: The variants by name, in table order.
VARIANTS: dict[str, Variant] = _variants()
#: The default set of ``freefloat compare`` (kept at the four of issue 5: every extra variant is
#: another plan in every default compare; the others are asked for with ``--variants``).
ALL: tuple[str, ...] = ("unoptimized", "resolved-rate", "multi-layer", "multi-layer-dp")
#: The variants that separate the contributions (issue 13): ``--variants`` with these.
SEPARATING: tuple[str, ...] = ("unoptimized", "paper", "rounding-only", "multi-layer", "multi-layer-dp")


def ablation_variants(names: Sequence[str] = ()) -> tuple[str, ...]:
    """``names`` followed by every rung of the ablation ladders not among them."""
    return tuple(dict.fromkeys([*names, *(n for ladder in LADDERS.values() for n in ladder)]))
BASELINE = "unoptimized"
CANDIDATE = "multi-layer"


@dataclasses.dataclass(frozen=True)
class VariantRun:
    """One variant's plan and metrics; ``status`` and ``message`` are the plan's."""

    variant: Variant
    status: str
    message: str | None
    result: CaptureResult | None
    metrics: dict[str, float]
    wall_time_s: float

    @property
    def solved(self) -> bool:
        return self.status == "exact"


def parse_variants(names: str | Sequence[str]) -> tuple[str, ...]:
    """Variant names from a comma-separated string or a sequence; unknown names are an
    :class:`~freefloat.InvalidParameterError` naming the value and the allowed names."""
    items = [n.strip() for n in names.split(",")] if isinstance(names, str) else [str(n).strip() for n in names]
    items = [n for n in items if n]
    if not items:
        raise InvalidParameterError(f"invalid value for `variants`: {names!r}; allowed: one or more of {', '.join(VARIANTS)}")
    unknown = [n for n in items if n not in VARIANTS]
    if unknown:
        raise InvalidParameterError(f"invalid value for `variants`: unknown variant(s) {', '.join(map(repr, unknown))}; "
                                    f"allowed: {', '.join(VARIANTS)}")
    return tuple(dict.fromkeys(items))


def _tree_key(overrides: dict[str, Any]) -> str:
    """What of a variant's overrides the tree reads: everything but tracking, time law,
    simulation and the post-tree optimization (the paper's energy hook is part of tree growth)."""
    tree = {k: v for k, v in overrides.items() if k not in ("tracking", "time_law", "simulation", "optimization")}
    tree["tree_energy"] = overrides.get("optimization", {}).get("tree_energy")
    return json.dumps(tree, sort_keys=True)


#: The timings of the tree phase (the tree and the checks it makes): a variant that shares its
#: group's tree spends none of them.
TREE_TIMINGS = ("tree", "clearance", "kinematic")


def tree_owners(names: Sequence[str]) -> dict[str, str]:
    """Per variant, the variant that grew the tree it uses: the first of ``names`` with the same
    tree options (the groups :func:`_plan_by_tree` plans, each growing its tree once)."""
    first: dict[str, str] = {}
    return {n: first.setdefault(_tree_key(VARIANTS[n].overrides), n) for n in names}


def _plan_by_tree(sc: CaptureScenario, names: Sequence[str], seed: int | None,
                  progress: Callable[[str], None] | None, workers: int = 1) -> list[tuple[CaptureResult, float]]:
    """Plans the variants in groups that grow the same tree (one tree per attempt and group),
    in the order of ``names``."""
    owners = tree_owners(names)  # one group per tree, planned by its first variant
    groups: dict[str, list[int]] = {}
    for i, n in enumerate(names):
        groups.setdefault(owners[n], []).append(i)
    planned: list[tuple[CaptureResult, float] | None] = [None] * len(names)
    for members in groups.values():
        results = plan_variants(sc, [VARIANTS[names[i]].overrides for i in members], seed=seed, progress=progress,
                                labels=[f"planning {names[i]}" for i in members], workers=workers)
        for i, r in zip(members, results):
            planned[i] = r
    return [p for p in planned if p is not None]


def moving_target(sc: CaptureScenario) -> bool:
    """True when the scenario's grasp point moves (a ``[target]`` with spin or velocity)."""
    return sc.file.target is not None and sc.file.target.moving


def compare(scenario_or_path: CaptureScenario | str | Path, *, variants: str | Sequence[str] = ALL, seed: int | None = None,
            baseline: str = BASELINE, candidate: str = CANDIDATE, noise_band_pct: float = NOISE_BAND_PCT,
            progress: Callable[[str], None] | None = None, ablation: bool = False, workers: int = 1) -> Comparison:
    """Plans every variant on the same scenario and seed (default: the scenario's) and computes
    their metrics. A variant whose plan fails keeps its status and NaN motion metrics; bad input
    (a bad scenario, an unknown variant name) raises :class:`~freefloat.InvalidInputError`.
    ``candidate`` is judged against ``baseline`` metric by metric, a change within
    ``noise_band_pct`` % counting as unchanged; ``progress(label)`` is called before each plan.
    Each attempt's tree is grown once and shared by the variants, so a variant's ``wall_time_s``
    is the time of its own stages (the first variant's includes the trees). ``workers > 1``
    plans the variants that share a tree in that many threads once it is grown (the same plans).
    The machine and its load are recorded with the timings (:func:`freefloat.machine.machine_info`)."""
    from freefloat.machine import machine_info

    names = parse_variants(variants)
    if ablation:
        names = ablation_variants(names)
    if not (isinstance(noise_band_pct, (int, float)) and 0 <= noise_band_pct < 100):
        raise InvalidParameterError(f"invalid value for `noise_band_pct`: {noise_band_pct!r}; allowed: a percentage from 0 to below 100")
    for key, value in (("baseline", baseline), ("candidate", candidate)):
        if value not in VARIANTS:
            raise InvalidParameterError(f"invalid value for `{key}`: {value!r}; allowed: {', '.join(VARIANTS)}")
    sc = scenario_or_path if isinstance(scenario_or_path, CaptureScenario) else load_capture_scenario(scenario_or_path)
    # One tree per attempt for every variant (they differ only after it); each plan is the one
    # plan_capture gives that variant alone.
    if moving_target(sc):
        # A moving target's pipeline grows its own trees (one per capture time tried): each
        # variant is planned on its own.
        planned = []
        for n in names:
            if progress is not None:
                progress(f"planning {n}")
            t0 = time.perf_counter()
            planned.append((plan_capture(sc, seed=seed, **VARIANTS[n].overrides), time.perf_counter() - t0))
    else:
        planned = _plan_by_tree(sc, names, seed, progress, workers)
    runs: dict[str, VariantRun] = {}
    for name, (result, wall) in zip(names, planned):
        runs[name] = VariantRun(VARIANTS[name], result.status, result.message, result, variant_metrics(result), wall)
    used_seed = next((r.result.seed for r in runs.values() if r.result is not None), seed if seed is not None else sc.file.planner.seed)
    return Comparison(sc, used_seed, runs, baseline, candidate, seed_given=seed is not None, noise_band_pct=float(noise_band_pct),
                      machine=machine_info(), ablation=ablation)


def _fmt(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{x:.4g}"


def _fmt_pct(c: Change) -> str:
    if c.improved is None:
        return "n/a"
    pct = "" if not math.isfinite(c.change_pct) else f"{c.change_pct:+.1f} % "
    return f"{pct}{c.verdict}"


@dataclasses.dataclass
class Comparison:
    """The variants of one capture, their metrics and the candidate-vs-baseline verdicts."""

    scenario: CaptureScenario
    seed: int
    runs: dict[str, VariantRun]
    baseline: str = BASELINE
    candidate: str = CANDIDATE
    seed_given: bool = False
    noise_band_pct: float = NOISE_BAND_PCT
    """A change within this many percent is "unchanged" (docs/decisions.md)."""
    machine: dict[str, Any] = dataclasses.field(default_factory=dict)
    """The machine the variants were planned (and timed) on, with its load then."""
    ablation: bool = False
    """The run included the ablation ladders' rungs (``--ablation``)."""

    # ---- the table ----

    @property
    def results(self) -> dict[str, CaptureResult | None]:
        """Each variant's :class:`~freefloat.CaptureResult`."""
        return {k: r.result for k, r in self.runs.items()}

    @property
    def metrics(self) -> list[Metric]:
        """The rows of the table (summary objectives as far as any variant has them); the layer
        times are :attr:`timing_keys`, in a table of their own."""
        objectives: dict[str, None] = {}
        for r in self.runs.values():
            if r.result is not None:
                objectives.update(dict.fromkeys(k for k in SUMMARY_OBJECTIVES if k in r.result.summary))
        return metric_specs(self.scenario.robot.n_joints, [], list(objectives))

    @property
    def timing_keys(self) -> list[str]:
        """The keys of ``timings_s`` (layers, ``total``) seen in any variant, in order."""
        keys: dict[str, None] = {}
        for r in self.runs.values():
            if r.result is not None:
                keys.update(dict.fromkeys(r.result.timings_s))
        return list(keys)

    def tree_grown_by(self, variant: str, key: str) -> str | None:
        """For a tree-phase timing (``tree``, ``clearance``, ``kinematic``) of a variant that
        shared another variant's tree: that variant (this one spent none of it); else None."""
        owner = tree_owners(list(self.runs))[variant]
        return owner if key in TREE_TIMINGS and owner != variant else None

    def value(self, variant: str, key: str) -> float:
        return self.runs[variant].metrics.get(key, math.nan)

    def comparable(self) -> str | None:
        """None when the candidate can be judged against the baseline, else the reason in words."""
        for role, name in (("baseline", self.baseline), ("candidate", self.candidate)):
            run = self.runs.get(name)
            if run is None:
                return f"the {role} `{name}` was not run (variants: {', '.join(self.runs)})"
            if not run.solved:
                why = f": {run.message}" if run.message else ""
                return f"the {role} `{name}` has status `{run.status}`{why}"
        return None

    def changes(self, candidate: str | None = None) -> dict[str, Change]:
        """``candidate`` (default: the comparison's) vs the baseline per metric, changes within
        the noise band unchanged (empty when they cannot be compared)."""
        name = self.candidate if candidate is None else candidate
        if candidate is None and self.comparable() is not None:
            return {}
        if not (self._solved(name) and self._solved(self.baseline)):
            return {}
        return {m.key: change(m, self.value(self.baseline, m.key), self.value(name, m.key), self.noise_band_pct) for m in self.metrics}

    def _solved(self, name: str) -> bool:
        return name in self.runs and self.runs[name].solved

    def not_improved(self) -> list[tuple[Metric, Change]]:
        """The metrics with a direction where the candidate is not better than the baseline by
        more than the noise band (worse, or unchanged)."""
        ch = self.changes()
        return [(m, ch[m.key]) for m in self.metrics if m.key in ch and ch[m.key].improved is False]

    def optimizing(self) -> list[str]:
        """The variants that optimize (dynamic stages or the paper's tree-growth hooks), in table
        order, the baseline excluded."""
        return [n for n, r in self.runs.items() if r.variant.optimizing and n != self.baseline]

    def stages(self) -> dict[str, list[StageDecision]]:
        """Per optimizing variant with a plan, what each dynamic stage did (in pipeline order)."""
        out = {}
        for n, r in self.runs.items():
            gated = bool(r.variant.overrides.get("optimization", {}).get("keep_if_better", True))
            if r.result is not None and (d := stage_decisions(r.result, gated)):
                out[n] = d
        return out

    def explanations(self) -> list[str]:
        """Why metrics did not improve, in words, from what the candidate's stages did (empty
        when every metric improved or there is no verdict)."""
        bad = self.not_improved()
        if not bad:
            return []
        stages = self.stages().get(self.candidate, [])
        out = []
        kept = [d.label for d in stages if d.kept]
        rejected = [d for d in stages if not d.kept and math.isfinite(d.objective)]
        if stages and not kept:
            same = (f", {self.baseline}'s, and the metrics are equal (equal counts as not improved)"
                    if self.baseline == BASELINE else "")
            out.append(f"{self.candidate} kept none of its dynamic stages (none lowered the executed objective "
                       f"∫(w_E T + w_τ‖τ‖²) dt, or produced no plan), so its plan is the unoptimized plan{same}.")
        elif kept:
            out.append(f"{self.candidate} kept: {', '.join(kept)}. The layers lower the executed objective "
                       "∫(w_E T + w_τ‖τ‖²) dt, and metrics outside it (peaks, base motion, path length, clearance, "
                       "RMS rates) can get worse in the trade.")
        for d in rejected:
            out.append(f"The {d.label}'s plan was not kept: {d.reason}.")
        bad_keys = {m.key for m, _ in bad}
        if "tau_sq_integral_n2m2s" in bad_keys and "executed_objective" not in bad_keys and kept:
            out.append("∫‖τ‖² dt alone can rise while the objective falls when the kinetic-energy term gains more.")
        for d in stages:
            if not d.kept and not math.isfinite(d.objective):
                out.append(f"The {d.label} produced no plan to judge ({d.detail}).")
        return out

    def stages_markdown(self) -> str:
        """One table per optimizing variant: each dynamic stage, its executed objective, kept or not."""
        parts = []
        for n, ds in self.stages().items():
            gate = self.runs[n].variant.overrides.get("optimization", {}).get("keep_if_better", True)
            rule = "kept only when lower" if gate else "no keep-if-better gate: every trackable plan is kept"
            lines = [f"**{n}**: executed objective ∫(w_E T + w_τ‖τ‖²) dt per dynamic stage ({rule}); the stage's own "
                     "model's objective of its start and of its choice", "",
                     "| stage | objective before | objective of its plan | own model: before → choice | decision | why | detail |",
                     "|---|---|---|---|---|---|---|"]
            lines += [f"| {d.label} | {_fmt(d.objective_before)} | {_fmt(d.objective)} | {_fmt(d.model_before)} → "
                      f"{_fmt(d.model_after)} | {d.verdict} | {d.reason} | {d.detail} |" for d in ds]
            parts.append("\n".join(lines) + "\n")
        return "\n".join(parts)

    @property
    def change_header(self) -> str:
        return f"{self.candidate} vs {self.baseline}"

    def to_markdown(self) -> str:
        """The table: one row per metric, one column per variant, then the verdict column."""
        names = list(self.runs)
        ch = self.changes()
        head = ["metric", "unit", *names, self.change_header]
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines.append("| status | – | " + " | ".join(self.runs[n].status for n in names) + " | – |")
        for m in self.metrics:
            verdict = _fmt_pct(ch[m.key]) if m.key in ch else "n/a"
            cells = [m.label, m.unit, *(_fmt(self.value(n, m.key)) for n in names), verdict]
            lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
        return "\n".join(lines) + "\n"

    def to_csv(self) -> str:
        """One row per metric: key, label, unit, direction, each variant's value (``repr``, NaN
        empty), the change in % and the verdict. Statuses are in metrics.json / metrics.md."""
        names = list(self.runs)
        ch = self.changes()
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["metric", "label", "unit", "direction", *names, "change_pct", "verdict"])
        for m in self.metrics:
            c = ch.get(m.key)
            w.writerow([m.key, m.label, m.unit, m.direction or "", *(_csv_num(self.value(n, m.key)) for n in names),
                        _csv_num(c.change_pct) if c else "", c.verdict if c else "n/a"])
        return buf.getvalue()

    def to_dict(self) -> dict[str, Any]:
        """The content of metrics.json (NaN → null)."""
        ch = self.changes()
        return {
            "scenario": self.scenario.name,
            "source": self.scenario.source,
            "seed": self.seed,
            "baseline": self.baseline,
            "candidate": self.candidate,
            "noise_band_pct": self.noise_band_pct,
            "machine": self.machine,
            "comparable": self.comparable() is None,
            "not_comparable_reason": self.comparable(),
            "metrics": [{"key": m.key, "label": m.label, "unit": m.unit, "direction": m.direction} for m in self.metrics],
            "variants": {
                n: {"label": r.variant.label, "status": r.status, "message": r.message, "overrides": r.variant.overrides,
                    "wall_time_s": r.wall_time_s, "metrics": {m.key: _json_num(self.value(n, m.key)) for m in self.metrics},
                    "timings_s": dict(r.result.timings_s) if r.result is not None else {}}
                for n, r in self.runs.items()
            },
            "changes": {k: {"baseline": _json_num(c.baseline), "candidate": _json_num(c.candidate),
                            "change_pct": _json_num(c.change_pct), "improved": c.improved, "unchanged": c.unchanged,
                            "verdict": c.verdict}
                        for k, c in ch.items()},
            "not_improved": [m.key for m, _ in self.not_improved()],
            "explanations": self.explanations(),
            "stages": {n: [{"stage": d.stage, "objective_before": _json_num(d.objective_before), "objective": _json_num(d.objective),
                            "model_before": _json_num(d.model_before), "model_after": _json_num(d.model_after),
                            "kept": d.kept, "decision": d.verdict, "reason": d.reason, "detail": d.detail} for d in ds]
                       for n, ds in self.stages().items()},
            "attribution": attribution_dict(self),
        }

    def to_json(self) -> str:
        return strict_json(self.to_dict())

    def command(self, out_dir: str | Path, *, figures: bool = True, gif: bool = True) -> str:
        """The shell command that regenerates ``out_dir``."""
        parts = ["freefloat", "compare", self.scenario.source, "--out", str(out_dir)]
        if self.seed_given:
            parts += ["--seed", str(self.seed)]
        if tuple(self.runs) != ALL:
            parts += ["--variants", ",".join(self.runs)]
        elif self.ablation:
            parts.append("--ablation")
        if self.baseline != BASELINE:
            parts += ["--baseline", self.baseline]
        if self.candidate != CANDIDATE:
            parts += ["--candidate", self.candidate]
        if not figures:
            parts.append("--no-figures")
        if not gif:
            parts.append("--no-gif")
        opts = figure_style.current()  # the figure options the output is written with
        if opts.formats != figure_style.FigureOptions().formats:
            parts += ["--format", ",".join(opts.formats)]
        if opts.dpi != figure_style.DEFAULT_DPI:
            parts += ["--dpi", str(opts.dpi)]
        if not opts.titles:
            parts.append("--no-titles")
        return shlex.join(parts)

    # ---- files ----

    def output_steps(self, *, figures: bool = True, gif: bool = True, report: bool = True) -> list[str]:
        """Labels of the steps of :meth:`write`, in order (for progress bars)."""
        from freefloat.compare import output as compare_output

        return compare_output.steps(self, figures=figures, gif=gif, report=report)

    def write(self, out_dir: str | Path, figures: bool = True, gif: bool = True, report: bool = True, *,
              variant_figures: bool = False, progress: Callable[[str], None] | None = None,
              force: bool = False, workers: int = 1) -> list[Path]:
        """Writes metrics.md/.csv/.json, each variant's trajectory.csv and summary.json in
        ``out_dir/<variant>/`` (and its capture figures with ``variant_figures``), the comparison
        figures, the animation and ``report.html``; returns the paths written. Everything is
        written into a temporary folder and moved into place when complete (an interrupted
        compare leaves no complete-looking output); a previous compare output in ``out_dir`` is
        replaced whole, any other non-empty folder needs ``force=True`` (docs/errors.md).
        ``workers > 1`` writes the figures, the animation and the variants' files in that many
        forked processes at once (the same files as in series)."""
        from freefloat import _outputs
        from freefloat.compare import output as compare_output

        final = Path(out_dir)
        with _outputs.staged_dir(final, "compare", force) as tmp:
            written = compare_output.write_all(self, tmp, figures=figures, gif=gif, report=report,
                                               variant_figures=variant_figures, progress=progress, final_dir=final,
                                               workers=workers)
        return [final / p.relative_to(tmp) for p in written]

    def __repr__(self) -> str:
        runs = ", ".join(f"{n}: {r.status}" for n, r in self.runs.items())
        return f"Comparison({self.scenario.name!r}, seed={self.seed}, {runs})"


def _csv_num(x: float) -> str:
    return repr(float(x)) if math.isfinite(x) else ""


def _json_num(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None
