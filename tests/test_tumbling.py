"""Capture of a tumbling target (issue 14) from Python: the scenario file, the outputs with the
target (trajectory.csv columns, summary.json keys, the snapshot figure and the GIF), bad input.

One plan of scenarios/tumbling_debris.toml (module fixture) is looked at by every test; the
geometry and kinematics of the target come from this file (rigid body, constant spin), not from
the code under test. The planner's own checks with an independent geometry are in
crates/freefloat/tests/capture_tumbling.rs.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

import freefloat as ff
from freefloat.capture import animation as capture_animation
from freefloat.capture import plots as capture_plots
from freefloat.capture.output import TARGET_COLUMNS, write_csv, write_summary
from freefloat.errors import FreefloatError

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "tumbling_debris.toml"


def grasp_motion(t: float) -> tuple[np.ndarray, np.ndarray]:
    """The handle of tumbling_debris at t: centre (1.95, 0.25) m at rest, attitude −1.6 rad +
    0.0524 rad/s · t, handle (−0.3, 0) m in the body frame; velocity ω ẑ × r."""
    a = -1.6 + 0.0524 * t
    r = np.array([-0.3 * math.cos(a), -0.3 * math.sin(a)])
    return np.array([1.95, 0.25]) + r, 0.0524 * np.array([-r[1], r[0]])


@pytest.fixture(scope="module")
def planned() -> ff.CaptureResult:
    return ff.plan_capture(SCENARIO)


def test_the_moving_handle_is_captured_at_its_position_and_velocity(planned: ff.CaptureResult) -> None:
    r = planned
    assert r.status == "exact", r.message
    t = r.trajectory.t
    assert r.summary["capture_time_s"] == pytest.approx(t[-1])
    g, vg = grasp_motion(t[-1])
    assert np.linalg.norm(r.trajectory.ee[-1] - g) <= 1e-3
    # Backward difference of the last two rows (5 ms): its error is below Δt · |a_ee| / 2 ≈ 1e-5 m/s.
    v_fd = (r.trajectory.ee[-1] - r.trajectory.ee[-2]) / (t[-1] - t[-2])
    assert np.linalg.norm(v_fd - vg) <= 1e-3 + 1e-4
    assert np.linalg.norm(vg) > 0.015  # the handle moves: 1.6 cm/s
    s = r.summary
    assert s["capture_relative_speed_m_s"] <= 1e-3 and s["sim_capture_relative_speed_m_s"] <= 1e-3
    assert s["min_clearance_moving_m"] >= 0.05 and s["grasp_speed_m_s"] == pytest.approx(np.linalg.norm(vg), rel=1e-9)


def test_trajectory_csv_and_summary_carry_the_target(planned: ff.CaptureResult, tmp_path: Path) -> None:
    path = write_csv(planned, tmp_path / "trajectory.csv")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    assert header[-len(TARGET_COLUMNS):] == TARGET_COLUMNS
    col = {name: data[:, i] for i, name in enumerate(header)}
    for k in (0, len(data) // 2, len(data) - 1):
        g, vg = grasp_motion(col["t"][k])
        assert col["target_theta"][k] == pytest.approx(-1.6 + 0.0524 * col["t"][k], abs=1e-12)
        assert (col["grasp_x"][k], col["grasp_y"][k]) == pytest.approx(tuple(g), abs=1e-12)
        assert (col["grasp_vx"][k], col["grasp_vy"][k]) == pytest.approx(tuple(vg), abs=1e-12)
    summary = json.loads(write_summary(planned, tmp_path / "summary.json", []).read_text())
    for key in ("capture_time_s", "capture_relative_position_m", "capture_relative_velocity_m_s", "min_clearance_moving_m"):
        assert summary[key] is not None, key
    assert np.linalg.norm(summary["capture_relative_position_m"]) <= 1e-3


def test_snapshots_and_gif_show_the_turning_target(planned: ff.CaptureResult, tmp_path: Path) -> None:
    fig = capture_plots.plot_snapshots(planned, tmp_path / "fig23a_snapshots.png")
    caption = (tmp_path / "fig23a_snapshots.txt").read_text()
    assert fig.is_file() and "The target" in caption and "relative speed" in caption, caption
    gif = capture_animation.write_gif([("whole arm", planned)], tmp_path / "capture.gif", frames=4)
    from PIL import Image

    with Image.open(gif) as im:
        assert im.n_frames == 4
        first = np.asarray(im.convert("RGB"), dtype=int)
        im.seek(3)
        last = np.asarray(im.convert("RGB"), dtype=int)
    # Around the target the frames differ: its panel turned (about 100° between the first and the last).
    assert np.abs(first - last).sum() > 0


def test_a_grasp_point_with_a_target_is_an_error_naming_the_key(tmp_path: Path) -> None:
    text = SCENARIO.read_text().replace("[grasp]\ntolerance_m = 0.001", "[grasp]\ntolerance_m = 0.001\npoint_m = [1.7, 0.2]")
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('"../robots/paper_3link.toml"', json.dumps(str(ROOT / "robots" / "paper_3link.toml"))))
    with pytest.raises(FreefloatError) as err:
        ff.load_capture_scenario(bad)
    assert "grasp.point_m" in str(err.value) and "target.grasp_point_m" in str(err.value)
