"""The collision checks of one robot in one scene: the interface solvers and planners use.

:meth:`CollisionModel.checks(scene) <armkit.collision.CollisionModel.checks>` validates the
scene and returns its :class:`Checks`, cached with the scene's collision structures (one per
scene state and thread). Everything here takes configurations that are already validated
(armkit's solvers and planners check them once per call, not once per test).

The tests, fastest first (:mod:`armkit.collision.model` has the method):

- the sphere model and GJK (:mod:`.narrow`), when the kernels are compiled (with held parts
  as geometry of their links, :mod:`.held`): most configurations are certified free in a
  microsecond or two;
- coal's narrow phase on the meshes for the pairs they leave;
- without the kernels, coal's broad phase on the meshes (:meth:`Checks.hit_test`).

Every answer is the meshes'.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from ..errors import NotSupported
from .held import code_map, packed, parts_key
from .motion import joint_reach
from .narrow import PairTests
from .spheres import kernel_checker

if TYPE_CHECKING:
    from .model import CollisionModel, _Checker
    from .scene import Scene

#: How many sets of held parts the collision model keeps the kernel arrays and reach of.
HELD_CACHE = 16

#: ``q -> bool`` on a validated configuration (nq,).
QTest = Callable[[np.ndarray], bool]


class Checks:
    """The checks of one collision model with one scene (or alone), on validated ``q``.

    One thread's: the structures it works on are the calling thread's (make one per thread
    with ``cm.checks(scene)``; it is cached, so that costs a dictionary lookup).

    Attributes:
        cm: The collision model.
        scene: The scene, or None for the robot alone.
        names: The checked pairs, as (link or object, link or object) names, in the order
            the sphere kernel's codes and :meth:`pairs_at` follow.
    """

    def __init__(self, cm: CollisionModel, scene: Scene | None, entry: _Checker):
        self.cm = cm
        self.scene = scene
        self.names = entry.names
        self._entry = entry

    # ------------------------------------------------------------ yes or no
    @cached_property
    def free(self) -> QTest:
        """``q -> free of collision?``: the spheres and GJK first, then coal on the meshes."""
        hit = self.hit_test()
        if hit is None:
            return lambda q: True
        narrowed = self.narrowed
        if narrowed is None:
            return lambda q: not hit(q)
        return lambda q: not narrowed(q)

    def in_collision(self, q: np.ndarray) -> bool:
        """True if some checked pair intersects at ``q`` (stops at the first)."""
        return not self.free(q)

    def free_with_clearance(self, clearance: float) -> QTest:
        """``q -> free and at least clearance [m] from a collision`` (the meshes' distance)."""
        if clearance == 0.0:
            return self.free
        hit, cm, scene = self.hit_test(), self.cm, self.scene

        def free(q: np.ndarray) -> bool:
            if hit is not None and hit(q):
                return False
            return cm.distance(q, scene=scene, model="meshes").distance >= clearance

        return free

    def hit_test(self, margin: float = 0.0) -> QTest | None:
        """``q -> in collision?`` on the meshes alone, or None when nothing is checked.

        Through coal's naive broad phase (Pinocchio's ``BroadPhaseManager``): it tests the
        axis-aligned boxes of the checked pairs and runs the narrow phase only where two
        boxes overlap -- the same pairs and the same answer as the plain pair loop, and faster
        (benchmarks/RESULTS.md). With ``margin`` > 0 a pair
        counts as colliding when closer than ``margin`` [m] (coal's security margin; the
        manager inflates the boxes by it). One manager per margin, built on first use.
        """
        c = self._entry
        if not c.names:
            return None
        fn = c.hits.get(margin)
        if fn is None:
            if len(c.hits) > 64:
                c.hits.clear()
            fn = c.hits[margin] = self._lazy_broad_phase(margin)
        return fn

    def _lazy_broad_phase(self, margin: float) -> QTest:
        """:meth:`_broad_phase`, built at its first call (coal's structures are built then)."""
        built: list[QTest] = []

        def hit(q: np.ndarray) -> bool:
            if not built:
                built.append(self._broad_phase(margin))
            return built[0](q)

        return hit

    def _broad_phase(self, margin: float) -> QTest:
        """The broad-phase test of one margin, one manager per block of the checker.

        At margin 0 on the block's own GeometryData (every user of it places the geometry
        first, and a GeometryData is made per pair), at others on one of its own.
        """
        c, km = self._entry, self.cm.km
        model, mdata, cc = km.model, self.cm.model_data, pin.computeCollisions
        datas = [b.data if not margin else data_with_margin(b.geom, margin) for b in c.blocks]
        managers = [
            pin.BroadPhaseManager_NaiveCollisionManager(model, b.geom, data)
            for b, data in zip(c.blocks, datas, strict=True)
        ]
        fresh = [pristine(data) for data in datas]
        if len(managers) == 1:
            (manager,), (data,), (requests,) = managers, datas, fresh

            def hit(q: np.ndarray, _keep: tuple = (c, datas)) -> bool:  # _keep: the geometry
                data.collisionRequests = requests  # the manager points into
                return bool(cc(model, mdata, manager, q, True))

            return hit

        def hit_any(q: np.ndarray, _keep: tuple = (c, datas)) -> bool:
            for data, requests in zip(datas, fresh, strict=True):
                data.collisionRequests = requests
            return any(cc(model, mdata, m, q, True) for m in managers)

        return hit_any

    @cached_property
    def narrowed(self) -> QTest | None:
        """``q -> in collision?`` on the spheres and GJK, then coal on the pairs they leave.

        The same answer as :meth:`hit_test` (see :mod:`armkit.collision.narrow`); None where
        :attr:`pair_tests` is.
        """
        found = self.pair_tests
        if found is None:
            return None
        checker, tests = found
        uncleared, codes = checker.uncleared, tests.codes

        def hit(q: np.ndarray) -> bool:
            n = uncleared(q, 0.0, codes)
            if not n:
                return False
            tests.place(q)
            return tests.hit(n, 0.0)

        return hit

    # ------------------------------------------------------------ which pairs
    def pairs_at(self, q: np.ndarray, margin: float = 0.0) -> list[tuple[str, str]]:
        """The checked pairs in collision at ``q``, or closer than ``margin`` [m] (by name).

        In the checker's pair order, each (link or object) name pair once.
        """
        c = self._entry
        if not c.names:
            return []
        km, mdata = self.cm.km, self.cm.model_data
        found = []
        for b in c.blocks:
            data = data_with_margin(b.geom, margin) if margin else b.data
            if not margin:  # (a new one's are as new)
                data.collisionRequests = b.requests  # see pristine()
            pin.computeCollisions(km.model, mdata, b.geom, data, q, False)
            found += [b.pairs[j] for j, r in enumerate(data.collisionResults) if r.isCollision()]
        return list(dict.fromkeys(c.names[k] for k in sorted(found)))  # a link may have several

    def nearest_on_meshes(self, q: np.ndarray) -> tuple[float, tuple[str, str], Any]:
        """(distance [m], pair names, coal's DistanceResult) of the closest checked pair.

        coal's exact distance on the collision geometry (0 or less for pairs in contact).

        Raises:
            NotSupported: Nothing is checked.
        """
        c, km, mdata = self._entry, self.cm.km, self.cm.model_data
        best: tuple[float, int, Any] | None = None
        for b in c.blocks:
            pin.computeDistances(km.model, mdata, b.geom, b.data, q)
            for j, r in enumerate(b.data.distanceResults):
                if best is None or (r.min_distance, b.pairs[j]) < best[:2]:
                    best = (r.min_distance, b.pairs[j], r)
        if best is None:
            raise NotSupported("no pair is checked: there is no nearest pair")
        return float(best[0]), c.names[best[1]], best[2]

    # ------------------------------------------------------------ the sphere model
    @cached_property
    def obstacles(self) -> list:
        """The scene's free objects for the sphere model (meshes loaded once); ``[]`` alone."""
        return [] if self.scene is None else self._entry.obstacles(self.scene)

    @cached_property
    def spheres_apply(self) -> bool:
        """False for a scene that holds parts: they are not in the robot's sphere model.

        The compiled kernel adds them (:attr:`sphere_checker`); the NumPy one does not.
        """
        return self.scene is None or all(o.attached_to is None for o in self.scene)

    def sphere_candidates(self, Q: np.ndarray) -> np.ndarray | None:
        """(N,) rows of ``Q`` (N, nq) the sphere model cannot clear, or None (held parts)."""
        if not self.spheres_apply:
            return None
        return self.cm.spheres.candidates(Q, self.obstacles, key=self._entry)

    @cached_property
    def sphere_checker(self) -> Any:
        """The compiled kernel's sphere ``Checker`` for the scene, or None.

        Its ``clear(q, margin)`` is True where the spheres certify every checked pair
        ``margin`` [m] apart (then so is the geometry, which the spheres contain; False says
        nothing), ``uncleared`` lists the pairs neither they nor GJK certify (:mod:`.narrow`).
        Held parts are geometry of their links in it (:mod:`.held`). None when the kernel is
        not compiled.
        """
        if self.spheres_apply:
            return self.cm.spheres.checker(self._entry, self.obstacles)
        held = self._held_kernel
        return None if held is None else held[0]

    @property
    def _held_kernel(self) -> tuple[Any, np.ndarray] | None:
        """(the kernel's Checker with the held parts, its code map), built once per entry."""
        c = self._entry
        if c.kernel is None:
            base = self.cm.spheres.kernel_arrays()
            if base is None:  # not compiled, or joints it does not model
                return None
            arrays = self._by_parts("held.arrays", lambda: packed(base, c.held, 0)[0])
            c.kernel = (kernel_checker(arrays, self.obstacles), code_map(base, c.held, c.n_free))
        return c.kernel

    def _by_parts(self, name: str, make: Callable[[], Any]) -> Any:
        """``make()``, kept in the collision model's cache per parts held (:func:`.parts_key`).

        The same parts held in another scene need the same kernel arrays and reach (a
        pick-and-place run builds many scenes holding one part); a held mesh is not kept.
        """
        key = parts_key(self._entry.held)
        if key is None:
            return make()
        cache = self.cm.cache.setdefault(name, {})
        key = (self.cm._version, key)
        found = cache.get(key)
        if found is None:
            if len(cache) >= HELD_CACHE:
                cache.clear()  # as the scene cache does: atomic, whatever other threads do
            found = cache[key] = make()
        return found

    @cached_property
    def pair_tests(self) -> tuple[Any, PairTests] | None:
        """(the sphere ``Checker``, coal's narrow phase on its uncleared pairs), or None.

        None where the kernel is not there (see :attr:`sphere_checker`) or nothing is
        checked; both built once per scene state.
        """
        checker = self.sphere_checker
        c = self._entry
        if checker is None or not c.names:
            return None
        if c.pair_tests is None:
            held = None if self.spheres_apply else self._held_kernel
            sides = c.sides if held is None else [c.sides[k] for k in held[1]]  # by kernel code
            model = self.cm.km.model
            c.pair_tests = PairTests(model, c.objects, sides, self.cm.request, len(c.names))
        return checker, c.pair_tests

    # ------------------------------------------------------------ for motion checks
    @property
    def reach(self) -> np.ndarray:
        """Per joint, a bound [m] on the distance from its axis to any geometry it moves."""
        c, robot = self._entry, self.cm.geometry.geometryObjects
        if c.reach is None and self.spheres_apply:  # no held parts: the robot's own reach
            cache = self.cm.cache
            if "motion.reach" not in cache:
                cache["motion.reach"] = joint_reach(self.cm.km.model, robot)
            c.reach = cache["motion.reach"]
        if c.reach is None:  # with the held parts, which move with their links
            parts = [*robot, *(go for go, _ in c.held)]
            c.reach = self._by_parts("held.reach", lambda: joint_reach(self.cm.km.model, parts))
        return c.reach

    @property
    def motion_tests(self) -> dict:
        """The motion checks' tests by resolution (:mod:`.motion` keeps them here)."""
        return self._entry.tests

    # ------------------------------------------------------------ for references
    @property
    def blocks(self) -> int:
        """How many GeometryModels the pairs are spread over (see ``model._with_scene``)."""
        return len(self._entry.blocks)

    @property
    def geometry(self) -> tuple[Any, Any, list[tuple[str, str]]]:
        """(GeometryModel, GeometryData, pair names): for references that test every pair.

        Raises:
            NotSupported: The scene has more than ``BLOCK`` free objects, so several models.
        """
        c = self._entry
        if len(c.blocks) != 1:
            raise NotSupported(f"the scene's {len(c.blocks)} blocks have no single model")
        return c.geom, c.data, c.names

    def __repr__(self) -> str:
        where = "alone" if self.scene is None else f"with {len(self.scene)} scene objects"
        return f"Checks({self.cm.km.name!r} {where}, {len(self.names)} pairs)"


def pristine(data: Any) -> Any:
    """A copy of a GeometryData's collision requests as they are now.

    coal 3.0.3 overwrites a request's GJK starting direction after each query, and its GJK
    started from a direction an earlier query left can miss a shallow contact (two cylinders
    of the Panda stick model 9.6 µm deep were free or in collision depending on a thread's
    history; tests/test_threads.py found it). Assigning this copy back
    (``data.collisionRequests = copy``, a C++ copy of a few microseconds for hundreds of
    pairs) before each query makes the answer independent of earlier ones.
    """
    import coal

    copy = coal.StdVec_CollisionRequest()
    for request in data.collisionRequests:
        copy.append(request)
    return copy


def data_with_margin(geom: Any, margin: float) -> Any:
    """A new GeometryData of ``geom`` whose pairs collide when closer than ``margin`` [m]."""
    data = geom.createData()
    for request in data.collisionRequests:
        request.security_margin = margin
    return data
