"""Capture planning: a free-floating arm reaching a grasp point (paper §4, Fig. 6).

Mirrors ``crates/freefloat/src/capture``. Modules: ``scenario`` (capture scenario files),
``planner`` (plan_capture and its result types), ``output`` (trajectory.csv, summary.json,
figures), ``plots`` and ``animation`` (figures and the GIF), ``generator`` (seeded capture
problems nobody tuned).
"""

from __future__ import annotations

from freefloat.capture.defaults import capture_defaults
from freefloat.capture.generator import GeneratedProblem, generate_capture_problems
from freefloat.capture.planner import (
    LAYERS,
    POLICIES,
    STATUSES,
    STOPPING_STAGE,
    CaptureResult,
    CaptureScenario,
    CaptureTree,
    EnergyMap,
    KinematicMaps,
    Pruned,
    SimulationTrace,
    Trajectory,
    TrajectoryCheck,
    Waypoints,
    file_names,
    is_capture_scenario,
    load_capture_scenario,
    plan_ablation,
    plan_capture,
)
from freefloat.capture.violations import violation_count

__all__ = [
    "GeneratedProblem",
    "generate_capture_problems",
    "LAYERS",
    "POLICIES",
    "STATUSES",
    "STOPPING_STAGE",
    "CaptureResult",
    "CaptureScenario",
    "CaptureTree",
    "EnergyMap",
    "KinematicMaps",
    "Pruned",
    "SimulationTrace",
    "Trajectory",
    "TrajectoryCheck",
    "Waypoints",
    "capture_defaults",
    "file_names",
    "is_capture_scenario",
    "load_capture_scenario",
    "plan_ablation",
    "plan_capture",
    "violation_count",
]
