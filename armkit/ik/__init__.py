"""Inverse kinematics: numerical (QP, hard limits), closed form, paths, resolved-rate control."""

from .analytic import solve_analytic
from .copies import copies_within_limits, nearest_copies
from .numerical import SOLVERS, parse_mask, pose_error, solve_box_qp, solve_ik
from .path import ik_batch, ik_path
from .result import REASONS, AnalyticSolution, IKPathResult, IKResult
from .rrmc import ResolvedRateController, RRMCResult, RRMCStep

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
