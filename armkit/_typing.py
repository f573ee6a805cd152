"""The type aliases of armkit's signatures (for editors and mypy; nothing here runs).

``ArrayLike`` (NumPy's) is what an array parameter accepts: a list, a tuple, an array; armkit
validates its shape and values and says what was wrong. ``RNGLike`` is what every ``rng``
parameter accepts.
"""

from __future__ import annotations

from typing import Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: A float64 array, as armkit returns them.
FloatArray = NDArray[np.float64]

#: A seed (an int >= 0), a NumPy Generator, or None (seed 0): the ``rng`` of every call.
#: (The Generator by name: a first IK needs nothing of ``np.random``, which is slow to load.)
RNGLike = Union[int, np.integer, "np.random.Generator", None]

__all__ = ["ArrayLike", "FloatArray", "NDArray", "RNGLike"]
