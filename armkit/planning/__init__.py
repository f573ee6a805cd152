"""Collision-free motion planning in joint space (OMPL is imported only here).

:func:`plan` with OMPL's planners, the collision model's checks and
Ruckig timing; :class:`PlanResult`.
"""

from .planner import PLANNERS, PlanResult, plan

__all__ = ["PLANNERS", "PlanResult", "plan"]
