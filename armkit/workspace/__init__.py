"""Workspace analyses at scale, and the batch back ends they run on (serial, processes, Dask).

See :mod:`armkit.workspace.backends`.
"""

from .backends import BACKENDS, run_chunks

__all__ = ["BACKENDS", "run_chunks"]
