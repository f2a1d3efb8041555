"""The capture pipeline stage by stage (issue 10): `ff.CaptureProblem` runs each layer on request
and its `finish()` is exactly `plan_capture`; `plan_variants` (what `freefloat compare` runs)
grows one tree per attempt and still gives every variant its own `plan_capture` plan."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import freefloat as ff
from freefloat.capture.stages import plan_variants
from freefloat.compare import VARIANTS

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper_capture.toml"


def _same(a: ff.CaptureResult, b: ff.CaptureResult) -> None:
    assert a.status == b.status
    for key in ("executed_objective", "goal_error_m", "sim_goal_error_m"):
        x, y = a.summary[key], b.summary[key]
        assert x == y or (math.isnan(x) and math.isnan(y)), (key, x, y)
    assert np.array_equal(a.trajectory.q, b.trajectory.q)
    assert [s["objective_after"] for s in a.stages] == [s["objective_after"] for s in b.stages]


@pytest.fixture(scope="module")
def stepped() -> dict:
    """paper_capture run stage by stage, keeping every stage's output, and plan_capture's plan."""
    p = ff.CaptureProblem(PAPER)
    out = {"grow": p.grow(), "track": p.track(), "time": p.time(), "finish": p.finish(), "problem": p}
    out["plan"] = ff.plan_capture(PAPER)
    return out


def test_finish_is_plan_capture(stepped: dict) -> None:
    assert stepped["plan"].status == "exact"
    _same(stepped["finish"], stepped["plan"])


def test_each_stage_shows_its_output(stepped: dict) -> None:
    grown, tracked, timed, plan = stepped["grow"], stepped["track"], stepped["time"], stepped["plan"]
    assert grown.status == "running" and grown.reached == "grow" and grown.attempt == plan.summary["attempts"]
    # The tree's path runs from the start end effector to the grasp point (within its tolerance).
    assert np.array_equal(grown.path, plan.ee_path_kinematic)
    assert np.allclose(grown.path[-1], plan.scenario.file.grasp.point_m, atol=1e-3)
    assert len(grown.orientations) == len(grown.path) and len(grown.tree.nodes) == len(plan.tree.nodes)
    assert grown.trajectory is None and math.isnan(grown.objective)
    # Tracking: the waypoints plan_capture reports (policy none: no later stage changes them).
    assert np.array_equal(tracked.waypoints_q, plan.waypoints.q)
    assert tracked.waypoints_ee_error_m.max() <= 1e-4
    assert np.all(np.diff(tracked.waypoints_s) > 0)
    assert timed.reached == "time" and timed.objective == plan.summary["executed_objective"]
    assert np.array_equal(timed.trajectory["tau"], plan.trajectory.tau)
    assert timed.duration_s == pytest.approx(plan.trajectory.t[-1])


def test_a_stage_runs_once_and_in_order(stepped: dict) -> None:
    p = stepped["problem"]
    with pytest.raises(ff.InvalidParameterError, match="stage"):
        p.track()  # the run has ended
    q = ff.CaptureProblem(PAPER)
    assert q.dynamic_stages == []
    with pytest.raises(ff.InvalidParameterError, match="corner_rounding"):
        q.refine("corner_rounding")  # policy none runs no dynamic stage
    q.track()  # grows the tree first
    with pytest.raises(ff.InvalidParameterError, match="grow"):
        q.grow()  # the attempt's tree exists and it did not stop


def test_refine_follows_the_policy() -> None:
    q = ff.CaptureProblem(PAPER, optimization={"policy": "greedy"})
    assert q.dynamic_stages == ["corner_rounding", "energy_layer", "torque_layer"]
    with pytest.raises(ff.InvalidParameterError, match="corner_rounding"):
        q.refine("torque_layer")  # not the next one
    out = q.refine("corner_rounding")
    assert [s["name"] for s in out.stages] == ["corner_rounding"] and out.stages_left == ["energy_layer", "torque_layer"]
    assert out.stages[0]["objective_before"] > 0


def test_variants_from_one_tree_are_their_own_plans(stepped: dict) -> None:
    names = ["unoptimized", "resolved-rate"]
    planned = plan_variants(PAPER, [VARIANTS[n].overrides for n in names])
    _same(planned[0][0], stepped["plan"])  # unoptimized = policy none, the scenario's seed
    _same(planned[1][0], ff.plan_capture(PAPER, **VARIANTS["resolved-rate"].overrides))
    assert all(wall > 0 for _, wall in planned)
    first, second = (r for r, _ in planned)
    assert first.timings_s["tree"] > 0
    # The second variant took the trees of the attempts the first one made: it grew none of them.
    if second.summary["attempts"] <= first.summary["attempts"]:
        assert second.timings_s["tree"] == 0 and second.timings_s["kinematic"] == 0


def test_a_variant_that_changes_the_tree_is_refused() -> None:
    # The tree is the first variant's; a later one that would grow another tree is refused.
    with pytest.raises(ff.InvalidParameterError, match="variants"):
        plan_variants(PAPER, [{}, {"planner": {"max_iterations": 10}}])
    with pytest.raises(ff.InvalidParameterError, match="variants"):
        plan_variants(PAPER, [{}, {"optimization": {"tree_energy": {"enabled": True}}}])
