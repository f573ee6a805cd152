"""The collision model of a robot: its URDF ``<collision>`` geometry and the pairs to check.

The geometry is Pinocchio's ``GeometryModel`` of the URDF's collision elements (meshes of the
example-robot-data arms resolved offline; cylinders and boxes that match the viewer's drawing
for the DH robots), with locked joints folded in. It is the truth: a configuration is in
collision when a checked pair of these geometries intersects (coal's narrow phase, through
``pinocchio.computeCollisions``).

Pairs to check (as MoveIt's setup assistant does): every pair of geometries on different
bodies, minus bodies joined by one joint (adjacent links always touch at the joint), minus the
pairs an SRDF disables (example-robot-data ships one for the Panda, UR and other arms). A robot
without an SRDF instead has the pairs that always collide, and those proven apart over the
joint box, disabled (:meth:`CollisionModel.disable_unneeded_pairs`, cached per URDF);
:meth:`CollisionModel.disable_pairs_by_sampling` disables MoveIt's "never in the samples"
pairs on request.

Checks run, when the kernels are compiled, on the sphere model and GJK first (their "apart"
is certified: :mod:`armkit.collision.narrow`), and coal's narrow phase on the meshes decides
the pairs they leave (held parts are geometry of their links there: :mod:`.held`); without
the kernels, through coal's broad phase on the meshes. Every answer is the meshes'. coal never
decides on the convex hulls of the meshes: its GJK (coal 3.0.3) can call a hull clear of a
box or cylinder that passes through one of its faces, depending on the initial search
direction left by the previous query (tests/collision/test_coal_hull_gjk.py keeps such a
case; every query now starts from the same direction, :func:`.checks.pristine`).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from .._deprecation import by_keyword
from .._native import c_float64
from .._typing import RNGLike
from .._validation import as_rng, as_scalar
from ..errors import InvalidInput, ModelError
from ..models.model import KinematicModel, as_model
from .checks import Checks, pristine
from .motion import MotionCheck, check_motion
from .results import Distance
from .scene import Scene, SceneObject
from .spheres import SphereModel, obstacles
from .srdf import disabled_pairs, write_disabled


@dataclass(frozen=True)
class PairsRemoved:
    """What a collision model's ``disable_unneeded_pairs`` or ``disable_pairs_by_sampling`` removed.

    Attributes:
        always: Pairs in collision in (almost) every sampled configuration (e.g. overlapping
            joint housings of a spherical wrist); in every one for ``proven``.
        never: Pairs in collision in none of them; for ``proven``, pairs proven apart over the
            whole joint box.
        samples: Configurations sampled.
        remaining: Pairs still checked.
        proven: Removed by :meth:`CollisionModel.disable_unneeded_pairs`.
    """

    always: tuple[tuple[str, str], ...]
    never: tuple[tuple[str, str], ...]
    samples: int
    remaining: int
    proven: bool = False

    def __str__(self) -> str:
        if self.proven:
            return (
                f"{len(self.always)} pairs in collision in all {self.samples} random "
                f"configurations and {len(self.never)} provably apart over the joint box were "
                f"disabled; {self.remaining} remain"
            )
        return (
            f"{len(self.always)} pairs (almost) always and {len(self.never)} never in collision in "
            f"{self.samples} random configurations were disabled; {self.remaining} remain"
        )


class CollisionModel:
    """Self-collision checking of one robot on its URDF collision geometry.

    Args:
        km: The kinematic model (``robot.model``).
        srdf: Path of an SRDF whose ``<disable_collisions>`` pairs are not checked.

    Attributes:
        km: The kinematic model.
        geometry: Pinocchio's ``GeometryModel`` of the collision geometry.
        srdf: The SRDF's path, or None.
        cache: Constants derived from the geometry (not the pairs), keyed ``"module.name"``
            (the convex hulls of :mod:`armkit.collision.hulls`).
        candidate_pairs: Every pair of geometries on bodies not joined by one joint, as
            indices into ``geometry.geometryObjects``: the pairs that could be checked.
        sampled: What the last :meth:`disable_pairs_by_sampling` removed, or None.

    Raises:
        ModelError: The URDF has no ``<collision>`` geometry, or it cannot be loaded.
    """

    def __init__(self, km: KinematicModel, srdf: str | None = None):
        km = as_model(km)
        self.km = km
        geom = km.collision_geometry()
        if not len(geom.geometryObjects):
            raise ModelError(
                f"{km.name!r} has no <collision> geometry in its URDF; add <collision> elements "
                "to check collisions"
            )
        self.geometry = geom
        model = km.model
        self._link = [model.frames[o.parentFrame].name for o in geom.geometryObjects]
        self._joint = [int(o.parentJoint) for o in geom.geometryObjects]
        pairs = [
            (i, j)
            for i in range(len(self._link))
            for j in range(i + 1, len(self._link))
            if not _adjacent(model, self._joint[i], self._joint[j])
        ]
        self.candidate_pairs = pairs  # every pair that could be checked
        self.srdf = srdf
        self.cache: dict[str, Any] = {}
        self.sampled: PairsRemoved | None = None
        disabled = disabled_pairs(srdf) if srdf else set()
        self._srdf_disabled = disabled
        pairs = [
            (i, j) for i, j in pairs if frozenset((self._link[i], self._link[j])) not in disabled
        ]
        self._set_pairs(pairs)

    # ----------------------------------------------------------------- pairs
    def _set_pairs(self, pairs: list[tuple[int, int]]) -> None:
        geom = self.geometry
        geom.removeAllCollisionPairs()
        for i, j in pairs:
            geom.addCollisionPair(pin.CollisionPair(i, j))
        self._pairs = pairs
        self._version = getattr(self, "_version", 0) + 1
        self._ws = _Workspace(self.km.model, geom, self.pairs)  # each thread's, made on use

    @property
    def data(self) -> Any:
        """The calling thread's ``pinocchio.GeometryData`` of :attr:`geometry`."""
        return self._ws.alone.data

    @property
    def model_data(self) -> Any:
        """The calling thread's ``pinocchio.Data`` for the checks (placed by each of them)."""
        return self._ws.model_data

    @cached_property
    def request(self) -> str:
        """The collision request a GeometryData makes for each pair, serialised.

        What ``pinocchio.computeCollision`` tests a pair with: the pair tests that run coal
        on one pair (:class:`armkit.collision.narrow.PairTests`) start from it.
        """
        import coal

        geom = pin.GeometryModel()
        for k in range(2):
            ball = pin.GeometryObject(f"s{k}", 0, 0, pin.SE3.Identity(), coal.Sphere(1.0))
            geom.addGeometryObject(ball)
        geom.addCollisionPair(pin.CollisionPair(0, 1))
        return geom.createData().collisionRequests[0].saveToString()

    def _link_names(self, pairs: list[tuple[int, int]]) -> tuple[tuple[str, str], ...]:
        """Geometry index pairs as (link, link) names."""
        return tuple((self._link[i], self._link[j]) for i, j in pairs)

    @property
    def pairs(self) -> list[tuple[str, str]]:
        """The checked pairs, as (link, link) names (a link with several geometries repeats)."""
        return list(self._link_names(self._pairs))

    @property
    def geometry_links(self) -> list[str]:
        """The link each collision geometry is on, in Pinocchio's order."""
        return list(self._link)

    @property
    def pair_indices(self) -> list[tuple[int, int]]:
        """The checked pairs as indices into ``geometry.geometryObjects`` (as :attr:`pairs`)."""
        return list(self._pairs)

    @property
    def geometry_names(self) -> list[str]:
        """Names of the collision geometries, in Pinocchio's order."""
        return [o.name for o in self.geometry.geometryObjects]

    def disable_pairs_by_sampling(
        self, n: int = 1000, rng: RNGLike = None, always: float = 0.95
    ) -> PairsRemoved:
        """Stop checking pairs that collide (almost) always or never in ``n`` random configurations.

        The MoveIt setup assistant's method and default: a pair in collision in at least
        ``always`` (95 %) of the samples is built that way (overlapping housings); one in
        collision in none is out of reach of itself. With a few hundred samples a rarely
        colliding pair can be mistaken for "never"; more samples make that less likely.

        Raises:
            InvalidInput: ``n`` not an integer in [10, 1e6], ``always`` not in (0, 1], or a bad
                ``rng``.
        """
        if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or not 10 <= n <= 10**6:
            raise InvalidInput(f"n must be an integer in [10, 1e6], got {n!r}")
        frac = as_scalar(always, "always")
        if not 0.0 < frac <= 1.0:
            raise InvalidInput(f"always must be a fraction in (0, 1], got {frac}")
        gen = as_rng(rng)
        hits = np.zeros(len(self._pairs), dtype=int)
        for _ in range(int(n)):
            hits += self._pair_hits(self.km.random_q(gen))
        limit = frac * n
        always_ = [p for p, h in zip(self._pairs, hits, strict=True) if h >= limit]
        never = [p for p, h in zip(self._pairs, hits, strict=True) if h == 0]
        keep = [p for p, h in zip(self._pairs, hits, strict=True) if 0 < h < limit]
        self._set_pairs(keep)

        self.sampled = PairsRemoved(
            self._link_names(always_), self._link_names(never), int(n), len(keep)
        )
        return self.sampled

    def disable_unneeded_pairs(self) -> PairsRemoved:
        """Stop checking the pairs that collide always, and those proven never to meet.

        What a robot without an SRDF gets when its collision model is built
        (:attr:`armkit.Robot.collision`): the pairs in collision in every one of 1000 seeded
        random configurations, and the pairs whose spheres (the sphere model's) are proven
        apart over the whole joint box (:mod:`armkit.collision.allowed`). Unlike
        :meth:`disable_pairs_by_sampling`, no pair that some sampled configuration shows in
        collision is disabled. Computed once per URDF and kept in the user's cache directory.
        """
        from .allowed import SAMPLES, unneeded

        always, apart = unneeded(self)
        drop = set(always) | set(apart)
        keep = [p for p in self._pairs if p not in drop]
        self._set_pairs(keep)

        self.sampled = PairsRemoved(
            self._link_names(always), self._link_names(apart), SAMPLES, len(keep), True
        )
        return self.sampled

    def write_srdf(self, path: str | Path) -> Path:
        """Write the link pairs this model does not check as an SRDF that MoveIt reads.

        One ``<disable_collisions link1= link2= reason=>`` element per pair of links with
        collision geometry none of whose geometry pairs is checked, with MoveIt's reason:
        "Adjacent" (joined by one joint), "User" (disabled by the SRDF the model was built
        with), "Always" or "Never" (removed by :meth:`disable_pairs_by_sampling` or
        :meth:`disable_unneeded_pairs`). A link pair
        only some of whose geometry pairs are checked stays checked (an SRDF names links). A
        model built with the written file (``CollisionModel(km, srdf=path)``) checks the same
        link pairs. Returns the path.

        Raises:
            ModelError: The file cannot be written.
        """
        links, joints = self._link, self._joint
        checked = {frozenset(p) for p in self.pairs}
        always = {frozenset(p) for p in self.sampled.always} if self.sampled else set()
        rows: dict[frozenset[str], tuple[str, str, str]] = {}  # in geometry order
        for i in range(len(links)):
            for j in range(i + 1, len(links)):
                key = frozenset((links[i], links[j]))
                if len(key) < 2 or key in checked or key in rows:
                    continue  # a link's geometries share its joint: one reason per link pair
                if _adjacent(self.km.model, joints[i], joints[j]):
                    reason = "Adjacent"
                elif key in self._srdf_disabled:
                    reason = "User"
                else:
                    reason = "Always" if key in always else "Never"
                rows[key] = (links[i], links[j], reason)
        return write_disabled(path, self.km.name, rows.values())

    # ----------------------------------------------------------------- queries
    def _pair_hits(self, q: np.ndarray) -> np.ndarray:
        pin.computeCollisions(self.km.model, self.model_data, self.geometry, self.data, q, False)
        return np.array([r.isCollision() for r in self.data.collisionResults], dtype=int)

    def _entry(self, scene: Scene | None) -> _Checker:
        """The cached checker of the robot alone or with a scene in its present state."""
        ws = self._ws
        if scene is None:
            return ws.alone
        if not isinstance(scene, Scene):
            raise InvalidInput(f"scene must be an armkit Scene or None, got {type(scene).__name__}")
        cached = ws.scenes.get(scene._state)
        if cached is None:
            if len(ws.scenes) > 8:
                ws.scenes.clear()
            cached = ws.scenes[scene._state] = _with_scene(self, scene)
        return cached

    def checks(self, scene: Scene | None = None) -> Checks:
        """The checks of the robot alone or with ``scene`` in its present state (cached).

        The interface armkit's solvers, planners and motion checks use, on validated
        configurations (see :mod:`armkit.collision.checks`).

        Raises:
            InvalidInput: ``scene`` is not a :class:`Scene` or None, or an object is attached
                to a link the robot does not have.
        """
        c = self._entry(scene)
        if c.view is None:
            c.view = Checks(self, scene, c)
        return c.view

    def in_collision(self, q: ArrayLike, *positional: Any, scene: Scene | None = None) -> bool:
        """True if the robot collides with itself (or the scene) at ``q``; stops at the first.

        Raises:
            InvalidInput: Bad ``q``, a scene that is not a :class:`Scene`, or an object
                attached to a link the robot does not have.
        """
        if positional:
            (scene,) = by_keyword(positional, "CollisionModel.in_collision", scene=(scene, None))
        qv = self.km.check_q(q)
        return not self.checks(scene).free(qv)

    def collisions(
        self, q: ArrayLike, *positional: Any, scene: Scene | None = None
    ) -> list[tuple[str, str]]:
        """Every checked pair in collision at ``q``, as (link or object, link or object) names.

        Raises:
            InvalidInput: Bad ``q`` or scene (see :meth:`in_collision`).
        """
        if positional:
            (scene,) = by_keyword(positional, "CollisionModel.collisions", scene=(scene, None))
        qv = self.km.check_q(q)
        return self.checks(scene).pairs_at(qv)

    def check_motion(
        self,
        q_start: ArrayLike,
        q_goal: ArrayLike,
        *positional: Any,
        scene: Scene | None = None,
        resolution: float = 0.01,
    ) -> MotionCheck:
        """Is the straight joint-space segment from ``q_start`` to ``q_goal`` free?

        Certified for the whole motion, not only at sampled states: clearance margins at
        bisected states bound how close any checked pair comes in between; states are at
        most ``resolution`` [m] of motion apart near obstacles, farther apart in open space,
        finer where the motion grazes something (see :mod:`armkit.collision.motion`).

        Raises:
            InvalidInput: Bad configurations, scene or resolution.
        """
        if positional:
            scene, resolution = by_keyword(
                positional,
                "CollisionModel.check_motion",
                scene=(scene, None),
                resolution=(resolution, 0.01),
            )
        return check_motion(self, q_start, q_goal, scene, resolution)

    @property
    def spheres(self) -> SphereModel:
        """The sphere model of the robot's geometry (see :mod:`armkit.collision.spheres`).

        Built on first use, and again after the checked pairs change.
        """
        built = self.__dict__.get("_spheres")  # (pairs version, model)
        if built is None or built[0] != self._version:
            built = self._spheres = (self._version, SphereModel(self))
        return built[1]

    def distance(
        self, q: ArrayLike, *positional: Any, scene: Scene | None = None, model: str = "meshes"
    ) -> Distance:
        """The smallest distance between checked pairs at ``q``, the pair and witness points.

        ``model="meshes"`` (default) runs coal's exact distance on the collision geometry
        (milliseconds on meshes); ``"spheres"`` measures on the sphere model (microseconds,
        and never more than the true distance: the spheres contain the geometry). Negative
        values are penetration depths on the spheres (an overlap) and 0 or less on the meshes.
        (The default was ``"spheres"`` before 0.2.)

        Raises:
            InvalidInput: Bad ``q``, scene or model.
        """
        if positional:
            scene, model = by_keyword(
                positional, "CollisionModel.distance", scene=(scene, None), model=(model, "meshes")
            )
        qv = self.km.check_q(q)
        if not isinstance(model, str) or model not in ("spheres", "meshes"):
            raise InvalidInput(f"model must be 'spheres' or 'meshes', got {model!r}")
        checks = self.checks(scene)
        if not checks.names:
            return Distance(math.inf, ("", ""), np.full((2, 3), np.nan))
        if model == "meshes":
            d, names, r = checks.nearest_on_meshes(qv)
            return Distance(d, names, np.array([r.getNearestPoint1(), r.getNearestPoint2()]))
        return self.spheres.distance(qv, checks)

    def in_collision_batch(
        self, Q: ArrayLike, *positional: Any, scene: Scene | None = None
    ) -> np.ndarray:
        """:meth:`in_collision` for each row of ``Q`` (N, nq), as an (N,) bool array.

        Raises:
            InvalidInput: Bad ``Q`` or scene.
        """
        if positional:
            (scene,) = by_keyword(
                positional, "CollisionModel.in_collision_batch", scene=(scene, None)
            )
        Qv = self.km.check_Q(Q)
        out = np.zeros(len(Qv), dtype=bool)
        checks = self.checks(scene)
        hit = checks.hit_test()
        if hit is None:
            return out
        checker, narrowed = checks.sphere_checker, checks.narrowed
        if checker is None or narrowed is None:
            for i in range(len(Qv)):
                out[i] = hit(Qv[i])
            return out
        # states the spheres clear are free: only the others go to the meshes
        for k in np.flatnonzero(checker.candidates(c_float64(Qv))):
            out[k] = narrowed(Qv[k])
        return out

    def __repr__(self) -> str:
        return (
            f"CollisionModel({self.km.name!r}, {len(self._link)} geometries, "
            f"{len(self._pairs)} pairs checked)"
        )


class _Workspace(threading.local):
    """One thread's scratch of a collision model: Pinocchio's and coal's data, the checkers.

    Everything a query writes lives here (GeometryData, broad-phase managers, the sphere
    kernel's buffers, which are keyed by the checker entry): ``__init__`` runs again in each
    thread that reads it, so the threads sharing one model never share a buffer. The
    geometry and the pairs (read only while checking) are shared.
    """

    def __init__(self, model: Any, geom: Any, names: list[tuple[str, str]]):
        self.model_data = model.createData()
        self.alone = _Checker.single(geom, names)
        self.scenes: dict[int, _Checker] = {}  # by Scene._state


@dataclass
class _Block:
    """Some of a checker's pairs, in a GeometryModel of their own, with its GeometryData.

    The model holds the robot, the held parts and some free objects; ``pairs`` is the
    checker's index of each of its collision pairs, in their order.
    """

    geom: Any
    data: Any
    pairs: list[int]

    @cached_property
    def requests(self) -> Any:
        """``data``'s collision requests as made, assigned back before a query.

        See :func:`armkit.collision.checks.pristine`.
        """
        return pristine(self.data)


@dataclass
class _Checker:
    """The robot alone, or with one scene state: geometry, checked pairs, derived parts.

    The pairs are spread over blocks (see :func:`_with_scene`); ``where[k]`` is the (block,
    index in it) of pair k. The broad-phase tests (one per margin) and the joints' reach are
    derived on first use.
    """

    make_blocks: Callable[[], list[_Block]]  # coal's structures, built on first use
    names: list[tuple[str, str]]
    where: list[tuple[int, int]]
    #: Each pair's (first, second) object, as indices for ``objects`` (narrow.PairTests).
    sides: list[tuple[int, int]]
    objects: Callable[[int], Any]
    hits: dict = field(default_factory=dict)  # margin -> broad-phase test
    reach: np.ndarray | None = None
    pair_tests: Any = None  # coal on the pairs the spheres do not clear (narrow.py)
    kernel: Any = None  # with held parts: the kernel's Checker and its code map (checks.py)
    tests: dict = field(default_factory=dict)  # resolution -> motion.py's _Tests
    view: Checks | None = None  # the Checks of this entry (checks.py)
    _obstacles: list | None = None
    #: Each held part's GeometryObject and the robot geometries it is checked against, and
    #: the number of free objects (held.py builds the kernel's model from them).
    held: list = field(default_factory=list)
    n_free: int = 0
    _blocks: list[_Block] | None = None

    @property
    def blocks(self) -> list[_Block]:
        """The pairs' blocks: coal's structures, built when coal is first asked.

        A new scene's GeometryModel and GeometryData take a few milliseconds (Pinocchio
        copies the robot's geometry and builds a request per pair); a plan whose every
        state the spheres and GJK decide never needs them.
        """
        if self._blocks is None:
            self._blocks = self.make_blocks()
        return self._blocks

    @classmethod
    def single(cls, geom: Any, names: list[tuple[str, str]]) -> _Checker:
        """The checker of one GeometryModel whose collision pairs are ``names``."""
        n = len(names)

        def make_blocks() -> list[_Block]:
            return [_Block(geom, geom.createData(), list(range(n)))]

        sides = [(p.first, p.second) for p in geom.collisionPairs]
        objects = geom.geometryObjects.__getitem__
        return cls(make_blocks, names, [(0, k) for k in range(n)], sides, objects)

    @property
    def geom(self) -> Any:
        """The first block's GeometryModel: the robot (and held parts) is in every block."""
        return self.blocks[0].geom

    @property
    def data(self) -> Any:
        """The first block's GeometryData."""
        return self.blocks[0].data

    def obstacles(self, scene: Scene) -> list:
        """The scene's free objects for the sphere model (meshes loaded once)."""
        if self._obstacles is None:
            self._obstacles = obstacles(scene)
        return self._obstacles


def _adjacent(model: Any, a: int, b: int) -> bool:
    """Bodies on the same joint, or joined by one joint (parent and child)."""
    return a == b or model.parents[a] == b or model.parents[b] == a


def _coal_shape(obj: SceneObject) -> Any:
    import coal

    if obj.shape == "box":
        return coal.Box(*obj.size)
    if obj.shape == "sphere":
        return coal.Sphere(obj.size[0])
    if obj.shape == "cylinder":
        return coal.Cylinder(obj.size[0], obj.size[1])
    try:
        return coal.MeshLoader().load(obj.path, np.full(3, obj.size[0]))
    except Exception as e:  # coal raises its own error types for unreadable meshes
        raise ModelError(f"cannot read the mesh of {obj.name!r} ({obj.path}): {e}") from e


#: Free scene objects per block of a scene's collision structures (see :func:`_with_scene`).
BLOCK = 200


def _with_scene(cm: CollisionModel, scene: Scene) -> _Checker:
    """The robot's geometry plus the scene's objects, with the pairs to check.

    Free objects sit on the universe joint at ``T_world_object``; an attached object on its
    link's parent joint, at the link's placement times ``T_link_object``. Checked: the robot's
    own pairs, every robot geometry against every free object, and every attached object
    against the robot (except its link, the links rigidly attached to that link -- a gripper's
    fingers when they are locked -- and its touch links) and against the free objects. The
    pairs are in that order (free objects, and attached ones, in scene order): the sphere
    kernel's codes and ``collisions()`` follow it.

    **Blocks.** Pinocchio's ``GeometryModel`` resizes an (n x n) pair map on every object
    added, so one model of n objects costs O(n³) to build (110 s for 4,000 boxes). The free
    objects are therefore cut into blocks of at most ``BLOCK``, each a GeometryModel of its
    own with the robot and the attached objects: the cost grows linearly with the scene.
    Block 0 holds the robot's own pairs and the attached objects' pairs with the robot; each
    block, its free objects' pairs. They are built when first asked for (coal's broad phase,
    ``pairs_at``, distances): the spheres, GJK and the pair tests of :mod:`.narrow` need none.
    """
    model = cm.km.model
    n_robot = len(cm._link)
    free = [o for o in scene if o.attached_to is None]
    held = [o for o in scene if o.attached_to is not None]
    order = {o.name: k for k, o in enumerate(scene)}  # scene order names a pair's two sides
    groups = [free[k : k + BLOCK] for k in range(0, len(free), BLOCK)] or [[]]
    held_objects = [(obj.name, _held_object(cm, obj)) for obj in held]  # once: in every block
    # The pairs as (block, i, j) rows, i and j the geometry indices in the block: the robot's,
    # then its group of free objects, then the held parts (the k-th free object is index
    # n_robot + k % BLOCK of block k // BLOCK; held part h, n_robot + len(group) + h in every
    # block). First the robot's own pairs, then each free object against every robot geometry,
    # then each held part's.
    k = np.arange(len(free))
    group_len = np.array([len(g) for g in groups])
    rows = [
        np.column_stack([np.zeros(len(cm._pairs), int), np.array(cm._pairs, int).reshape(-1, 2)]),
        np.column_stack([
            np.repeat(k // BLOCK, n_robot),
            np.tile(np.arange(n_robot), len(free)),
            np.repeat(n_robot + k % BLOCK, n_robot),
        ]),
    ]  # fmt: skip
    names = [(cm._link[i], cm._link[j]) for i, j in cm._pairs]
    names += [(cm._link[i], obj.name) for obj in free for i in range(n_robot)]
    held_pairs = []
    for h, (obj, (_, go)) in enumerate(zip(held, held_objects, strict=True)):
        frame = model.frames[cm.km.frame_id(obj.attached_to)]
        # it may touch its link, the links rigid with it (a gripper's), and touch_links
        rigid = {cm._link[i] for i in range(n_robot) if cm._joint[i] == frame.parentJoint}
        allowed = {obj.attached_to, *obj.touch_links, *rigid}
        robot = [i for i in range(n_robot) if cm._link[i] not in allowed]
        held_pairs.append((go, robot))
        r = np.array(robot, int)
        rows.append(
            np.column_stack([np.zeros_like(r), r, np.full_like(r, n_robot + group_len[0] + h)])
        )
        names += [(cm._link[i], obj.name) for i in robot]
        b = k // BLOCK  # each free object's block, and the part's index there
        rows.append(np.column_stack([b, n_robot + group_len[b] + h, n_robot + k % BLOCK]))
        names += [
            (obj.name, f.name) if order[obj.name] < order[f.name] else (f.name, obj.name)
            for f in free
        ]
    pairs = np.concatenate(rows)
    block = pairs[:, 0]
    # where[k]: pair k's (block, its rank among that block's pairs)
    by_block = np.argsort(block, kind="stable")
    rank = np.empty(len(pairs), int)
    rank[by_block] = np.arange(len(pairs)) - np.searchsorted(block[by_block], block[by_block])
    where = list(zip(block.tolist(), rank.tolist(), strict=True))
    # Each pair's two sides as indices into one list of every object (the robot's geometry,
    # then the free objects, then the held parts): within a block the same order as its own
    # indices, so each pair's first and second are Pinocchio's (min, max) of the block.
    in_group = group_len[block]

    def overall(x: np.ndarray) -> np.ndarray:
        scene_k = x - n_robot  # a scene object's rank in its block: its group, then held parts
        held_k = n_robot + len(free) + scene_k - in_group
        free_k = n_robot + block * BLOCK + scene_k
        return np.where(x < n_robot, x, np.where(scene_k < in_group, free_k, held_k))

    ends = np.sort(pairs[:, 1:], axis=1)
    position = {obj.name: n_robot + k for k, obj in enumerate([*free, *held])}
    # tuples, which the garbage collector stops tracking (the scene cache keeps them)
    sides = list(zip(overall(ends[:, 0]).tolist(), overall(ends[:, 1]).tolist(), strict=True))
    robot_objects = cm.geometry.geometryObjects
    made: dict[int, Any] = {}

    def objects(i: int) -> Any:
        """The GeometryObject of overall index i (a free object's made on first use)."""
        if i < n_robot:
            return robot_objects[i]
        if i >= n_robot + len(free):
            return held_objects[i - n_robot - len(free)][1]
        if i not in made:
            made[i] = _free_object(free[i - n_robot])
        return made[i]

    def make_blocks() -> list[_Block]:
        """The blocks' GeometryModels and GeometryData (coal's structures)."""
        blocks = []
        for b, group in enumerate(groups):
            geom = pin.GeometryModel()
            for o in robot_objects:
                geom.addGeometryObject(o)
            for obj in [*group, *held]:  # the pair tests' objects, made once
                geom.addGeometryObject(objects(position[obj.name]))
            local = np.flatnonzero(block == b).tolist()
            for i, j in ends[local].tolist():
                geom.addCollisionPair(pin.CollisionPair(i, j))
            blocks.append(_Block(geom, geom.createData(), local))
        return blocks

    return _Checker(make_blocks, names, where, sides, objects, held=held_pairs, n_free=len(free))


def _free_object(obj: SceneObject) -> Any:
    """A free scene object as a GeometryObject on the universe joint."""
    return pin.GeometryObject(obj.name, 0, 0, obj.pose.to_pin(), _coal_shape(obj))


def _held_object(cm: CollisionModel, obj: SceneObject) -> Any:
    """An attached object as a GeometryObject on its link's parent joint."""
    fid = cm.km.frame_id(obj.attached_to)
    frame = cm.km.model.frames[fid]
    placement = frame.placement * obj.pose.to_pin()
    return pin.GeometryObject(obj.name, frame.parentJoint, fid, placement, _coal_shape(obj))
