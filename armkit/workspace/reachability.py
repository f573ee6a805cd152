r"""Reachability maps (Zacharias et al. 2007; Makhal and Goins 2018, "Reuleaux").

A box of half-size ``extent`` around the robot's base is cut into cubic voxels of side
``resolution``. At each voxel centre the tool is asked to take ``n_orientations x n_spins``
poses: its approach axis along each of ``n_orientations`` directions spread uniformly over the
sphere (a Fibonacci lattice: the golden-angle spiral, whose points cover equal areas to within
:math:`O(1/N)`), pointing *into* the voxel from outside, each turned about that axis by
``n_spins`` equally spaced angles. Every pose is one IK request on the chosen back end (where
the robot has a closed form, its answer, exact and immediate; otherwise the numerical IK with
a bounded number of restarts); the voxel's reachability index
is :math:`D = 100\,R / N`, R of its N poses solved, and its manipulability the largest
Yoshikawa measure among the solutions.

**Pruning** (the default): the voxels are solved in waves, a flood fill that starts from the
voxels holding the tool positions of 2,000 random configurations and spreads to the 26
neighbours of every voxel found reachable; voxels the fill never reaches are left at 0
without being solved, and ``meta["requests_saved"]`` counts the requests that saved. An arm's
reachable region is connected, and it is entered from every seed, so the pruned map equals
the full one (tested).

Request k (voxel i, rotation j: k = i N + j) is solved with seed ``rng + k``, so a map does not
depend on the back end, the chunking or the pruning, and :meth:`ReachabilityMap.poses` gives
back exactly the poses that were solved.
Maps are saved to HDF5 (h5py) with the settings, the robot and the armkit version as
attributes, and with a fingerprint of everything the answer depends on (the robot's URDF or
DH table, its limits and locked joints, the tool frame, the IK options, the map settings and
the file format): a run resumes only from a checkpoint with the same fingerprint, and says
what differs otherwise. Files are written atomically, carry a checksum, and are locked while
a run writes them (:mod:`armkit.workspace.store`).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import __version__
from .._typing import RNGLike
from .._validation import as_count, as_points, as_scalar, as_seed
from ..errors import InvalidInput, StorageError
from ..robot import Robot
from ..spatial import SE3
from ..spatial._math import fibonacci_sphere
from . import store
from .backends import reach_chunk, run_chunks

#: The most IK requests one map may take (about a 2.5 cm map of a 1 m arm at 50 x 1).
MAX_REQUESTS = 200_000_000
#: The most voxels along an axis a map file may declare (its arrays stay below
#: store.MAX_ARRAY_BYTES).
MAX_VOXELS_PER_AXIS = 1000
#: Checkpoints are written at most this often [s] (and never taking more than a tenth of
#: the run): a kill loses at most the chunks since the last one; an exception or Ctrl-C
#: writes one on the way out.
CHECKPOINT_INTERVAL = 2.0
#: What each part of a map's fingerprint covers (named when a resume is refused).
FINGERPRINT = {
    "fp_robot": "the robot (its URDF or DH table)",
    "fp_limits": "the joint limits",
    "fp_locked": "the locked joints",
    "fp_tool": "the tool frame",
    "fp_ik": "the IK options",
    "fp_map": "the map settings",
    "fp_format": "armkit's map format version",
}
_MAP_ARRAYS = ("centers", "index", "manipulability", "rotations")


def sphere_directions(n: int) -> np.ndarray:
    """(n, 3) unit vectors spread uniformly over the sphere (the Fibonacci lattice).

    Raises:
        InvalidInput: ``n`` not an integer in [1, 1,000,000].
    """
    return fibonacci_sphere(as_count(n, "n", 1_000_000))


def orientation_set(n_orientations: int, n_spins: int, approach_axis: int = 2) -> np.ndarray:
    """(n_orientations * n_spins, 3, 3) tool rotations.

    The approach axis along each direction (pointing inwards: minus the lattice vector),
    turned about it by the spins.

    Raises:
        InvalidInput: Counts that are not integers in [1, 10,000], or an axis not 0, 1 or 2.
    """
    n_orientations, n_spins = (
        as_count(n_orientations, "n_orientations"),
        as_count(n_spins, "n_spins"),
    )
    ok = isinstance(approach_axis, (int, np.integer)) and not isinstance(approach_axis, bool)
    if not ok or approach_axis not in (0, 1, 2):
        raise InvalidInput(f"approach_axis must be 0, 1 or 2 (x, y, z), got {approach_axis!r:.80}")
    out = []
    for d in -sphere_directions(n_orientations):
        # a right-handed frame with its third column along d
        helper = np.array([1.0, 0.0, 0.0]) if abs(d[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        x = np.cross(helper, d)
        x /= np.linalg.norm(x)
        y = np.cross(d, x)
        for j in range(n_spins):
            a = 2.0 * math.pi * j / n_spins
            xs, ys = math.cos(a) * x + math.sin(a) * y, -math.sin(a) * x + math.cos(a) * y
            cols = {2: (xs, ys, d), 0: (d, xs, ys), 1: (ys, d, xs)}[approach_axis]
            out.append(np.column_stack(cols))
    return np.array(out)


@dataclass
class ReachabilityMap:
    """A computed map (see the module docstring); build it with :func:`reachability_map`.

    Attributes:
        centers: (M, 3) voxel centres in the base frame [m].
        index: (M,) reachability index, 0-100.
        manipulability: (M,) best Yoshikawa manipulability found (NaN where unreachable).
        resolution: Voxel side [m].
        extent: Half-size of the box [m].
        rotations: (N, 3, 3) the tool rotations tried at every voxel.
        meta: The settings and provenance (robot, tool frame, seed, armkit version, ...).
        fingerprint: Hashes of what the map depends on (``FINGERPRINT`` names the parts).
    """

    centers: np.ndarray
    index: np.ndarray
    manipulability: np.ndarray
    resolution: float
    extent: float
    rotations: np.ndarray
    meta: dict[str, Any] = field(default_factory=dict)
    fingerprint: dict[str, str] = field(default_factory=dict)

    def poses(self, i: int) -> list[SE3]:
        """The SE3 targets of voxel ``i``, exactly those that were solved.

        Raises:
            InvalidInput: ``i`` not a voxel index.
        """
        if (
            not isinstance(i, (int, np.integer))
            or isinstance(i, bool)
            or not 0 <= i < len(self.index)
        ):
            raise InvalidInput(f"i must be a voxel index in [0, {len(self.index) - 1}], got {i!r}")
        c = self.centers[int(i)]
        return [SE3._trusted_rt(R, c.copy()) for R in self.rotations]

    @property
    def shape(self) -> tuple[int, int, int]:
        """Voxels along x, y, z."""
        n = round(2.0 * self.extent / self.resolution)
        return (n, n, n)

    def index_at(self, point: ArrayLike) -> float | np.ndarray:
        """The reachability index of the voxel containing ``point`` [m] (0 outside the box).

        ``point`` may be one (3,) point (a float back) or (K, 3) points (a (K,) array back).

        Raises:
            InvalidInput: ``point`` is not a finite (3,) or (K, 3) array.
        """
        P, single = as_points(point, 3, "point")
        n = self.shape[0]
        out = np.zeros(len(P))
        near = np.all(np.abs(P) <= self.extent, axis=1)  # far points never reach the division
        k = np.floor((P[near] + self.extent) / self.resolution).astype(np.int64)
        inside = np.all((k >= 0) & (k < n), axis=1)
        kk = k[inside]
        out[np.flatnonzero(near)[inside]] = self.index[(kk[:, 0] * n + kk[:, 1]) * n + kk[:, 2]]
        return float(out[0]) if single else out

    def layer(self, axis: str = "z", value: float = 0.0) -> tuple[np.ndarray, tuple]:
        """The (n, n) indices of the voxel layer containing ``value`` [m] along ``axis``.

        Rows run along the second remaining axis and columns along the first (``x``-``y``
        for ``axis="z"``, ``x``-``z`` for ``"y"``, ``y``-``z`` for ``"x"``), ready for
        ``imshow(..., origin="lower", extent=extent)``; also returns that extent
        (left, right, bottom, top) [m].

        Raises:
            InvalidInput: ``axis`` not one of x, y, z, or ``value`` outside the box.
        """
        if not isinstance(axis, str) or axis not in ("x", "y", "z"):
            raise InvalidInput(f"axis must be 'x', 'y' or 'z', got {axis!r}")
        v = as_scalar(value, "value")
        n, e = self.shape[0], self.extent
        k = math.floor((v + e) / self.resolution) if abs(v) <= e else -1
        if not 0 <= k < n:
            raise InvalidInput(f"value must be inside the box [{-e:g}, {e:g}) m, got {v:g}")
        grid = self.index.reshape(n, n, n)  # x, y, z
        cut = {"x": grid[k, :, :], "y": grid[:, k, :], "z": grid[:, :, k]}[axis]
        return cut.T.copy(), (-e, e, -e, e)

    def plot_slice(self, axis: str = "z", value: float = 0.0, ax: Any = None) -> Any:
        """Draw a layer of the map (colour = reachability index, 0-100); returns the axes.

        Raises:
            InvalidInput: As :meth:`layer`.
        """
        import matplotlib.pyplot as plt

        image, extent = self.layer(axis, value)
        if ax is None:
            _, ax = plt.subplots(figsize=(5.5, 4.5))
        shown = np.ma.masked_equal(image, 0.0)  # unreachable voxels left blank
        im = ax.imshow(shown, origin="lower", extent=extent, cmap="viridis", vmin=0, vmax=100)
        ax.figure.colorbar(im, ax=ax, label="reachability index D [%]")
        first, second = {"x": ("y", "z"), "y": ("x", "z"), "z": ("x", "y")}[axis]
        ax.set_xlabel(f"{first} [m]")
        ax.set_ylabel(f"{second} [m]")
        ax.set_title(f"{self.meta.get('robot', '')}: {axis} = {value:g} m")
        ax.set_aspect("equal")
        return ax

    def save(self, path: str | Path) -> Path:
        """Write the map to an HDF5 file (the settings as attributes); returns the path.

        Atomically, with a checksum (:mod:`armkit.workspace.store`).

        Raises:
            InvalidInput: ``path`` is not a str or Path.
            StorageError: The file cannot be written (the message says why).
        """
        p = _as_path(path)
        store.write(p, self._arrays(), self._attrs())
        return p

    def _arrays(self) -> dict[str, np.ndarray]:
        return {name: getattr(self, name) for name in _MAP_ARRAYS}

    def _attrs(self) -> dict[str, Any]:
        return {"resolution": self.resolution, "extent": self.extent, **self.meta,
                **self.fingerprint}  # fmt: skip

    @classmethod
    def load(cls, path: str | Path) -> ReachabilityMap:
        """Read a map written by :meth:`save` (or by :func:`reachability_map` with a path).

        What is read is checked before it is used: the checksum, each array's declared size
        against the bytes the file stores and ``store.MAX_ARRAY_BYTES``, the resolution
        (> 0) and extent (finite, at most ``MAX_VOXELS_PER_AXIS`` voxels a side), the
        arrays' shapes against them, and the indices (finite, in [0, 100]).

        Raises:
            InvalidInput: ``path`` is not a file path, or no file is there.
            StorageError: The file is damaged, torn, not a map armkit wrote, or its
                contents are out of range (the message says which, and to delete it).
        """
        p = _as_path(path)
        if not p.is_file():
            raise InvalidInput(f"no reachability map file at {str(p)!r}")
        arrays, attrs = store.read(p, _MAP_ARRAYS)
        res, ext = _checked_box(p, attrs)
        _check_map_arrays(p, arrays, round(2.0 * ext / res))
        fp = {k: attrs.pop(k) for k in list(attrs) if k.startswith("fp_")}
        meta = {k: v for k, v in attrs.items() if k not in ("resolution", "extent")}
        return cls(arrays["centers"], arrays["index"], arrays["manipulability"], res, ext,
                   arrays["rotations"], meta, fp)  # fmt: skip


def _checked_box(path: Path, attrs: dict[str, Any]) -> tuple[float, float]:
    """The file's (resolution, extent), or StorageError if they are not a map's."""
    try:
        res, ext = float(attrs["resolution"]), float(attrs["extent"])
    except (KeyError, TypeError, ValueError):
        raise StorageError(f"{str(path)!r} has no valid resolution and extent") from None
    if not (math.isfinite(res) and math.isfinite(ext) and res > 0.0 and ext > 0.0):
        raise StorageError(
            f"{str(path)!r}: resolution {res:g} and extent {ext:g} must be finite and > 0"
        )
    if 2.0 * ext / res > MAX_VOXELS_PER_AXIS + 0.5:
        raise StorageError(
            f"{str(path)!r}: {2.0 * ext / res:.0f} voxels a side, more than the "
            f"{MAX_VOXELS_PER_AXIS} a map file may declare (MAX_VOXELS_PER_AXIS)"
        )
    return res, ext


def _check_map_arrays(path: Path, a: dict[str, np.ndarray], n: int) -> None:
    """StorageError unless the map's arrays have the shapes and ranges of an n³ map."""
    M = n**3
    shapes = {"centers": (M, 3), "index": (M,), "manipulability": (M,)}
    for name, shape in shapes.items():
        if a[name].shape != shape or a[name].dtype.kind != "f":
            raise StorageError(
                f"{str(path)!r}: {name} must be a float array of shape {shape} for "
                f"{n}³ voxels, got {a[name].dtype} {a[name].shape}"
            )
    R = a["rotations"]
    if R.ndim != 3 or R.shape[1:] != (3, 3) or R.dtype.kind != "f" or not len(R):
        raise StorageError(f"{str(path)!r}: rotations must be (N, 3, 3), got {R.shape}")
    index = a["index"]
    if not (np.all(np.isfinite(index)) and np.all((index >= 0.0) & (index <= 100.0))):
        raise StorageError(f"{str(path)!r}: the reachability indices must be in [0, 100]")
    if not (np.all(np.isfinite(a["centers"])) and np.all(np.isfinite(R))):
        raise StorageError(f"{str(path)!r}: the voxel centres and rotations must be finite")


def _as_path(path: object) -> Path:
    if not isinstance(path, (str, Path)) or not str(path):
        raise InvalidInput(f"path must be a file path (str or Path), got {path!r:.80}")
    return Path(path)


def voxel_centers(resolution: float, extent: float) -> np.ndarray:
    """(n^3, 3) centres of the voxels of side ``resolution`` tiling [-extent, extent]^3.

    Ordered x slowest, z fastest.
    """
    n = round(2.0 * extent / resolution)
    axis = (np.arange(n) + 0.5) * resolution - extent
    X, Y, Z = np.meshgrid(axis, axis, axis, indexing="ij")
    return np.c_[X.ravel(), Y.ravel(), Z.ravel()]


def reachability_map(
    robot: Any,
    *,
    resolution: float,
    extent: float | None = None,
    n_orientations: int = 50,
    n_spins: int = 1,
    backend: str = "serial",
    client: Any = None,
    path: str | Path | None = None,
    progress: bool = True,
    rng: RNGLike = 0,
    chunk_size: int | None = None,
    ik_options: dict[str, Any] | None = None,
    prune: bool = True,
    overwrite: bool = False,
) -> ReachabilityMap:
    """The reachability map of ``robot`` (see the module docstring).

    Args:
        robot: The :class:`~armkit.Robot`.
        resolution: Voxel side [m].
        extent: Half-size of the box around the base [m] (default: the farthest tool
            position over 2,000 random configurations, plus one voxel, rounded up to whole
            voxels).
        n_orientations: Approach directions per voxel.
        n_spins: Rotations about each approach axis.
        backend: ``"serial"``, ``"processes"`` or ``"dask"`` (:mod:`armkit.workspace.backends`).
        client: A ``dask.distributed.Client`` for ``backend="dask"``.
        path: An HDF5 file: progress is checkpointed there (every ``CHECKPOINT_INTERVAL``
            seconds, and when the run stops on an exception or Ctrl-C), a run of the same
            map resumes from it without recomputing finished chunks, and the finished map
            is saved there. "The same map" is checked by fingerprint (robot, limits, locked
            joints, tool frame, IK options, settings, format): another map's file is
            refused, not mixed in. Writes are atomic; one process at a time per path.
        progress: Show a progress bar.
        rng: Seed (int), Generator (one seed is drawn from it) or None (0): request k is
            solved with seed ``rng + k``.
        chunk_size: Requests per chunk (default: 1,000 to 100,000).
        ik_options: Options for the numerical IK of robots without a closed form (default
            ``max_restarts=5``: an unreachable pose costs six attempts).
        prune: Flood-fill from the reachable region instead of solving every voxel (see
            the module docstring); ``meta["requests_saved"]`` says how many that saved.
        overwrite: Start over at ``path`` whatever it holds (the only way to replace
            another map's checkpoint, besides deleting the file).

    Raises:
        InvalidInput: Bad settings, or more than ``MAX_REQUESTS`` IK requests.
        StorageError: ``path`` holds another map's checkpoint (the message names what
            differs), a damaged or foreign file, or is being written by another process;
            or it cannot be written (permissions, a full disk). Raised before any IK
            solve where it can be known then.
    """
    res, n_orientations, n_spins = _check_settings(
        robot, resolution, n_orientations, n_spins, path, ik_options,
        progress=progress, prune=prune, overwrite=overwrite,
    )  # fmt: skip
    seed = as_seed(rng)
    ext, tools = _box(robot, res, extent, prune)
    n = round(2.0 * ext / res)
    n_req = n**3 * n_orientations * n_spins
    if n_req > MAX_REQUESTS:
        raise InvalidInput(
            f"the map needs {n_req:,} IK requests (at most {MAX_REQUESTS:,}); use a coarser "
            "resolution, a smaller extent or fewer orientations"
        )
    centers = voxel_centers(res, ext)
    rotations = orientation_set(n_orientations, n_spins, robot.model.approach_axis)
    options = {"max_restarts": 5, **(ik_options or {})}
    init = {
        "model": robot.model.init_args(), "analytic": robot._analytic_solver(),
        "rotations": rotations, "options": options,
        "rng": seed, "n": n, "resolution": res, "extent": ext,
    }  # fmt: skip
    settings = {
        "robot": robot.name, "tool_frame": robot.tool_frame, "resolution": res, "extent": ext,
        "n_orientations": n_orientations, "n_spins": n_spins, "rng": seed,
        "pruned": bool(prune),
    }  # fmt: skip
    fp = fingerprint(robot, settings, options, init["analytic"] is not None)
    run = (backend, client, chunk_size, progress)
    p = None if path is None else Path(path)
    with store.locked(p):
        ok, best, done = _checkpointed_solve(
            robot, init, tools, prune, p, fp, settings, overwrite, run
        )
        rmap = _finished(robot, centers, rotations, res, ext, ok, best, done, settings, fp)
        if p is not None:
            store.write(p, {**rmap._arrays(), "ok": ok, "best": best, "done": done},
                        {**rmap._attrs(), **settings})  # fmt: skip
    return rmap


def _check_settings(
    robot: Any,
    resolution: float,
    n_orientations: int,
    n_spins: int,
    path: object,
    ik_options: object,
    **flags: object,
) -> tuple[float, int, int]:
    """(resolution [m], n_orientations, n_spins), checked with the other settings.

    Raises:
        InvalidInput: Not a Robot, a resolution outside [1 mm, 10 m], bad counts, flags,
            path or IK options.
    """
    if not isinstance(robot, Robot):
        raise InvalidInput(f"robot must be an armkit Robot, got {type(robot).__name__}")
    res = as_scalar(resolution, "resolution")
    if not 1e-3 <= res <= 10.0:
        raise InvalidInput(f"resolution must be in [0.001, 10] m, got {res}")
    n_orientations = as_count(n_orientations, "n_orientations")
    n_spins = as_count(n_spins, "n_spins")
    for name, v in flags.items():
        if not isinstance(v, (bool, np.bool_)):
            raise InvalidInput(f"{name} must be True or False, got {v!r:.80}")
    if path is not None and not isinstance(path, (str, Path)):
        raise InvalidInput(f"path must be a file path (str or Path) or None, got {path!r:.80}")
    if ik_options is not None and not isinstance(ik_options, dict):
        raise InvalidInput(f"ik_options must be a dict of solve_ik options, got {ik_options!r:.80}")
    return res, n_orientations, n_spins


def _box(
    robot: Any, res: float, extent: float | None, prune: bool
) -> tuple[float, np.ndarray | None]:
    """(the box's half-size [m] in whole voxels, the sampled tool positions or None).

    The tool positions size the box when ``extent`` is None and seed the flood fill.

    Raises:
        InvalidInput: An extent outside [resolution, 100 m].
    """
    if extent is None:
        found = _tool_positions(robot)
        return _whole_voxels(_extent(found, res), res), found
    ext = _whole_voxels(as_scalar(extent, "extent"), res)
    return ext, _tool_positions(robot) if prune else None


def _whole_voxels(ext: float, res: float) -> float:
    """``ext`` [m] in [res, 100 m], rounded up to whole voxels.

    Raises:
        InvalidInput: Outside the range.
    """
    if not res <= ext <= 100.0:
        raise InvalidInput(f"extent must be in [resolution, 100] m, got {ext}")
    return math.ceil(ext / res - 1e-9) * res


def _checkpointed_solve(robot, init, tools, prune, p, fp, settings, overwrite, run):
    """Resume from ``p``'s checkpoint (or start), solve what is left, checkpointing.

    Returns the (ok, best, done) arrays. A fresh file is written before any solve (a path
    that cannot be written says so now); on any exception, Ctrl-C included, what was solved
    is written for the next run.
    """
    n_voxels, n_rot = round(init["n"]) ** 3, len(init["rotations"])
    fresh = p is None or overwrite or not p.exists()
    ok, best, done = _resume(p, fp, n_voxels, n_rot, overwrite)
    progress_file = _Checkpoints(p, {**settings, **fp}, ok, best, done)
    if fresh:
        progress_file.write()  # (a file resumed from is left whole until the next write)
    try:
        _solve_all(robot, init, tools, prune, progress_file, *run)
    except BaseException:
        with contextlib.suppress(StorageError):
            progress_file.write()  # what was solved is kept for the next run
        raise
    return ok, best, done


def _solve_all(robot, init, tools, prune, progress_file, backend, client, chunk_size, progress):
    """Solve the voxels still to do, by flood fill from the tools' voxels or all of them."""
    ok, best, done = progress_file.ok, progress_file.best, progress_file.done
    n_rot, n = len(init["rotations"]), init["n"]
    res, ext = init["resolution"], init["extent"]

    def solve(voxels: np.ndarray) -> None:
        """Solve some voxels into ok/best/done, checkpointing when one is due.

        Request k (voxel i, rotation j: k = i n_rot + j) always gets seed rng + k; chunks
        hold whole voxels, so a checkpoint never splits one.
        """
        requests = (voxels[:, None] * n_rot + np.arange(n_rot)[None, :]).ravel()

        def finished(first: int, answers: list) -> None:
            ids = voxels[first // n_rot : (first + len(answers)) // n_rot]
            ok[ids] = np.array([a for a, _ in answers], dtype=bool).reshape(len(ids), n_rot)
            best[ids] = np.array([m for _, m in answers], dtype=float).reshape(len(ids), n_rot)
            done[ids] = True
            progress_file.due()

        run_chunks(
            reach_chunk, requests, init, backend=backend, client=client, size=chunk_size,
            progress=progress, label="reachability", on_chunk=finished, align=n_rot,
        )  # fmt: skip

    if prune:  # the fill's closure does not depend on the order, so a resumed fill ends alike
        seeds = _seeds(tools, res, ext)
        wave = np.union1d(seeds, _neighbours(np.flatnonzero(ok.any(axis=1) & done), n, done))
        wave = wave[~done[wave]]
        while len(wave):
            solve(wave)
            wave = _neighbours(wave[ok[wave].any(axis=1)], n, done)
    else:
        todo = np.flatnonzero(~done)
        if len(todo):
            solve(todo)


def _finished(robot, centers, rotations, res, ext, ok, best, done, settings, fp):
    """The map of the solved requests: indices, best manipulability, provenance."""
    n_rot = len(rotations)
    index = 100.0 * ok.mean(axis=1)
    with np.errstate(all="ignore"):
        manip = np.where(ok.any(axis=1), np.max(np.where(ok, best, -np.inf), axis=1), np.nan)
    meta = {
        "robot": robot.name,
        "tool_frame": robot.tool_frame,
        "n_orientations": settings["n_orientations"],
        "n_spins": settings["n_spins"],
        "rng": settings["rng"],
        "orientation_sampling": "Fibonacci lattice, approach axis inwards, equal spins",
        "armkit_version": __version__,
        "pruned": settings["pruned"],
        "requests": int(done.sum()) * n_rot,
        "requests_saved": int((~done).sum()) * n_rot,
    }
    return ReachabilityMap(centers, index, manip, res, ext, rotations, meta, dict(fp))


def _digest(value: Any) -> str:
    raw = value if isinstance(value, bytes) else json.dumps(value, sort_keys=True, default=repr)
    return hashlib.sha256(raw if isinstance(raw, bytes) else raw.encode()).hexdigest()[:20]


def fingerprint(
    robot: Any, settings: dict[str, Any], ik_options: dict[str, Any], closed_form: bool
) -> dict[str, str]:
    """The hashes of everything a map's answer depends on, by part (see ``FINGERPRINT``).

    The robot part hashes the URDF as armkit loaded it (a DH robot's generated URDF, so its
    table), the limits part the loaded limits, the IK part the options and whether the
    closed form answers.
    """
    km = robot.model
    return {
        "fp_robot": _digest(km.urdf.encode()),
        "fp_limits": _digest(np.concatenate([km.lower, km.upper]).tobytes()),
        "fp_locked": _digest(km.init_args()["locked_joints"] or {}),
        "fp_tool": _digest([km.tool_frame, km.approach_axis]),
        "fp_ik": _digest({"options": ik_options, "closed_form": closed_form}),
        "fp_map": _digest(settings),
        "fp_format": str(store.FORMAT),
    }


def _resume(path: Path | None, fp: dict[str, str], M: int, n_rot: int, overwrite: bool):
    """(reached, best, done) from the checkpoint at ``path``; fresh arrays when there is none.

    Raises:
        StorageError: The file is damaged, foreign, or another map's (naming what differs),
            unless ``overwrite``.
    """
    ok, best = np.zeros((M, n_rot), dtype=bool), np.full((M, n_rot), np.nan)
    done = np.zeros(M, dtype=bool)
    if path is None or overwrite or not path.exists():
        return ok, best, done
    arrays, attrs = store.read(path, ())
    differ = [label for key, label in FINGERPRINT.items() if attrs.get(key) != fp[key]]
    if differ:
        raise StorageError(
            f"{str(path)!r} holds the checkpoint of another map ({', '.join(differ)} "
            "differ); pass overwrite=True to start over on this path, or choose another path"
        )
    shapes = {"ok": ((M, n_rot), "b"), "best": ((M, n_rot), "f"), "done": ((M,), "b")}
    for name, (shape, kind) in shapes.items():
        a = arrays.get(name)
        if a is None or a.shape != shape or a.dtype.kind != kind:
            raise StorageError(
                f"{str(path)!r} has no valid {name!r} progress array for this map; delete it "
                "or pass overwrite=True"
            )
    return arrays["ok"], arrays["best"], arrays["done"]


class _Checkpoints:
    """The progress arrays of a run and when they were last written to its path."""

    def __init__(self, path: Path | None, attrs: dict[str, Any], ok, best, done):
        self.path, self.attrs = path, attrs
        self.ok, self.best, self.done = ok, best, done
        self._next = 0.0

    def write(self) -> None:
        """Write the progress now (atomically: the old checkpoint or this one survives)."""
        if self.path is None:
            return
        t0 = time.monotonic()
        store.write(self.path, {"ok": self.ok, "best": self.best, "done": self.done}, self.attrs)
        took = time.monotonic() - t0
        self._next = time.monotonic() + max(CHECKPOINT_INTERVAL, 10.0 * took)

    def due(self) -> None:
        """Write the progress if the last write is old enough (see ``CHECKPOINT_INTERVAL``)."""
        if self.path is not None and time.monotonic() >= self._next:
            self.write()


def _tool_positions(robot: Any) -> np.ndarray:
    """Tool positions of 2,000 random configurations (default_rng(0))."""
    gen = np.random.default_rng(0)
    Q = np.array([robot.random_q(gen) for _ in range(2000)])
    return robot.fk_batch(Q)[:, :3, 3]


def _seeds(tools: np.ndarray, res: float, ext: float) -> np.ndarray:
    """The voxels holding the sampled tool positions ``tools``: where the flood fill starts."""
    n = round(2.0 * ext / res)
    k = np.floor((tools + ext) / res).astype(int)
    k = k[np.all((k >= 0) & (k < n), axis=1)]
    return np.unique((k[:, 0] * n + k[:, 1]) * n + k[:, 2])


def _neighbours(voxels: np.ndarray, n: int, done: np.ndarray) -> np.ndarray:
    """The 26-neighbours of ``voxels`` in an n^3 grid not yet ``done``."""
    if not len(voxels):
        return voxels
    ijk = np.stack(np.unravel_index(voxels, (n, n, n)), axis=1)
    offsets = np.array([(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)])
    cand = (ijk[:, None, :] + offsets[None]).reshape(-1, 3)
    cand = cand[np.all((cand >= 0) & (cand < n), axis=1)]
    ids = np.unique(np.ravel_multi_index(cand.T, (n, n, n)))
    return ids[~done[ids]]


def _extent(tools: np.ndarray, res: float) -> float:
    """The farthest of the sampled tool positions ``tools``, plus one voxel."""
    return float(np.max(np.linalg.norm(tools, axis=1))) + res
