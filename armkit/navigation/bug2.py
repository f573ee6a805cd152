r"""Bug2: reactive navigation with only local sensing (Lumelsky and Stepanov 1987; *RVC* 5.1.2).

The robot knows where the goal is and senses only the cells around it. It drives along the
*m-line*, the straight line from start to goal (here its 4-connected cells, so that the wall
follower cannot step across it unseen), until the next cell on it is occupied -- the *hit
point*. It then follows the obstacle's
boundary, keeping it on its right (the right-hand wall follower: turn right if it can, else
go ahead, else left, else back, over the four straight moves, which never lose the wall),
until it comes back onto the m-line at a cell closer to the goal than the hit point: there it
leaves the boundary and drives on along the m-line (if the m-line is blocked again right away,
that cell is the next hit point, nearer the goal than the last, so the robot makes
progress).

If the boundary walk comes back to a cell it has left in the same heading, without such a
leave point, the obstacle encloses the goal (or the start) and the goal is unreachable: the
query fails with that reason rather than looping. A step limit (four times the number of cells)
guards against anything else.
"""

from __future__ import annotations

import math

from numpy.typing import ArrayLike

from .._threads import serialized
from .grid import OccupancyGrid, as_grid
from .path import NavPath, failure, from_cells

#: The four boundary-following headings, counter-clockwise from east: (dx, dy).
SIDES = ((1, 0), (0, 1), (-1, 0), (0, -1))


def line_cells(a: tuple[int, int], b: tuple[int, int]) -> list[tuple[int, int]]:
    """The 4-connected digital straight line from a to b, both included.

    Each step goes along x or y, whichever keeps nearer the true segment (the next cell
    border it crosses). A 4-connected line cannot be crossed by a path of straight moves
    without stepping on one of its cells, so the wall follower always sees the m-line again.
    """
    (x, y), (x1, y1) = a, b
    dx, dy = abs(x1 - x), abs(y1 - y)
    sx, sy = (1 if x1 > x else -1), (1 if y1 > y else -1)
    ix = iy = 0
    cells = [(x, y)]
    while (x, y) != (x1, y1):
        if dy == 0 or (dx and (0.5 + ix) * dy < (0.5 + iy) * dx):
            x, ix = x + sx, ix + 1
        else:
            y, iy = y + sy, iy + 1
        cells.append((x, y))
    return cells


class Bug2:
    """The Bug2 reactive planner on an occupancy grid (see the module docstring).

    ``query`` simulates the robot's drive and returns the cells it visits; it never looks
    beyond the eight neighbours of its current cell.

    Args:
        grid: The :class:`OccupancyGrid` (the world the robot senses locally).
    """

    def __init__(self, grid: OccupancyGrid):
        as_grid(grid)
        self.grid = grid

    @serialized
    def plan(self) -> None:
        """Nothing to prepare: Bug2 is reactive (kept for the common planner interface)."""

    @serialized
    def query(self, start: ArrayLike, goal: ArrayLike) -> NavPath:
        """Drive from ``start`` to ``goal``; ``expanded`` counts the cells driven through.

        Raises:
            InvalidInput: A start or goal outside the grid or occupied.
        """
        s = self.grid.check_cell(start, "start")
        g = self.grid.check_cell(goal, "goal")
        line = line_cells(s, g)
        on_line = {c: k for k, c in enumerate(line)}
        path, k = [s], 0  # k: the index of the robot's cell on the m-line
        limit = 4 * self.grid.occupied.size
        while path[-1] != g:
            if len(path) > limit:
                return failure("gave up: the step limit was reached", len(path))
            here, ahead = line[k], line[k + 1]
            if self._can_move(here, ahead):
                path.append(ahead)
                k += 1
                continue
            k = self._follow_boundary(path, line, on_line, k, g)
            if k < 0:
                return failure(
                    f"no path from {s} to {g}: the boundary walk from the hit point "
                    f"{here} came back to it without leaving the obstacle",
                    len(path),
                )
        return from_cells(self.grid, path, len(path))

    # ----------------------------------------------------------------- boundary following
    def _follow_boundary(self, path, line, on_line, k, goal) -> int:
        """Walk the boundary from the hit point path[-1] (= line[k]), obstacle on the right.

        Returns the m-line index to leave at, or -1 if the walk closes on itself.
        """
        hit = path[-1]
        d_hit = _dist(hit, goal)
        ahead = SIDES.index((line[k + 1][0] - hit[0], line[k + 1][1] - hit[1]))
        heading = (ahead + 1) % 4  # turn left: the blocked m-line cell is now on the right
        seen = set()
        for _ in range(4 * self.grid.occupied.size):
            turned = self._right_hand_step(path[-1], heading)
            if turned is None:
                return -1
            heading = turned
            dx, dy = SIDES[heading]
            cell = (path[-1][0] + dx, path[-1][1] + dy)
            path.append(cell)
            if (cell, heading) in seen:
                return -1  # all the way round the obstacle
            seen.add((cell, heading))
            j = on_line.get(cell)
            if j is not None and j > k and _dist(cell, goal) < d_hit:
                return j  # back on the m-line, nearer the goal: leave (it may hit again)
        return -1

    def _right_hand_step(self, cell, heading) -> int | None:
        """The next heading of a right-hand wall follower: right, ahead, left, back."""
        for turn in (-1, 0, 1, 2):
            h = (heading + turn) % 4
            dx, dy = SIDES[h]
            if self._can_move(cell, (cell[0] + dx, cell[1] + dy)):
                return h
        return None

    def _can_move(self, a, b) -> bool:
        """A move between neighbouring cells is allowed (free, inside, no cut corner)."""
        occ = self.grid.occupied
        h, w = occ.shape
        (x0, y0), (x1, y1) = a, b
        if not (0 <= x1 < w and 0 <= y1 < h) or occ[y1, x1]:
            return False
        if x0 != x1 and y0 != y1:
            return not occ[y0, x1] and not occ[y1, x0]
        return True


def _dist(a, b) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])
