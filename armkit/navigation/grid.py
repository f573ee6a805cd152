r"""Occupancy grids: the map every navigation planner works on (Corke, *RVC*, ch. 5).

A grid is an (H, W) array of booleans, True where a cell is occupied. Cells are addressed as in
RVC, ``(x, y) = (column, row)``; the centre of cell (x, y) lies at ``origin + (x, y) *
cell_size`` in world coordinates (metres), so :meth:`OccupancyGrid.world_to_cell` rounds and
:meth:`OccupancyGrid.cell_to_world` multiplies.

Moves between cells (every grid planner uses the same rule, :func:`moves`): to the eight
neighbours, at a cost of one cell size for a straight step and :math:`\sqrt2` cell sizes for a
diagonal one, and a diagonal step only when both cells it passes between are free (a path
never cuts an occupied corner).

Inflation by a robot radius marks every cell whose centre lies within the radius of an
occupied cell's centre: a Euclidean distance transform (``scipy.ndimage``), not a square
kernel.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._typing import RNGLike
from .._validation import as_rng, as_scalar, as_vector
from ..errors import InvalidInput
from .matfile import mat_arrays
from .png import check_png

#: The most cells a map file may declare (a 5,000 x 5,000 image: 25 MB decoded as bytes).
MAX_IMAGE_PIXELS = 25_000_000

#: The eight moves (dx, dy) and their lengths in cells; straight moves first.
MOVES = ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1))
STEP = tuple(math.hypot(dx, dy) for dx, dy in MOVES)


class OccupancyGrid:
    """A 2-D occupancy grid (see the module docstring).

    Args:
        occupied: (H, W) array, True (or 1) where occupied, False (or 0) where free.
        cell_size: Side of a cell [m].
        origin: World coordinates [m] of the centre of cell (0, 0).

    Raises:
        InvalidInput: Not a non-empty 2-D array, values other than 0/1 or booleans (the
            first such cell is named), or a bad cell size or origin.
    """

    def __init__(self, occupied: ArrayLike, cell_size: float = 1.0, origin: ArrayLike = (0.0, 0.0)):
        self.occupied = _binary(occupied)
        self.occupied.setflags(write=False)
        self.cell_size = as_scalar(cell_size, "cell_size")
        if not 1e-6 <= self.cell_size <= 1e6:
            raise InvalidInput(f"cell_size must be in [1e-6, 1e6] m, got {self.cell_size}")
        self.origin = as_vector(origin, 2, "origin")

    # ----------------------------------------------------------------- construction
    @classmethod
    def from_file(
        cls,
        path: str | Path,
        cell_size: float = 1.0,
        origin: ArrayLike = (0.0, 0.0),
        *,
        key: str | None = None,
        threshold: float = 0.5,
    ) -> OccupancyGrid:
        """A grid from a ``.npy`` array, a MATLAB ``.mat`` file or a PNG image.

        An image is occupied where it is dark (grey level below ``threshold`` of white;
        transparent pixels count as white); its top row is the grid's last row (y up, as a
        map is drawn), one pixel per cell. A ``.mat`` file's
        array is the variable ``key``, or its only 2-D variable.

        The size a file declares (the PNG header, the ``.npy`` header, the ``.mat``
        variable headers) is checked before anything is decoded: at most
        ``MAX_IMAGE_PIXELS`` cells.

        Raises:
            InvalidInput: Unreadable, damaged or truncated file, unknown suffix, more than
                ``MAX_IMAGE_PIXELS`` cells, no or several 2-D variables in a ``.mat`` file
                without ``key``, or non-binary values in an array.
        """
        p = Path(path)
        suffix = p.suffix.lower()
        readers = {".npy": _npy_array, ".mat": lambda p: _mat_array(p, key),
                   ".png": lambda p: _image_occupied(p, threshold)}  # fmt: skip
        if suffix not in readers:
            raise InvalidInput(f"unknown map file type {suffix!r}: use .npy, .mat or .png")
        try:
            data = readers[suffix](p)
        except (InvalidInput, MemoryError):
            raise
        except Exception as e:  # numpy, scipy and Pillow raise many kinds for a bad file
            raise InvalidInput(
                f"cannot read the map {str(p)!r} ({type(e).__name__}: {str(e)[:200]}); "
                "the file is damaged or not a map"
            ) from e
        return cls(data, cell_size, origin)

    @classmethod
    def random(
        cls,
        shape: tuple[int, int],
        kind: str = "clutter",
        density: float = 0.2,
        rng: RNGLike = None,
        cell_size: float = 1.0,
    ) -> OccupancyGrid:
        """A seeded random map for tests.

        ``"clutter"``: rectangles covering about ``density`` of the map; ``"maze"``: a perfect
        maze (every free cell reachable along exactly one path), corridors one cell wide.

        Raises:
            InvalidInput: A shape smaller than 3 x 3, an unknown kind, or a density outside
                [0, 0.9].
        """
        h, w = _shape(shape)
        gen = as_rng(rng)
        if not isinstance(kind, str) or kind not in ("clutter", "maze"):
            raise InvalidInput(f"kind must be 'clutter' or 'maze', got {kind!r:.80}")
        if kind == "maze":
            return cls(_maze(h, w, gen), cell_size)
        if kind != "clutter":
            raise InvalidInput(f"kind must be 'clutter' or 'maze', got {kind!r}")
        dens = as_scalar(density, "density")
        if not 0.0 <= dens <= 0.9:
            raise InvalidInput(f"density must be in [0, 0.9], got {dens}")
        return cls(_clutter(h, w, dens, gen), cell_size)

    # ----------------------------------------------------------------- geometry
    @property
    def shape(self) -> tuple[int, int]:
        """(H, W): rows, columns."""
        return self.occupied.shape

    @property
    def width(self) -> int:
        """W: columns (the x extent in cells)."""
        return self.occupied.shape[1]

    @property
    def height(self) -> int:
        """H: rows (the y extent in cells)."""
        return self.occupied.shape[0]

    def world_to_cell(self, point: ArrayLike) -> tuple[int, int]:
        """The (x, y) cell whose square contains the world point (x, y) [m].

        Raises:
            InvalidInput: Not a finite 2-vector, or outside the grid.
        """
        p = as_vector(point, 2, "point")
        x, y = np.floor((p - self.origin) / self.cell_size + 0.5).astype(int)
        return self.check_cell((int(x), int(y)), "point", occupied_ok=True)

    def cell_to_world(self, cell: ArrayLike) -> np.ndarray:
        """World coordinates [m] of the centre of an (x, y) cell (or of (N, 2) cells)."""
        c = np.asarray(cell, dtype=float)
        return self.origin + c * self.cell_size

    def is_occupied(self, cell: ArrayLike) -> bool:
        """True if the (x, y) cell is occupied.

        Raises:
            InvalidInput: Not an integer cell inside the grid.
        """
        x, y = self.check_cell(cell, "cell", occupied_ok=True)
        return bool(self.occupied[y, x])

    def check_cell(
        self, cell: object, name: str = "cell", occupied_ok: bool = False
    ) -> tuple[int, int]:
        """``cell`` as an (x, y) pair of ints inside the grid (and free, unless ``occupied_ok``).

        Raises:
            InvalidInput: Not two integers, outside the grid, or occupied -- saying which cell.
        """
        x, y = _integer_pair(cell, name)
        h, w = self.shape
        if not (0 <= x < w and 0 <= y < h):
            raise InvalidInput(
                f"{name} {(x, y)} is outside the grid: x must be in [0, {w - 1}], y in [0, {h - 1}]"
            )
        if not occupied_ok and self.occupied[y, x]:
            raise InvalidInput(f"{name} {(x, y)} is an occupied cell; choose a free one")
        return x, y

    # ----------------------------------------------------------------- derived maps
    def inflate(self, radius: float) -> OccupancyGrid:
        """A copy with every cell within ``radius`` [m] of an obstacle occupied.

        Centre to centre: for a round robot of that radius planned as a point.

        Raises:
            InvalidInput: A negative or non-finite radius.
        """
        from scipy.ndimage import distance_transform_edt

        r = as_scalar(radius, "radius")
        if r < 0.0:
            raise InvalidInput(f"radius must be >= 0 m, got {r}")
        if not self.occupied.any():
            return OccupancyGrid(self.occupied.copy(), self.cell_size, self.origin)
        distance = distance_transform_edt(~self.occupied) * self.cell_size
        return OccupancyGrid(distance <= r + 1e-12, self.cell_size, self.origin)

    def plot(self, ax: Any = None, path: Any = None, **kwargs: Any) -> Any:
        """Draw the grid (occupied cells dark) and optionally a path's points; returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots()
        h, w = self.shape
        lo = self.origin - 0.5 * self.cell_size
        extent = (lo[0], lo[0] + w * self.cell_size, lo[1], lo[1] + h * self.cell_size)
        ax.imshow(self.occupied, origin="lower", cmap="gray_r", extent=extent, **kwargs)
        if path is not None and len(path.points):
            ax.plot(path.points[:, 0], path.points[:, 1], "-", color="tab:blue", lw=2)
            ax.plot(*path.points[0], "o", color="tab:green")
            ax.plot(*path.points[-1], "*", color="tab:red", ms=12)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_aspect("equal")
        return ax

    def __repr__(self) -> str:
        h, w = self.shape
        return (
            f"OccupancyGrid({w} x {h} cells of {self.cell_size:g} m, "
            f"{100 * self.occupied.mean():.1f} % occupied)"
        )


def as_grid(grid: object) -> OccupancyGrid:
    """``grid`` itself if it is an :class:`OccupancyGrid`.

    Raises:
        InvalidInput: It is not.
    """
    if not isinstance(grid, OccupancyGrid):
        raise InvalidInput(f"grid must be an OccupancyGrid, got {type(grid).__name__}")
    return grid


def padded_free(occupied: np.ndarray) -> tuple[int, np.ndarray]:
    """(row width W + 2, flat free mask of the grid framed by one occupied cell).

    Cell (x, y) is index (y + 1) * (W + 2) + x + 1, and its eight neighbours are at fixed
    offsets, none outside the array: the search loops need no bounds tests.
    """
    h, w = occupied.shape
    free = np.zeros((h + 2, w + 2), dtype=bool)
    free[1:-1, 1:-1] = ~occupied
    return w + 2, free.ravel()


def padded_index(x: int, y: int, W: int) -> int:
    """The flat index of cell (x, y) in a :func:`padded_free` grid of padded row width W."""
    return (y + 1) * W + x + 1


def padded_cells(indices: Iterable[int], W: int) -> list[tuple[int, int]]:
    """The (x, y) cells of flat :func:`padded_free` indices, in order."""
    return [(u % W - 1, u // W - 1) for u in indices]


def moves(free: np.ndarray) -> list[tuple[int, int, float, np.ndarray]]:
    """Per move: (dx, dy, length in cells, (H, W) mask of the cells it may start from).

    A move is allowed from a free cell to a free neighbour; a diagonal one only when both
    cells it passes between are free too (no corner cutting).
    """
    h, w = free.shape
    out = []
    for (dx, dy), step in zip(MOVES, STEP, strict=True):
        ok = np.zeros((h, w), dtype=bool)
        ys, yd = slice(max(0, -dy), h - max(0, dy)), slice(max(0, dy), h - max(0, -dy))
        xs, xd = slice(max(0, -dx), w - max(0, dx)), slice(max(0, dx), w - max(0, -dx))
        ok[ys, xs] = free[ys, xs] & free[yd, xd]
        if dx and dy:  # both cells beside the diagonal: (x + dx, y) and (x, y + dy)
            ok[ys, xs] &= free[ys, xd] & free[yd, xs]
        out.append((dx, dy, step, ok))
    return out


def _integer_pair(cell: object, name: str) -> tuple[int, int]:
    """``cell`` as two Python ints, or InvalidInput (not two finite whole numbers)."""
    try:
        v = as_vector(cell, 2, name)
    except InvalidInput:
        v = None
    if v is None or not np.all(v == np.round(v)):
        raise InvalidInput(f"{name} must be an (x, y) pair of integers, got {cell!r:.80}")
    if np.any(np.abs(v) > 2**31):
        raise InvalidInput(f"{name} {tuple(v)} is far outside any grid")
    return int(v[0]), int(v[1])


def _binary(occupied: ArrayLike) -> np.ndarray:
    try:
        a = np.asarray(occupied)
    except (TypeError, ValueError) as e:
        raise InvalidInput(
            f"occupied must be an (H, W) array, got {type(occupied).__name__}"
        ) from e
    if a.ndim != 2 or a.size == 0:
        raise InvalidInput(f"occupied must be a non-empty (H, W) array, got shape {a.shape}")
    if a.dtype == bool:
        return a.copy()
    if not (np.issubdtype(a.dtype, np.integer) or np.issubdtype(a.dtype, np.floating)):
        raise InvalidInput(f"occupied must hold booleans or 0/1 numbers, got dtype {a.dtype}")
    bad = ~np.isin(a, (0, 1))
    if bad.any():
        y, x = (int(v) for v in np.argwhere(bad)[0])
        raise InvalidInput(
            f"occupied must hold only 0 (free) and 1 (occupied); cell (x, y) = {(x, y)} "
            f"holds {a[y, x]!r} ({int(bad.sum())} such cells); threshold the map first"
        )
    return a.astype(bool)


def _shape(shape: object) -> tuple[int, int]:
    h, w = _integer_pair(shape, "shape")
    if not (3 <= h <= 10_000 and 3 <= w <= 10_000):
        raise InvalidInput(f"shape must be between 3 x 3 and 10000 x 10000 cells, got {(h, w)}")
    return h, w


def _check_cells(path: Path, shape: tuple, what: str) -> None:
    """InvalidInput if ``shape`` (as a file declares it) is over ``MAX_IMAGE_PIXELS``."""
    cells = math.prod(int(n) for n in shape)
    if cells > MAX_IMAGE_PIXELS:
        raise InvalidInput(
            f"{str(path)!r} declares {what} of shape {tuple(shape)}: {cells:,} cells, more "
            f"than the {MAX_IMAGE_PIXELS:,} a map is read with (MAX_IMAGE_PIXELS)"
        )


def _npy_array(path: Path) -> np.ndarray:
    """The array of a ``.npy`` file, its declared shape checked before it is read."""
    from numpy.lib import format as npy

    with open(path, "rb") as f:
        version = npy.read_magic(f)
        header = npy.read_array_header_2_0 if version[0] >= 2 else npy.read_array_header_1_0
        shape, _, _ = header(f)
    _check_cells(path, shape, "an array")
    return np.load(path, allow_pickle=False)


def _mat_array(path: Path, key: str | None) -> np.ndarray:
    arrays = mat_arrays(path, MAX_IMAGE_PIXELS)
    if key is not None:
        if key not in arrays:
            raise InvalidInput(
                f"{str(path)!r} has no 2-D variable {key!r}; it has {sorted(arrays)}"
            )
        return arrays[key]
    if len(arrays) != 1:
        raise InvalidInput(
            f"{str(path)!r} has {len(arrays)} 2-D variables ({sorted(arrays)}); name one with key="
        )
    return next(iter(arrays.values()))


def _image_occupied(path: Path, threshold: object) -> np.ndarray:
    """Dark pixels of an image (grey below ``threshold``), transparent ones counted as white.

    Colour is reduced to grey by the mean of R, G and B; an alpha channel composites the
    image over white first (a floor plan exported with a transparent background is free
    where nothing is drawn). The header's size is checked against ``MAX_IMAGE_PIXELS``
    before the pixels are decoded, and an image whose data ends early is refused (its
    missing rows are not guessed as obstacles). Read with Pillow, 8 bits per channel.
    """
    from PIL import Image

    t = as_scalar(threshold, "threshold")
    if not 0.0 < t <= 1.0:
        raise InvalidInput(f"threshold must be in (0, 1] (a fraction of white), got {t}")
    w, h = check_png(path, MAX_IMAGE_PIXELS)  # the size and the data, before decoding
    with Image.open(path) as im:
        if im.size != (w, h):
            raise InvalidInput(f"the image {str(path)!r} is damaged (its size is not its header's)")
        try:
            im.load()
        except OSError as e:
            raise InvalidInput(
                f"the image {str(path)!r} is truncated or damaged: {e}; its missing rows "
                "are not read as obstacles"
            ) from e
        rgba = np.asarray(im.convert("RGBA"))
    occupied = np.empty((h, w), dtype=bool)
    for r in range(0, h, 512):  # float64 a block of rows at a time
        block = rgba[r : r + 512].astype(float) / 255.0
        grey = block[..., :3].mean(axis=2)
        alpha = block[..., 3]
        occupied[r : r + 512] = alpha * grey + (1.0 - alpha) < t
    return np.flipud(occupied)


def _clutter(h: int, w: int, density: float, gen: np.random.Generator) -> np.ndarray:
    occ = np.zeros((h, w), dtype=bool)
    for _ in range(100 * h * w):
        if occ.mean() >= density:
            break
        bh = int(gen.integers(1, max(2, h // 6) + 1))
        bw = int(gen.integers(1, max(2, w // 6) + 1))
        y, x = int(gen.integers(0, h - bh + 1)), int(gen.integers(0, w - bw + 1))
        occ[y : y + bh, x : x + bw] = True
    return occ


def _maze(h: int, w: int, gen: np.random.Generator) -> np.ndarray:
    """A perfect maze by depth-first search (recursive backtracking) on the odd cells."""
    occ = np.ones((h, w), dtype=bool)
    rows, cols = (h - 1) // 2, (w - 1) // 2
    seen = np.zeros((rows, cols), dtype=bool)
    stack = [(0, 0)]
    seen[0, 0] = True
    occ[1, 1] = False
    while stack:
        r, c = stack[-1]
        options = [
            (r + dr, c + dc)
            for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1))
            if 0 <= r + dr < rows and 0 <= c + dc < cols and not seen[r + dr, c + dc]
        ]
        if not options:
            stack.pop()
            continue
        nr, nc = options[int(gen.integers(len(options)))]
        seen[nr, nc] = True
        occ[2 * nr + 1, 2 * nc + 1] = False
        occ[r + nr + 1, c + nc + 1] = False  # the wall between them
        stack.append((nr, nc))
    return occ
