"""The verdict of ``freefloat compare`` in words: one paragraph over every optimizing variant
against the baseline (what the report's first screen says), and the paper's claims about the
multi-layer optimization (§5.1, Figs. 19–22), each reproduced or not on this run.

Changes within the comparison's noise band count as unchanged (docs/decisions.md).
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from freefloat.compare.run import Comparison
    from freefloat.compare.metrics import Change

#: Metrics quoted in the verdict paragraph: (metric key, words).
HEADLINE = (
    ("executed_objective", "executed objective J"),
    ("tau_sq_integral_n2m2s", "∫‖τ‖² dt"),
    ("peak_base_omega_rad_s", "peak base |ω0|"),
)


def _pct(c: Change) -> str:
    return f"{c.change_pct:+.1f} %" if math.isfinite(c.change_pct) else f"{c.baseline:.3g} → {c.candidate:.3g}"


def variant_sentence(c: Comparison, name: str) -> str:
    """``multi-layer (greedy): 20 of 31 metrics improved, 4 unchanged, 7 worse; J −12.0 %, ...``."""
    run = c.runs[name]
    if not run.solved:
        return f"{run.variant.label}: no plan to judge (status {run.status})."
    ch = c.changes(name)
    judged = [x for x in ch.values() if x.improved is not None]
    better = sum(1 for x in judged if x.improved)
    same = sum(1 for x in judged if x.unchanged)
    worse = sum(1 for x in judged if x.worse)
    quoted = [f"{words} {_pct(ch[key])} ({ch[key].verdict})" for key, words in HEADLINE if key in ch and ch[key].improved is not None]
    return (f"{run.variant.label}: {better} of {len(judged)} metrics improved, {same} unchanged, {worse} worse"
            + (f"; {', '.join(quoted)}" if quoted else "") + ".")


def verdict_paragraph(c: Comparison) -> str:
    """One paragraph: every optimizing variant against the baseline, and which lowers the
    executed objective most."""
    base = c.runs.get(c.baseline)
    if base is None or not base.solved:
        why = "was not run" if base is None else f"has status {base.status}"
        return f"No verdict: the baseline {c.baseline} {why}."
    # Every optimizing variant, and the candidate even when it does not optimize (resolved rate).
    judged = set(c.optimizing()) | ({c.candidate} if c.candidate in c.runs else set())
    names = [n for n in c.runs if n in judged and n != c.baseline]
    if not names:
        return f"No optimizing variant was run; the table compares the variants with {base.variant.label}."
    parts = [f"Against {base.variant.label} (changes within ±{c.noise_band_pct:g} % count as unchanged):"]
    parts += [variant_sentence(c, n) for n in names]
    solved = [n for n in names if c.runs[n].solved and math.isfinite(c.value(n, "executed_objective"))]
    if len(solved) > 1:
        best = min(solved, key=lambda n: c.value(n, "executed_objective"))
        parts.append(f"{c.runs[best].variant.label} lowers the executed objective most "
                     f"(J = {c.value(best, 'executed_objective'):.4g} against {c.value(c.baseline, 'executed_objective'):.4g}).")
    return " ".join(parts)


@dataclasses.dataclass(frozen=True)
class Claim:
    """One claim of the paper and what this run shows of it."""

    text: str
    figure: str
    keys: tuple[str, ...]
    """The metrics that test it (all must improve for "reproduced")."""


def claims(n_joints: int) -> list[Claim]:
    """The paper's claims about the optimization's effect (§5.1), for an arm of ``n_joints``."""
    j = range(1, n_joints + 1)
    return [
        Claim("lower joint angular velocities (peak |q̇| of every joint)", "Fig. 19", tuple(f"peak_dq{i}_rad_s" for i in j)),
        Claim("lower joint angular accelerations (peak |q̈| of every joint)", "Fig. 20", tuple(f"peak_ddq{i}_rad_s2" for i in j)),
        Claim("lower joint torques (peak |τ| of every joint)", "Fig. 21", tuple(f"peak_tau{i}_nm" for i in j)),
        Claim("lower torque consumption (∫‖τ‖² dt)", "Fig. 21", ("tau_sq_integral_n2m2s",)),
        Claim("smaller base disturbance: angular velocity (peak |ω0|)", "Fig. 22", ("peak_base_omega_rad_s",)),
        Claim("smaller base disturbance: linear velocity (peak ‖v0‖)", "Fig. 22", ("peak_base_speed_m_s",)),
    ]


def claim_outcome(c: Comparison, claim: Claim, name: str) -> tuple[str, str]:
    """(``reproduced`` / ``partly`` / ``not reproduced`` / ``n/a``, the numbers in words) of
    ``claim`` for variant ``name`` against the baseline."""
    ch = c.changes(name)
    got = [(k, ch[k]) for k in claim.keys if k in ch and ch[k].improved is not None]
    if not got:
        return "n/a", "no value to judge"
    better = sum(1 for _, x in got if x.improved)
    detail = ", ".join(_pct(x) for _, x in got)
    if better == len(got):
        return "reproduced", detail
    return ("partly" if better else "not reproduced"), detail
