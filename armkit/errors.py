"""Every failure armkit raises, in one place.

All exceptions derive from :class:`ArmkitError`, so ``except armkit.ArmkitError`` catches anything
armkit raises on purpose. Where a built-in category fits, the class also derives from it
(``InvalidInput`` is a ``ValueError``, ``FrameNotFound`` a ``LookupError``), so generic
handlers keep working. Messages say what was wrong and what is allowed; solver failures
keep the evidence as attributes.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

__all__ = [
    "ArmkitError",
    "FrameNotFound",
    "InvalidInput",
    "ModelError",
    "NotSupported",
    "RobotNotFound",
    "SingularityError",
    "SolverError",
    "StorageError",
    "TrajectoryError",
]


def _names(available: Iterable[str], limit: int = 40) -> str:
    names = sorted(str(a) for a in available)
    if len(names) > limit:
        return ", ".join(names[:limit]) + f", ... ({len(names) - limit} more)"
    return ", ".join(names)


class ArmkitError(Exception):
    """Base class of every exception armkit raises on purpose."""


class InvalidInput(ArmkitError, ValueError):
    """An argument has the wrong shape, type or value (NaN, out of range, not a rotation, ...)."""


class NotSupported(ArmkitError, ValueError):
    """The request is valid in general but not for this object.

    For example closed-form IK on a robot that has none, or Asada manipulability without inertias.
    """


class SingularityError(ArmkitError, ArithmeticError):
    """A quantity is undefined at this configuration (e.g. an RPY rate Jacobian at pitch = ±π/2).

    Attributes:
        value: The value that made the quantity undefined, when there is one.
    """

    def __init__(self, message: str, value: Any = None):
        super().__init__(message)
        self.value = value


class FrameNotFound(ArmkitError, LookupError):
    """A frame (link, joint or tool frame) name is not in the model.

    Attributes:
        name: The requested name.
        available: The names that exist.
    """

    def __init__(self, name: str, available: Iterable[str], kind: str = "frame"):
        self.name = name
        self.available = tuple(sorted(str(a) for a in available))
        super().__init__(
            f"{kind} {name!r} is not in the model; available: {_names(self.available)}"
        )

    def __str__(self) -> str:  # LookupError would add quotes around the message
        return str(self.args[0])


class RobotNotFound(ArmkitError, LookupError):
    """A robot name is neither a bundled robot nor an example-robot-data robot.

    Attributes:
        name: The requested name.
        available: The names that can be loaded.
    """

    def __init__(self, name: str, available: Iterable[str]):
        self.name = name
        self.available = tuple(sorted(str(a) for a in available))
        super().__init__(f"unknown robot {name!r}; available: {_names(self.available, limit=80)}")

    def __str__(self) -> str:
        return str(self.args[0])


class ModelError(ArmkitError):
    """A robot description (DH table or URDF) is malformed or cannot be loaded."""


class NativeBuildError(ArmkitError, ImportError):
    """armkit's compiled core does not match its sources (an editable install not rebuilt).

    The message names the changed files and the command that rebuilds the core.
    """


class SolverError(ArmkitError):
    """A numerical solver (QP, Ruckig, ...) failed; the evidence is kept.

    Attributes:
        solver: Name of the solver that failed.
        details: Whatever the solver returned or raised (problem, result, exception).
    """

    def __init__(self, message: str, solver: str = "", details: Any = None):
        super().__init__(message)
        self.solver = solver
        self.details = details


class StorageError(ArmkitError, OSError):
    """A file armkit reads or writes is busy, damaged, not armkit's, or cannot be written.

    The message names the file and says what to do (delete it, pass ``overwrite=True``,
    free disk space, wait for the other process).
    """


class TrajectoryError(ArmkitError):
    """A trajectory cannot be computed, sampled or combined as requested.

    Attributes:
        details: Evidence (limit violations, solver result), when there is any.
    """

    def __init__(self, message: str, details: Any = None):
        super().__init__(message)
        self.details = details
