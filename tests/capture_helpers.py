"""Shared by the capture tests: a minimal capture scenario file on the paper robot."""

from __future__ import annotations

import csv
import dataclasses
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


def csv_torque(t_rows: np.ndarray, tau_rows: np.ndarray, t: float) -> np.ndarray:
    """The written torque at time ``t`` as docs/capture-outputs.md defines it: between rows 2k and
    2k + 2 the quadratic through rows 2k, 2k + 1, 2k + 2 (written here from that definition)."""
    n = len(t_rows)
    i = int(np.clip(np.searchsorted(t_rows, t, side="right") - 1, 0, n - 2))
    j = min(i - i % 2, n - 3)
    t0, t1, t2 = t_rows[j:j + 3]
    w0 = (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2))
    w1 = (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2))
    w2 = (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1))
    return w0 * tau_rows[j] + w1 * tau_rows[j + 1] + w2 * tau_rows[j + 2]


@dataclasses.dataclass
class Replay:
    """An open-loop replay: times, configurations ``[x0, y0, θ0, q..]`` and velocities per row."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray


def replay(sc: ff.CaptureScenario, data: np.ndarray, sub: int | None = None) -> tuple[Replay, float]:
    """Forward simulation of the full dynamics from the CSV's first state under the CSV's torques
    alone (no feedback), with an integrator of this test suite: classic RK4 written here, ``sub``
    steps per row interval (default: steps of at most 5 ms), the accelerations from Pinocchio's ABA (not freefloat's dynamics),
    the torque interpolated as the docs say (:func:`csv_torque`). Returns the state at every row."""
    import pinocchio as pin

    from freefloat.robot.pinocchio_model import build

    pr = build(sc.robot.spec)
    model, pdata = pr.model, pr.data
    n = sc.robot.n_joints
    t = data[:, 0]
    if sub is None:
        sub = max(1, int(np.ceil((t[1] - t[0]) / 0.005 - 1e-9)))
    c = Columns(n)
    tau = data[:, c.tau]  # columns of docs/capture-outputs.md
    q = np.concatenate([data[0, c.base_q], data[0, c.q]])
    v = np.concatenate([data[0, c.base_v], data[0, c.dq]])

    def acc(tt: float, qq: np.ndarray, vv: np.ndarray) -> np.ndarray:
        full = np.zeros(model.nv)
        full[3:] = csv_torque(t, tau, tt)
        return np.array(pin.aba(model, pdata, qq, vv, full))

    qs, vs = [q.copy()], [v.copy()]
    for k in range(len(t) - 1):
        h = (t[k + 1] - t[k]) / sub
        for m in range(sub):
            t0 = t[k] + m * h
            a1 = acc(t0, q, v)
            q2, v2 = q + 0.5 * h * v, v + 0.5 * h * a1
            a2 = acc(t0 + 0.5 * h, q2, v2)
            q3, v3 = q + 0.5 * h * v2, v + 0.5 * h * a2
            a3 = acc(t0 + 0.5 * h, q3, v3)
            q4, v4 = q + h * v3, v + h * a3
            a4 = acc(t0 + h, q4, v4)
            q = q + h / 6 * (v + 2 * v2 + 2 * v3 + v4)
            v = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        qs.append(q.copy())
        vs.append(v.copy())
    return Replay(t=t.copy(), q=np.array(qs), v=np.array(vs)), float(t[1] - t[0]) / sub

