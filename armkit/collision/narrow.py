r"""The narrow phase on the pairs the sphere model does not clear: compiled GJK, then coal.

The spheres contain every collision geometry (:mod:`armkit.collision.spheres`), so a checked
pair whose spheres are at least a margin apart is at least that far apart on the meshes too.
Only the other pairs need a narrow phase. The compiled kernel runs GJK (Gilbert, Johnson and
Keerthi's distance algorithm) on them first, on the checking geometry itself (the hulls of
nearly convex meshes, boxes, cylinders, the scene's primitives): it bounds each pair's distance
from below (a separating direction) and from above (a pair of points), exactly whatever the
iteration does, so "at least the margin apart" and "closer than the margin" are both decided
where the bounds allow (``native/spheres.cpp``'s GJK section). What it leaves -- touching pairs, a
distance within round-off of the margin, shapes it does not model (concave meshes,
capsules, mesh obstacles) -- comes here: ``Checker.uncleared`` lists those pairs by their
index in the scene checker's pairs (see :func:`armkit.collision.model._with_scene`), and
this module places the geometry once and runs coal's narrow phase on just them
(``pinocchio.computeCollision`` on one pair, with the margin's collision request) instead of
the broad phase over every geometry.

The answer is the broad phase's: every pair it could find colliding (or closer than the
margin) is either listed or certified apart by its spheres or by GJK. GJK runs on the convex
hulls of nearly convex meshes (:mod:`armkit.collision.hulls`), which contain them, so its
"apart" holds for the meshes; coal, here, always runs on the meshes themselves (GJK never
decides a collision: touching pairs come here, but for one certificate of the compiled
bisection: a hull's vertex, which is a vertex of its mesh, inside a sphere, box or cylinder
of the scene is a point of the mesh's surface inside the solid obstacle, a collision coal
finds too). Not on the hulls: coal's own GJK on a
hull can miss a box or cylinder through one of its faces (see :mod:`armkit.collision.model`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin


class PairTests:
    """coal's narrow phase on the listed pairs of one cached checker, on its meshes.

    A cached checker is the robot alone or with one scene; its pairs may be spread over
    several blocks (:func:`armkit.collision.model._with_scene`), each placed only when one of
    its pairs is tested.

    Args:
        model: The Pinocchio model.
        blocks: The checker's blocks (the collision geometry, the truth, and its data).
        where: For each of the kernel's pair codes, its (block, index in the block).
        codes: How many pair codes the sphere ``Checker`` may write.
    """

    def __init__(self, model: Any, blocks: list, where: list, codes: int):
        self.model, self.mdata = model, model.createData()
        self.blocks = [(b.geom, b.data) for b in blocks]
        self._block = [b for b, _ in where]
        self._local = [j for _, j in where]
        self.codes = np.zeros(max(codes, 1), dtype=np.int32)  # the Checker writes codes here
        self._template = blocks[0].data.collisionRequests[0].saveToString() if codes else ""
        self._requests: dict[float, Any] = {}
        self._guess = np.array([1.0, 0.0, 0.0])
        self._q: np.ndarray | None = None
        self._placed: set[int] = set()

    def request(self, margin: float) -> Any:
        """The collision request of the geometry's pairs, with security margin ``margin``."""
        r = self._requests.get(margin)
        if r is None:
            import coal

            if len(self._requests) > 64:
                self._requests.clear()
            r = coal.CollisionRequest()
            r.loadFromString(self._template)
            r.security_margin = margin
            self._requests[margin] = r
        return r

    def place(self, q: np.ndarray) -> None:
        """Place the geometry at the validated configuration ``q`` (a block when it is used)."""
        if len(self.blocks) == 1:
            meshes, data = self.blocks[0]
            pin.updateGeometryPlacements(self.model, self.mdata, meshes, data, q)
            self._placed = {0}
        else:
            self._q, self._placed = q, set()

    def _pair(self, k: int) -> tuple[Any, Any, int]:
        """(GeometryModel, GeometryData, index) of pair code ``k``, its block placed."""
        b = self._block[k]
        meshes, data = self.blocks[b]
        if b not in self._placed:
            pin.updateGeometryPlacements(self.model, self.mdata, meshes, data, self._q)
            self._placed.add(b)
        return meshes, data, self._local[k]

    def hit(self, n: int, margin: float) -> bool:
        """Is any of the first ``n`` listed pairs closer than ``margin`` (0: colliding)?

        At the configuration of the last :meth:`place`, through a request of this object's
        whose GJK starting direction coal overwrites after each query: it is reset before
        each one, so that the answer does not depend on earlier queries. (coal 3.0.3's GJK
        started from a direction a previous query left can miss a shallow contact: two
        cylinders of the Panda stick model 9.6 µm deep were free or in collision depending on
        the thread's history of queries; tests/test_threads.py found it.)
        """
        check, codes = pin.computeCollision, self.codes[:n].tolist()
        request, guess = self.request(margin), self._guess
        if len(self.blocks) == 1:  # the common case: one block, the pair's index in it
            local = self._local
            meshes, data = self.blocks[0]
            for k in codes:
                request.cached_gjk_guess = guess
                if check(meshes, data, local[k], request):
                    return True
            return False
        for k in codes:
            request.cached_gjk_guess = guess
            if check(*self._pair(k), request):
                return True
        return False
