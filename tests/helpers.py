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
