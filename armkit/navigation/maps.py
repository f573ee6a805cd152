"""Built-in maps with named places (shipped with armkit; nothing is downloaded).

:func:`house` is a 16 m x 10 m single-storey plan at 0.1 m per cell, drawn in code: outer
walls, seven rooms joined by 0.9 m doors off a hall (the kitchen also through the living
room), and furniture. Its named places are points in the free space, in metres (the notebooks
and the tests plan between them).

:func:`rvc_house` is a real floor plan, read from a PNG image: the 397 x 596 house of Corke's
*Robotics, Vision and Control* (chapter 5), with the book's twelve named places
(``data/README.md`` says where it comes from).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .._validation import as_scalar
from ..errors import InvalidInput
from .grid import OccupancyGrid

#: Wall thickness [m].
WALL = 0.2


def house(cell_size: float = 0.1) -> tuple[OccupancyGrid, dict[str, tuple[float, float]]]:
    """(the house's OccupancyGrid, {place name: (x, y) [m]}).

    The grid's origin is at the centre of cell (0, 0), the house's south-west corner at
    (0, 0) m; x runs east, y north.

    Raises:
        InvalidInput: A cell size outside [0.02, 0.5] m.
    """
    c = as_scalar(cell_size, "cell_size")
    if not 0.02 <= c <= 0.5:
        raise InvalidInput(f"cell_size must be in [0.02, 0.5] m, got {c}")
    W, H = 16.0, 10.0
    occ = np.zeros((round(H / c), round(W / c)), dtype=bool)

    def fill(x0: float, y0: float, x1: float, y1: float, value: bool = True) -> None:
        r0, r1 = max(0, round(y0 / c)), max(0, round(y1 / c))
        c0, c1 = max(0, round(x0 / c)), max(0, round(x1 / c))
        occ[r0:r1, c0:c1] = value

    def wall_x(y: float, x0: float, x1: float) -> None:  # a wall along x at height y
        fill(x0, y - WALL / 2, x1, y + WALL / 2)

    def wall_y(x: float, y0: float, y1: float) -> None:
        fill(x - WALL / 2, y0, x + WALL / 2, y1)

    def door_x(y: float, x: float, width: float = 0.9) -> None:
        fill(x, y - WALL, x + width, y + WALL, False)

    def door_y(x: float, y: float, width: float = 0.9) -> None:
        fill(x - WALL, y, x + WALL, y + width, False)

    # outer walls
    wall_x(WALL / 2, 0, W)
    wall_x(H - WALL / 2, 0, W)
    wall_y(WALL / 2, 0, H)
    wall_y(W - WALL / 2, 0, H)
    # a hall along y = 4 .. 6 from west to east; rooms north and south of it
    wall_x(4.0, 0, W)
    wall_x(6.0, 0, W)
    for x in (5.0, 10.0):  # south rooms: living (0-5), kitchen (5-10), bedroom (10-16)
        wall_y(x, 0, 4.0)
    for x in (4.0, 8.0, 12.0):  # north rooms: study, bath, bedroom 2, office
        wall_y(x, 6.0, H)
    for x in (2.0, 7.0, 13.0):
        door_x(4.0, x)
    for x in (1.5, 5.5, 9.5, 13.5):
        door_x(6.0, x)
    door_y(5.0, 2.2)  # living room - kitchen: a second way into the kitchen
    door_y(0.1, 4.5, 1.2)  # the front door, on the west wall of the hall
    # furniture
    fill(1.0, 1.0, 3.0, 2.0)  # sofa
    fill(6.0, 0.3, 9.7, 0.9)  # kitchen counter
    fill(7.0, 2.0, 8.5, 3.0)  # kitchen table
    fill(12.5, 1.0, 15.0, 3.0)  # bed
    fill(0.5, 8.5, 2.5, 9.5)  # desk
    fill(13.0, 8.0, 15.5, 9.5)  # office shelves
    places = {
        "front door": (0.6, 5.0),
        "hall": (8.0, 5.0),
        "living room": (2.5, 3.0),
        "kitchen": (7.5, 1.5),
        "bedroom": (11.5, 2.0),
        "study": (2.0, 7.5),
        "bathroom": (6.0, 8.0),
        "bedroom 2": (10.0, 8.0),
        "office": (14.0, 7.0),
    }
    return OccupancyGrid(occ, c, (0.5 * c, 0.5 * c)), places


#: The named places of the RVC house, in cells (x = column, y = row; as in RVC's ``house.mat``).
RVC_PLACES: dict[str, tuple[int, int]] = {
    "kitchen": (320, 190),
    "garage": (500, 150),
    "br1": (50, 220),
    "br2": (120, 50),
    "br3": (50, 50),
    "nook": (320, 280),
    "mudroom": (320, 50),
    "patio": (200, 350),
    "study": (220, 50),
    "garden": (100, 350),
    "driveway": (500, 350),
    "living": (220, 200),
}


def rvc_house(cell_size: float = 1.0) -> tuple[OccupancyGrid, dict[str, tuple[float, float]]]:
    """(the RVC house's OccupancyGrid, {place name: (x, y) [m]}), read from its PNG image.

    A real floor plan (Corke, *Robotics, Vision and Control*, chapter 5): 397 x 596 cells, one
    per pixel of ``data/rvc_house.png`` (walls dark), loaded with
    :meth:`OccupancyGrid.from_file` as any floor-plan image is. The book gives no scale;
    ``cell_size`` sets one (default 1: metres and cells coincide). The grid's origin is the
    centre of cell (0, 0), so place ``name`` is at ``RVC_PLACES[name] * cell_size``.

    Raises:
        InvalidInput: A bad cell size (as :class:`OccupancyGrid` says).
    """
    png = Path(__file__).with_name("data") / "rvc_house.png"
    grid = OccupancyGrid.from_file(png, cell_size=cell_size)
    c = grid.cell_size
    places = {name: (x * c, y * c) for name, (x, y) in RVC_PLACES.items()}
    return grid, places
