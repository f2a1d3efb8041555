"""Seeded generator of capture problems (issue 12): problems nobody tuned, to test and benchmark
the capture planner on (``freefloat bench capture``).

Each problem is an ordinary capture scenario file (docs/scenario-format.md), so any failure is
reproduced with ``freefloat plan FILE``. Problem ``i`` of seed ``s`` depends only on ``(s, i)``
(``numpy.random.default_rng([s, i])``): the same seed gives the same files, and a run of 10
problems is the start of a run of 200.

A problem is, for any planar robot file:

- the base at rest at the origin (attitude 0); joint angles drawn uniformly inside the joint
  limits until every body keeps ``d_safe + START_SLACK_M`` from every obstacle and itself;
- 1–6 obstacles: circles, axis-aligned rectangles, rotated rectangles and convex polygons,
  inertial ones in front of the base within the arm's reach and, with probability
  ``BASE_FRAME_PROBABILITY`` each, ones fixed to the base beside it (solar panels); the first
  inertial one, with probability ``DEBRIS_PROBABILITY``, is a debris body just behind the grasp;
- a grasp point that is *reachable*: the core's ``goal_reachability`` finds a grid orientation
  with a configuration inside the limits, every body at least ``d_safe + margin + δ`` (the
  planner's own clearance rule, default 0.07 m) from every obstacle and non-singular, at the base
  attitude that configuration would have (a straight joint motion from the start,
  capture/reachability.rs). Every option of the file is left at its default.

``reachable=False`` makes the grasp point unreachable instead: it is ringed by six discs that
leave the end effector clear but no way in for the last link at any base attitude (the planner
must report ``no_ik``).

All distances in m, angles in rad, inertial frame unless a key says ``base``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from freefloat import _core
from freefloat._toml import validate
from freefloat.capture.planner import CaptureScenario
from freefloat.capture.scenario import CaptureScenarioFile
from freefloat.errors import InvalidParameterError
from freefloat.robot.model import Robot

#: The shipped 3-joint paper robot, the default robot of the generator.
DEFAULT_ROBOT = Path(__file__).resolve().parents[3] / "robots" / "paper_3link.toml"

#: Most problems one call makes (each is a file; the bench plans every one).
MAX_PROBLEMS = 100_000
#: Most obstacles of a problem, and the kinds drawn.
MAX_OBSTACLES = 6
KINDS = ("circle", "rect", "rotated_rect", "polygon")
BASE_FRAME_PROBABILITY = 0.2
DEBRIS_PROBABILITY = 0.5
#: Extra clearance of the start configuration over d_safe (m), so the start is not grazing.
START_SLACK_M = 0.02
#: The grasp is at least this far from the start end effector (m): a real motion.
MIN_TRAVEL_M = 0.3
#: Default clearance options of the core (docs/capture-pipeline.md): d_safe, margin, δ (m).
D_SAFE_M, MARGIN_M, DELTA_M = 0.05, 0.01, 0.01
#: Draws per problem before giving up (each draw is a full candidate problem).
MAX_DRAWS = 500


@dataclasses.dataclass(frozen=True)
class GeneratedProblem:
    """One generated problem: its scenario file content, where it was written, and the
    reachability of its grasp point at generation (``goal_reachability`` of the core)."""

    name: str
    document: dict[str, Any]
    path: Path | None
    reach: dict[str, Any]
    scenario: CaptureScenario = dataclasses.field(repr=False, compare=False)


def _robot_geometry(robot: Robot) -> tuple[float, float, float, list[tuple[float, float]]]:
    """(shoulder x in the base frame, reach from the shoulder, base half side, joint limits)."""
    spec = robot.spec
    if spec.dh is None:
        raise InvalidParameterError(f"invalid value for `robot`: {spec.name!r}; allowed: a planar robot file with `dh` rows")
    mount = spec.dh.mount_xyz_m
    reach = sum(abs(r.a_m) for r in spec.dh.rows)
    half = 0.5
    if spec.base.shape is not None and spec.base.shape.size_m is not None:
        half = 0.5 * max(spec.base.shape.size_m[0], spec.base.shape.size_m[1])
    limits = [tuple(r.position_limits) if r.position_limits is not None else (-math.pi, math.pi) for r in spec.dh.rows]
    return float(mount[0]), float(reach), float(half), limits  # type: ignore[return-value]


def _shape(rng: np.random.Generator, kind: str, center: np.ndarray, size: float) -> dict[str, Any]:
    c = [round(float(center[0]), 4), round(float(center[1]), 4)]
    if kind == "circle":
        return {"kind": "circle", "center": c, "radius": round(size, 4)}
    if kind == "rect":
        hx, hy = size * rng.uniform(0.4, 1.0), size * rng.uniform(0.4, 1.0)
        return {"kind": "rect", "min": [round(c[0] - hx, 4), round(c[1] - hy, 4)], "max": [round(c[0] + hx, 4), round(c[1] + hy, 4)]}
    if kind == "rotated_rect":
        return {"kind": "rotated_rect", "center": c, "half_extents": [round(size * rng.uniform(0.5, 1.0), 4), round(size * rng.uniform(0.2, 0.6), 4)],
                "angle_rad": round(float(rng.uniform(-math.pi, math.pi)), 4)}
    # Convex polygon: 3–6 vertices on a circle, evenly spaced angles jittered by less than half
    # a spacing (so they stay in order and the polygon strictly convex).
    m = int(rng.integers(3, 7))
    start = rng.uniform(0, 2 * math.pi)
    ang = start + 2 * math.pi * (np.arange(m) + rng.uniform(-0.3, 0.3, m)) / m
    return {"kind": "polygon", "vertices": [[round(c[0] + size * math.cos(a), 4), round(c[1] + size * math.sin(a), 4)] for a in ang]}


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"no TOML form for {v!r}")


def to_toml(doc: dict[str, Any]) -> str:
    """The TOML text of a scenario document (scalars, tables of scalars, arrays of tables)."""
    lines = [f"{k} = {_toml_value(v)}" for k, v in doc.items() if not isinstance(v, (dict, list)) or (isinstance(v, list) and not (v and isinstance(v[0], dict)))]
    for k, v in doc.items():
        if isinstance(v, dict):
            lines += ["", f"[{k}]"] + [f"{kk} = {_toml_value(vv)}" for kk, vv in v.items()]
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            for item in v:
                lines += ["", f"[[{k}]]"] + [f"{kk} = {_toml_value(vv)}" for kk, vv in item.items()]
    return "\n".join(lines) + "\n"


class _Draw:
    """One candidate problem being built (robot, start, obstacles), checked by the core."""

    def __init__(self, robot: Robot, robot_path: Path, q: list[float]) -> None:
        self.robot, self.robot_path, self.q = robot, robot_path, q
        self.inertial: list[dict[str, Any]] = []
        self.base: list[dict[str, Any]] = []

    def document(self, name: str, grasp: np.ndarray, robot_ref: str) -> dict[str, Any]:
        doc: dict[str, Any] = {"name": name, "description": "", "robot": robot_ref,
                               "start": {"base_xy_m": [0.0, 0.0], "base_theta_rad": 0.0, "joints_rad": [round(x, 6) for x in self.q]},
                               "grasp": {"point_m": [round(float(grasp[0]), 4), round(float(grasp[1]), 4)]}}
        if self.inertial:
            doc["obstacles"] = list(self.inertial)
        if self.base:
            doc["base_obstacles"] = list(self.base)
        return doc

    def scenario(self, grasp: np.ndarray) -> CaptureScenario:
        doc = self.document("draw", grasp, str(self.robot_path))
        return CaptureScenario(validate(CaptureScenarioFile, doc, "<generated>"), "<generated>", self.robot_path.parent)

    def start_clearance(self, grasp: np.ndarray) -> float:
        sc = self.scenario(grasp)
        raw = _core.check_trajectory(sc.spec_json(), np.asarray([sc.q0]))
        return float(np.min(raw["min_clearance"]))

    def reach(self, grasp: np.ndarray, threshold: float) -> dict[str, Any]:
        sc = self.scenario(grasp)
        return dict(_core.goal_reachability(sc.spec_json(), (float(grasp[0]), float(grasp[1])), threshold))


def _ee_start(robot: Robot, q: list[float]) -> np.ndarray:
    return np.asarray(robot.forward_kinematics(np.array([0.0, 0.0, 0.0, *q])).ee_position[:2], dtype=float)


def _one(rng: np.random.Generator, robot: Robot, robot_path: Path, reachable: bool) -> tuple[_Draw, np.ndarray, dict[str, Any]]:
    shoulder_x, reach, half, limits = _robot_geometry(robot)
    shoulder = np.array([shoulder_x, 0.0])
    threshold = D_SAFE_M + MARGIN_M + DELTA_M
    for _ in range(MAX_DRAWS):
        q = [float(rng.uniform(lo + 0.05, hi - 0.05)) for lo, hi in limits]
        draw = _Draw(robot, robot_path, q)
        ee0 = _ee_start(robot, q)
        # The grasp: in front of the base, 45–92 % of the reach from the shoulder.
        ang = rng.uniform(-0.6 * math.pi, 0.6 * math.pi)
        grasp = shoulder + rng.uniform(0.45, 0.92) * reach * np.array([math.cos(ang), math.sin(ang)])
        if np.linalg.norm(grasp - ee0) < MIN_TRAVEL_M or abs(grasp[1]) < half + 0.1 and grasp[0] < shoulder_x + 0.15:
            continue
        if draw.start_clearance(grasp) < D_SAFE_M + START_SLACK_M:
            continue
        if not reachable:
            # A ring of six discs 0.1 m around the grasp: the end effector keeps 0.055 m, no
            # link of radius ≥ 0.03 m fits between two of them (gap 0.01 m).
            for k in range(6):
                a = math.pi / 6 + k * math.pi / 3
                draw.inertial.append({"kind": "circle", "center": [round(float(grasp[0] + 0.1 * math.cos(a)), 4), round(float(grasp[1] + 0.1 * math.sin(a)), 4)], "radius": 0.045})
            if draw.start_clearance(grasp) < D_SAFE_M + START_SLACK_M:
                continue
            reach_info = draw.reach(grasp, D_SAFE_M)
            if reach_info["at_any"] == 0 and reach_info["ee_clearance_m"] >= D_SAFE_M and reach_info["in_annulus"]:
                return draw, grasp, reach_info
            continue
        n_obst = int(rng.integers(1, MAX_OBSTACLES + 1))
        tries = 0
        while len(draw.inertial) + len(draw.base) < n_obst and tries < 40:
            tries += 1
            kind = KINDS[int(rng.integers(len(KINDS)))]
            size = float(rng.uniform(0.04, 0.14))
            if not draw.inertial and rng.uniform() < DEBRIS_PROBABILITY:
                # The debris body: behind the grasp as seen from the shoulder, 0.08–0.15 m
                # between the grasp and its nearest point (a disc of its outer radius).
                u = (grasp - shoulder) / np.linalg.norm(grasp - shoulder)
                u = np.array([u[0] * math.cos(d) - u[1] * math.sin(d), u[0] * math.sin(d) + u[1] * math.cos(d)]) if (d := rng.uniform(-0.6, 0.6)) else u
                size = float(rng.uniform(0.08, 0.18))
                obst, frame = _shape(rng, kind, grasp + u * (size * 1.5 + rng.uniform(0.08, 0.15)), size), "inertial"
            elif rng.uniform() < BASE_FRAME_PROBABILITY:
                side = 1.0 if rng.uniform() < 0.5 else -1.0
                center = np.array([rng.uniform(-half, half), side * (half + rng.uniform(0.1, 0.3))])
                obst, frame = _shape(rng, kind, center, size), "base"
            else:
                a = rng.uniform(-0.7 * math.pi, 0.7 * math.pi)
                center = shoulder + rng.uniform(0.3, 1.05) * reach * np.array([math.cos(a), math.sin(a)])
                obst, frame = _shape(rng, kind, center, size), "inertial"
            (draw.inertial if frame == "inertial" else draw.base).append(obst)
            ok = draw.start_clearance(grasp) >= D_SAFE_M + START_SLACK_M
            if ok:
                ok = draw.reach(grasp, threshold)["ee_clearance_m"] >= D_SAFE_M + 0.02
            if not ok:
                (draw.inertial if frame == "inertial" else draw.base).pop()
        if not draw.inertial and not draw.base:
            continue
        reach_info = draw.reach(grasp, threshold)
        if reach_info["in_annulus"] and reach_info["at_predicted"] >= 1:
            return draw, grasp, reach_info
    raise RuntimeError(f"no problem found in {MAX_DRAWS} draws (robot {robot.name})")  # pragma: no cover - a generator bug


def generate_capture_problems(n: int, seed: int = 0, robot: str | Path = DEFAULT_ROBOT, out_dir: str | Path | None = None, *,
                              reachable: bool = True, first: int = 0) -> list[GeneratedProblem]:
    """``n`` capture problems for the planar robot file ``robot`` (default the paper's 3-joint
    arm), problems ``first`` to ``first + n - 1``, problem ``i`` drawn from
    ``numpy.random.default_rng([seed, i])`` (so ``first=85, n=1`` is problem 85 of a run of 200).
    With ``out_dir`` each is written as ``out_dir/<name>.toml`` (the robot referred to by a
    relative path). See the module documentation for what is drawn and what "reachable" means."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= int(n) <= MAX_PROBLEMS:
        raise InvalidParameterError(f"invalid value for `n`: {n!r}; allowed: an integer from 1 to {MAX_PROBLEMS}")
    if isinstance(first, bool) or not isinstance(first, (int, np.integer)) or not 0 <= int(first) <= MAX_PROBLEMS:
        raise InvalidParameterError(f"invalid value for `first`: {first!r}; allowed: an integer from 0 to {MAX_PROBLEMS}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) < 2**63:
        raise InvalidParameterError(f"invalid value for `seed`: {seed!r}; allowed: an integer from 0 to 2^63 - 1")
    robot_path = Path(robot).resolve()
    if not robot_path.is_file():
        raise InvalidParameterError(f"invalid value for `robot`: {str(robot)!r}; allowed: the path of a planar robot file (no file there)")
    rob = Robot.from_file(robot_path)
    if rob.kind != "planar":
        raise InvalidParameterError(f"invalid value for `robot`: {str(robot)!r} is a {rob.kind} robot; allowed: a planar robot file")
    out = Path(out_dir) if out_dir is not None else None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    problems = []
    tag = "gen" if reachable else "gen-unreachable"
    for i in range(int(first), int(first) + int(n)):
        rng = np.random.default_rng([int(seed), i])
        draw, grasp, reach = _one(rng, rob, robot_path, reachable)
        name = f"{tag}-{rob.name}-s{int(seed)}-{i:04d}"
        robot_ref = os.path.relpath(robot_path, out.resolve()) if out is not None else str(robot_path)
        doc = draw.document(name, grasp, robot_ref)
        kinds = [o["kind"] for o in draw.inertial] + [f"{o['kind']} (base)" for o in draw.base]
        doc["description"] = (f"generated (seed {int(seed)}, problem {i}): {len(kinds)} obstacles ({', '.join(kinds)}); grasp clear in "
                              f"{reach['at_predicted']}/{reach['orientation_samples']} orientations at the predicted attitude, "
                              f"{reach['at_any']} at some attitude")
        path = None
        if out is not None:
            path = out / f"{name}.toml"
            path.write_text(f"# {doc['description']}\n# Reproduce: freefloat plan {path.name}\n" + to_toml(doc), encoding="utf-8")
        base_dir = out if out is not None else robot_path.parent
        sc = CaptureScenario(validate(CaptureScenarioFile, doc, str(path or name)), str(path or name), base_dir)
        problems.append(GeneratedProblem(name=name, document=doc, path=path, reach=reach, scenario=sc))
    return problems
