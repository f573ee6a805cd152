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
this module places their geometry and runs coal's narrow phase on just them (coal's
``ComputeCollision`` on the two geometries, what ``pinocchio.computeCollision`` runs for one
pair, with the margin's collision request) instead of the broad phase over every geometry. It
needs no GeometryModel of the scene: a scene's first plan does not pay for building one.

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

from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin


class PairTests:
    """coal's narrow phase on the listed pairs of one cached checker, on its meshes.

    A cached checker is the robot alone or with one scene. Each pair is tested on its own
    (coal's ``ComputeCollision`` on the two geometries at their placements, what
    ``pinocchio.computeCollision`` does for one pair of a GeometryModel), so no GeometryModel
    of the scene is built: a new scene costs nothing here until a pair is tested, and then
    only that pair's geometry.

    Args:
        model: The Pinocchio model.
        objects: The GeometryObject of each index the pairs name (robot geometry, free
            scene objects, held parts; built on first use).
        sides: For each of the kernel's pair codes, its (first, second) object index, in
            the order Pinocchio's collision pair has them.
        template: The collision request the pairs are tested with, serialised (its security
            margin is set per test).
        codes: How many pair codes the sphere ``Checker`` may write.
    """

    def __init__(
        self,
        model: Any,
        objects: Callable[[int], Any],
        sides: list[tuple[int, int]],
        template: str,
        codes: int,
    ):
        self.model, self.mdata = model, model.createData()
        self._objects = objects
        self._sides = sides
        self._template = template
        self.codes = np.zeros(max(codes, 1), dtype=np.int32)  # the Checker writes codes here
        self._requests: dict[float, Any] = {}
        self._functors: dict[int, Any] = {}
        self._guess = np.array([1.0, 0.0, 0.0])
        self._placed: dict[int, Any] = {}  # object index -> its coal placement at the last q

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
        """Place the geometry at the validated configuration ``q``.

        The joints now; each object when a pair of it is first tested.
        """
        pin.forwardKinematics(self.model, self.mdata, q)
        self._placed = {}

    def _placement(self, i: int) -> Any:
        """Object i's placement at the last :meth:`place`, as coal's transform."""
        tf = self._placed.get(i)
        if tf is None:
            import coal

            o = self._objects(i)
            tf = self._placed[i] = coal.Transform3s(self.mdata.oMi[o.parentJoint] * o.placement)
        return tf

    def _functor(self, k: int) -> Any:
        """Coal's collision functor of pair code k (its solver kept between tests)."""
        f = self._functors.get(k)
        if f is None:
            import coal

            a, b = self._sides[k]
            f = self._functors[k] = coal.ComputeCollision(
                self._objects(a).geometry, self._objects(b).geometry
            )
        return f

    def hit(self, n: int, margin: float) -> bool:
        """Is any of the first ``n`` listed pairs closer than ``margin`` (0: colliding)?

        At the configuration of the last :meth:`place`, through a request of this object's
        whose GJK starting direction is reset before each query, so that the answer does not
        depend on earlier queries. (coal 3.0.3's GJK started from a direction a previous
        query left can miss a shallow contact: two cylinders of the Panda stick model 9.6 µm
        deep were free or in collision depending on the thread's history of queries;
        tests/test_threads.py found it.)
        """
        import coal

        request, guess, sides = self.request(margin), self._guess, self._sides
        for k in self.codes[:n].tolist():
            a, b = sides[k]
            request.cached_gjk_guess = guess
            result = coal.CollisionResult()
            if self._functor(k)(self._placement(a), self._placement(b), request, result):
                return True
        return False
