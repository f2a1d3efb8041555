"""Bounded fuzz suite (hypothesis) over every file format and the API: whatever the input, the
result is a value, a planner status or a :class:`freefloat.FreefloatError` with a message, never
another exception, a crash, a non-finite number where a finite one is promised, or a path that
fails the exact check. ``make test`` runs the ``bounded`` profile (a few hundred examples,
derandomized so every run is the same); ``make fuzz`` runs the ``long`` profile (random seeds,
many more examples; counts in docs/reliability.md)."""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

import freefloat as ff
from freefloat.cli import app

settings.register_profile("bounded", max_examples=80, derandomize=True, database=None, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("long", max_examples=int(os.environ.get("FREEFLOAT_FUZZ_EXAMPLES", "3000")), derandomize=False,
                          database=None, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("FREEFLOAT_FUZZ_PROFILE", "bounded"))

ROOT = Path(__file__).parent.parent
SCENARIOS_2D = [ROOT / "scenarios" / n for n in ("paper_2d.toml", "cluttered.toml", "narrow_passage.toml")]
CAPTURES = [ROOT / "scenarios" / n for n in ("paper_capture.toml", "capture_cluttered.toml", "capture_base_fixed.toml")]
ROBOTS = [ROOT / "robots" / n for n in ("paper_3link.toml", "spatial_7dof.toml")]
STATUSES = {"exact", "approximate", "timeout", "invalid_start", "invalid_goal"}

# Values a mutation puts where a value was: wrong types, absurd numbers, non-finite numbers.
TOKENS = ['"14"', '"yes"', '"off"', "true", "false", "0", "-1", "1e300", "-1e300", "1e-300", "nan", "inf", "-inf",
          "[]", "[1.0]", "[1.0, 2.0, 3.0]", "{}", '""', "1.8e19", "0.0", "2", "-0.0", "[nan, 1.0]", '"\\u00ff"']

_VALUE = re.compile(r"(=\s*)([^\n]+)")


@st.composite
def mutated(draw: st.DrawFn, files: list[Path]) -> tuple[Path, bytes]:
    """A shipped file with 1-3 mutations: a value replaced, a line dropped or duplicated, a key
    misspelled, raw bytes inserted."""
    path = draw(st.sampled_from(files))
    lines = path.read_text(encoding="utf-8").split("\n")
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, len(lines) - 1))
        kind = draw(st.sampled_from(["value", "drop", "dup", "key", "bytes"]))
        if kind == "value" and _VALUE.search(lines[i]):
            token = draw(st.sampled_from(TOKENS))
            lines[i] = _VALUE.sub(lambda m: m.group(1) + token, lines[i], count=1)
        elif kind == "drop":
            del lines[i]
            if not lines:
                lines = [""]
        elif kind == "dup":
            lines.insert(i, lines[i])
        elif kind == "key" and "=" in lines[i]:
            lines[i] = "x" + lines[i].lstrip()
        elif kind == "bytes":
            lines[i] = lines[i] + "\udcff"  # surrogate escape -> a raw 0xff byte below
    data = "\n".join(lines).encode("utf-8", errors="surrogateescape")
    return path, data


def _write(tmp: Path, source: Path, data: bytes) -> Path:
    # Relative robot paths of capture scenarios are resolved against the file: keep them valid.
    text = data.replace(b'"../robots/', ("\"" + str(ROOT / "robots") + "/").encode())
    p = tmp / source.name
    p.write_bytes(text)
    return p


def _path_is_valid(world: ff.World, path: np.ndarray) -> bool:
    return all(world.is_segment_valid(a, b) for a, b in zip(path, path[1:]))


@given(mutated(SCENARIOS_2D))
def test_fuzz_2d_scenario_files(tmp_path_factory: pytest.TempPathFactory, case: tuple[Path, bytes]) -> None:
    p = _write(tmp_path_factory.mktemp("s"), *case)
    try:
        sc = ff.load_scenario(p)
    except ff.FreefloatError as err:
        assert str(p) in str(err)
        return
    try:
        res = ff.plan_scenario(sc, max_iterations=300, time_limit_s=5.0)
    except ff.InvalidInputError:
        return
    assert res.status in STATUSES
    if res.status in ("exact", "approximate"):
        assert _path_is_valid(sc.world(), res.path)


@given(mutated(CAPTURES))
def test_fuzz_capture_scenario_files(tmp_path_factory: pytest.TempPathFactory, case: tuple[Path, bytes]) -> None:
    p = _write(tmp_path_factory.mktemp("c"), *case)
    try:
        sc = ff.load_capture_scenario(p)
    except ff.FreefloatError as err:
        assert str(p) in str(err) or "robot" in str(err)
        return
    assert sc.robot.n_joints >= 1


@given(mutated(ROBOTS))
def test_fuzz_robot_files(tmp_path_factory: pytest.TempPathFactory, case: tuple[Path, bytes]) -> None:
    p = _write(tmp_path_factory.mktemp("r"), *case)
    try:
        robot = ff.Robot.from_file(p)
    except ff.FreefloatError as err:
        assert str(p) in str(err)
        return
    q = robot.neutral_configuration()
    try:
        h = robot.mass_matrix(q)
    except ff.InvalidInputError:
        return  # e.g. a mutated joint limit that excludes the neutral configuration
    assert np.all(np.isfinite(h))
    assert np.linalg.eigvalsh(h).min() > 0  # the load bounds keep H positive definite


FLOATS = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.floats(-1e3, 1e3), st.sampled_from([0.0, 1e16, -1e16, 1e8]))
ODD = st.one_of(st.text(max_size=3), st.booleans(), st.none(), st.just(np.float32(1.5)), st.just(np.int64(3)))


@given(robot_index=st.integers(0, 1), q_extra=st.lists(FLOATS, min_size=0, max_size=3), seed=st.integers(0, 2**32 - 1),
       scale=st.sampled_from([1e-3, 1.0, 1e6, 1e12, 1e13]), odd=st.one_of(st.none(), ODD))
def test_fuzz_robot_api(robot_index: int, q_extra: list[float], seed: int, scale: float, odd: object) -> None:
    robot = ff.Robot.from_file(ROBOTS[robot_index])
    rng = np.random.default_rng(seed)
    q = robot.neutral_configuration()
    q[: min(3, robot.nq_base)] += rng.uniform(-1, 1, min(3, robot.nq_base)) * scale
    for i, x in enumerate(q_extra):
        q[robot.nq_base + i % robot.n_joints] = x
    v = rng.uniform(-1, 1, robot.nv) * min(scale, 1e12)
    tau = rng.uniform(-1, 1, robot.n_joints)
    args: list[object] = [q, v, tau]
    if odd is not None:
        args[int(rng.integers(0, 3))] = odd
    for call in (lambda: robot.forward_dynamics(*args), lambda: robot.mass_matrix(args[0]),
                 lambda: robot.kinetic_energy(args[0], args[1]), lambda: robot.generalized_jacobian(args[0])):
        try:
            out = np.asarray(call())
        except ff.FreefloatError as err:
            assert str(err)
            continue
        assert np.all(np.isfinite(out)), out


COORD = st.one_of(st.floats(0, 100), st.sampled_from([22.656, 32.194, 37.565, 39.648, 0.0, 100.0]))


@st.composite
def worlds(draw: st.DrawFn) -> tuple[ff.World, list[object]]:
    shapes: list[object] = []
    for _ in range(draw(st.integers(0, 4))):
        kind = draw(st.sampled_from(["rect", "circle", "rotated_rect", "polygon"]))
        x, y = draw(COORD), draw(COORD)
        w, h = draw(st.floats(0.01, 30)), draw(st.floats(0.01, 30))
        if kind == "rect":
            shapes.append(ff.Rect(min=(x, y), max=(x + w, y + h)))
        elif kind == "circle":
            shapes.append(ff.Circle(center=(x, y), radius=w))
        elif kind == "rotated_rect":
            shapes.append(ff.RotatedRect(center=(x, y), half_extents=(w, h), angle_rad=draw(st.floats(-4, 4))))
        else:
            shapes.append(ff.Polygon(vertices=[(x, y), (x + w, y), (x + w / 2, y + h)]))
    return ff.World(((0, 0), (100, 100)), shapes), shapes


def _boundary_point(shape: object, t: float) -> tuple[float, float]:
    """A point on the boundary of ``shape`` (parameter t in [0, 1))."""
    if isinstance(shape, ff.Rect):
        (x0, y0), (x1, y1) = shape.min, shape.max
        side, u = divmod(4 * t, 1.0)
        return [(x0 + u * (x1 - x0), y0), (x1, y0 + u * (y1 - y0)), (x1 - u * (x1 - x0), y1), (x0, y1 - u * (y1 - y0))][int(side) % 4]
    if isinstance(shape, ff.Circle):
        a = 2 * math.pi * t
        return shape.center[0] + shape.radius * math.cos(a), shape.center[1] + shape.radius * math.sin(a)
    if isinstance(shape, ff.RotatedRect):
        (cx, cy), (hx, hy), ang = shape.center, shape.half_extents, shape.angle_rad
        side, u = divmod(4 * t, 1.0)
        lx, ly = [(-hx + 2 * u * hx, -hy), (hx, -hy + 2 * u * hy), (hx - 2 * u * hx, hy), (-hx, hy - 2 * u * hy)][int(side) % 4]
        c, s = math.cos(ang), math.sin(ang)
        return cx + c * lx - s * ly, cy + s * lx + c * ly
    verts = shape.vertices  # type: ignore[attr-defined]
    side, u = divmod(len(verts) * t, 1.0)
    (ax, ay), (bx, by) = verts[int(side) % len(verts)], verts[(int(side) + 1) % len(verts)]
    return ax + u * (bx - ax), ay + u * (by - ay)


@given(worlds(), st.floats(0, 0.999), st.integers(0, 2**16), st.sampled_from(["rrt", "rrt_connect", "rrt_star", "improved_rrt_star", "lazy_rrt"]))
def test_fuzz_worlds_and_planners(case: tuple[ff.World, list[object]], t: float, seed: int, planner: str) -> None:
    world, shapes = case
    for shape in shapes:
        p = _boundary_point(shape, t)
        if 0 <= p[0] <= 100 and 0 <= p[1] <= 100:
            assert not world.is_point_valid(p), (shape, p)  # closed obstacles: touching collides
    start, goal = (1.0, 1.0), (99.0, 99.0)
    res = ff.plan(world, start, goal, planner=planner, seed=seed, max_iterations=400, time_limit_s=None)
    assert res.status in STATUSES
    if res.status in ("exact", "approximate"):
        assert _path_is_valid(world, res.path)
    if world.is_point_valid(start) and world.is_point_valid(goal):
        sp = ff.shortest_path(world, start, goal)
        if sp is not None:
            assert _path_is_valid(world, sp.path)
            if res.status == "exact":
                # The plan ends within the goal tolerance (0.5 m) of the goal: it cannot be
                # shorter than the exact shortest path to the goal minus that tolerance.
                assert res.length >= sp.length - 0.5 - 1e-9


OUT_PATHS = st.sampled_from(["", "{file}", "{file}/sub", "{dir}", "{dir}/new", "/proc/self/x", "{dir}/a/b/c", "{used}"])


@settings(max_examples=max(20, settings().max_examples // 20))
@given(option=st.sampled_from(["--out", "--json", "--plot"]), target=OUT_PATHS, force=st.booleans())
def test_fuzz_cli_output_paths(tmp_path_factory: pytest.TempPathFactory, option: str, target: str, force: bool) -> None:
    tmp = tmp_path_factory.mktemp("o")
    (tmp / "f").write_text("keep\n")
    (tmp / "d").mkdir()
    (tmp / "u").mkdir()
    (tmp / "u" / "notes.txt").write_text("keep\n")
    path = target.format(file=tmp / "f", dir=tmp / "d", used=tmp / "u")
    args = ["plan", str(SCENARIOS_2D[0]), "--max-iterations", "100", option, path] + (["--force"] if force else [])
    here = sorted(os.listdir("."))
    res = CliRunner().invoke(app, args)
    assert sorted(os.listdir(".")) == here  # nothing written into the current folder
    assert res.exit_code in (0, 1, 2), res.output
    assert "Traceback" not in res.output and (res.exception is None or isinstance(res.exception, SystemExit))
    if not (option in ("--json", "--plot") and target == "{file}"):  # a named file is replaced
        assert (tmp / "f").read_text() == "keep\n"
    if res.exit_code == 2:
        assert res.output.count("error:") == 1
    if not force:
        assert (tmp / "u" / "notes.txt").read_text() == "keep\n"
    for written in tmp.rglob("*.json"):
        json.loads(written.read_text(), parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c} in {written}"))
