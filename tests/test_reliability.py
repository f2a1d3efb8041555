"""One test per reproduction of issue 11 that this package answers for: the error path to the
user, awkward output paths, numerics independent of where the robot is, closed obstacles,
strict input and safe outputs (docs/errors.md, docs/reliability.md). The capture status and
resource bounds and the planners' k-nearest bound are tested with their own code."""

from __future__ import annotations

import json
import math
import threading
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import freefloat as ff
from freefloat._outputs import MARKER
from freefloat.cli import app

ROOT = Path(__file__).parent.parent
PAPER_2D = str(ROOT / "scenarios" / "paper_2d.toml")
CAPTURE = str(ROOT / "scenarios" / "paper_capture.toml")
PAPER_ROBOT = ROOT / "robots" / "paper_3link.toml"
SPATIAL_ROBOT = ROOT / "robots" / "spatial_7dof.toml"
runner = CliRunner()


def one_error_line(res: object, code: int = 2) -> str:
    """The run exited with ``code`` and printed exactly one ``error:`` line, no traceback."""
    assert res.exit_code == code, res.output  # type: ignore[attr-defined]
    assert res.exception is None or isinstance(res.exception, SystemExit), res.exception  # type: ignore[attr-defined]
    assert "Traceback" not in res.output  # type: ignore[attr-defined]
    lines = [line for line in res.output.splitlines() if line.startswith("error:")]  # type: ignore[attr-defined]
    assert len(lines) == 1, res.output  # type: ignore[attr-defined]
    return lines[0]


def tiny_2d(tmp_path: Path, obstacles: str = "") -> Path:
    p = tmp_path / "tiny.toml"
    p.write_text('name = "tiny"\n[bounds]\nmin = [0.0, 0.0]\nmax = [10.0, 10.0]\n'
                 '[problem]\nstart = [1.0, 1.0]\ngoal = [9.0, 9.0]\n'
                 '[planner]\nname = "rrt_connect"\nmax_iterations = 2000\ntime_limit_s = 5.0\n' + obstacles)
    return p


# ---- 3. one error path --------------------------------------------------------------------

def test_non_utf8_scenario_is_an_input_error(tmp_path: Path) -> None:
    p = tmp_path / "s.toml"
    p.write_bytes(b'name = "x"\n\xff\n')
    line = one_error_line(runner.invoke(app, ["plan", str(p)]))
    assert str(p) in line and "not UTF-8" in line
    with pytest.raises(ff.ScenarioError, match="not UTF-8"):
        ff.load_scenario(p)
    robot = tmp_path / "r.toml"
    robot.write_bytes(b'name = "\xfe"\n')
    with pytest.raises(ff.ScenarioError, match="not UTF-8"):
        ff.Robot.from_file(robot)


def test_unreadable_file_is_an_input_error(tmp_path: Path) -> None:
    line = one_error_line(runner.invoke(app, ["plan", str(tmp_path)]))  # a folder, not a file
    assert str(tmp_path) in line


@pytest.mark.parametrize("args, option", [
    (["--out", "{file}"], "--out"),
    (["--out", "{file}/sub"], "--out"),
    (["--json", "{dir}"], "--json"),
    (["--json", "/proc/self/freefloat.json"], "--json"),
    (["--out", ""], "--out"),
    (["--plot", "{dir}"], "--plot"),
    (["--json", "{file}/sub.json"], "--json"),
])
def test_plan_awkward_output_paths(tmp_path: Path, args: list[str], option: str) -> None:
    f = tmp_path / "a_file"
    f.write_text("user data\n")
    d = tmp_path / "a_dir"
    d.mkdir()
    args = [a.format(file=f, dir=d) for a in args]
    line = one_error_line(runner.invoke(app, ["plan", PAPER_2D, "--max-iterations", "200", *args]))
    assert f"`{option}`" in line
    assert f.read_text() == "user data\n" and list(d.iterdir()) == []
    assert not (tmp_path / "a_dir.png").exists()  # --plot DIR does not write DIR.png beside it


@pytest.mark.parametrize("args", [["--out", "{file}"], ["--out", "{file}/sub"], ["--out", ""], ["--out", "/proc/self/x"]])
def test_compare_awkward_output_paths(tmp_path: Path, args: list[str]) -> None:
    f = tmp_path / "a_file"
    f.write_text("user data\n")
    args = [a.format(file=f) for a in args]
    line = one_error_line(runner.invoke(app, ["compare", CAPTURE, "--variants", "unoptimized", *args]))
    assert "`--out`" in line
    assert f.read_text() == "user data\n"


@pytest.mark.parametrize("args", [["--out", "{file}"], ["--out", "{file}/sub"], ["--out", ""], ["--out", "/proc/self/x"]])
def test_simulate_awkward_output_paths(tmp_path: Path, args: list[str]) -> None:
    f = tmp_path / "a_file"
    f.write_text("user data\n")
    args = [a.format(file=f) for a in args]
    line = one_error_line(runner.invoke(app, ["simulate", str(PAPER_ROBOT), "--duration-s", "0.01", *args]))
    assert "`--out`" in line
    assert f.read_text() == "user data\n"


def test_bench_dynamics_calls_zero() -> None:
    line = one_error_line(runner.invoke(app, ["bench", "dynamics", "--calls", "0"]))
    assert "`--calls`" in line and "0" in line and "from 1" in line
    line = one_error_line(runner.invoke(app, ["bench", "dynamics", "--batch", "-3"]))
    assert "`--batch`" in line


def test_simulate_record_every_negative(tmp_path: Path) -> None:
    line = one_error_line(runner.invoke(app, ["simulate", str(PAPER_ROBOT), "--record-every", "-1", "--out", str(tmp_path / "s")]))
    assert "`record_every`" in line and "-1" in line
    assert not (tmp_path / "s").exists()
    robot = ff.Robot.from_file(PAPER_ROBOT)
    with pytest.raises(ff.InvalidParameterError, match="record_every"):
        robot.simulate(robot.neutral_configuration(), record_every=0)


def test_every_exception_class_derives_from_freefloat_error() -> None:
    import freefloat.errors as errors

    classes = [c for c in vars(errors).values() if isinstance(c, type) and issubclass(c, BaseException)]
    assert len(classes) > 10
    assert all(issubclass(c, ff.FreefloatError) for c in classes)


# ---- 4. numerics independent of where the robot is ---------------------------------------

def _dynamics(robot: ff.Robot, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> dict[str, np.ndarray]:
    m = robot.momentum(q, v)
    return {
        "H": robot.mass_matrix(q),
        "Cv": robot.nonlinear_effects(q, v),
        "a": robot.forward_dynamics(q, v, tau),
        "J*": robot.generalized_jacobian(q),
        "J": robot.ee_jacobian(q),
        "T": np.array([robot.kinetic_energy(q, v)]),
        "P": np.asarray(m.linear),
        "L_com": np.asarray(m.angular_com),
    }


@pytest.mark.parametrize("path", [PAPER_ROBOT, SPATIAL_ROBOT], ids=["planar", "spatial"])
@pytest.mark.parametrize("x0", [7e6, 1e8, -1e8])
def test_dynamics_do_not_depend_on_the_base_position(path: Path, x0: float) -> None:
    robot = ff.Robot.from_file(path)
    rng = np.random.default_rng(3)
    q = robot.neutral_configuration()
    q[robot.nq_base:] = rng.uniform(-1, 1, robot.n_joints)
    v = rng.uniform(-0.5, 0.5, robot.nv)
    tau = rng.uniform(-1, 1, robot.n_joints)
    at_origin = _dynamics(robot, q, v, tau)
    q_far = q.copy()
    q_far[0] += x0
    q_far[1] -= 0.5 * x0
    far = _dynamics(robot, q_far, v, tau)
    for key, ref in at_origin.items():
        scale = np.abs(ref).max()
        assert np.abs(far[key] - ref).max() <= 1e-12 * scale, (key, np.abs(far[key] - ref).max() / scale)
    assert np.linalg.eigvalsh(far["H"]).min() > 0
    # Angular momentum about the inertial origin moves with the base as L_O = L_com + c × P.
    m = robot.momentum(q_far, v)
    expected = np.asarray(m.angular_com) + np.cross(np.asarray(m.com), np.asarray(m.linear))
    assert np.allclose(m.angular_origin, expected, rtol=1e-12, atol=1e-12 * np.abs(m.com).max() * np.abs(m.linear).max())


@pytest.mark.parametrize("index, value", [(0, 1e16), (0, -1e300), (2, 1e16), (-1, 1e16)])
def test_huge_finite_configuration_is_rejected(index: int, value: float) -> None:
    robot = ff.Robot.from_file(PAPER_ROBOT)
    q = robot.neutral_configuration()
    q[index] = value
    with pytest.raises(ff.InvalidParameterError, match=r"q\[") as err:
        robot.mass_matrix(q)
    assert "magnitude" in str(err.value)


def test_huge_finite_velocity_and_torque_are_rejected() -> None:
    robot = ff.Robot.from_file(PAPER_ROBOT)
    q = robot.neutral_configuration()
    v = np.zeros(robot.nv)
    v[4] = 1e200
    with pytest.raises(ff.InvalidParameterError, match=r"v\[4\]"):
        robot.kinetic_energy(q, v)
    with pytest.raises(ff.InvalidParameterError, match=r"tau\[0\]"):
        robot.forward_dynamics(q, np.zeros(robot.nv), np.array([1e300, 0.0, 0.0]))


# ---- 5. closed obstacles -------------------------------------------------------------------

REPRO_RECT = ff.Rect(min=(22.656, 32.194), max=(37.565, 39.648))


def test_rect_boundary_is_a_collision_at_non_integer_corners() -> None:
    world = ff.World(((0, 0), (100, 100)), [REPRO_RECT])
    (x0, y0), (x1, y1) = REPRO_RECT.min, REPRO_RECT.max
    for t in np.linspace(0.0, 1.0, 101):
        x, y = x0 + t * (x1 - x0), y0 + t * (y1 - y0)
        for p in [(x, y0), (x, y1), (x0, y), (x1, y)]:
            assert not world.is_point_valid(p), p
    for corner in [(x0, y0), (x1, y0), (x0, y1), (x1, y1)]:
        assert not world.is_point_valid(corner)
        assert not world.is_segment_valid((corner[0] - 5, corner[1] - 20), corner)
    # A segment sliding along the bottom edge touches it.
    assert not world.is_segment_valid((x0 - 1, y0), (x1 + 1, y0))
    # Clearly outside stays free.
    assert world.is_point_valid((x0 - 1e-3, y0 - 1e-3))


def test_start_on_a_corner_is_invalid_and_shortest_path_is_exact() -> None:
    world = ff.World(((0, 0), (100, 100)), [REPRO_RECT])
    corner = REPRO_RECT.min
    res = ff.plan(world, corner, (90, 90), planner="rrt_connect", max_iterations=200, time_limit_s=None)
    assert res.status == "invalid_start"
    with pytest.raises(ff.InvalidParameterError, match="start"):
        ff.shortest_path(world, corner, (90, 90))
    # The straight line from below to the upper left crosses the rectangle's bottom edge; the
    # exact shortest path bends at the bottom-left corner (the way round the right is 38.3 m).
    bl = REPRO_RECT.min
    start, goal = (35.0, 20.0), (20.0, 45.0)
    assert not world.is_segment_valid(start, goal)
    exact = math.dist(start, bl) + math.dist(bl, goal)
    sp = ff.shortest_path(world, start, goal)
    assert sp is not None
    # Above the infimum by the growth δ = 1e-7 m per bend, never below it.
    assert exact <= sp.length <= exact + 1e-6
    assert all(world.is_segment_valid(a, b) for a, b in zip(sp.path, sp.path[1:]))


@pytest.mark.parametrize("shape", [
    ff.Circle(center=(50.3, 50.7), radius=10.123),
    ff.RotatedRect(center=(50.3, 50.7), half_extents=(10.1, 5.3), angle_rad=0.3),
    ff.Polygon(vertices=[(40.1, 40.3), (60.7, 41.9), (52.3, 61.1)]),
])
def test_every_shape_is_closed(shape: object) -> None:
    world = ff.World(((0, 0), (100, 100)), [shape])
    poly = _boundary_points(shape)
    assert all(not world.is_point_valid(p) for p in poly)


def _boundary_points(shape: object) -> list[tuple[float, float]]:
    if isinstance(shape, ff.Circle):
        (cx, cy), r = shape.center, shape.radius
        return [(cx + r * math.cos(a), cy + r * math.sin(a)) for a in np.linspace(0, 2 * math.pi, 97)]
    if isinstance(shape, ff.RotatedRect):
        (cx, cy), (hx, hy), a = shape.center, shape.half_extents, shape.angle_rad
        c, s = math.cos(a), math.sin(a)
        out = []
        for t in np.linspace(-1, 1, 41):
            for lx, ly in [(t * hx, -hy), (t * hx, hy), (-hx, t * hy), (hx, t * hy)]:
                out.append((cx + c * lx - s * ly, cy + s * lx + c * ly))
        return out
    verts = shape.vertices  # type: ignore[attr-defined]
    out = []
    for (ax, ay), (bx, by) in zip(verts, verts[1:] + verts[:1]):
        out += [(ax + t * (bx - ax), ay + t * (by - ay)) for t in np.linspace(0, 1, 41)]
    return out


# ---- 6. strict input -----------------------------------------------------------------------

@pytest.mark.parametrize("text, key", [
    ('[[obstacles]]\nkind = "circle"\ncenter = [5.0, 5.0]\nradius = "14"\n', "obstacles[0].radius"),
    ('[planner]\nseed = "7"\n', "planner.seed"),
    ('[planner]\nfirst_solution = "yes"\n', "planner.first_solution"),
    ('[planner]\nfirst_solution = 1\n', "planner.first_solution"),
    ('[problem]\ngoal_tolerance = true\n', "problem.goal_tolerance"),
    ('[[obstacles]]\nkind = "circle"\ncenter = [5.0, 5.0]\nradius = 1.0\nmin = [1.0, 1.0]\n', "obstacles[0].min"),
])
def test_scenario_strings_are_not_coerced(tmp_path: Path, text: str, key: str) -> None:
    base = {"name": 'name = "s"\n', "bounds": "[bounds]\nmin = [0.0, 0.0]\nmax = [10.0, 10.0]\n",
            "problem": "[problem]\nstart = [1.0, 1.0]\ngoal = [9.0, 9.0]\n"}
    if text.startswith("[problem]"):
        base["problem"] = base["problem"] + text.split("\n", 1)[1]
        text = ""
    p = tmp_path / "s.toml"
    p.write_text("".join(base.values()) + text)
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_scenario(p)
    assert err.value.key_path == key


def test_capture_whole_arm_checking_off_is_an_error(tmp_path: Path) -> None:
    text = Path(CAPTURE).read_text()
    text = text.replace('robot = "../robots/paper_3link.toml"', f'robot = "{PAPER_ROBOT}"\nwhole_arm_checking = "off"', 1)
    p = tmp_path / "c.toml"
    p.write_text(text)
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(p)
    assert err.value.key_path == "whole_arm_checking"
    with pytest.raises(ff.InvalidInputError, match="whole_arm_checking"):
        ff.plan_capture(CAPTURE, whole_arm_checking="off")


@pytest.mark.parametrize("edit, key", [
    (("mass_kg = 200.0", "mass_kg = 1.8e19"), "base.mass_kg"),
    (("mass_kg = 200.0", 'mass_kg = "200"'), "base.mass_kg"),
    (("[[0.0048, 0.0, 0.0], [0.0, 0.16906666666666667, 0.0], [0.0, 0.0, 0.16906666666666667]]",
      "[[1e-300, 0.0, 0.0], [0.0, 1e-300, 0.0], [0.0, 0.0, 1e-300]]"), "dh.rows[0].link.inertia_kg_m2"),
    (("com_m = [0.25, 0.0, 0.0]", "com_m = [2.5e9, 0.0, 0.0]"), "dh.rows[0].link.com_m"),
])
def test_absurd_robot_values_are_rejected_at_load(tmp_path: Path, edit: tuple[str, str], key: str) -> None:
    text = PAPER_ROBOT.read_text()
    assert edit[0] in text
    p = tmp_path / "r.toml"
    p.write_text(text.replace(edit[0], edit[1], 1))
    with pytest.raises(ff.InvalidInputError) as err:
        ff.Robot.from_file(p)
    assert key in str(err.value) and str(p) in str(err.value)


def test_shape_keys_of_another_kind_are_errors(tmp_path: Path) -> None:
    text = PAPER_ROBOT.read_text()
    old = 'shape = { kind = "capsule", radius_m = 0.03, length_m = 0.5'
    assert old in text
    p = tmp_path / "r.toml"
    p.write_text(text.replace(old, 'shape = { kind = "capsule", size_m = [1.0, 1.0, 1.0], radius_m = 0.03, length_m = 0.5', 1))
    with pytest.raises(ff.ScenarioError, match="size_m"):
        ff.Robot.from_file(p)


def test_numpy_scalars_are_numbers_strings_are_not() -> None:
    world = ff.World(((0, 0), (100, 100)))
    res = ff.plan(world, (np.float32(5), np.int64(5)), (95, 95), planner="rrt", step=np.float32(2),
                  max_iterations=np.int64(3000), seed=np.uint8(1), goal_tolerance=np.float64(0.5),
                  first_solution=np.bool_(True), time_limit_s=None)
    assert res.status == "exact"
    with pytest.raises(ff.OptionTypeError, match="goal_tolerance"):
        ff.plan(world, (5, 5), (95, 95), goal_tolerance="0.5")
    with pytest.raises(ff.OptionTypeError, match="first_solution"):
        ff.plan(world, (5, 5), (95, 95), first_solution="yes")
    with pytest.raises(ff.InvalidInputError, match="start"):
        ff.plan(world, ("5", "5"), (95, 95))
    with pytest.raises(ff.InvalidInputError, match="step"):
        ff.plan(world, (5, 5), (95, 95), planner="rrt", step="2")


def test_plan_json_is_strict_without_obstacles(tmp_path: Path) -> None:
    out = tmp_path / "p.json"
    p = tiny_2d(tmp_path)
    res = runner.invoke(app, ["plan", str(p), "--json", str(out)])
    assert res.exit_code == 0, res.output
    text = out.read_text()
    assert "Infinity" not in text and "NaN" not in text
    data = json.loads(text, parse_constant=lambda c: pytest.fail(f"non-strict constant {c}"))
    assert data["stats"]["solution_clearance"] is None  # no obstacle: no finite clearance


# ---- 7. safe outputs -----------------------------------------------------------------------

def test_plan_out_does_not_overwrite_a_users_folder(tmp_path: Path) -> None:
    d = tmp_path / "mine"
    d.mkdir()
    (d / "plan.json").write_text("my notes\n")
    line = one_error_line(runner.invoke(app, ["plan", PAPER_2D, "--max-iterations", "200", "--out", str(d)]))
    assert "--force" in line
    assert (d / "plan.json").read_text() == "my notes\n"
    res = runner.invoke(app, ["plan", PAPER_2D, "--max-iterations", "200", "--out", str(d), "--force"])
    assert res.exit_code in (0, 1), res.output
    assert json.loads((d / "plan.json").read_text())["planner"]


def test_a_previous_output_is_replaced_whole(tmp_path: Path) -> None:
    d = tmp_path / "run"
    res = runner.invoke(app, ["plan", PAPER_2D, "--max-iterations", "200", "--out", str(d)])
    assert res.exit_code in (0, 1), res.output
    assert (d / MARKER).exists()
    (d / "fig_stale.png").write_bytes(b"old figure")
    res = runner.invoke(app, ["plan", PAPER_2D, "--max-iterations", "200", "--out", str(d)])
    assert res.exit_code in (0, 1), res.output
    assert not (d / "fig_stale.png").exists()
    # plan.txt: the caption of plan.png (figures write their captions beside them).
    assert sorted(p.name for p in d.iterdir()) == sorted([MARKER, "plan.json", "plan.png", "plan.txt"])
    # The output of another command is not a previous output of this one.
    line = one_error_line(runner.invoke(app, ["simulate", str(PAPER_ROBOT), "--duration-s", "0.01", "--out", str(d)]))
    assert "freefloat plan" in line


def test_interrupted_compare_leaves_no_complete_looking_output(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from freefloat.compare import report as compare_report

    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(compare_report, "write_report", interrupted)
    out = tmp_path / "cmp"
    res = runner.invoke(app, ["compare", CAPTURE, "--variants", "unoptimized", "--no-figures", "--no-gif", "--out", str(out)])
    assert res.exit_code == 130, res.output
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []  # the staging folder is gone too


def test_failed_capture_into_previous_folder_leaves_no_stale_figures(tmp_path: Path) -> None:
    d = tmp_path / "cap"
    d.mkdir()
    for i in range(7):
        (d / f"fig{i}_old.png").write_bytes(b"old")
    (d / MARKER).write_text(json.dumps({"command": "plan"}))
    res = runner.invoke(app, ["plan", CAPTURE, "--max-iterations", "1", "--no-figures", "--no-gif", "--out", str(d)])
    assert res.exit_code == 1, res.output  # one iteration cannot reach the grasp point
    assert not list(d.glob("fig*_old.png"))


def test_robot_shared_across_threads() -> None:
    robot = ff.Robot.from_file(PAPER_ROBOT)
    q = robot.neutral_configuration()
    qs = np.tile(q, (20000, 1))
    expected = robot.mass_matrix(q)
    errors: list[BaseException] = []
    results: list[np.ndarray] = []

    def batch() -> None:
        try:
            for _ in range(5):
                robot.generalized_jacobian_batch(qs)
        except BaseException as err:  # noqa: BLE001 - collected and asserted below
            errors.append(err)

    def single() -> None:
        try:
            for _ in range(2000):
                results.append(robot.mass_matrix(q))
        except BaseException as err:  # noqa: BLE001
            errors.append(err)

    threads = [threading.Thread(target=batch), threading.Thread(target=single), threading.Thread(target=single)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert all(np.array_equal(r, expected) for r in results)


def test_shapes_built_from_python_raise_freefloat_errors() -> None:
    with pytest.raises(ff.ScenarioError) as err:
        ff.Rect(min=(1.0, 1.0), max=("2", 3.0))
    assert err.value.key_path == "max[0]" and "Rect" in str(err.value)
    with pytest.raises(ff.ScenarioError, match="unknown key"):
        ff.Circle(center=(1.0, 1.0), radius=1.0, min=(0.0, 0.0))


def test_capture_shifted_by_7e6_m_plans_like_at_the_origin() -> None:
    # The same capture 7e6 m away (an Earth-centred frame): every position shifted. The tree's
    # samples round differently out there (spacing of doubles 9e-10 m), so the plan may differ
    # in detail, but it must still be exact, within the grasp tolerance.
    sc = ff.load_capture_scenario(CAPTURE)
    dx = 7e6
    f = sc.file
    shifted_obstacles = []
    for o in f.obstacles:
        d = o.model_dump()
        if d["kind"] == "circle":
            d["center"] = (d["center"][0] + dx, d["center"][1])
        elif d["kind"] == "rect":
            d["min"], d["max"] = (d["min"][0] + dx, d["min"][1]), (d["max"][0] + dx, d["max"][1])
        shifted_obstacles.append(d)
    res = ff.plan_capture(
        CAPTURE,
        planner={"time_limit_s": None},
        start={"base_xy_m": [f.start.base_xy_m[0] + dx, f.start.base_xy_m[1]]},
        grasp={"point_m": [f.grasp.point_m[0] + dx, f.grasp.point_m[1]]},
        bounds={"min_m": [f.bounds.min_m[0] + dx, f.bounds.min_m[1]], "max_m": [f.bounds.max_m[0] + dx, f.bounds.max_m[1]]},
        obstacles=shifted_obstacles,
    )
    assert res.status == "exact", res.message
    assert res.summary["goal_error_m"] <= f.grasp.tolerance_m


def test_shortest_path_along_a_rotated_rect_passes_the_exact_check() -> None:
    # Found by the long fuzz run: the shortest path runs δ = 1e-7 m outside a rotated
    # rectangle's 10 m edge; parry's GJK segment test called that a contact. The closed
    # separating-axis test of geometry/outline.rs does not.
    world = ff.World(((0, 0), (100, 100)), [ff.RotatedRect(center=(6.0, 5.0), half_extents=(5.0, 2.0), angle_rad=4.0)])
    sp = ff.shortest_path(world, (1, 1), (99, 99))
    assert sp is not None
    assert world.is_path_valid(sp.path)


# ---- The commands merged from main (generate, bench planners, campaign) follow the same rules ----


def test_generate_checks_its_out_file_before_generating(tmp_path: Path) -> None:
    res = runner.invoke(app, ["generate", "slalom", "--out", str(tmp_path)])
    assert res.exit_code == 2 and "is a folder" in res.output, res.output
    res = runner.invoke(app, ["generate", "slalom", "--out", "/proc/freefloat.toml"])
    assert res.exit_code == 2 and "/proc" in res.output, res.output
    target = tmp_path / "w.toml"
    target.write_text("mine")
    res = runner.invoke(app, ["generate", "slalom", "--out", str(target)])
    assert res.exit_code == 2 and "--force" in res.output and target.read_text() == "mine"
    res = runner.invoke(app, ["generate", "slalom", "--out", str(target), "--force"])
    assert res.exit_code == 0, res.output
    assert ff.load_scenario(target).obstacles, "the overwritten file is the whole generated scenario"
    assert [p.name for p in tmp_path.iterdir()] == ["w.toml"], "no temporary file left behind"


def test_bench_planners_refuses_a_foreign_folder_and_stages_its_output(tmp_path: Path) -> None:
    foreign = tmp_path / "notes"
    foreign.mkdir()
    (foreign / "mine.txt").write_text("keep")
    args = ["bench", "planners", PAPER_2D, "--runs", "1", "--planners", "rrt_connect", "--time-limit", "0.05", "--no-figures"]
    res = runner.invoke(app, [*args, "--out", str(foreign)])
    assert res.exit_code == 2 and "not a freefloat output" in res.output and "--force" in res.output, res.output
    assert [p.name for p in foreign.iterdir()] == ["mine.txt"]
    out = tmp_path / "b"
    res = runner.invoke(app, [*args, "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert json.loads((out / MARKER).read_text())["command"] == "bench planners"
    summary = json.loads((out / "summary.json").read_text())  # strict JSON: json.loads of NaN would pass, so check the text
    assert "NaN" not in (out / "summary.json").read_text() and summary["runs"] == 1
    assert not [p for p in tmp_path.iterdir() if ".incomplete-" in p.name]
    res = runner.invoke(app, [*args, "--out", str(foreign), "--force"])
    assert res.exit_code == 0 and (foreign / "mine.txt").read_text() == "keep" and (foreign / "runs.csv").exists()


def test_campaign_refuses_a_foreign_folder_before_any_run(tmp_path: Path) -> None:
    spec = tmp_path / "c.toml"
    spec.write_text(f'name = "c"\nseeds = {{ start = 0, count = 1 }}\n[[worlds]]\nscenario = "{PAPER_2D}"\n[[planners]]\nname = "rrt"\n')
    foreign = tmp_path / "notes"
    foreign.mkdir()
    (foreign / "mine.txt").write_text("keep")
    res = runner.invoke(app, ["campaign", str(spec), "--out", str(foreign), "--workers", "1"])
    assert res.exit_code == 2 and "not a freefloat output" in res.output and "--force" in res.output, res.output
    assert [p.name for p in foreign.iterdir()] == ["mine.txt"]
    res = runner.invoke(app, ["campaign", str(spec), "--out", "/proc/c", "--workers", "1"])
    assert res.exit_code == 2 and "/proc" in res.output, res.output
