"""Independent reference implementations and comparison helpers for the tests.

Written from the textbook formulas (Corke, *Robotics, Vision and Control*), not from armkit.
"""

import numpy as np


def rotx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]], dtype=float)


def roty(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]], dtype=float)


def rotz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]], dtype=float)


ROT = {"x": rotx, "y": roty, "z": rotz}


def transl(x, y, z):
    T = np.eye(4)
    T[:3, 3] = [x, y, z]
    return T


def homog(R, t=(0.0, 0.0, 0.0)):
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = t
    return T


def skew_ref(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]], dtype=float)


def random_rotation(rng):
    """Uniform random rotation by QR of a Gaussian matrix (independent of armkit's sampler)."""
    A = rng.normal(size=(3, 3))
    Q, Rr = np.linalg.qr(A)
    Q = Q @ np.diag(np.sign(np.diag(Rr)))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    return Q


def assert_rot_close(R1, R2, atol=1e-12):
    np.testing.assert_allclose(np.asarray(R1), np.asarray(R2), rtol=0, atol=atol)


def dh_fk_ref(dh, q):
    """Independent DH product from elementary transforms (Corke RVC §7.1 / Craig §3.4).

    Returns the list of 4x4 frames [T0 (= base), T1, ..., Tn] and the tool pose.
    """
    T = dh.base.as_matrix()
    frames = [T.copy()]
    for link, qi in zip(dh.links, q, strict=True):
        var = (-qi if link.flip else qi) + link.offset
        theta = var if link.joint == "R" else link.theta
        d = var if link.joint == "P" else link.d
        if dh.mdh:
            A = (
                homog(rotx(link.alpha))
                @ transl(link.a, 0, 0)
                @ homog(rotz(theta))
                @ transl(0, 0, d)
            )
        else:
            A = (
                homog(rotz(theta))
                @ transl(0, 0, d)
                @ transl(link.a, 0, 0)
                @ homog(rotx(link.alpha))
            )
        T = T @ A
        frames.append(T.copy())
    return frames, T @ dh.tool.as_matrix()


def _stack(rows):
    """(N, 4, 4) homogeneous matrices from a 4x4 nested list of scalars or (N,) arrays."""
    n = max(np.size(x) for row in rows for x in row)
    return np.stack([np.stack([np.broadcast_to(x, (n,)) for x in row], -1) for row in rows], -2)


def dh_fk_ref_batch(dh, Q):
    """Tool poses (N, 4, 4) of the rows of Q by the same elementary transforms as dh_fk_ref.

    The textbook product of Rz(θ) Tz(d) Tx(a) Rx(α) (modified: Rx(α) Tx(a) Rz(θ) Tz(d)), each
    factor written out for a stack of angles; tests/test_helpers.py checks it against dh_fk_ref.
    """
    Q = np.atleast_2d(np.asarray(Q, float))
    one, zero = np.ones(len(Q)), np.zeros(len(Q))
    T = np.broadcast_to(dh.base.as_matrix(), (len(Q), 4, 4))
    for j, link in enumerate(dh.links):
        var = (-Q[:, j] if link.flip else Q[:, j]) + link.offset
        theta = var if link.joint == "R" else np.full(len(Q), link.theta)
        d = var if link.joint == "P" else np.full(len(Q), link.d)
        ct, st = np.cos(theta), np.sin(theta)
        Rz = _stack(
            [
                [ct, -st, zero, zero],
                [st, ct, zero, zero],
                [zero, zero, one, zero],
                [zero, zero, zero, one],
            ]
        )
        Tz = _stack(
            [
                [one, zero, zero, zero],
                [zero, one, zero, zero],
                [zero, zero, one, d],
                [zero, zero, zero, one],
            ]
        )
        Tx = transl(link.a, 0, 0)
        Rx = homog(rotx(link.alpha))
        A = Rx @ Tx @ Rz @ Tz if dh.mdh else Rz @ Tz @ Tx @ Rx
        T = T @ A
    return T @ dh.tool.as_matrix()


def dh_jacob0_ref(dh, q):
    """World Jacobian [v; w] of the tool by the textbook column formula.

    Standard DH: joint j moves about/along z_{j-1}; modified DH: about/along z_j.
    Revolute: [z x (p_tool - p_axis); z]; prismatic: [z; 0]; flipped joints negate z.
    """
    frames, T_tool = dh_fk_ref(dh, q)
    p = T_tool[:3, 3]
    J = np.zeros((6, dh.n))
    for j, link in enumerate(dh.links):
        F = frames[j + 1] if dh.mdh else frames[j]
        z = F[:3, 2] * (-1.0 if link.flip else 1.0)
        o = F[:3, 3]
        if link.joint == "R":
            J[:3, j] = np.cross(z, p - o)
            J[3:, j] = z
        else:
            J[:3, j] = z
    return J


def random_q_ref(dh, rng):
    lo, hi = dh.qlim
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    return rng.uniform(lo, hi)


def collides_along(robot, scene, Q, step):
    """Any state in collision along the polyline through Q, sampled at joint steps of at most
    ``step`` rad, by plain Pinocchio on the meshes (pinocchio.computeCollisions, not armkit's
    checks)."""
    import pinocchio as pin

    geom, gdata, _ = robot.collision.checks(scene).geometry
    model = robot.model.model
    data = model.createData()
    for a, b in zip(Q[:-1], Q[1:], strict=True):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        for s in np.linspace(0.0, 1.0, n + 1):
            if pin.computeCollisions(model, data, geom, gdata, a + s * (b - a), True):
                return True
    return False


def motion_fields(m):
    """What two motion checks of the same segment are compared on."""
    return (m.free, m.s, m.states, m.pairs)
