"""Forward kinematics on a :class:`~armkit.models.model.KinematicModel` (Pinocchio underneath)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from .._deprecation import by_keyword
from .._parallel import resolve_backend, run_chunks
from ..errors import InvalidInput
from ..models.model import KinematicModel, as_model, worker_model
from ..spatial import SE3
from ..spatial.se3 import _new, _set_T

_ndarray = np.ndarray
_F64 = np.dtype(np.float64)
_isfinite = math.isfinite
_forward = pin.forwardKinematics
_update_frame = pin.updateFramePlacement


def fk(km: KinematicModel, q: ArrayLike, *positional: Any, frame: str | None = None) -> SE3:
    """``T_world_frame`` at configuration ``q``.

    Args:
        km: The model.
        q: (nq,) joint coordinates [rad or m].
        *positional: The keyword-only parameters below, by position: the old spelling,
            deprecated (a ``DeprecationWarning``; removed in 0.3).
        frame: Frame name; None for the tool frame.

    Returns:
        The frame's pose in the world (the URDF root).

    Raises:
        InvalidInput: ``q`` has the wrong shape or is not finite.
        FrameNotFound: Unknown frame (the message lists the frames).
    """
    if positional:
        (frame,) = by_keyword(positional, "fk", frame=(frame, None))
    # The common case (a float64 array of the right shape, all finite) is checked inline: this
    # function is the hot path of IK and trajectory loops.
    if km.__class__ is not KinematicModel:
        km = as_model(km)
    if not (
        q.__class__ is _ndarray
        and q.dtype is _F64
        and q.shape == km._shape
        and _isfinite(sum(q.tolist()))
    ):
        q = km.check_q(q)
    fid = km.tool_frame_id if frame is None else km.frame_id(frame)
    model = km.model
    data = km.data
    _forward(model, data, q)
    T = _new(SE3)
    _set_T(T, _update_frame(model, data, fid).homogeneous)
    return T


def fk_frames(km: KinematicModel, q: ArrayLike, frames: list[str]) -> dict[str, SE3]:
    """Poses of several frames from one FK pass, as ``{name: T_world_frame}``.

    Raises:
        InvalidInput: Bad ``q``, or ``frames`` not a list of names.
        FrameNotFound: Unknown frame.
    """
    km = as_model(km)
    qv = km.check_q(q)
    if isinstance(frames, (str, bytes)) or not isinstance(frames, (list, tuple)):
        raise InvalidInput(f"frames must be a list of frame names, got {type(frames).__name__}")
    ids = [km.frame_id(f) for f in frames]
    model, data = km.model, km.data
    pin.forwardKinematics(model, data, qv)
    return {
        f: SE3._trusted(pin.updateFramePlacement(model, data, i).homogeneous)
        for f, i in zip(frames, ids, strict=True)
    }


def fk_batch(
    km: KinematicModel,
    Q: ArrayLike,
    *positional: Any,
    frame: str | None = None,
    backend: str | None = None,
    client: Any = None,
    chunk_size: int | None = None,
    workers: int | None = None,
) -> np.ndarray:
    """``T_world_frame`` for each row of ``Q`` (N, nq), as an (N, 4, 4) array.

    In this process by default: one validation for the whole batch, then a tight loop over
    Pinocchio calls. ``backend``, ``client``, ``chunk_size`` and ``workers`` send it out in
    chunks instead, as :func:`armkit.ik.path.ik_batch` does (the rule of
    :func:`armkit._parallel.resolve_backend`).

    Raises:
        InvalidInput: Bad ``Q`` or back end.
        FrameNotFound: Unknown frame.
    """
    if positional:
        (frame,) = by_keyword(positional, "fk_batch", frame=(frame, None))
    km = as_model(km)
    where = resolve_backend(backend, client, workers)
    Qv = km.check_Q(Q)
    fid = km.frame_id(frame)
    if where != "serial" or chunk_size is not None:
        rows = run_chunks(
            fk_chunk,
            list(Qv),
            {"model": km.init_args(), "frame": frame},
            backend=where,
            client=client,
            workers=workers,
            size=chunk_size,
            label="FK",
        )
        return np.array(rows).reshape(-1, 4, 4)
    model, data = km.model, km.data
    out = np.empty((Qv.shape[0], 4, 4))
    fkin, upd = pin.forwardKinematics, pin.updateFramePlacement
    for i, qi in enumerate(Qv):
        fkin(model, data, qi)
        out[i] = upd(model, data, fid).homogeneous
    return out


def fk_chunk(init: dict[str, Any], rows: Sequence[Any]) -> list:
    """FK of one chunk of configurations (vectorised): a list of 4x4 arrays."""
    km = worker_model(init["model"])
    return list(fk_batch(km, np.asarray(rows), frame=init["frame"]))
