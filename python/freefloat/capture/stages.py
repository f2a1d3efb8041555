"""Capture planning stage by stage (issue 10, docs/capture-pipeline.md "Stage by stage"): a
:class:`CaptureProblem` is built once from a scenario and runs the pipeline's stages one call at
a time, so a notebook can stop after any layer and look at its output.

>>> import freefloat as ff
>>> p = ff.CaptureProblem("scenarios/paper_capture.toml")  # doctest: +SKIP
>>> tree = p.grow()              # tree, simplified path, vertex orientations  # doctest: +SKIP
>>> joints = p.track()           # joint waypoints with the base pose  # doctest: +SKIP
>>> timed = p.time()             # timed trajectory and its executed objective  # doctest: +SKIP
>>> result = p.finish()          # = ff.plan_capture("scenarios/paper_capture.toml")  # doctest: +SKIP

:func:`plan_variants` plans several option sets of one scenario from one tree per attempt
(what ``freefloat compare`` runs): each plan equals its own :func:`freefloat.plan_capture`.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from freefloat import _core, _repr
from freefloat.capture.planner import (CaptureResult, CaptureScenario, CaptureTree, _arr, _result, _rows, file_names,
                                       load_capture_scenario)
from freefloat.errors import InvalidInputError

Array = np.ndarray


@dataclasses.dataclass(frozen=True)
class StageOutput:
    """The current attempt after a stage: what every stage so far produced (arrays of stages that
    did not run are empty). ``status`` is ``running`` while the attempt goes on, else the status
    it stopped with (``retry``: another attempt may do better; :meth:`CaptureProblem.grow` starts
    it, :meth:`CaptureProblem.finish` runs the retry policy)."""

    __repr__ = _repr.compact

    attempt: int
    """1-based attempt number."""
    reached: str
    """The last stage that ran: ``grow``, ``track``, ``time``, ``refine``."""
    status: str
    message: str
    retry: bool
    tree: CaptureTree
    path: Array
    """(m, 2) the tree's simplified end-effector path, inertial, m."""
    orientations: Array
    """(m,) end-effector orientation at each path vertex, rad."""
    tracked_path: Array
    """(m', 2) the path tracked (corners rounded when asked; the best dynamic stage's after ``refine``)."""
    waypoints_s: Array
    """(k,) arc length of each tracking waypoint, m."""
    waypoints_q: Array
    """(k, nq) joint waypoints with the base pose the motion produces."""
    waypoints_ee_error_m: Array
    """(k,) end-effector distance from each waypoint, m."""
    trajectory: dict[str, Array] | None
    """After ``time``: the sampled trajectory (``t``, ``q``, ``v``, ``a``, ``tau``, ``ee``)."""
    objective: float
    """After ``time``: executed objective ∫ (w_E T + w_τ ‖τ‖²) dt of the current best plan."""
    duration_s: float
    stages: list[dict[str, Any]]
    """Reports of the dynamic stages run so far (as :attr:`CaptureResult.stages`)."""
    stages_left: list[str]
    """Dynamic stages still to run, in order."""

    @property
    def stopped(self) -> bool:
        return self.status != "running"


def _output(raw: Mapping[str, Any], sc: CaptureScenario) -> StageOutput:
    nq, nv, n = sc.robot.nq, sc.robot.nv, sc.robot.n_joints
    tr = raw.get("tree") or {}
    tj = raw.get("trajectory")
    traj = None if tj is None else {
        "t": _arr(tj.get("t")), "s": _arr(tj.get("s")), "q": _rows(tj.get("q"), nq), "v": _rows(tj.get("v"), nv),
        "a": _rows(tj.get("a"), nv), "tau": _rows(tj.get("tau"), n), "ee": _rows(tj.get("ee"), 2)}
    return StageOutput(
        attempt=int(raw["attempt"]), reached=str(raw["reached"]), status=str(raw["status"]),
        message=file_names(raw.get("message") or ""), retry=bool(raw.get("retry")),
        tree=CaptureTree(nodes=_arr(tr.get("nodes"), (2,)), parents=np.asarray(tr.get("parents", []), dtype=np.int64),
                         iteration=np.asarray(tr.get("iteration", []), dtype=np.int64)),
        path=_arr(raw.get("path"), (2,)), orientations=_arr(raw.get("orientations")),
        tracked_path=_arr(raw.get("tracked_path"), (2,)), waypoints_s=_arr(raw.get("waypoints_s")),
        waypoints_q=_rows(raw.get("waypoints_q"), nq), waypoints_ee_error_m=_arr(raw.get("waypoints_ee_error")),
        trajectory=traj, objective=float(raw.get("objective", float("nan"))),
        duration_s=float(raw.get("duration_s", float("nan"))),
        stages=[dict(r) for r in raw.get("stages") or []], stages_left=[str(s) for s in raw.get("stages_left") or []])


def _spec(scenario_or_path: CaptureScenario | str | Path, seed: int | None, whole_arm_checking: bool | None,
          overrides: Mapping[str, Any]) -> tuple[CaptureScenario, dict[str, Any]]:
    sc = scenario_or_path if isinstance(scenario_or_path, CaptureScenario) else load_capture_scenario(scenario_or_path)
    sc = sc.with_overrides(**overrides)
    return sc, sc.spec(seed=seed, whole_arm_checking=whole_arm_checking)


def _native(sc: CaptureScenario, call: Any, *args: Any) -> Any:
    try:
        return call(*args)
    except InvalidInputError as err:
        # The core names the JSON key path; add the file it came from.
        raise type(err)(f"{sc.source}: {file_names(str(err))}") from None


class CaptureProblem:
    """A capture run built once from a scenario (a file, a :class:`CaptureScenario`) with the
    keywords of :func:`freefloat.plan_capture` (``seed``, ``whole_arm_checking``, section
    overrides). Each stage method runs its stage of the current attempt (and the earlier ones it
    needs) once and returns the :class:`StageOutput`; :meth:`finish` runs what is left, with the
    retry policy, and returns exactly the :class:`CaptureResult` of ``plan_capture``."""

    def __init__(self, scenario_or_path: CaptureScenario | str | Path, *, seed: int | None = None,
                 whole_arm_checking: bool | None = None, **overrides: Any) -> None:
        self.scenario, spec = _spec(scenario_or_path, seed, whole_arm_checking, overrides)
        self.seed = int(spec["planner"]["seed"])
        self.whole_arm_checking = bool(spec["whole_arm_checking"])
        self._native = _native(self.scenario, _core.CaptureProblem, json.dumps(spec))

    @property
    def dynamic_stages(self) -> list[str]:
        """The dynamic stages of the scenario's ``optimization.policy``, in order (for :meth:`refine`)."""
        return list(self._native.dynamic_stages)

    def grow(self) -> StageOutput:
        """Tree growth with the clearance and kinematic layers (the next attempt's, after a stop with a retry)."""
        return _output(_native(self.scenario, self._native.grow), self.scenario)

    def track(self) -> StageOutput:
        """Free-floating tracking of the tree's path."""
        return _output(_native(self.scenario, self._native.track), self.scenario)

    def time(self) -> StageOutput:
        """Time law, sampling, inverse-dynamics torques and the executed objective."""
        return _output(_native(self.scenario, self._native.time), self.scenario)

    def refine(self, stage: str) -> StageOutput:
        """The next dynamic stage (``stage`` must be it: :attr:`dynamic_stages` in order)."""
        return _output(_native(self.scenario, self._native.refine, str(stage)), self.scenario)

    def view(self) -> StageOutput:
        """The current attempt as it is."""
        return _output(self._native.view(), self.scenario)

    def finish(self) -> CaptureResult:
        """Every stage left (dynamic stages, final exact check, simulation) and the retry policy."""
        raw = _native(self.scenario, self._native.finish)
        return _result(dict(raw), self.scenario, self.seed, self.whole_arm_checking)

    def __repr__(self) -> str:
        return f"CaptureProblem({self.scenario.name!r}, seed={self.seed}, {self.view().status})"


def plan_variants(scenario_or_path: CaptureScenario | str | Path, overrides: Sequence[Mapping[str, Any]], *,
                  seed: int | None = None, progress: Any = None, labels: Sequence[str] | None = None,
                  workers: int = 1) -> list[tuple[CaptureResult, float]]:
    """Plans the scenario once per entry of ``overrides`` (keyword overrides of
    :func:`freefloat.plan_capture` that agree on everything the tree reads and differ only in
    ``tracking``, ``optimization`` (the energy hook ``optimization.tree_energy`` excepted),
    ``time_law`` or ``simulation``), growing each attempt's tree once for all of them: the tree
    is the first entry's. Returns each result
    with the wall time of its own call (s; the first variant's includes the trees it grew).
    ``progress(label)`` is called before each plan with ``labels[i]``.

    ``workers > 1``: after the first entry (which grows the trees), the others are planned in
    that many threads at once (the core plans without the GIL; each plan is the same as in
    series, its wall time overlaps the others')."""
    import time
    from concurrent.futures import ThreadPoolExecutor

    base, base_spec = _spec(scenario_or_path, seed, None, dict(overrides[0]) if overrides else {})
    variants = _native(base, _core.CaptureVariants, json.dumps(base_spec))

    def plan(o: Mapping[str, Any]) -> tuple[CaptureResult, float]:
        sc, spec = _spec(base, seed, None, o)
        t0 = time.perf_counter()
        raw = _native(sc, variants.plan, json.dumps(spec))
        return (_result(dict(raw), sc, int(spec["planner"]["seed"]), bool(spec["whole_arm_checking"])),
                time.perf_counter() - t0)

    def label(i: int) -> None:
        if progress is not None:
            progress(labels[i] if labels is not None else f"variant {i + 1}")

    out = []
    with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        for i, o in enumerate(overrides):
            label(i)
            if i == 0 or workers <= 1:
                out.append(plan(o))
                continue
            if i == 1:
                rest = [pool.submit(plan, x) for x in overrides[1:]]
            out.append(rest[i - 1].result())
    return out
