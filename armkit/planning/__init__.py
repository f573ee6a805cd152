"""Collision-free motion planning in joint space (OMPL is imported only here).

Part 5 of issue 13: :func:`plan` with OMPL's planners, the collision model's checks and
Ruckig timing; :class:`PlanResult`.
"""

from .planner import PLANNERS, PlanResult, plan

__all__ = ["PLANNERS", "PlanResult", "plan"]
