"""Everything that touches Ruckig (the only module that imports it).

Ruckig (Berscheid & Kröger, "Jerk-limited real-time trajectory generation with arbitrary
target states", RSS 2021) computes time-optimal, jerk-limited state-to-state motions. The
community build sends intermediate waypoints to a cloud service, which armkit never uses:
waypoints are chained state-to-state segments. Ruckig ignores position limits, so results are
checked against them here (exactly, from Ruckig's own position extrema).
"""

from __future__ import annotations

import numpy as np
import ruckig

from ..errors import SolverError, TrajectoryError
from .core import Evaluator

_OK = (ruckig.Result.Working, ruckig.Result.Finished)


def state_to_state(
    p0: np.ndarray,
    v0: np.ndarray,
    a0: np.ndarray,
    p1: np.ndarray,
    v1: np.ndarray,
    a1: np.ndarray,
    vmax: np.ndarray,
    amax: np.ndarray,
    jmax: np.ndarray,
    min_duration: float | None = None,
) -> ruckig.Trajectory:
    """One time-optimal, time-synchronised Ruckig trajectory between two states.

    Raises:
        TrajectoryError: Ruckig rejects the input (its message is kept in ``details``).
        SolverError: Ruckig could not compute a trajectory for valid input.
    """
    n = len(p0)
    inp = ruckig.InputParameter(n)
    inp.current_position = p0.tolist()
    inp.current_velocity = v0.tolist()
    inp.current_acceleration = a0.tolist()
    inp.target_position = p1.tolist()
    inp.target_velocity = v1.tolist()
    inp.target_acceleration = a1.tolist()
    inp.max_velocity = vmax.tolist()
    inp.max_acceleration = amax.tolist()
    inp.max_jerk = jmax.tolist()
    if min_duration is not None:
        inp.minimum_duration = float(min_duration)
    traj = ruckig.Trajectory(n)
    otg = ruckig.Ruckig(n)
    try:
        result = otg.calculate(inp, traj)
    except ruckig.RuckigError as e:
        raise TrajectoryError(
            f"Ruckig rejected the request: {str(e).strip()}", details={"input": str(inp)}
        ) from e
    if result not in _OK:
        raise SolverError(
            f"Ruckig could not compute the trajectory ({result.name})",
            solver="ruckig",
            details={"result": result, "input": str(inp)},
        )
    return traj


def duration(traj: ruckig.Trajectory) -> float:
    """Total duration [s]."""
    return float(traj.duration)


def position_extrema(
    traj: ruckig.Trajectory,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Exact (min, max, t_min, t_max) of each DoF's position over the trajectory."""
    ext = traj.position_extrema
    return (
        np.array([e.min for e in ext]),
        np.array([e.max for e in ext]),
        np.array([e.t_min for e in ext]),
        np.array([e.t_max for e in ext]),
    )


def evaluator(traj: ruckig.Trajectory) -> Evaluator:
    """A vectorised exact evaluator built from the trajectory's piecewise-constant-jerk phases.

    Raises:
        SolverError: The numerical solver failed (the evidence is attached).
    """
    section = traj.profiles[-1] if len(traj.profiles) == 1 else None
    if section is None:  # pragma: no cover - armkit never asks for multi-section trajectories
        raise SolverError("unexpected multi-section Ruckig trajectory", solver="ruckig")
    rows = []  # per dof: (start, p, v, a, j) of each phase
    for prof in section:
        br, t0, phases = prof.brake, 0.0, []
        if br.duration > 0:
            bt, bp, bv, ba, bj = br.t, br.p, br.v, br.a, br.j  # each read copies the list
            for k in range(2):
                if bt[k] > 0:
                    phases.append((t0, bp[k], bv[k], ba[k], bj[k]))
                    t0 += bt[k]
        pt, pp, pv, pa, pj = prof.t, prof.p, prof.v, prof.a, prof.j
        for k in range(7):
            phases.append((t0, pp[k], pv[k], pa[k], pj[k]))
            t0 += pt[k]
        # after the last phase: hold the final state (constant velocity, no jerk)
        phases.append((t0, pp[7], pv[7], pa[7], 0.0))
        rows.append(phases)
    # Every dof gets as many phases, its hold repeated (same start, same values: the search
    # below picks the last of equal starts), so that one (n, width) array holds each field.
    width = max(len(r) for r in rows)
    table = np.array([r + [r[-1]] * (width - len(r)) for r in rows])  # (n, width, 5)
    st, p, v, a, j = (np.ascontiguousarray(table[:, :, f]).ravel() for f in range(5))
    first = np.arange(len(rows)) * width  # dof d's phases are st[first[d]:first[d] + width]
    # One sorted array of every dof's phase starts, dof d's shifted by d * span (more than the
    # trajectory lasts), so that one search finds each dof's phase at each time.
    offsets = np.arange(len(rows)) * 2.0 * (float(st.max()) + 1.0)
    shifted = st + np.repeat(offsets, width)

    def ev(tau: np.ndarray):
        # each dof's phase at each time: the last starting at or before it (flat indices)
        k = np.searchsorted(shifted, tau[:, None] + offsets, side="right") - 1
        np.clip(k, first, first + width - 1, out=k)
        h = tau[:, None] - st.take(k)
        jk, ak, vk = j.take(k), a.take(k), v.take(k)
        q = p.take(k) + h * (vk + h * (ak / 2.0 + h * jk / 6.0))
        return q, vk + h * (ak + h * jk / 2.0), ak + h * jk, jk

    return ev


def at_time(traj: ruckig.Trajectory, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Ruckig's own evaluation (used to cross-check the vectorised evaluator)."""
    p, v, a = traj.at_time(t)
    return np.array(p), np.array(v), np.array(a)
