"""The free-floating robot: robot files, the native model (kinematics, momentum, dynamics,
simulation) and its Pinocchio twin used as the test oracle.

Mirrors ``crates/freefloat/src/model``. Modules: ``model`` (Robot and its results), ``file``
(robot TOML files), ``pinocchio_model`` (the same robot built in Pinocchio).
"""

from __future__ import annotations

from freefloat.robot.model import Drift, Kinematics, Momentum, ReducedKinematicsResult, Robot, SimulationResult

__all__ = ["Drift", "Kinematics", "Momentum", "ReducedKinematicsResult", "Robot", "SimulationResult"]
