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


class Columns:
    """Column ranges of a ``trajectory.csv`` for an arm of ``n`` joints, written out from the
    issue's layout: t, base pose (3), base velocity (3), q, dq, ddq, tau (n each), ee (2),
    min_clearance."""

    def __init__(self, n: int) -> None:
        self.n = n
        self.base_q = slice(1, 4)
        self.base_v = slice(4, 7)
        self.q = slice(7, 7 + n)
        self.dq = slice(7 + n, 7 + 2 * n)
        self.ddq = slice(7 + 2 * n, 7 + 3 * n)
        self.tau = slice(7 + 3 * n, 7 + 4 * n)
        self.ee = slice(7 + 4 * n, 9 + 4 * n)
        self.width = 10 + 4 * n

    def names(self) -> list[str]:
        """The header, by hand from the issue."""
        j = range(1, self.n + 1)
        return (["t", "base_x", "base_y", "base_theta", "base_vx", "base_vy", "base_omega"]
                + [f"q{k}" for k in j] + [f"dq{k}" for k in j] + [f"ddq{k}" for k in j]
                + [f"tau{k}" for k in j] + ["ee_x", "ee_y", "min_clearance"])


def replay(sc: ff.CaptureScenario, data: np.ndarray) -> tuple[ff.SimulationResult, float]:
    """Forward simulation of the full dynamics from the CSV's first state under the CSV's torques
    alone (no feedback; linear between samples, evaluated at the middle of each integration step)."""
    c = Columns(sc.robot.n_joints)
    t = data[:, 0]
    q0 = np.concatenate([data[0, c.base_q], data[0, c.q]])
    v0 = np.concatenate([data[0, c.base_v], data[0, c.dq]])
    tau = data[:, c.tau]
    sub = 4
    dt = float(t[1] - t[0]) / sub
    steps = int(round(t[-1] / dt))
    mid = (np.arange(steps) + 0.5) * dt
    table = np.column_stack([np.interp(mid, t, tau[:, j]) for j in range(tau.shape[1])])
    sim = sc.robot.simulate(q0, v0, table, dt_s=dt, duration_s=steps * dt, integrator="rk4", record_every=sub)
    return sim, dt

