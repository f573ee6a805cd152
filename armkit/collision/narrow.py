r"""The narrow phase on the pairs the sphere model does not clear: GJK in C, then coal.

The spheres contain every collision geometry (:mod:`armkit.collision.spheres`), so a checked
pair whose spheres are at least a margin apart is at least that far apart on the meshes too.
Only the other pairs need a narrow phase. The C kernel runs GJK (Gilbert, Johnson and
Keerthi's distance algorithm) on them first, on the checking geometry itself (the hulls of
nearly convex meshes, boxes, cylinders, the scene's primitives): it bounds each pair's distance
from below (a separating direction) and from above (a pair of points), exactly whatever the
iteration does, so "at least the margin apart" and "closer than the margin" are both decided
where the bounds allow (``_spheres.c``'s GJK section). What it leaves -- touching pairs, a
distance within round-off of the margin, shapes it does not model (concave meshes,
capsules, mesh obstacles) -- comes here: ``Checker.uncleared`` lists those pairs by their
index in the scene checker's pairs (see :func:`armkit.collision.model._with_scene`), and
this module places the geometry once and runs coal's narrow phase on just them
(``pinocchio.computeCollision`` on one pair, with the margin's collision request) instead of
the broad phase over every geometry.

The answer is the broad phase's: every pair it could find colliding (or closer than the
margin) is either listed or certified apart by its spheres or by GJK. As there, the checks
run on the hulls of nearly convex meshes (:mod:`armkit.collision.hulls`) and an exact
collision found on a hull is confirmed on that pair's meshes (GJK never decides a collision:
touching pairs always come here).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin


class PairTests:
    """The narrow phase of one cached checker (the robot alone or with one scene).

    Args:
        model: The Pinocchio model.
        fast: The checking geometry (hulls where they apply), pairs in the checker's order.
        meshes: The collision geometry itself, with the same pairs (the truth).
        mesh_data: Its GeometryData (the cached checker's: every user places it first).
        hulled: Some meshes of ``fast`` are hulls: exact collisions need confirming.
        codes: How many pair codes the sphere ``Checker`` may write.
    """

    def __init__(
        self, model: Any, fast: Any, meshes: Any, mesh_data: Any, hulled: bool, codes: int
    ):
        self.model, self.mdata = model, model.createData()
        self.fast, self.fdata = fast, fast.createData()
        self.meshes, self.mesh_data = meshes, mesh_data
        self.hulled = hulled
        self.codes = np.zeros(max(codes, 1), dtype=np.int32)  # the Checker writes codes here
        self._template = self.fdata.collisionRequests[0].saveToString() if codes else ""
        self._requests: dict[float, Any] = {}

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
        """Place the checking geometry at the validated configuration ``q``."""
        pin.updateGeometryPlacements(self.model, self.mdata, self.fast, self.fdata, q)

    def hit(self, n: int, margin: float) -> bool:
        """Is any of the first ``n`` listed pairs closer than ``margin`` (0: colliding)?

        At the configuration of the last :meth:`place`; an exact hit on a hull is confirmed on
        the pair's meshes.
        """
        request, fast, fdata = self.request(margin), self.fast, self.fdata
        check = pin.computeCollision
        for k in self.codes[:n].tolist():
            if check(fast, fdata, k, request) and (margin or not self.hulled or self._on_meshes(k)):
                return True
        return False

    def _on_meshes(self, k: int) -> bool:
        pin.updateGeometryPlacements(self.model, self.mdata, self.meshes, self.mesh_data)
        return bool(pin.computeCollision(self.meshes, self.mesh_data, k))
