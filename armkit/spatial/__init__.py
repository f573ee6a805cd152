"""Pose types shared by the arm and mobile modules: :class:`SO3`, :class:`SE3`, :class:`SE2`.

Also the small helpers :func:`skew`, :func:`vex` and :func:`wrap_angle`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_matrix, as_vector
from . import _math
from .se2 import SE2, wrap_angle
from .se3 import SE3
from .so3 import EULER_SEQUENCES, NORMALIZE_TOL, ORTHONORMAL_TOL, SO3

__all__ = [
    "EULER_SEQUENCES",
    "NORMALIZE_TOL",
    "ORTHONORMAL_TOL",
    "SE2",
    "SE3",
    "SO3",
    "skew",
    "vex",
    "wrap_angle",
]


def skew(v: ArrayLike) -> np.ndarray:
    """The 3x3 skew-symmetric matrix ``[v]x`` of a (3,) vector, so that ``[v]x u = v × u``.

    Raises:
        InvalidInput: ``v`` is not a finite (3,) vector.
    """
    return _math.skew(as_vector(v, 3, "v"))


def vex(S: object) -> np.ndarray:
    """The (3,) vector of a 3x3 skew-symmetric matrix, the inverse of :func:`skew`.

    For a matrix that is only nearly skew-symmetric (a finite-difference ``Ṙ Rᵀ``, say), the
    vector of its skew-symmetric part ``(S - Sᵀ)/2`` is returned, which is the least-squares
    answer.

    Raises:
        InvalidInput: ``S`` is not a finite 3x3 matrix.
    """
    M = as_matrix(S, (3, 3), "S")
    return 0.5 * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])
