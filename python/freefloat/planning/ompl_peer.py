"""OMPL as a peer in the planner benchmark (`freefloat bench planners --peers ompl`).

The peer is a small C++ program, ``benches/ompl_peer/``, built against Debian's ``libompl-dev``
by ``make ompl-peer``. Each run is one process: it reads the world from a text file written by
:func:`world_text`, plans with one OMPL planner under an exact segment validity checker, times
``solve()`` alone and prints one JSON object (:func:`parse_output` reads and checks it):
``planner``, ``seed``, ``status`` (freefloat's names, or ``crash``), ``time`` (s),
``iterations``, ``graph_states``, ``graph_motions``, ``solution_length`` (m or null),
``state_validity_checks``, ``motion_validity_checks``, ``ompl_version``, ``path`` ([[x, y], ...]
m) and ``best_cost_trace`` ([[time s, iteration, length m], ...], one entry per improvement).
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any

import numpy as np

from freefloat.errors import PeerError
from freefloat.planning.scenario import Circle, Polygon, Rect, RotatedRect, Scenario

#: OMPL planners the peer runs, in benchmark order (OMPL's class names).
PLANNERS: tuple[str, ...] = ("RRT", "RRTConnect", "LazyRRT", "RRTstar", "InformedRRTstar", "BITstar")

#: The benchmark labels of the peer's planners.
LABEL_PREFIX = "ompl_"

#: OMPL's anytime planners (keep improving until the limit, like freefloat's RRT*).
ANYTIME = ("RRTstar", "InformedRRTstar", "BITstar")

#: Where ``make ompl-peer`` puts the program, relative to the repository root.
DEFAULT_BINARY = Path("benches/ompl_peer/build/ompl_peer")

#: freefloat's default step (m) for every planner (docs/decisions.md, "Default step 2 m"); the
#: peer sets it as the range of OMPL's RRT-family planners so steps are equal.
DEFAULT_STEP_M = 2.0

#: A peer run may overrun its limit by OMPL's last iteration plus process start-up; beyond
#: this many seconds over the limit it is stopped and reported as failed.
TIMEOUT_MARGIN_S = 30.0

_STATUSES = ("exact", "approximate", "timeout", "invalid_start", "invalid_goal", "crash")


def labels() -> list[str]:
    """The benchmark labels of every peer planner (``ompl_RRT``, ...)."""
    return [LABEL_PREFIX + p for p in PLANNERS]


def find_binary(path: str | Path | None = None) -> Path:
    """The peer program: ``path``, else ``$FREEFLOAT_OMPL_PEER``, else :data:`DEFAULT_BINARY`.
    A missing one raises :class:`PeerError` saying how to build it."""
    candidate = Path(path) if path is not None else Path(os.environ.get("FREEFLOAT_OMPL_PEER", DEFAULT_BINARY))
    if candidate.is_file() and os.access(candidate, os.X_OK):
        return candidate
    raise PeerError(
        f"the OMPL peer program is missing: no executable at `{candidate}`. Build it with `make ompl-peer` "
        "(installs Debian's libompl-dev through apt-get and compiles benches/ompl_peer/), or give its "
        "path with --ompl-peer PATH or the FREEFLOAT_OMPL_PEER variable"
    )


def _f(x: float) -> str:
    return repr(float(x))  # shortest text that reads back to the same double


def world_text(scenario: Scenario) -> str:
    """The scenario's world in the peer's line format (benches/ompl_peer/world.hpp)."""
    b, p = scenario.bounds, scenario.problem
    lines = [
        f"bounds {_f(b.min[0])} {_f(b.min[1])} {_f(b.max[0])} {_f(b.max[1])}",
        f"start {_f(p.start[0])} {_f(p.start[1])}",
        f"goal {_f(p.goal[0])} {_f(p.goal[1])} {_f(p.goal_tolerance)}",
    ]
    for o in scenario.obstacles:
        if isinstance(o, Circle):
            lines.append(f"circle {_f(o.center[0])} {_f(o.center[1])} {_f(o.radius)}")
        elif isinstance(o, Rect):
            lines.append(f"rect {_f(o.min[0])} {_f(o.min[1])} {_f(o.max[0])} {_f(o.max[1])}")
        elif isinstance(o, RotatedRect):
            c, h = o.center, o.half_extents
            lines.append(f"rotated_rect {_f(c[0])} {_f(c[1])} {_f(h[0])} {_f(h[1])} {_f(o.angle_rad)}")
        elif isinstance(o, Polygon):
            coords = " ".join(f"{_f(x)} {_f(y)}" for x, y in o.vertices)
            lines.append(f"polygon {len(o.vertices)} {coords}")
        else:  # a new obstacle kind must be taught to the peer first
            raise PeerError(f"the OMPL peer cannot read obstacles of kind `{o.kind}`")
    return "\n".join(lines) + "\n"


def step_of(scenario: Scenario) -> float:
    """The step (m) the scenario gives freefloat's RRT (its ``planner.options.rrt.step``), else
    the default: the range the peer gives OMPL's planners."""
    step = scenario.planner.options.get("rrt", {}).get("step", DEFAULT_STEP_M)
    return float(step)


def parse_output(text: str, planner: str, seed: int) -> dict[str, Any]:
    """Reads the JSON object one peer run prints; checks every field it relies on, so a peer of
    another version fails here with the field's name rather than later."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise PeerError(f"OMPL peer {planner} seed {seed}: output is not JSON ({err}): {text[:200]!r}") from None
    if not isinstance(data, dict):
        raise PeerError(f"OMPL peer {planner} seed {seed}: output is not a JSON object: {text[:200]!r}")

    def need(key: str, kind: type | tuple[type, ...], allow_none: bool = False) -> Any:
        value = data.get(key)
        if value is None and allow_none and key in data:
            return None
        if isinstance(value, bool) or not isinstance(value, kind):
            raise PeerError(f"OMPL peer {planner} seed {seed}: field `{key}` is {value!r}; expected {kind}")
        return value

    if need("planner", str) != planner or need("seed", int) != seed:
        raise PeerError(f"OMPL peer answered for {data.get('planner')} seed {data.get('seed')}, asked {planner} seed {seed}")
    status = need("status", str)
    if status not in _STATUSES:
        raise PeerError(f"OMPL peer {planner} seed {seed}: unknown status `{status}`; known: {', '.join(_STATUSES)}")
    out = {
        "status": status,
        "time": float(need("time", (int, float))),
        "iterations": need("iterations", int),
        "graph_states": need("graph_states", int),
        "graph_motions": need("graph_motions", int),
        "solution_length": need("solution_length", (int, float), allow_none=True),
        "state_validity_checks": need("state_validity_checks", int),
        "motion_validity_checks": need("motion_validity_checks", int),
        "ompl_version": need("ompl_version", str),
    }
    path = np.asarray(need("path", list), dtype=float).reshape(-1, 2)
    trace = np.asarray(need("best_cost_trace", list), dtype=float).reshape(-1, 3)
    if not (np.all(np.isfinite(path)) and np.all(np.isfinite(trace))):
        raise PeerError(f"OMPL peer {planner} seed {seed}: non-finite numbers in `path` or `best_cost_trace`")
    if status in ("exact", "approximate") and len(path) == 0:
        raise PeerError(f"OMPL peer {planner} seed {seed}: status {status} without a path")
    out["path"] = path
    out["best_cost_trace"] = trace
    return out


def run(binary: Path, world_file: Path, planner: str, seed: int, time_limit_s: float | None, max_iterations: int | None, step_m: float) -> dict[str, Any]:
    """One peer run; returns :func:`parse_output`'s dict. A crash or a hang raises PeerError."""
    if planner not in PLANNERS:
        raise PeerError(f"unknown OMPL planner `{planner}`; known: {', '.join(PLANNERS)}")
    cmd = [str(binary), str(world_file), planner, str(seed), "--range", repr(float(step_m))]
    if time_limit_s is not None:
        cmd += ["--time-limit", repr(float(time_limit_s))]
    if max_iterations is not None:
        cmd += ["--max-iterations", str(int(max_iterations))]
    # An iteration-limited run has no time limit of its own; the watchdog still bounds it.
    watchdog = (time_limit_s or 0.0) + TIMEOUT_MARGIN_S * (1 if time_limit_s is not None else 10)
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=watchdog, check=False)
    except subprocess.TimeoutExpired:
        raise PeerError(f"OMPL peer {planner} seed {seed} did not finish within {watchdog:.0f} s: {' '.join(cmd)}") from None
    if done.returncode != 0:
        tail = done.stderr.strip().splitlines()[-3:]
        raise PeerError(f"OMPL peer {planner} seed {seed} failed (exit status {done.returncode}): {' | '.join(tail)}")
    return parse_output(done.stdout.strip(), planner, seed)


def row_stats(result: dict[str, Any]) -> dict[str, Any]:
    """The benchmark statistics of a peer run, under freefloat's names (docs/plan-json.md)."""
    trace = result["best_cost_trace"]
    first = trace[0] if len(trace) else None
    exact = result["status"] == "exact"
    return {
        "time": result["time"],
        "time_first_solution": float(first[0]) if first is not None else None,
        "first_solution_length": float(first[2]) if first is not None else None,
        "iterations": result["iterations"],
        "iterations_first_solution": int(first[1]) if first is not None else None,
        "graph_states": result["graph_states"],
        "graph_motions": result["graph_motions"],
        "path_states": len(result["path"]),
        "solution_length": result["solution_length"] if exact or result["status"] == "approximate" else None,
        "state_validity_checks": result["state_validity_checks"],
        "motion_validity_checks": result["motion_validity_checks"],
    }
