"""Builds a Pinocchio model of a freefloat robot file, independently of freefloat's Rust core.

Requires the optional ``pin`` package (a test extra). Used as the oracle of the tests
(tests/test_pinocchio_oracle.py) and by ``freefloat bench dynamics`` for Pinocchio's timings.

Only the parsed file (pydantic ``RobotFile``) is shared with freefloat: placements, DH frames and
the end effector are computed here from their definitions with Pinocchio's own SE3/RPY, so an
error in freefloat's DH conversion or kinematics cannot hide in the oracle.

Coordinates (docs/conventions.md, "Pinocchio"):
- planar base: joints PX, PY, RZ in series (massless PX/PY bodies); ``q = [x, y, θ, …]`` and
  ``v = [ẋ, ẏ, θ̇, …]`` are exactly freefloat's, so T = identity;
- spatial base: a free-flyer whose frame is the base CoM frame; Pinocchio's configuration
  ``[x, y, z, qx, qy, qz, qw, …]`` equals freefloat's, but its velocity is in the LOCAL base frame,
  ``v_pin = T v`` with ``T = blockdiag(Rᵀ, Rᵀ, 1)`` (R = base→inertial), and
  ``a_pin = T a + Ṫ v`` with ``Ṫ v = [−ω_l × v_l; 0; 0]`` (``ω_l = Rᵀ ω0``, ``v_l = Rᵀ v0``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin  # optional dependency: import this module only when `pin` is installed

from freefloat.robot.file import RobotFile


def se3(xyz, rpy) -> pin.SE3:
    return pin.SE3(pin.rpy.rpyToMatrix(*[float(a) for a in rpy]), np.array(xyz, dtype=float))


def dh_offset_se3(theta: float) -> pin.SE3:
    """Rz(θ): the fixed offset of a DH row, before the joint turns (docs/robot-format.md: the link
    frame is the joint frame turned by θ + q)."""
    return pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, theta), np.zeros(3))


def dh_distal_se3(a: float, alpha: float, d: float) -> pin.SE3:
    """Tz(d) · Tx(a) · Rx(α): from a DH row's link frame to the next joint."""
    tz = pin.SE3(np.eye(3), np.array([0.0, 0.0, d]))
    tx = pin.SE3(np.eye(3), np.array([a, 0.0, 0.0]))
    rx = pin.SE3(pin.rpy.rpyToMatrix(alpha, 0.0, 0.0), np.zeros(3))
    return tz * tx * rx


@dataclass
class PinRobot:
    model: pin.Model
    data: pin.Data
    ee_frame: int
    spatial: bool
    nvb: int

    def T(self, q: np.ndarray) -> np.ndarray:
        """v_pin = T v."""
        nv = self.model.nv
        t = np.eye(nv)
        if self.spatial:
            rt = pin.Quaternion(q[6], q[3], q[4], q[5]).normalized().matrix().T
            t[:3, :3] = rt
            t[3:6, 3:6] = rt
        return t

    def Tdot_v(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Ṫ v: the extra term of a_pin = T a + Ṫ v."""
        out = np.zeros(self.model.nv)
        if self.spatial:
            rt = pin.Quaternion(q[6], q[3], q[4], q[5]).normalized().matrix().T
            v_l, w_l = rt @ v[:3], rt @ v[3:6]
            out[:3] = -np.cross(w_l, v_l)
        return out


def build(spec: RobotFile) -> PinRobot:
    model = pin.Model()
    model.gravity = pin.Motion.Zero()
    spatial = spec.kind == "spatial"
    if spatial:
        base = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base")
    else:
        jx = model.addJoint(0, pin.JointModelPX(), pin.SE3.Identity(), "base_x")
        jy = model.addJoint(jx, pin.JointModelPY(), pin.SE3.Identity(), "base_y")
        base = model.addJoint(jy, pin.JointModelRZ(), pin.SE3.Identity(), "base_theta")
    b = spec.base
    model.appendBodyToJoint(base, pin.Inertia(b.mass_kg, np.zeros(3), np.array(b.inertia_kg_m2)), pin.SE3.Identity())

    # (name, parent, kind, placement in parent link frame, axis, link)
    joints = []
    ee_parent, ee_placement = None, None
    if spec.dh is not None:
        placement = se3(spec.dh.mount_xyz_m, spec.dh.mount_rpy_rad)
        parent = "base"
        for i, row in enumerate(spec.dh.rows):
            name = row.name or f"j{i + 1}"
            placement = placement * dh_offset_se3(row.theta_rad)
            joints.append((name, parent, "revolute", placement, np.array([0.0, 0.0, 1.0]), row.link))
            placement = dh_distal_se3(row.a_m, row.alpha_rad, row.d_m)
            parent = name
        ee_parent, ee_placement = parent, placement
    else:
        for j in spec.joints:
            joints.append((j.name, j.parent, j.kind, se3(j.xyz_m, j.rpy_rad), np.array(j.axis, dtype=float), j.link))
    if spec.ee is not None:
        ee_parent, ee_placement = spec.ee.parent, se3(spec.ee.xyz_m, spec.ee.rpy_rad)

    # name -> (pinocchio joint id, placement of the link frame in that joint's frame)
    table = {"base": (base, pin.SE3.Identity())}
    for name, parent, kind, placement, axis, link in joints:
        pj, offset = table[parent]
        m = offset * placement
        inertia = pin.Inertia(link.mass_kg, np.array(link.com_m), np.array(link.inertia_kg_m2))
        if kind == "fixed":
            model.appendBodyToJoint(pj, inertia, m)
            table[name] = (pj, m)
            continue
        axis = axis / np.linalg.norm(axis)
        jm = pin.JointModelRevoluteUnaligned(axis) if kind == "revolute" else pin.JointModelPrismaticUnaligned(axis)
        jid = model.addJoint(pj, jm, m, name)
        model.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
        table[name] = (jid, pin.SE3.Identity())
    pj, offset = table[ee_parent]
    fid = model.addFrame(pin.Frame("ee", pj, offset * ee_placement, pin.FrameType.OP_FRAME))
    return PinRobot(model, model.createData(), fid, spatial, 6 if spatial else 3)
