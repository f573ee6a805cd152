"""Result records of the IK solvers (a path's: :mod:`armkit.ik.path_result`)."""

from __future__ import annotations

from dataclasses import FrozenInstanceError, dataclass
from typing import NamedTuple

import numpy as np

#: Every value ``IKResult.reason`` can take, and what it means.
REASONS: dict[str, str] = {
    "converged": "the FK error of q is within both tolerances",
    "max_iterations": "the iteration cap was reached without converging",
    "max_restarts": "every allowed restart was used without converging",
    "timeout": "the time budget ran out before convergence",
    "in collision": (
        "every configuration found on the target is in collision (the request's feasibility "
        "test, e.g. robot.ik(..., scene=...)); ``collisions`` lists the pairs at q"
    ),
    "unreachable-looking": (
        "every attempt stalled at a non-zero error (a local minimum): the target is probably "
        "outside the workspace or behind the joint limits"
    ),
}


# A dataclass (fields(), replace()) whose methods are written out: generating them costs 0.8 ms
# at import, which a user's first robot.ik would wait for.
@dataclass(init=False, repr=False, eq=False)
class IKResult:
    """The outcome of one IK request.

    ``q`` is always finite and inside the joint limits, even when ``success`` is False (then it
    is the best configuration found). ``success`` is computed from the FK error of ``q``, never
    from a solver flag.

    Attributes:
        q: (nq,) joint coordinates [rad or m]; continuous joints wrapped into [-π, π).
        success: Both errors are within their tolerances.
        position_error: Distance between the frame origin and the target [m] (masked rows only).
        rotation_error: Rotation angle between the frame and the target [rad] (with a rotation
            mask: the norm of the kept rotation-vector components).
        iterations: Iterations used, all attempts together.
        restarts: Attempts started from a new random configuration.
        reason: One of ``REASONS`` (e.g. "converged", "timeout", "unreachable-looking").
        duration: Wall time of the solve [s].
        collisions: With ``reason == "in collision"``: the colliding pairs at ``q`` (link or
            object names), when the caller's check names them.
    """

    q: np.ndarray
    success: bool
    position_error: float
    rotation_error: float
    iterations: int
    restarts: int
    reason: str
    duration: float
    collisions: tuple[tuple[str, str], ...] = ()

    def __init__(
        self,
        q: np.ndarray,
        success: bool,
        position_error: float,
        rotation_error: float,
        iterations: int,
        restarts: int,
        reason: str,
        duration: float,
        collisions: tuple[tuple[str, str], ...] = (),
    ) -> None:
        set_ = object.__setattr__  # frozen: __setattr__ refuses
        set_(self, "q", q)
        set_(self, "success", success)
        set_(self, "position_error", position_error)
        set_(self, "rotation_error", rotation_error)
        set_(self, "iterations", iterations)
        set_(self, "restarts", restarts)
        set_(self, "reason", reason)
        set_(self, "duration", duration)
        set_(self, "collisions", collisions)
        q.flags.writeable = False

    def __setattr__(self, name: str, value: object) -> None:
        raise FrozenInstanceError(f"cannot assign to field {name!r} (IKResult is frozen)")

    def __delattr__(self, name: str) -> None:
        raise FrozenInstanceError(f"cannot delete field {name!r} (IKResult is frozen)")

    def __eq__(self, other: object) -> bool:
        if other.__class__ is not self.__class__:
            return NotImplemented
        return np.array_equal(self.q, other.q) and all(
            getattr(self, f) == getattr(other, f) for f in _SCALAR_FIELDS
        )

    __hash__ = None  # type: ignore[assignment]  # q is an array

    def __repr__(self) -> str:
        shown = np.where(np.abs(self.q) < 5e-5, 0.0, self.q)  # no "-0." from round-off
        q = np.array2string(shown, precision=4, separator=", ", suppress_small=True)
        return (
            f"IKResult(success={self.success}, reason={self.reason!r}, q={q}, "
            f"position_error={self.position_error:.3g} m, "
            f"rotation_error={self.rotation_error:.3g} rad, iterations={self.iterations}, "
            f"restarts={self.restarts}, duration={1e3 * self.duration:.3g} ms)"
        )

    def __reduce__(self):
        # q as a list of floats (exact): a pickled batch of results is then one stream, not
        # one out-of-band buffer per result (Dask ships those one by one, each with a header)
        fields = (self.success, self.position_error, self.rotation_error, self.iterations,
                  self.restarts, self.reason, self.duration, self.collisions)  # fmt: skip
        return (_ik_result, (self.q.tolist(), *fields))


_SCALAR_FIELDS = ("success", "position_error", "rotation_error", "iterations", "restarts",
                  "reason", "duration", "collisions")  # fmt: skip


def _ik_result(q: list[float], *fields) -> IKResult:
    return IKResult(np.array(q, dtype=float), *fields)


class AnalyticSolution(NamedTuple):
    """One closed-form IK solution.

    Attributes:
        name: The configuration, e.g. ``"elbow_up"`` or ``"right-up-noflip"``.
        q: (nq,) joint coordinates.
    """

    name: str
    q: np.ndarray
