"""freefloat: motion planning for free-floating space robots.

The heavy computation lives in the Rust core (``freefloat._core``); this package adds scenario
files, plotting, the command line and reports. Units are SI and every array names its frame.
"""

from __future__ import annotations

from freefloat._core import __version__
from freefloat.errors import (
    DimensionMismatchError,
    FreefloatError,
    InvalidInputError,
    InvalidInertiaError,
    InvalidMassError,
    InvalidParameterError,
    JointOutOfLimitsError,
    NonFiniteError,
    NotPositiveDefiniteError,
    ScenarioError,
    UnknownJointKindError,
    UnknownParentError,
)
from freefloat.robot import Drift, Kinematics, Momentum, ReducedKinematicsResult, Robot, SimulationResult

__all__ = [
    "__version__",
    "DimensionMismatchError",
    "FreefloatError",
    "InvalidInputError",
    "InvalidInertiaError",
    "InvalidMassError",
    "InvalidParameterError",
    "JointOutOfLimitsError",
    "NonFiniteError",
    "NotPositiveDefiniteError",
    "Drift",
    "Kinematics",
    "Momentum",
    "ReducedKinematicsResult",
    "Robot",
    "SimulationResult",
    "ScenarioError",
    "UnknownJointKindError",
    "UnknownParentError",
]
