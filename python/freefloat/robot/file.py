"""The robot TOML file format (docs/robot-format.md) as pydantic models.

The schema checks structure and types (unknown keys, wrong types, missing fields, joint kinds)
and reports them with the file, key path and value. The physics of the values (mass > 0,
inertia symmetric positive definite and obeying the triangle inequality, parents that exist,
planar robots staying in the plane) is checked by the Rust core when the robot is built, with
errors naming the same key paths.
"""

from __future__ import annotations

from typing import Any, Literal

import pydantic
from pydantic import Field

from freefloat._toml import Finite, Str, StrictModel

# Every number in a robot file must be finite (the core checks the physics of the values).
Vec3 = tuple[Finite, Finite, Finite]
Mat3 = tuple[Vec3, Vec3, Vec3]


class ShapeFile(StrictModel):
    """A collision shape in the frame of its body: ``box`` (``size_m``) or ``capsule``
    (``radius_m``, ``length_m``; segment along the body x axis), centred at ``xyz_m``."""

    kind: Literal["box", "capsule"]
    size_m: Vec3 | None = None
    radius_m: Finite | None = None
    length_m: Finite | None = None
    xyz_m: Vec3 = (0.0, 0.0, 0.0)

    @pydantic.model_validator(mode="after")
    def _keys_of_kind(self) -> ShapeFile:
        # A key of the other kind is a mistake (a box has no radius), not something to ignore.
        own = {"box": ("size_m",), "capsule": ("radius_m", "length_m")}[self.kind]
        given = {k for k in ("size_m", "radius_m", "length_m") if getattr(self, k) is not None}
        if given - set(own):
            raise ValueError(f"a {self.kind} has {', '.join(own)} (and xyz_m); "
                             f"{', '.join(sorted(given - set(own)))} belong to another kind")
        if set(own) - given:
            raise ValueError(f"a {self.kind} needs {', '.join(own)}")
        return self


class BaseFile(StrictModel):
    """The base body; its frame has its origin at the base centre of mass."""

    mass_kg: Finite
    inertia_kg_m2: Mat3 = Field(description="about the base CoM, base axes, kg m^2")
    shape: ShapeFile | None = None


class LinkFile(StrictModel):
    """Mass properties of a link, in the link frame (the joint frame moved by the joint)."""

    mass_kg: Finite
    com_m: Vec3
    inertia_kg_m2: Mat3 = Field(description="about the link CoM, link axes, kg m^2")
    shape: ShapeFile | None = None


class JointFile(StrictModel):
    """One joint given explicitly; ``parent`` is ``base`` or an earlier joint."""

    name: Str
    parent: Str
    kind: Literal["revolute", "prismatic", "fixed"]
    xyz_m: Vec3 = (0.0, 0.0, 0.0)
    rpy_rad: Vec3 = (0.0, 0.0, 0.0)
    axis: Vec3 = (0.0, 0.0, 1.0)
    position_limits: tuple[Finite, Finite] | None = None
    velocity_limit: Finite | None = None
    torque_limit: Finite | None = None
    link: LinkFile


class DhRowFile(StrictModel):
    """One standard DH row ``Rz(θ + q) Tz(d) Tx(a) Rx(α)`` with the link it moves."""

    name: Str | None = None
    a_m: Finite
    alpha_rad: Finite = 0.0
    d_m: Finite = 0.0
    theta_rad: Finite = 0.0
    position_limits: tuple[Finite, Finite] | None = None
    velocity_limit: Finite | None = None
    torque_limit: Finite | None = None
    link: LinkFile


class DhFile(StrictModel):
    """A serial chain of DH rows mounted on the base at ``mount_xyz_m`` / ``mount_rpy_rad``."""

    mount_xyz_m: Vec3 = (0.0, 0.0, 0.0)
    mount_rpy_rad: Vec3 = (0.0, 0.0, 0.0)
    rows: list[DhRowFile] = Field(min_length=1)


class EeFile(StrictModel):
    """The end-effector frame on the link of joint ``parent``."""

    parent: Str
    xyz_m: Vec3 = (0.0, 0.0, 0.0)
    rpy_rad: Vec3 = (0.0, 0.0, 0.0)


class RobotFile(StrictModel):
    """A robot file: a free-floating base and either explicit ``joints`` or ``dh`` rows."""

    name: Str = ""
    kind: Literal["planar", "spatial"]
    base: BaseFile
    joints: list[JointFile] = []
    dh: DhFile | None = None
    ee: EeFile | None = None

    def to_core_dict(self) -> dict[str, Any]:
        """The plain dict the Rust core reads (absent optional values are left out: the core's
        defaults are "no limit")."""
        return self.model_dump(mode="json", exclude_none=True)
