"""Shared by the capture tests: a minimal capture scenario file on the paper robot."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

import freefloat as ff

ROOT = Path(__file__).parent.parent

#: A capture scenario body (after the `robot` line) that loads and plans.
BASE = """
name = "t"
[start]
joints_rad = [-1.4, 0.6, 0.6]
[grasp]
point_m = [1.55, 0.9]
"""


def write_scenario(tmp_path: Path, text: str) -> Path:
    """Writes ``text`` as a capture scenario on robots/paper_3link.toml; returns its path."""
    p = tmp_path / "s.toml"
    p.write_text(f'robot = "{ROOT / "robots" / "paper_3link.toml"}"\n' + text)
    return p


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    """Header and rows of a ``trajectory.csv``."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


def replay(sc: ff.CaptureScenario, data: np.ndarray) -> tuple[ff.SimulationResult, float]:
    """Forward simulation of the full dynamics from the CSV's first state under the CSV's torques
    alone (no feedback; linear between samples, evaluated at the middle of each integration step)."""
    t = data[:, 0]
    q0 = np.concatenate([data[0, 1:4], data[0, 7:10]])
    v0 = np.concatenate([data[0, 4:7], data[0, 10:13]])
    tau = data[:, 16:19]
    sub = 4
    dt = float(t[1] - t[0]) / sub
    steps = int(round(t[-1] / dt))
    mid = (np.arange(steps) + 0.5) * dt
    table = np.column_stack([np.interp(mid, t, tau[:, j]) for j in range(tau.shape[1])])
    sim = sc.robot.simulate(q0, v0, table, dt_s=dt, duration_s=steps * dt, integrator="rk4", record_every=sub)
    return sim, dt

