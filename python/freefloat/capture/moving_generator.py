"""Seeded generator of moving-target capture problems (issue 14), the counterpart of
:mod:`freefloat.capture.generator` for ``freefloat bench capture --moving``.

Problem ``i`` of seed ``s`` depends only on ``(s, i)`` (``numpy.random.default_rng([s, i, 14])``).
Each is an ordinary capture scenario file with a ``[target]`` (docs/scenario-format.md):

- the robot (default the paper's 3-joint arm) with its base at rest at the origin and joint
  angles drawn inside the limits until every body keeps ``d_safe + START_SLACK_M`` from the
  target at t = 0;
- a target: a box body (0.24–0.40 × 0.20–0.34 m), with probability ``PANEL_PROBABILITY`` a boom
  and a solar panel on the face opposite the handle; the handle (grasp point) 0.12–0.16 m in
  front of the body's −x face, grasp direction +x (body frame);
- spin uniform in ``±[0, max_spin]`` (default 5°/s), with probability ``DRIFT_PROBABILITY`` a
  drift of up to ``MAX_DRIFT_M_S``;
- the time ``T_face`` (uniform in ``FACE_WINDOW_S``) at which the handle faces the shoulder from
  55–85 % of the reach; the initial pose is the target's pose at ``T_face`` moved back by its
  motion. The problem is kept only when the grasp point at ``T_face`` passes the core's
  ``goal_reachability`` with the target frozen there (a clear configuration at the predicted
  attitude on the start's elbow branch, the planner's own clearance rule): reachable at least
  once in the window, not necessarily easy.

Every option is left at its default (window 0–120 s, 0.5 s steps, approach ±0.5 rad).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from freefloat import _core
from freefloat._toml import validate
from freefloat.capture.generator import (
    D_SAFE_M,
    DEFAULT_ROBOT,
    DELTA_M,
    MARGIN_M,
    MAX_DRAWS,
    MAX_PROBLEMS,
    START_SLACK_M,
    GeneratedProblem,
    _ee_start,
    _robot_geometry,
    to_toml,
)
from freefloat.capture.planner import CaptureScenario
from freefloat.capture.scenario import CaptureScenarioFile
from freefloat.errors import InvalidParameterError
from freefloat.robot import Robot

PANEL_PROBABILITY = 0.6
DRIFT_PROBABILITY = 0.3
#: Largest drift speed of the target's centre (m/s).
MAX_DRIFT_M_S = 0.003
#: When the handle faces the arm (s): late enough for a path at the default 0.1 m/s.
FACE_WINDOW_S = (25.0, 60.0)
#: Default largest spin (rad/s): 5°/s.
MAX_SPIN_RAD_S = math.radians(5.0)


def _rect(x0: float, y0: float, x1: float, y1: float) -> dict[str, Any]:
    return {"kind": "rect", "min": [round(x0, 4), round(y0, 4)], "max": [round(x1, 4), round(y1, 4)]}


def _document(name: str, robot_ref: str, q: list[float], target: dict[str, Any]) -> dict[str, Any]:
    return {"name": name, "description": "", "robot": robot_ref,
            "start": {"base_xy_m": [0.0, 0.0], "base_theta_rad": 0.0, "joints_rad": [round(x, 6) for x in q]},
            "target": target}


def _scenario(doc: dict[str, Any], base_dir: Path, source: str) -> CaptureScenario:
    return CaptureScenario(validate(CaptureScenarioFile, doc, source), source, base_dir)


def _frozen(doc: dict[str, Any], t: float) -> dict[str, Any]:
    """The document with the target frozen where it is at ``t`` (spin 0, velocity 0)."""
    tg = dict(doc["target"])
    v, w = tg.get("velocity_m_s", [0.0, 0.0]), tg.get("spin_rad_s", 0.0)
    tg["center_m"] = [tg["center_m"][0] + v[0] * t, tg["center_m"][1] + v[1] * t]
    tg["angle_rad"] = tg.get("angle_rad", 0.0) + w * t
    tg["spin_rad_s"], tg["velocity_m_s"] = 0.0, [0.0, 0.0]
    return {**doc, "target": tg}


def _one(rng: np.random.Generator, robot: Robot, robot_path: Path, max_spin: float) -> tuple[dict[str, Any], dict[str, Any], float]:
    shoulder_x, reach, _half, limits = _robot_geometry(robot)
    shoulder = np.array([shoulder_x, 0.0])
    threshold = D_SAFE_M + MARGIN_M + DELTA_M
    for _ in range(MAX_DRAWS):
        q = [float(rng.uniform(lo + 0.05, hi - 0.05)) for lo, hi in limits]
        hx, hy = float(rng.uniform(0.12, 0.20)), float(rng.uniform(0.10, 0.17))
        standoff = float(rng.uniform(0.12, 0.16))
        obstacles = [_rect(-hx, -hy, hx, hy)]
        if rng.uniform() < PANEL_PROBABILITY:
            boom = float(rng.uniform(0.15, 0.3))
            half_panel = float(rng.uniform(0.15, 0.3))
            obstacles += [_rect(hx, -0.03, hx + boom, 0.03), _rect(hx + boom, -half_panel, hx + boom + 0.05, half_panel)]
        spin = float(rng.uniform(-max_spin, max_spin))
        drift = [0.0, 0.0]
        if rng.uniform() < DRIFT_PROBABILITY:
            a, s = rng.uniform(0, 2 * math.pi), rng.uniform(0, MAX_DRIFT_M_S)
            drift = [round(s * math.cos(a), 5), round(s * math.sin(a), 5)]
        t_face = float(rng.uniform(*FACE_WINDOW_S))
        # At t_face the handle is on the line from the shoulder at 55–85 % of the reach, the
        # body's +x axis pointing away from the shoulder.
        psi = float(rng.uniform(-0.5 * math.pi, 0.5 * math.pi))
        u = np.array([math.cos(psi), math.sin(psi)])
        grasp = shoulder + rng.uniform(0.55, 0.85) * reach * u
        center_face = grasp + (hx + standoff) * u
        center0 = center_face - np.asarray(drift) * t_face
        target = {"center_m": [round(float(center0[0]), 4), round(float(center0[1]), 4)],
                  "angle_rad": round(psi - spin * t_face, 6), "spin_rad_s": round(spin, 6), "velocity_m_s": drift,
                  "grasp_point_m": [round(-(hx + standoff), 4), 0.0], "grasp_direction_rad": 0.0, "obstacles": obstacles}
        if np.linalg.norm(grasp - _ee_start(robot, q)) < 0.3:
            continue
        doc = _document("draw", str(robot_path), q, target)
        try:
            at0 = _scenario(_frozen(doc, 0.0), robot_path.parent, "<generated>")
        except Exception:  # noqa: BLE001 - a draw the core rejects (e.g. the start in an obstacle) is redrawn
            continue
        clear = float(np.min(_core.check_trajectory(at0.spec_json(), np.asarray([at0.q0]))["min_clearance"]))
        if clear < D_SAFE_M + START_SLACK_M:
            continue
        face = _scenario(_frozen(doc, t_face), robot_path.parent, "<generated>")
        g = face.grasp_point
        reach_info = dict(_core.goal_reachability(face.spec_json(), (float(g[0]), float(g[1])), threshold))
        if reach_info["in_annulus"] and reach_info["at_predicted_start_branch"] >= 1:
            return doc, reach_info, t_face
    raise RuntimeError(f"no moving-target problem found in {MAX_DRAWS} draws (robot {robot.name})")  # pragma: no cover


def generate_moving_capture_problems(n: int, seed: int = 0, robot: str | Path = DEFAULT_ROBOT, out_dir: str | Path | None = None, *,
                                     max_spin_rad_s: float = MAX_SPIN_RAD_S) -> list[GeneratedProblem]:
    """``n`` moving-target capture problems (module documentation), problem ``i`` drawn from
    ``numpy.random.default_rng([seed, i, 14])``; with ``out_dir`` each is written as
    ``out_dir/<name>.toml``."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= int(n) <= MAX_PROBLEMS:
        raise InvalidParameterError(f"invalid value for `n`: {n!r}; allowed: an integer from 1 to {MAX_PROBLEMS}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) < 2**63:
        raise InvalidParameterError(f"invalid value for `seed`: {seed!r}; allowed: an integer from 0 to 2^63 - 1")
    if not (isinstance(max_spin_rad_s, (int, float)) and math.isfinite(max_spin_rad_s) and 0 <= max_spin_rad_s <= 10.0):
        raise InvalidParameterError(f"invalid value for `max_spin_rad_s`: {max_spin_rad_s!r}; allowed: a spin in [0, 10] rad/s")
    robot_path = Path(robot).resolve()
    if not robot_path.is_file():
        raise InvalidParameterError(f"invalid value for `robot`: {str(robot)!r}; allowed: the path of a planar robot file (no file there)")
    rob = Robot.from_file(robot_path)
    out = Path(out_dir) if out_dir is not None else None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    problems = []
    for i in range(int(n)):
        rng = np.random.default_rng([int(seed), i, 14])
        doc, reach, t_face = _one(rng, rob, robot_path, float(max_spin_rad_s))
        name = f"gen-moving-{rob.name}-s{int(seed)}-{i:04d}"
        doc["name"] = name
        doc["robot"] = os.path.relpath(robot_path, out.resolve()) if out is not None else str(robot_path)
        tg = doc["target"]
        doc["description"] = (f"generated moving target (seed {int(seed)}, problem {i}): spin {math.degrees(tg['spin_rad_s']):.2f} deg/s, "
                              f"drift {tg['velocity_m_s']} m/s, {len(tg['obstacles'])} target obstacles; the handle faces the arm "
                              f"at t = {t_face:.1f} s")
        path = None
        if out is not None:
            path = out / f"{name}.toml"
            text = to_toml({k: v for k, v in doc.items() if k != "target"})
            text += "\n[target]\n" + "\n".join(f"{k} = {_value(v)}" for k, v in tg.items() if k != "obstacles") + "\n"
            for o in tg["obstacles"]:
                text += "\n[[target.obstacles]]\n" + "\n".join(f"{k} = {_value(v)}" for k, v in o.items()) + "\n"
            path.write_text(f"# {doc['description']}\n# Reproduce: freefloat plan {path.name}\n" + text, encoding="utf-8")
        base_dir = out if out is not None else robot_path.parent
        sc = _scenario(doc, base_dir, str(path or name))
        problems.append(GeneratedProblem(name=name, document=doc, path=path, reach=reach, scenario=sc))
    return problems


def _value(v: Any) -> str:
    from freefloat.capture.generator import _toml_value

    return _toml_value(v)
