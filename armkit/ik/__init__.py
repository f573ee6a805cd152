"""Inverse kinematics: numerical (QP, hard limits), closed form, paths, resolved-rate control."""

import importlib
from typing import TYPE_CHECKING, Any

from .analytic import solve_analytic
from .copies import copies_within_limits, nearest_copies
from .numerical import SOLVERS, parse_mask, pose_error, solve_box_qp, solve_ik
from .result import REASONS, AnalyticSolution, IKResult

if TYPE_CHECKING:
    from .path import ik_batch, ik_path
    from .path_result import IKPathResult
    from .rrmc import ResolvedRateController, RRMCResult, RRMCStep

# paths, batches and resolved-rate control load on first use: robot.ik's first call waits for
# less (PEP 562)
_LAZY = {
    "IKPathResult": ".path_result",
    "ik_batch": ".path",
    "ik_path": ".path",
    "ResolvedRateController": ".rrmc",
    "RRMCResult": ".rrmc",
    "RRMCStep": ".rrmc",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'armkit.ik' has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


__all__ = [
    "REASONS",
    "SOLVERS",
    "AnalyticSolution",
    "IKPathResult",
    "IKResult",
    "RRMCResult",
    "RRMCStep",
    "ResolvedRateController",
    "copies_within_limits",
    "ik_batch",
    "ik_path",
    "nearest_copies",
    "parse_mask",
    "pose_error",
    "solve_analytic",
    "solve_box_qp",
    "solve_ik",
]
