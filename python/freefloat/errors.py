"""Exceptions raised by freefloat.

Every error freefloat raises is a :class:`FreefloatError`. Errors caused by bad arguments or bad
files also subclass :class:`ValueError`, so ``except ValueError`` keeps working. Planner outcomes
(timeout, no solution) are never exceptions: they are the ``status`` of a result.

The native module maps each variant of the Rust ``freefloat::Error`` enum to the class of the
same role here, by name (see ``crates/freefloat-py/src/error.rs``).
"""

from __future__ import annotations


class FreefloatError(Exception):
    """Base class of every exception raised by freefloat."""


class InvalidInputError(FreefloatError, ValueError):
    """An argument, option or file value is not allowed (base of the specific input errors)."""


class InvalidParameterError(InvalidInputError):
    """A parameter is outside its allowed range; the message names the field, value and range."""


class NonFiniteError(InvalidInputError):
    """A NaN or infinite number was given where a finite one is needed."""


class DimensionMismatchError(InvalidInputError):
    """An array has the wrong length or shape."""


class ScenarioError(InvalidInputError):
    """A scenario or robot file is malformed: the message names the file, the key path and the value."""

    def __init__(self, file: str, key_path: str, value: object, problem: str) -> None:
        self.file = file
        self.key_path = key_path
        self.value = value
        self.problem = problem
        super().__init__(f"{file}: `{key_path}` = {value!r}: {problem}")


class InvalidMassError(InvalidInputError):
    """A body mass is not a finite number > 0 kg; the message names the field and the value."""


class InvalidInertiaError(InvalidInputError):
    """An inertia tensor is not symmetric positive definite or violates the triangle inequality."""


class UnknownJointKindError(InvalidInputError):
    """A joint kind other than revolute, prismatic or fixed."""


class UnknownParentError(InvalidInputError):
    """A joint or the end effector names a parent that is not ``base`` nor an earlier joint."""


class JointOutOfLimitsError(InvalidInputError):
    """A joint position is outside its position limits."""


class NotPositiveDefiniteError(FreefloatError):
    """A mass matrix (H or H_b) is not positive definite: a degenerate model or a numerical breakdown."""


class UnknownPlannerError(InvalidInputError):
    """A planner name that does not exist; the message lists the known planners."""


class UnknownOptionError(InvalidInputError):
    """An option key the chosen planner does not have; the message lists its keys."""


class OptionTypeError(InvalidInputError):
    """An option given a value of the wrong type (a string where a number is expected, ...)."""


class PlannerBugError(FreefloatError):
    """A planner produced a path that failed the exact check: a bug in freefloat, please report."""


class OutputPathError(InvalidInputError):
    """An output path (``--out``, ``--json``, ``--plot`` or a ``write`` folder) that cannot or may
    not receive the outputs: the message names the option, the path and what is allowed."""

    def __init__(self, option: str, path: str, problem: str) -> None:
        self.option = option
        self.path = path
        self.problem = problem
        super().__init__(f"`{option}` {path!r}: {problem}")


class PeerError(FreefloatError):
    """A benchmark peer (the OMPL program of ``--peers ompl``) is missing or failed; the message
    says what is missing and how to build it."""
