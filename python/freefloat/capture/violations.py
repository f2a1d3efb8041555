"""The one violation count of a checked trajectory (a leaf module shared by the planner's
result, the figures and the report)."""

from __future__ import annotations

from typing import Any


def violation_count(collisions: list[dict[str, Any]]) -> int:
    """The one count of violations every report uses (message, ``summary.n_violations``,
    Fig. 23b and, over the rows it checks, :attr:`TrajectoryCheck.n_violations`;
    docs/capture-outputs.md): the number of output
    samples with at least one collision entry (an entry found between two samples carries the
    sample before it)."""
    return len({int(c["sample"]) for c in collisions})
