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
attributes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._validation import as_points, as_scalar, as_seed
from ..errors import InvalidInput
from ..spatial import SE3
from ..spatial._math import fibonacci_sphere

#: The most IK requests one map may take (about a 2.5 cm map of a 1 m arm at 50 x 1).
MAX_REQUESTS = 200_000_000


def _count(v: object, name: str, hi: int = 10_000) -> int:
    if not isinstance(v, (int, np.integer)) or isinstance(v, bool) or not 1 <= v <= hi:
        raise InvalidInput(f"{name} must be an integer in [1, {hi}], got {v!r:.80}")
    return int(v)


def sphere_directions(n: int) -> np.ndarray:
    """(n, 3) unit vectors spread uniformly over the sphere (the Fibonacci lattice).

    Raises:
        InvalidInput: ``n`` not an integer in [1, 1,000,000].
    """
    return fibonacci_sphere(_count(n, "n", 1_000_000))


def orientation_set(n_orientations: int, n_spins: int, approach_axis: int = 2) -> np.ndarray:
    """(n_orientations * n_spins, 3, 3) tool rotations.

    The approach axis along each direction (pointing inwards: minus the lattice vector),
    turned about it by the spins.

    Raises:
        InvalidInput: Counts that are not integers in [1, 10,000], or an axis not 0, 1 or 2.
    """
    n_orientations, n_spins = _count(n_orientations, "n_orientations"), _count(n_spins, "n_spins")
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
    """

    centers: np.ndarray
    index: np.ndarray
    manipulability: np.ndarray
    resolution: float
    extent: float
    rotations: np.ndarray
    meta: dict[str, Any] = field(default_factory=dict)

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

    def index_at(self, point: object) -> float | np.ndarray:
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
        first, second = {"x": "yz", "y": "xz", "z": "xy"}[axis]
        ax.set_xlabel(f"{first} [m]")
        ax.set_ylabel(f"{second} [m]")
        ax.set_title(f"{self.meta.get('robot', '')}: {axis} = {value:g} m")
        ax.set_aspect("equal")
        return ax

    def save(self, path: str | Path) -> Path:
        """Write the map to an HDF5 file (the settings as attributes); returns the path.

        Raises:
            InvalidInput: ``path`` is not a str or Path.
        """
        import h5py

        p = _as_path(path)
        with h5py.File(p, "w") as f:
            for name in ("centers", "index", "manipulability", "rotations"):
                f.create_dataset(name, data=getattr(self, name), compression="gzip")
            f.attrs["resolution"] = self.resolution
            f.attrs["extent"] = self.extent
            for k, v in self.meta.items():
                f.attrs[k] = v
        return p

    @classmethod
    def load(cls, path: str | Path) -> ReachabilityMap:
        """Read a map written by :meth:`save`.

        Raises:
            InvalidInput: The file cannot be read or is not a reachability map.
        """
        import h5py

        p = _as_path(path)
        try:
            with h5py.File(p, "r") as f:
                data = {
                    k: np.array(f[k]) for k in ("centers", "index", "manipulability", "rotations")
                }
                attrs = dict(f.attrs)
            res, ext = float(attrs.pop("resolution")), float(attrs.pop("extent"))
        except (OSError, KeyError, ValueError, TypeError) as e:
            raise InvalidInput(f"cannot read a reachability map from {str(p)!r}: {e}") from e
        meta = {k: (v.item() if hasattr(v, "item") else v) for k, v in attrs.items()}
        return cls(data["centers"], data["index"], data["manipulability"], res, ext,
                   data["rotations"], meta)  # fmt: skip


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
    rng: int = 0,
    chunk_size: int | None = None,
    ik_options: dict[str, Any] | None = None,
    prune: bool = True,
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
        path: An HDF5 file: progress is checkpointed there after every chunk, a run with
            the same settings resumes from it without recomputing finished chunks, and the
            finished map is saved there.
        progress: Show a progress bar.
        rng: Int seed: request k is solved with seed ``rng + k``.
        chunk_size: Requests per chunk (default: 1,000 to 100,000).
        ik_options: Options for the numerical IK of robots without a closed form (default
            ``max_restarts=5``: an unreachable pose costs six attempts).
        prune: Flood-fill from the reachable region instead of solving every voxel (see
            the module docstring); ``meta["requests_saved"]`` says how many that saved.

    Raises:
        InvalidInput: Bad settings, or more than ``MAX_REQUESTS`` IK requests.
    """
    from .. import __version__
    from ..robot import Robot

    if not isinstance(robot, Robot):
        raise InvalidInput(f"robot must be an armkit Robot, got {type(robot).__name__}")
    res = as_scalar(resolution, "resolution")
    if not 1e-3 <= res <= 10.0:
        raise InvalidInput(f"resolution must be in [0.001, 10] m, got {res}")
    n_orientations, n_spins = _count(n_orientations, "n_orientations"), _count(n_spins, "n_spins")
    as_seed(rng)
    for name, v in (("progress", progress), ("prune", prune)):
        if not isinstance(v, (bool, np.bool_)):
            raise InvalidInput(f"{name} must be True or False, got {v!r:.80}")
    if path is not None and not isinstance(path, (str, Path)):
        raise InvalidInput(f"path must be a file path (str or Path) or None, got {path!r:.80}")
    if ik_options is not None and not isinstance(ik_options, dict):
        raise InvalidInput(f"ik_options must be a dict of solve_ik options, got {ik_options!r:.80}")
    tools = _tool_positions(robot) if extent is None or prune else None  # the fill seeds too
    ext = _extent(tools, res) if extent is None else as_scalar(extent, "extent")
    if not res <= ext <= 100.0:
        raise InvalidInput(f"extent must be in [resolution, 100] m, got {ext}")
    ext = math.ceil(ext / res - 1e-9) * res  # whole voxels
    n_req = round(2.0 * ext / res) ** 3 * int(n_orientations) * int(n_spins)
    if n_req > MAX_REQUESTS:
        raise InvalidInput(
            f"the map needs {n_req:,} IK requests (at most {MAX_REQUESTS:,}); use a coarser "
            "resolution, a smaller extent or fewer orientations"
        )
    centers = voxel_centers(res, ext)
    rotations = orientation_set(int(n_orientations), int(n_spins), robot.model.approach_axis)
    from .backends import reach_chunk, run_chunks

    n_rot = len(rotations)
    init = {
        "model": robot.model.init_args(), "analytic": robot._analytic_solver(),
        "rotations": rotations, "options": {"max_restarts": 5, **(ik_options or {})},
        "rng": int(rng), "n": round(2.0 * ext / res), "resolution": res, "extent": ext,
    }  # fmt: skip

    def solve(voxels: np.ndarray) -> None:
        """Solve some voxels into ok/best/done, checkpointing after every chunk.

        Request k (voxel i, rotation j: k = i n_rot + j) always gets seed rng + k; chunks
        hold whole voxels, so a checkpoint never splits one.
        """
        requests = (voxels[:, None] * n_rot + np.arange(n_rot)[None, :]).ravel()

        def finished(first: int, answers: list) -> None:
            ids = voxels[first // n_rot : (first + len(answers)) // n_rot]
            ok[ids] = np.array([a for a, _ in answers], dtype=bool).reshape(len(ids), n_rot)
            best[ids] = np.array([m for _, m in answers], dtype=float).reshape(len(ids), n_rot)
            done[ids] = True
            _checkpoint(path, settings, ok, best, done, rows=ids)

        run_chunks(
            reach_chunk, requests, init, backend=backend, client=client, size=chunk_size,
            progress=progress, label="reachability", on_chunk=finished, align=n_rot,
        )  # fmt: skip

    M = len(centers)
    settings = {
        "robot": robot.name, "tool_frame": robot.tool_frame, "resolution": res, "extent": ext,
        "n_orientations": int(n_orientations), "n_spins": int(n_spins), "rng": int(rng),
        "pruned": bool(prune),
    }  # fmt: skip
    ok, best, done = _resume(path, settings, M, n_rot)
    _checkpoint(path, settings, ok, best, done)  # the whole arrays once; then chunk rows
    n = round(2.0 * ext / res)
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
    index = 100.0 * ok.mean(axis=1)
    with np.errstate(all="ignore"):
        manip = np.where(ok.any(axis=1), np.max(np.where(ok, best, -np.inf), axis=1), np.nan)
    meta = {
        "robot": robot.name,
        "tool_frame": robot.tool_frame,
        "n_orientations": int(n_orientations),
        "n_spins": int(n_spins),
        "rng": int(rng),
        "orientation_sampling": "Fibonacci lattice, approach axis inwards, equal spins",
        "armkit_version": __version__,
        "pruned": bool(prune),
        "requests": int(done.sum()) * n_rot,
        "requests_saved": int((~done).sum()) * n_rot,
    }
    rmap = ReachabilityMap(centers, index, manip, res, ext, rotations, meta)
    if path is not None:
        rmap.save(path)
        _checkpoint(path, settings, ok, best, done)  # a rerun with these settings is instant
    return rmap


def _resume(path, settings, M, n_rot):
    """(reached, best, done) from a checkpoint at ``path`` with the same settings.

    Fresh arrays when there is none (or it was made with other settings).
    """
    ok, best = np.zeros((M, n_rot), dtype=bool), np.full((M, n_rot), np.nan)
    done = np.zeros(M, dtype=bool)
    if path is None or not Path(path).exists():
        return ok, best, done
    import h5py

    try:
        with h5py.File(Path(path), "r") as f:
            same = all(_same(f.attrs.get(k), v) for k, v in settings.items())
            if same and "done" in f and f["done"].shape == (M,):
                return np.array(f["ok"]), np.array(f["best"]), np.array(f["done"])
    except OSError:
        pass
    return ok, best, done


def _same(a: Any, b: Any) -> bool:
    if a is None:
        return False
    if isinstance(b, float):
        return bool(np.isclose(float(a), b))
    return (a.item() if hasattr(a, "item") else a) == b


def _checkpoint(path, settings, ok, best, done, rows=None) -> None:
    """Write the progress so far to ``path`` (what a resumed run starts from).

    With ``rows`` (increasing voxel indices) only those rows are written, so a checkpoint
    costs what its chunk solved, not the size of the map.
    """
    if path is None:
        return
    import h5py

    with h5py.File(Path(path), "a") as f:
        for name, data in (("ok", ok), ("best", best), ("done", done)):
            if rows is not None and name in f and f[name].shape == data.shape:
                f[name][rows] = data[rows]
                continue
            if name in f:
                del f[name]
            f.create_dataset(name, data=data)
        for k, v in settings.items():
            f.attrs[k] = v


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
