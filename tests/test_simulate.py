"""Simulation from Python and the CLI: drift reports, torque tables, reduced kinematics, files."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import freefloat
from freefloat import Robot

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


@pytest.fixture(scope="module")
def paper() -> Robot:
    return Robot.from_file(ROBOTS / "paper_3link.toml")


def test_free_motion_drift_report(paper: Robot) -> None:
    q0 = np.array([0.0, 0.0, 0.0, 0.4, -0.6, 0.8])
    v0 = np.array([0.1, -0.05, 0.05, 0.5, -0.4, 0.6])
    r = paper.simulate(q0, v0, duration_s=2.0, dt_s=1e-3, record_every=100)
    assert r.t.shape == (21,) and r.q.shape == (21, 6) and r.ee.shape == (21, 3)
    # Conservation, recomputed here from the recorded states with the (Pinocchio-checked) model.
    p0, e0 = paper.momentum(q0, v0), paper.kinetic_energy(q0, v0)
    p1, e1 = paper.momentum(r.q[-1], r.v[-1]), paper.kinetic_energy(r.q[-1], r.v[-1])
    np.testing.assert_allclose(p1.linear, p0.linear, rtol=0, atol=1e-10)
    np.testing.assert_allclose(p1.angular_origin, p0.angular_origin, rtol=0, atol=1e-10)
    assert abs(e1 - e0) < 1e-10
    assert r.drift.energy < 1e-10 and r.drift.linear_momentum < 1e-10
    # The CoM drifts uniformly with the initial momentum: c(t) = c(0) + P/M t.
    c_expected = r.com[0] + p0.linear / paper.total_mass * r.t[-1]
    np.testing.assert_allclose(r.com[-1], c_expected, atol=1e-10)


def test_torque_table_is_held_per_step(paper: Robot) -> None:
    # Torque on joint 1 during the first 100 steps only: no work is done afterwards.
    steps = 300
    table = np.zeros((steps, 3))
    table[:100, 0] = 2.0
    r = paper.simulate(paper.neutral_configuration(), tau=table, dt_s=1e-3, duration_s=steps * 1e-3)
    assert r.work[100] > 0 and r.work[-1] == pytest.approx(r.work[100], rel=1e-12)
    # The work equals the energy gained (the system started at rest).
    assert r.energy[-1] == pytest.approx(r.work[-1], rel=1e-9)
    np.testing.assert_allclose(r.linear_momentum, 0.0, atol=1e-12)


def test_reduced_kinematics_keeps_zero_momentum(paper: Robot) -> None:
    t = np.linspace(0.0, 5.0, 501)
    q1 = 0.5 * math.pi * (t / 5 - np.sin(2 * math.pi * t / 5) / (2 * math.pi))
    q1d = 0.5 * math.pi * (1 - np.cos(2 * math.pi * t / 5)) / 5
    jq = np.stack([q1, np.full_like(t, 0.4), np.full_like(t, -0.7)], axis=1)
    jv = np.stack([q1d, np.zeros_like(t), np.zeros_like(t)], axis=1)
    r = paper.reduced_kinematics(np.zeros(6), jq, jv, dt_s=0.01)
    assert r.q.shape == (501, 6)
    for k in (0, 250, 500):
        m = paper.momentum(r.q[k], r.v[k])
        np.testing.assert_allclose(m.linear, 0.0, atol=1e-12)
        np.testing.assert_allclose(m.angular_origin, 0.0, atol=1e-11)
    assert r.q[-1, 2] < -0.01  # the base turns against the joint
    assert r.drift.com < 1e-10


def test_bad_simulation_input(paper: Robot) -> None:
    with pytest.raises(freefloat.InvalidParameterError, match="integrator"):
        paper.simulate(paper.neutral_configuration(), integrator="euler")
    with pytest.raises(freefloat.InvalidParameterError, match="dt_s"):
        paper.simulate(paper.neutral_configuration(), dt_s=-1.0)
    with pytest.raises(freefloat.DimensionMismatchError, match="tau columns"):
        paper.simulate(paper.neutral_configuration(), tau=np.zeros(2))


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "freefloat", *args], capture_output=True, text=True)


def test_cli_robot_info() -> None:
    out = _cli("robot", "info", str(ROBOTS / "paper_3link.toml"))
    assert out.returncode == 0, out.stderr
    assert "paper_3link (planar): 3 joints, nq = 6, nv = 6, total mass 224 kg" in out.stdout
    assert "q = [x0, y0, theta0, j1, j2, j3]" in out.stdout


def test_cli_simulate_writes_csv_and_summary(tmp_path: Path) -> None:
    out = _cli("simulate", str(ROBOTS / "paper_3link.toml"), "--duration-s", "1", "--v0", "0.1,0,0.05,0.3,-0.2,0.4",
               "--integrator", "rk4_projected", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    assert "drift: linear momentum" in out.stdout
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["integrator"] == "rk4_projected" and summary["samples"] == 101
    assert summary["drift"]["energy"] < 1e-12
    with (tmp_path / "trajectory.csv").open() as f:
        rows = list(csv.reader(f))
    assert rows[0][:7] == ["t_s", "x0", "y0", "theta0", "j1", "j2", "j3"]
    assert len(rows) == 102 and float(rows[-1][0]) == pytest.approx(1.0)


def test_cli_bad_input_is_one_line_exit_2(tmp_path: Path) -> None:
    out = _cli("simulate", str(ROBOTS / "paper_3link.toml"), "--q0", "1,2", "--out", str(tmp_path))
    assert out.returncode == 2
    assert out.stderr.strip() == "error: `q0` has length 2, expected 6"
    out = _cli("robot", "info", str(tmp_path / "missing.toml"))
    assert out.returncode == 2 and "cannot be read" in out.stderr


def test_results_have_named_fields_and_to_dict(paper: Robot) -> None:
    r = paper.simulate(paper.neutral_configuration(), tau=[0.1, 0.0, 0.0], duration_s=0.01)
    d = r.to_dict()
    assert set(d) == {"t", "q", "v", "ee", "com", "linear_momentum", "angular_momentum", "energy", "work", "drift"}
    assert set(d["drift"]) == {"linear_momentum", "angular_momentum", "energy", "energy_relative", "com"}
    assert json.loads(json.dumps(d))["q"][0] == [0.0] * 6
    m = paper.momentum(paper.neutral_configuration(), np.ones(6)).to_dict()
    assert set(m) == {"linear", "angular_origin", "angular_com", "com", "com_velocity"}


def test_cli_simulate_with_a_torque_table(tmp_path: Path) -> None:
    table = tmp_path / "tau.csv"
    table.write_text("j1,j2,j3\n" + "\n".join("0.5,0,0" if i < 50 else "0,0,0" for i in range(100)) + "\n")
    out = _cli("simulate", str(ROBOTS / "paper_3link.toml"), "--duration-s", "0.2", "--tau-csv", str(table),
               "--record-every", "1", "--out", str(tmp_path / "run"))
    assert out.returncode == 0, out.stderr
    with (tmp_path / "run" / "trajectory.csv").open() as f:
        rows = list(csv.DictReader(f))
    work = [float(r["work_j"]) for r in rows]
    assert work[50] > 0 and work[-1] == pytest.approx(work[50], rel=1e-12)  # torque only in the first 50 steps
    bad = tmp_path / "bad.csv"
    bad.write_text("0.5,x,0\n")
    out = _cli("simulate", str(ROBOTS / "paper_3link.toml"), "--tau-csv", str(bad), "--out", str(tmp_path / "r2"))
    assert out.returncode == 2 and "every torque must be a number" in out.stderr
