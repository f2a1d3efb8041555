"""Capture scenario files: the schema, its error messages and the mapping to the core's JSON."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

import freefloat as ff
from freefloat.cli import app

from capture_helpers import BASE
from capture_helpers import write_scenario as _write

ROOT = Path(__file__).parent.parent
runner = CliRunner()


# ---- bad input ----




def test_misspelled_key_names_file_key_and_value(tmp_path: Path) -> None:
    p = _write(tmp_path, BASE + "[clearance]\nd_saf_m = 0.05\n")
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(p)
    assert err.value.key_path == "clearance.d_saf_m" and err.value.value == 0.05 and "d_safe_m" in str(err.value)
    assert str(p) in str(err.value)
    res = runner.invoke(app, ["plan", str(p)])
    assert res.exit_code == 2 and "clearance.d_saf_m" in res.output and "Traceback" not in res.output


def test_nan_is_rejected(tmp_path: Path) -> None:
    p = _write(tmp_path, BASE.replace("[1.55, 0.9]", "[nan, 0.9]"))
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(p)
    assert err.value.key_path == "grasp.point_m[0]" and "finite" in str(err.value)


def test_wrong_joint_count_and_limits(tmp_path: Path) -> None:
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(_write(tmp_path, BASE.replace("[-1.4, 0.6, 0.6]", "[0.1, 0.2]")))
    assert err.value.key_path == "start.joints_rad" and "3 joints" in str(err.value)
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(_write(tmp_path, BASE.replace("[-1.4, 0.6, 0.6]", "[4.0, 0.6, 0.6]")))
    assert err.value.key_path == "start.joints_rad"




def test_robot_path_missing_and_inline_robot(tmp_path: Path) -> None:
    p = tmp_path / "s.toml"
    p.write_text('robot = "nowhere.toml"\n' + BASE)
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(p)
    assert err.value.key_path == "robot" and "nowhere.toml" in str(err.value)
    # An inline robot table with a wrong key is reported with its key path inside `robot`.
    p.write_text(BASE + "[robot]\nkind = \"planar\"\nbase = { mass_kg = 1.0, inertia_kg_m2 = [[1,0,0],[0,1,0],[0,0,1]], colour = 1 }\n")
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(p)
    assert err.value.key_path == "robot.base.colour"


def test_spec_is_the_file_with_the_robot_inline(tmp_path: Path) -> None:
    extra = """
[[obstacles]]
kind = "circle"
center = [1.0, 1.0]
radius = 0.1
[[base_obstacles]]
kind = "rect"
min = [-0.2, 0.6]
max = [0.2, 1.5]
[[keep_out]]
kind = "circle"
center = [2.0, 0.0]
radius = 0.2
[clearance]
d_safe_m = 0.04
[time_law]
kind = "trapezoidal"
max_ee_speed_m_s = 0.1
[planner]
seed = 7
max_iterations = 100
"""
    sc = ff.load_capture_scenario(_write(tmp_path, BASE + extra))
    spec = sc.spec()
    # The core reads the file's own keys; absent options are left out (the core's defaults).
    assert spec["start"] == {"base_xy_m": [0.0, 0.0], "base_theta_rad": 0.0, "joints_rad": [-1.4, 0.6, 0.6]}
    assert spec["grasp"] == {"point_m": [1.55, 0.9]}
    assert spec["obstacles"] == [{"kind": "circle", "center": [1.0, 1.0], "radius": 0.1}]
    assert spec["base_obstacles"] == [{"kind": "rect", "min": [-0.2, 0.6], "max": [0.2, 1.5]}]
    assert spec["keep_out"][0]["center"] == [2.0, 0.0]
    assert spec["clearance"] == {"d_safe_m": 0.04}
    assert spec["time_law"] == {"kind": "trapezoidal", "max_ee_speed_m_s": 0.1}
    assert spec["planner"] == {"seed": 7, "max_iterations": 100, "options": {}}
    assert spec["whole_arm_checking"] is True and "bounds" not in spec
    assert spec["robot"]["name"] == "paper_3link"
    assert sc.spec(seed=9, whole_arm_checking=False)["planner"]["seed"] == 9
    over = sc.with_overrides(planner={"max_iterations": 5}, whole_arm_checking=False).spec()
    assert over["planner"]["max_iterations"] == 5 and over["planner"]["seed"] == 7 and over["whole_arm_checking"] is False
    with pytest.raises(ff.ScenarioError) as err:
        sc.with_overrides(clearance={"d_safe_m": -1.0})
    assert err.value.key_path == "clearance.d_safe_m"


def test_time_law_takes_duration_or_speed_not_both(tmp_path: Path) -> None:
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(_write(tmp_path, BASE + "[time_law]\nduration_s = 5.0\nmax_ee_speed_m_s = 0.1\n"))
    assert err.value.key_path == "time_law" and "not both" in str(err.value)


def test_shipped_capture_scenarios_load() -> None:
    names = sorted(p.name for p in (ROOT / "scenarios").glob("*capture*.toml"))
    assert names
    for name in names:
        sc = ff.load_capture_scenario(ROOT / "scenarios" / name)
        assert sc.robot.n_joints == len(sc.file.start.joints_rad)
        assert sc.file.clearance.d_safe_m is not None


def test_2d_scenarios_are_not_capture_scenarios() -> None:
    from freefloat.capture.planner import is_capture_scenario

    assert is_capture_scenario(ROOT / "scenarios" / "paper_capture.toml")
    assert not is_capture_scenario(ROOT / "scenarios" / "paper_2d.toml")


def test_documented_example_loads(tmp_path: Path) -> None:
    text = (ROOT / "docs" / "scenario-format.md").read_text()
    section = text[text.index("# Capture scenarios"):]
    example = section[section.index("```toml") + len("```toml"):]
    example = example[: example.index("```")]
    p = tmp_path / "example.toml"
    p.write_text(example.replace('"../robots/paper_3link.toml"', f'"{ROOT / "robots" / "paper_3link.toml"}"'))
    sc = ff.load_capture_scenario(p)
    assert sc.file.time_law.duration_s == 12.0 and len(sc.file.base_obstacles) == 1


def test_unknown_planner_and_option_name_the_key(tmp_path: Path) -> None:
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(_write(tmp_path, BASE + "[planner]\nname = \"prm\"\n"))
    assert err.value.key_path == "planner.name" and "improved_rrt_star" in str(err.value)
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(_write(tmp_path, BASE + "[planner.options]\nstepp = 0.1\n"))
    assert err.value.key_path == "planner.options.stepp" and "step" in str(err.value)


_LINK = ('link = { mass_kg = 8.0, com_m = [0.25, 0.0, 0.0], inertia_kg_m2 = [[0.0048, 0.0, 0.0], '
         '[0.0, 0.169, 0.0], [0.0, 0.0, 0.169]] }')
_BASE = ('kind = "planar"\n[base]\nmass_kg = 200.0\n'
         'inertia_kg_m2 = [[33.3, 0.0, 0.0], [0.0, 33.3, 0.0], [0.0, 0.0, 33.3]]\n')


_EE = '[ee]\nparent = "j3"\nxyz_m = [0.3, 0.0, 0.0]\n'


def _dh_robot(n: int) -> str:
    rows = "".join(f'[[dh.rows]]\na_m = 0.3\n{_LINK}\n' for _ in range(n))
    return f'name = "dh{n}"\n{_BASE}[dh]\nmount_xyz_m = [0.5, 0.0, 0.0]\n{rows}'


def _joint(name: str, parent: str, kind: str = "revolute", xyz: str = "[0.5, 0.0, 0.0]") -> str:
    # A planar prismatic joint slides in the x–y plane (docs/robot-format.md).
    axis = "[1.0, 0.0, 0.0]" if kind == "prismatic" else "[0.0, 0.0, 1.0]"
    return f'[[joints]]\nname = "{name}"\nparent = "{parent}"\nkind = "{kind}"\nxyz_m = {xyz}\naxis = {axis}\n{_LINK}\n'


@pytest.mark.parametrize(("robot", "joints", "reason"), [
    (_dh_robot(1), 1, "2 bodies and 1 joint coordinates"),
    (_dh_robot(8), 8, "9 bodies and 8 joint coordinates"),
    (f'name = "p"\n{_BASE}' + _joint("j1", "base") + _joint("j2", "j1", "prismatic", "[0.5, 0.0, 0.0]")
     + _joint("j3", "j2") + _EE, 3, "joint `j2` is prismatic, not revolute"),
    (f'name = "b"\n{_BASE}' + _joint("j1", "base") + _joint("j2", "j1") + _joint("j3", "j1") + _EE, 3,
     "joint `j3` branches off body 1 (not a serial chain)"),
])
def test_arms_capture_planning_cannot_use_are_named_with_the_reason(tmp_path: Path, robot: str, joints: int, reason: str) -> None:
    """Capture planning takes planar serial arms of 2–7 revolute joints: any other robot file is
    a ScenarioError naming the scenario file, the `robot` key and why (issue 10)."""
    (tmp_path / "r.toml").write_text(robot)
    p = tmp_path / "s.toml"
    p.write_text(f'robot = "r.toml"\nname = "t"\n[start]\njoints_rad = {[0.1] * joints}\n[grasp]\npoint_m = [1.2, 0.3]\n')
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(p)
    assert err.value.key_path == "robot" and str(p) in str(err.value)
    assert reason in str(err.value) and "2 to 7 revolute joints" in str(err.value)


def test_spatial_robot_is_refused_for_capture(tmp_path: Path) -> None:
    p = tmp_path / "s.toml"
    p.write_text(f'robot = "{ROOT / "robots" / "spatial_7dof.toml"}"\nname = "t"\n[start]\njoints_rad = {[0.0] * 7}\n'
                 '[grasp]\npoint_m = [1.2, 0.3]\n')
    with pytest.raises(ff.ScenarioError) as err:
        ff.load_capture_scenario(p)
    assert err.value.key_path == "robot" and str(p) in str(err.value) and "planar" in str(err.value)
