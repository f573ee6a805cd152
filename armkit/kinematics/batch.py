r"""Forward kinematics of many configurations at once, vectorised over the batch in NumPy.

A serial chain of 1-DoF joints is a product of fixed placements and joint motions,
:math:`{}^0T_j = {}^0T_{p(j)}\, M_j\, \exp(\hat\xi_j q_j)` (Pinocchio's ``oMi``, with ``M_j``
the joint placement in its parent and :math:`\xi_j` the joint axis in the joint frame). For a
revolute joint about the unit axis a, Rodrigues' formula gives
:math:`R(q) = I + \sin q\, [a]_\times + (1 - \cos q)\, [a]_\times^2`; a prismatic joint moves
by :math:`q\, a`. Written per joint over all N configurations, the batch costs a few NumPy
operations on (N, 3, 3) arrays per joint instead of N Python calls into Pinocchio, for
thousands of configurations at once (IK restart banks, workspace sampling).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..models.model import KinematicModel


def _joint_axes(km: KinematicModel) -> list[tuple[str, np.ndarray]]:
    """("R" or "P", unit axis in the joint frame) of every joint, cached on the model.

    Read off each joint's motion subspace, the column of its LOCAL joint Jacobian (the same
    at any q): ``[v; ω] = [0; a]`` for a revolute joint, ``[a; 0]`` for a prismatic one, so
    every 1-DoF joint type Pinocchio builds (aligned, unaligned, unbounded) is covered.
    """
    cached = km.cache.get("batch.joint_axes")
    if cached is not None:
        return cached
    import pinocchio as pin

    model = km.model
    data = model.createData()
    pin.computeJointJacobians(model, data, pin.neutral(model))
    out: list[tuple[str, np.ndarray]] = [("R", np.zeros(3))]  # the universe, unused
    for j in range(1, model.njoints):
        J = pin.getJointJacobian(model, data, j, pin.LOCAL).reshape(6, -1)  # (6,) when nv = 1
        S = J[:, model.joints[j].idx_v]
        v, w = S[:3], S[3:]
        if float(w @ w) > 0.5:
            out.append(("R", w / np.linalg.norm(w)))
        else:
            out.append(("P", v / np.linalg.norm(v)))
    km.cache["batch.joint_axes"] = out
    return out


def chain_arrays(km: KinematicModel) -> tuple[np.ndarray, np.ndarray] | None:
    """The model's joints as armkit's compiled kernels read them (``native/chain.h``), or None.

    ``joints`` (nj, 15) float64: each joint placement's rotation (row-major) and translation
    and the joint's unit axis; ``jint`` (nj, 3) int32: parent, kind (0 revolute, 1
    prismatic), q index. None when a joint has more than one coordinate (the kernels model
    1-DoF joints only). Cached on the model.
    """
    if "batch.chain_arrays" in km.cache:
        return km.cache["batch.chain_arrays"]
    model = km.model
    out = None
    if model.nq == model.nv and all(model.joints[j].nq == 1 for j in range(1, model.njoints)):
        axes = _joint_axes(km)
        joints = np.zeros((model.njoints, 15))
        jint = np.zeros((model.njoints, 3), dtype=np.int32)
        for j in range(1, model.njoints):
            M = model.jointPlacements[j]
            kind, a = axes[j]
            joints[j] = np.concatenate([np.ravel(M.rotation), M.translation, a])
            jint[j] = (model.parents[j], 0 if kind == "R" else 1, model.joints[j].idx_q)
        out = (joints, jint)
    km.cache["batch.chain_arrays"] = out
    return out


def _basis_to(a: np.ndarray) -> np.ndarray:
    """A rotation B with B e_z = a (the identity for a = e_z), so Rot(a, q) = B Rz(q) Bᵀ."""
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, a)
    s, c = float(np.linalg.norm(v)), float(a @ z)
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    K = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]]) / s
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def chain_placements(
    km: KinematicModel, Q: np.ndarray, fid: int, dtype: type = np.float64
) -> tuple[np.ndarray, np.ndarray]:
    """World rotation (N, 3, 3) and position (N, 3) of frame ``fid`` for each row of ``Q``.

    ``Q`` must already be a finite (N, nq) float array (no validation here). ``dtype``
    float32 halves the cost where 1e-6 relative accuracy is enough (IK restart seeds).
    Each joint turns about z of a basis B with B e_z = a, so its motion is a plane rotation
    of two columns;
    every product with a constant matrix is one BLAS call on the stacked (3N, 3) rotations
    (NumPy's batched matmul of small matrices is slow).
    """
    N = Q.shape[0]
    chain, F_rot, F_trans = _chain_to(km, fid, dtype)
    R: np.ndarray = np.tile(np.eye(3, dtype=dtype), (N, 1, 1))
    p: np.ndarray = np.zeros((N, 3), dtype=dtype)
    for i_q, prismatic, t, MB, Bt, a in chain:
        q: np.ndarray = Q[:, i_q].astype(dtype)
        Rs = R.reshape(3 * N, 3)
        p += (Rs @ t).reshape(N, 3)
        R = (Rs @ MB).reshape(N, 3, 3)  # R M (B), and for a revolute joint Rz(q), Bᵀ
        if prismatic:
            p += q[:, None] * (R.reshape(3 * N, 3) @ a).reshape(N, 3)
            continue
        c, s = np.cos(q)[:, None], np.sin(q)[:, None]
        x, y = R[:, :, 0].copy(), R[:, :, 1]
        R[:, :, 0] = c * x + s * y
        R[:, :, 1] = c * y - s * x
        if Bt is not None:
            R = (R.reshape(3 * N, 3) @ Bt).reshape(N, 3, 3)
    Rs = R.reshape(3 * N, 3)
    return (Rs @ F_rot).reshape(N, 3, 3), p + (Rs @ F_trans).reshape(N, 3)


def _chain_to(km: KinematicModel, fid: int, dtype: type) -> tuple[list, np.ndarray, np.ndarray]:
    """The constants of :func:`chain_placements` for frame ``fid`` in ``dtype``, cached.

    Per joint from the root to the frame's parent joint: (q index, prismatic, placement
    translation, rotation times the axis basis B (just the rotation for a prismatic joint),
    Bᵀ or None when B = I, axis); then the frame's placement in its joint.
    """
    cache = km.cache
    key = ("batch.chain_to", fid, np.dtype(dtype).str)
    found = cache.get(key)
    if found is not None:
        return found
    model = km.model
    frame = model.frames[fid]
    joints = []  # the joints from the root to the frame's parent joint
    j = frame.parentJoint
    while j > 0:
        joints.append(j)
        j = model.parents[j]
    axes = _joint_axes(km)
    chain: list[tuple[Any, ...]] = []
    for j in reversed(joints):
        M = model.jointPlacements[j]
        kind, a = axes[j]
        B = np.eye(3) if kind == "P" else _basis_to(a)
        chain.append(
            (
                model.joints[j].idx_q,
                kind == "P",
                M.translation.astype(dtype),
                (M.rotation @ B).astype(dtype),
                None if np.array_equal(B, np.eye(3)) else B.T.astype(dtype),
                a.astype(dtype),
            )
        )
    F = frame.placement
    found = cache[key] = (chain, F.rotation.astype(dtype), F.translation.astype(dtype))
    return found


def fk_many(km: KinematicModel, Q: np.ndarray, fid: int) -> np.ndarray:
    """(N, 4, 4) homogeneous matrices of frame ``fid`` for each row of a validated ``Q``."""
    R, p = chain_placements(km, Q, fid)
    out = np.zeros((Q.shape[0], 4, 4))
    out[:, :3, :3] = R
    out[:, :3, 3] = p
    out[:, 3, 3] = 1.0
    return out


def joint_placements(
    km: KinematicModel, Q: np.ndarray, dtype: type = np.float64
) -> tuple[np.ndarray, np.ndarray]:
    """World rotations (N, njoints, 3, 3) and origins (N, njoints, 3) of every joint frame.

    Index 0 is the universe (identity). The same recursion as :func:`chain_placements`, for
    all joints at once (Pinocchio numbers joints so that parents come first).
    """
    model = km.model
    N, nj = Q.shape[0], model.njoints
    axes = _joint_axes(km)
    R = np.empty((N, nj, 3, 3), dtype=dtype)
    p = np.empty((N, nj, 3), dtype=dtype)
    R[:, 0] = np.eye(3)
    p[:, 0] = 0.0
    for j in range(1, nj):
        M = model.jointPlacements[j]
        joint = model.joints[j]
        kind, a = axes[j]
        q: np.ndarray = Q[:, joint.idx_q].astype(dtype)
        Rp = np.ascontiguousarray(R[:, model.parents[j]])
        Rs = Rp.reshape(3 * N, 3)
        p[:, j] = p[:, model.parents[j]] + (Rs @ M.translation.astype(dtype)).reshape(N, 3)
        if kind == "P":
            Rj = (Rs @ M.rotation.astype(dtype)).reshape(N, 3, 3)
            p[:, j] += q[:, None] * (Rj.reshape(3 * N, 3) @ a.astype(dtype)).reshape(N, 3)
            R[:, j] = Rj
            continue
        B = _basis_to(a)
        Rj = (Rs @ (M.rotation @ B).astype(dtype)).reshape(N, 3, 3)
        c, s = np.cos(q)[:, None], np.sin(q)[:, None]
        x, y = Rj[:, :, 0].copy(), Rj[:, :, 1].copy()
        Rj[:, :, 0] = c * x + s * y
        Rj[:, :, 1] = c * y - s * x
        if not np.array_equal(B, np.eye(3)):
            Rj = (Rj.reshape(3 * N, 3) @ B.T.astype(dtype)).reshape(N, 3, 3)
        R[:, j] = Rj
    return R, p
