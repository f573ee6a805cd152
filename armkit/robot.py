"""The :class:`Robot` facade: one object for a robot arm, whatever it was built from.

The work lives in :mod:`armkit.kinematics`, :mod:`armkit.ik` and :mod:`armkit.collision`;
``Robot`` validates nothing itself and adds no math, it only holds the model and forwards.
:mod:`armkit.collision` (coal's meshes, the scene files' YAML) is imported on first use, at this
package boundary: FK and IK do not pay for it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path
from types import MethodType
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from . import kinematics as _kin
from ._deprecation import by_keyword
from ._validation import as_scalar
from .errors import InvalidInput, RobotNotFound
from .ik import solve_ik
from .ik.analytic import closed_form_solver, solve_analytic
from .ik.path import ik_batch, ik_path
from .ik.rrmc import ResolvedRateController
from .kinematics.measures import Ellipsoid
from .models import erd as _erd
from .models.dh import DHRobot
from .models.library import BUNDLED, urdf_path
from .models.model import KinematicModel
from .spatial import SE3

if TYPE_CHECKING:
    from .collision import CollisionModel, Distance, MotionCheck, Scene
    from .ik import AnalyticSolution, IKPathResult, IKResult


def _read_urdf(path_or_string: str | Path) -> tuple[str, str | None]:
    if not isinstance(path_or_string, (str, Path)):
        raise InvalidInput(
            "from_urdf takes a path to a .urdf file (str or pathlib.Path) or the URDF text, got "
            f"{type(path_or_string).__name__}"
        )
    if isinstance(path_or_string, Path) or not str(path_or_string).lstrip().startswith("<"):
        path = Path(path_or_string)
        if not path.is_file():
            raise InvalidInput(
                f"URDF file {str(path)!r} does not exist (pass a path to a .urdf file or the "
                "URDF text itself)"
            )
        try:
            return path.read_text(encoding="utf-8"), str(path.resolve())
        except UnicodeDecodeError as e:
            raise InvalidInput(f"URDF file {str(path)!r} is not UTF-8 text: {e}") from e
        except OSError as e:
            raise InvalidInput(f"cannot read the URDF file {str(path)!r}: {e}") from e
    return str(path_or_string), None


def _matches_table(km: KinematicModel, dh: DHRobot) -> bool:
    """True if the model's tool pose equals the DH product at two fixed configurations."""
    if km.nq != dh.n:
        return False
    finite = ~km.continuous
    lo, hi = np.where(finite, km.lower, -1.0), np.where(finite, km.upper, 1.0)
    mid, span = 0.5 * (lo + hi), 0.4 * (hi - lo)
    for q in (mid, mid + span * np.sin(np.arange(1, km.nq + 1))):
        if not _kin.fk(km, q).isclose(dh.fk(q), atol=1e-12):
            return False
    return True


class Robot:
    """A robot arm: a Pinocchio model plus the DH table it came from, if any.

    Build one with :meth:`from_dh`, :meth:`from_urdf` or :meth:`load`. Joint coordinates ``q``
    are (nq,) arrays in URDF joint order: radians for revolute and continuous joints, metres for
    prismatic ones.
    """

    def __init__(self, model: KinematicModel, *, dh: DHRobot | None = None, source: str = ""):
        if not isinstance(model, KinematicModel):
            raise InvalidInput(
                "Robot(...) takes a KinematicModel; use Robot.from_dh, Robot.from_urdf or "
                "Robot.load"
            )
        self._km = model
        self.dh = dh
        if dh is not None:
            model.dh = dh  # the model's closed-form IK solver (if any) needs the table
        self.source = source
        #: The SRDF whose disabled collision pairs :attr:`collision` honours (None: none).
        self.srdf_path: str | None = None
        # The two hot paths (IK and trajectory loops call them per sample) are bound straight
        # to the kinematics functions, skipping one Python call; the class methods below
        # document them and behave the same.
        self.fk = MethodType(_kin.fk, model)  # type: ignore[method-assign]
        self.jacobian = MethodType(_kin.jacobian, model)  # type: ignore[method-assign]

    # ----------------------------------------------------------------- construction
    @classmethod
    def from_dh(cls, dh: DHRobot) -> Robot:
        """The robot of a DH table, through its generated URDF; the tool frame is ``"tool"``.

        Raises:
            InvalidInput: Bad ``dh`` (the message says which, and what is allowed).
        """
        if not isinstance(dh, DHRobot):
            raise InvalidInput(f"from_dh takes a DHRobot, got {type(dh).__name__}")
        km = KinematicModel(dh.to_urdf(), tool_frame="tool")
        return cls(km, dh=dh, source=f"DH table {dh.name!r}")

    @classmethod
    def from_urdf(
        cls,
        path_or_string: str | Path,
        tool_frame: str | None = None,
        *,
        package_dirs: Sequence[str | Path] = (),
        locked_joints: dict[str, float] | None = None,
        allow_meshes_outside: bool = False,
    ) -> Robot:
        """A robot from a URDF file or URDF text.

        Mesh files are read only from inside the URDF's directory and ``package_dirs``
        (``..`` above them, absolute paths and ``file://`` URLs outside them are refused
        before any file is opened), and a URDF with more than ``MAX_JOINTS`` (100) movable
        joints is refused before Pinocchio allocates its work space.

        Args:
            path_or_string: Path to a ``.urdf`` file, or the URDF document itself.
            tool_frame: Default frame for FK/Jacobians/IK; None picks the deepest leaf link.
            package_dirs: Where ``package://`` mesh paths resolve (used by the viewer).
            locked_joints: Joints to fix, ``{name: position}`` (e.g. gripper fingers).
            allow_meshes_outside: Read meshes wherever the URDF names them (only for a URDF
                you trust: it can then make armkit open any file it names).

        Raises:
            InvalidInput: The file does not exist, or is not UTF-8 text.
            ModelError: The URDF is malformed (every problem found is listed), has too many
                joints, or names a mesh outside the allowed directories.
            FrameNotFound: ``tool_frame`` or a locked joint is not in the model.
        """
        text, path = _read_urdf(path_or_string)
        dirs = list(package_dirs)
        if path is not None:
            dirs.append(str(Path(path).parent))
        km = KinematicModel(
            text,
            tool_frame=tool_frame,
            package_dirs=dirs,
            locked_joints=locked_joints,
            urdf_path=path,
            allow_meshes_outside=allow_meshes_outside,
        )
        return cls(km, source=path or "URDF text")

    @classmethod
    def load(
        cls,
        name: str,
        tool_frame: str | None = None,
        *,
        locked_joints: dict[str, float] | None = None,
    ) -> Robot:
        """A bundled robot (see :meth:`available`) or an example-robot-data arm, by name.

        Bundled DH robots: ``puma560``, ``stanford``, ``ur5_dh``, ``kr5``, ``cobra600``,
        ``planar2``, ``planar3``, ``panda_mdh``. Example-robot-data arms (e.g. ``panda``,
        ``ur5``) are read from the installed data, offline; the Panda's fingers are locked so it
        is the 7-DoF arm, with ``panda_hand_tcp`` as tool frame. The LeRobot SO-ARM arms
        (``so100``, ``so101``) load as fixed-base 5-DoF arms with the jaw locked and the
        gripper as tool; reach a position and a pointing direction with
        ``robot.ik(target, q0, mask="pointing")``.

        ``locked_joints`` sets (or adds) locked joints of an example-robot-data arm, e.g. an
        open hand for grasping: ``Robot.load("panda", locked_joints={"panda_finger_joint1":
        0.04, "panda_finger_joint2": 0.04})`` (each value within the joint's limits). The
        fingers then sit open in the kinematics, the viewer and the collision model.

        Raises:
            RobotNotFound: The name is neither; the message lists what can be loaded.
            InvalidInput: ``locked_joints`` for a bundled DH robot (it has no hand to open),
                or a locked position outside the joint's limits.
            FrameNotFound: A locked joint the arm does not have.
        """
        if not isinstance(name, str):
            raise InvalidInput(f"robot name must be a string, got {type(name).__name__}")
        key = name.strip().lower()
        factory = BUNDLED.get(key)
        if factory is not None and locked_joints is not None:
            raise InvalidInput(
                f"{key!r} is a bundled DH robot with no joints to lock; locked_joints applies "
                "to example-robot-data arms (or Robot.from_urdf(robot.urdf, locked_joints=...))"
            )
        if factory is not None:
            robot = cls._from_bundled(key, factory())
            if tool_frame is not None:
                robot._km.tool_frame = tool_frame
            return robot
        try:
            urdf_path, package_dir, arm = _erd.locate(key)
        except RobotNotFound:
            raise RobotNotFound(name, cls.available()) from None
        robot = cls.from_urdf(
            urdf_path,
            tool_frame=tool_frame or arm.tool_frame,
            package_dirs=[package_dir],
            locked_joints=_locked(arm.locked, locked_joints),
        )
        robot.source = f"example-robot-data {key!r}"
        if tool_frame is None:
            robot._km.approach_axis = arm.approach_axis
        robot.srdf_path = arm.srdf_path
        return robot

    @classmethod
    def _from_bundled(cls, name: str, dh: DHRobot) -> Robot:
        """A bundled DH robot from its checked-in URDF (no URDF writer, no yourdfpy import).

        The file is the writer's own output for this table (``urdf/``, a test fails if they
        drift); a cheap guard compares its FK with the table's own DH product at two
        configurations, and a file that disagrees (edited, or stale) is written anew.
        """
        path = urdf_path(name)
        if path.is_file():
            km = KinematicModel(path.read_text(encoding="utf-8"), tool_frame="tool")
            if _matches_table(km, dh):
                return cls(km, dh=dh, source=f"DH table {dh.name!r}")
        return cls.from_dh(dh)

    @staticmethod
    def available() -> list[str]:
        """Names :meth:`load` accepts: the bundled DH robots, then example-robot-data arms."""
        return list(BUNDLED) + _erd.available()

    # ----------------------------------------------------------------- properties
    @property
    def model(self) -> KinematicModel:
        """The :class:`~armkit.models.model.KinematicModel` (Pinocchio model and data)."""
        return self._km

    @property
    def name(self) -> str:
        """Robot name."""
        return self._km.name

    @property
    def nq(self) -> int:
        """Number of joint coordinates (one per joint)."""
        return self._km.nq

    @property
    def nv(self) -> int:
        """Number of joint velocities (equal to ``nq``)."""
        return self._km.nv

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names in ``q`` order."""
        return self._km.joint_names

    @property
    def qlim(self) -> np.ndarray:
        """(2, nq) array: row 0 the lower, row 1 the upper limits (±inf for continuous joints)."""
        return np.array([self._km.lower, self._km.upper])

    @property
    def continuous(self) -> np.ndarray:
        """(nq,) bool mask of continuous (unlimited revolute) joints."""
        return self._km.continuous

    @property
    def velocity_limit(self) -> np.ndarray:
        """(nv,) joint speed limits from the URDF [rad/s or m/s]; inf where none is given."""
        return self._km.velocity_limit

    @property
    def frames(self) -> tuple[str, ...]:
        """Names of every frame (links, joints, fixed frames)."""
        return self._km.frame_names

    @property
    def tool_frame(self) -> str:
        """The default frame of FK, Jacobians and IK."""
        return self._km.tool_frame

    @property
    def urdf(self) -> str:
        """The URDF text the model was built from."""
        return self._km.urdf

    def random_q(self, rng: np.random.Generator) -> np.ndarray:
        """A configuration drawn uniformly within the limits (continuous joints in [-π, π))."""
        return self._km.random_q(rng)

    def neutral(self) -> np.ndarray:
        """Zeros, except the middle of the range for joints whose range excludes zero."""
        return self._km.neutral()

    def within_limits(self, q: ArrayLike, tol: float = 0.0) -> bool:
        """True if ``q`` is inside the joint limits (widened by ``tol`` >= 0).

        Raises:
            InvalidInput: Bad ``q`` or ``tol``.
        """
        t = as_scalar(tol, "tol")
        if t < 0:
            raise InvalidInput(f"tol must be >= 0, got {t}")
        return self._km.within_limits(self._km.check_q(q), t)

    # ----------------------------------------------------------------- kinematics
    def fk(self, q: ArrayLike, *positional: Any, frame: str | None = None) -> SE3:
        """``T_world_frame`` at ``q`` (the tool frame by default): :func:`armkit.kinematics.fk`."""
        if positional:
            (frame,) = by_keyword(positional, "Robot.fk", frame=(frame, None))
        return _kin.fk(self._km, q, frame=frame)

    def fk_all(self, q: ArrayLike) -> dict[str, SE3]:
        """Every joint frame at ``q``, as ``{name: T_world_frame}``.

        For a DH robot these are the DH frames ``link0`` … ``linkN`` (frame j moves with
        joint j); for a URDF robot the frames of its joints, in joint order.
        """
        if self.dh is not None:
            names = [f"link{j}" for j in range(self.dh.n + 1)]
        else:
            names = list(self.joint_names)
        return _kin.fk_frames(self._km, q, names)

    def fk_batch(
        self,
        Q: ArrayLike,
        *positional: Any,
        frame: str | None = None,
        backend: str | None = None,
        client: Any = None,
        chunk_size: int | None = None,
        workers: int | None = None,
    ) -> np.ndarray:
        """FK for each row of ``Q`` (N, nq), as (N, 4, 4) homogeneous matrices.

        ``backend``, ``client`` and ``workers`` as for :meth:`ik_batch` (default: this
        process, vectorised).

        Raises:
            InvalidInput: Bad ``Q``, frame or back end.
        """
        if positional:
            (frame,) = by_keyword(positional, "Robot.fk_batch", frame=(frame, None))
        return _kin.fk_batch(
            self._km,
            Q,
            frame=frame,
            backend=backend,
            client=client,
            chunk_size=chunk_size,
            workers=workers,
        )

    def jacobian(
        self, q: ArrayLike, *positional: Any, frame: str | None = None, reference: str = "world"
    ) -> np.ndarray:
        """Geometric Jacobian (6, nv), rows ``[v; ω]``; ``reference`` "world" or "local"."""
        if positional:
            frame, reference = by_keyword(
                positional, "Robot.jacobian", frame=(frame, None), reference=(reference, "world")
            )
        return _kin.jacobian(self._km, q, frame=frame, reference=reference)  # type: ignore[arg-type]

    def jacobian_batch(
        self, Q: ArrayLike, *positional: Any, frame: str | None = None, reference: str = "world"
    ) -> np.ndarray:
        """Geometric Jacobians for each row of ``Q`` (N, nq), as (N, 6, nv)."""
        if positional:
            frame, reference = by_keyword(
                positional,
                "Robot.jacobian_batch",
                frame=(frame, None),
                reference=(reference, "world"),
            )
        return _kin.jacobian_batch(self._km, Q, frame=frame, reference=reference)  # type: ignore[arg-type]

    def jacobian_analytical(
        self, q: ArrayLike, representation: str = "rpy", *positional: Any, frame: str | None = None
    ) -> np.ndarray:
        """Analytical Jacobian (6, nv) for ``"rpy"``, ``"euler"`` (ZYZ) or ``"exp"`` rates."""
        if positional:
            (frame,) = by_keyword(positional, "Robot.jacobian_analytical", frame=(frame, None))
        return _kin.jacobian_analytical(self._km, q, representation, frame=frame)  # type: ignore[arg-type]

    def jacobian_dot(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        *positional: Any,
        frame: str | None = None,
        reference: str = "world",
    ) -> np.ndarray:
        """``dJ/dt`` (6, nv) along joint velocity ``qd``."""
        if positional:
            frame, reference = by_keyword(
                positional,
                "Robot.jacobian_dot",
                frame=(frame, None),
                reference=(reference, "world"),
            )
        return _kin.jacobian_dot(self._km, q, qd, frame=frame, reference=reference)  # type: ignore[arg-type]

    def manipulability(
        self,
        q: ArrayLike,
        method: str = "yoshikawa",
        axes: str | Sequence[int] = "all",
        *positional: Any,
        frame: str | None = None,
    ) -> float:
        """Manipulability at ``q``: "yoshikawa", "invcondition", "minsingular" or "asada"."""
        if positional:
            (frame,) = by_keyword(positional, "Robot.manipulability", frame=(frame, None))
        return _kin.manipulability(self._km, q, method, axes, frame=frame)  # type: ignore[arg-type]

    def velocity_ellipsoid(
        self, q: ArrayLike, axes: str = "trans", *positional: Any, frame: str | None = None
    ) -> Ellipsoid:
        """Radii, principal axes and centre of the velocity ellipsoid at ``q``."""
        if positional:
            (frame,) = by_keyword(positional, "Robot.velocity_ellipsoid", frame=(frame, None))
        return _kin.velocity_ellipsoid(self._km, q, axes, frame=frame)  # type: ignore[arg-type]

    # ----------------------------------------------------------------- collision
    @property
    def collision(self) -> CollisionModel:
        """The self-collision model on the URDF's collision geometry (built on first use).

        Pairs an SRDF disables are not checked (example-robot-data's, found by
        :meth:`load`). A robot without an SRDF (a DH robot, a URDF on its own) has the pairs
        that collide in every one of 1000 seeded random configurations (joint housings that
        overlap by construction: a spherical wrist's three hubs share a point) and those
        proven apart over the whole joint box disabled when the model is built
        (:meth:`~armkit.collision.CollisionModel.disable_unneeded_pairs`, computed once per
        URDF and kept in the user's cache directory); ``robot.collision.write_srdf(path)``
        saves the result as an SRDF.

        Raises:
            ModelError: The URDF has no collision geometry, or its meshes cannot be read.
        """
        cm = self.__dict__.get("_collision")
        if cm is None:
            from .collision import CollisionModel

            cm = CollisionModel(self._km, srdf=self.srdf_path)
            if self.srdf_path is None:
                cm.disable_unneeded_pairs()  # kept as cm.sampled
            self._collision = cm
        return cm

    def in_collision(self, q: ArrayLike, *positional: Any, scene: Scene | None = None) -> bool:
        """True if the robot collides with itself, or with ``scene``, at ``q``.

        See :attr:`collision` for the geometry and the pairs checked.

        Raises:
            InvalidInput: Bad ``q`` or scene.
        """
        if positional:
            (scene,) = by_keyword(positional, "Robot.in_collision", scene=(scene, None))
        return self.collision.in_collision(q, scene=scene)

    def collisions(
        self, q: ArrayLike, *positional: Any, scene: Scene | None = None
    ) -> list[tuple[str, str]]:
        """The pairs in collision at ``q``, by link and object name.

        Raises:
            InvalidInput: Bad ``q`` or scene.
        """
        if positional:
            (scene,) = by_keyword(positional, "Robot.collisions", scene=(scene, None))
        return self.collision.collisions(q, scene=scene)

    def in_collision_batch(
        self, Q: ArrayLike, *positional: Any, scene: Scene | None = None
    ) -> np.ndarray:
        """:meth:`in_collision` for each row of ``Q`` (N, nq): an (N,) bool array.

        Raises:
            InvalidInput: Bad ``Q`` or scene.
        """
        if positional:
            (scene,) = by_keyword(positional, "Robot.in_collision_batch", scene=(scene, None))
        return self.collision.in_collision_batch(Q, scene=scene)

    def distance(
        self,
        q: ArrayLike,
        *positional: Any,
        scene: Scene | None = None,
        model: str = "meshes",
    ) -> Distance:
        """Smallest distance at ``q`` between the robot's checked pairs (and the scene).

        On the collision meshes by default (coal's exact distance, milliseconds on meshes);
        ``model="spheres"`` for the sphere model's bound (never more than the true distance,
        in microseconds). See :meth:`armkit.collision.CollisionModel.distance`.

        Raises:
            InvalidInput: Bad ``q``, scene or model.
        """
        if positional:
            scene, model = by_keyword(
                positional, "Robot.distance", scene=(scene, None), model=(model, "meshes")
            )
        return self.collision.distance(q, scene=scene, model=model)

    def check_motion(
        self,
        q_start: ArrayLike,
        q_goal: ArrayLike,
        *positional: Any,
        scene: Scene | None = None,
        resolution: float = 0.01,
    ) -> MotionCheck:
        """Is the straight joint-space motion from ``q_start`` to ``q_goal`` collision-free?

        Certified for the whole motion, not only at sampled states; ``resolution`` [m] bounds
        the motion between checked states near obstacles (see
        :meth:`armkit.collision.CollisionModel.check_motion`).

        Raises:
            InvalidInput: Bad configurations, scene or resolution.
        """
        if positional:
            scene, resolution = by_keyword(
                positional,
                "Robot.check_motion",
                scene=(scene, None),
                resolution=(resolution, 0.01),
            )
        return self.collision.check_motion(
            q_start,
            q_goal,
            scene=scene,
            resolution=resolution,
        )

    def attach(
        self, scene: Scene, name: str, q: ArrayLike, link: str | None = None, touch_links=()
    ) -> None:
        """Attach scene object ``name`` to ``link`` (the tool frame) where it is at ``q``.

        The object keeps its world pose at ``q`` and moves with the link from then on (a
        grasped part): ``T_link_object = T_world_link(q)⁻¹ T_world_object``.

        Raises:
            InvalidInput: Bad arguments, or an object that is already attached.
            FrameNotFound: Unknown link.
        """
        from .collision import Scene as _Scene

        if not isinstance(scene, _Scene):
            raise InvalidInput(f"scene must be an armkit Scene, got {type(scene).__name__}")
        obj = scene[name]
        if obj.attached_to is not None:
            raise InvalidInput(f"object {name!r} is already attached to {obj.attached_to!r}")
        link = self.tool_frame if link is None else link
        T_world_link = self.fk(q, frame=link)
        scene.attach(name, link, T_world_link.inverse() @ obj.pose, tuple(touch_links))

    # ----------------------------------------------------------------- inverse kinematics
    def ik(
        self,
        target: SE3,
        q0: ArrayLike | None = None,
        *positional: Any,
        frame: str | None = None,
        scene: Scene | None = None,
        collision_free: bool = False,
        margin: float = 0.0,
        **options: Any,
    ) -> IKResult:
        """Inverse kinematics with hard joint limits; see :func:`armkit.ik.solve_ik` for options.

        On robots with a closed form (see :meth:`ik_analytic`), a plain full-pose request on
        the tool frame returns the closed-form solution nearest ``q0`` inside the limits,
        checked by FK; pass ``method="numerical"`` to iterate from ``q0`` instead (the
        closed-form solutions are then the first restart seeds).

        With ``scene`` (or ``collision_free=True`` for self-collision alone) only solutions
        free of self- and scene collision count (see :attr:`collision`): closed-form solutions
        in collision are skipped, iterations restart; when every solution found collides,
        ``reason`` is "in collision" and ``collisions`` names the pairs. ``margin`` [m] asks
        for at least that clearance, measured on the collision geometry (coal's distance).

        Returns an :class:`~armkit.ik.IKResult` (``q`` always inside the limits; ``success``
        from the FK error). An unreachable target does not raise: ``success`` is False and
        ``reason`` says why.

        Raises:
            InvalidInput: Bad target, q0, scene or options (see :func:`armkit.ik.solve_ik`).
        """
        if positional:
            (frame,) = by_keyword(positional, "Robot.ik", frame=(frame, None))
        clearance = as_scalar(margin, "margin")
        if not 0.0 <= clearance <= 10.0:
            raise InvalidInput(f"margin must be in [0, 10] m, got {clearance}")
        if scene is None and not collision_free and clearance == 0.0:
            return solve_ik(self._km, target, q0, frame=frame, **options)
        cm = self.collision
        free = cm.checks(scene).free_with_clearance(clearance)  # validates the scene first
        res = solve_ik(self._km, target, q0, frame=frame, feasible=free, **options)
        if res.reason == "in collision":
            res = dataclasses.replace(res, collisions=tuple(cm.collisions(res.q, scene=scene)))
        return res

    def _analytic_solver(self):
        """The closed-form solver of this robot's tool frame, or None (cached on the model)."""
        return closed_form_solver(self._km)

    def ik_batch(
        self,
        targets: Sequence[SE3],
        q0: ArrayLike | None = None,
        *,
        backend: str | None = None,
        client: Any = None,
        chunk_size: int | None = None,
        **options: Any,
    ) -> list[IKResult]:
        """IK of many independent targets, in order (``progress=True`` shows a bar).

        Each target is solved as :meth:`ik` would (closed form first where the robot has one),
        target k with seed ``rng + k`` (``rng`` an int), so the results do not depend on where
        they are computed. ``backend``: ``"serial"`` (this process), ``"processes"`` (a pool
        of ``workers=`` processes, default: one per core) or ``"dask"`` (``client=`` a
        ``dask.distributed.Client``, else the current one, else a ``LocalCluster`` closed
        afterwards); the work goes out in chunks of ``chunk_size`` targets (default: 1,000 to
        100,000), the robot rebuilt from its URDF once per worker (see
        :mod:`armkit._parallel`). ``workers``: None, the back end's default (this process
        without ``backend``, one per core with one); 0, this process; N, N worker processes
        (``"processes"`` when no back end is named) -- the same in every batch call.

        Raises:
            InvalidInput: Bad targets, q0, options or back end.
            NotSupported: ``backend="dask"`` without dask installed.
            SolverError: Workers could not start, or a chunk failed twice (its indices named).
        """
        return ik_batch(
            self._km, targets, q0, backend=backend, client=client, chunk_size=chunk_size, **options
        )

    def ik_path(
        self,
        poses: Sequence[SE3],
        q0: ArrayLike,
        *positional: Any,
        scene: Scene | None = None,
        **options: Any,
    ) -> IKPathResult:
        """IK along a path, warm-starting each pose from the previous solution.

        With ``scene`` only collision-free solutions count; the first pose with none is
        reported as ``collision_index`` with its ``collision_pairs``.

        Raises:
            InvalidInput: Bad poses, q0, scene or options.
        """
        if positional:
            (scene,) = by_keyword(positional, "Robot.ik_path", scene=(scene, None))
        if scene is None:
            return ik_path(self._km, poses, q0, **options)
        cm = self.collision
        res = ik_path(self._km, poses, q0, feasible=cm.checks(scene).free, **options)
        bad = [k for k, r in enumerate(res.results) if r.reason == "in collision"]
        if not bad:
            return res
        k = bad[0]
        pairs = tuple(cm.collisions(res.results[k].q, scene=scene))
        return dataclasses.replace(res, collision_index=k, collision_pairs=pairs)

    def ik_analytic(self, target: SE3, within_limits: bool = True) -> list[AnalyticSolution]:
        """Every closed-form solution (named) for ``target``, inside the limits by default.

        Inside the limits means every 2π copy of each solution that lies inside them, so a
        joint whose range reaches past ±π (or spans more than a turn) is covered.

        Available for two- and three-link planar arms, Puma560-type arms (DH robots) and 6R
        arms of the Universal Robots type (joints 2-4 parallel, axes 5 and 6 meeting), from a
        DH table or a URDF (see :mod:`armkit.ik.analytic`).

        Raises:
            NotSupported: This robot has no closed-form solver.
        """
        return solve_analytic(self._km, target, within_limits=within_limits)

    def resolved_rate(self, goal: SE3, **options: Any) -> ResolvedRateController:
        """A resolved-rate motion controller toward ``goal`` (see :mod:`armkit.ik.rrmc`)."""
        return ResolvedRateController(self._km, goal, **options)

    # ----------------------------------------------------------------- display
    def __repr__(self) -> str:
        return (
            f"Robot({self.name!r}, nq={self.nq}, tool_frame={self.tool_frame!r}, "
            f"source={self.source!r})"
        )

    def __str__(self) -> str:
        lines = [repr(self)]
        lo, hi = self.qlim
        for name, a, b, c in zip(self.joint_names, lo, hi, self.continuous, strict=True):
            rng = "continuous" if c else f"[{a:.4g}, {b:.4g}]"
            lines.append(f"  {name}: {rng}")
        return "\n".join(lines)


def _locked(defaults: dict[str, float], given: object) -> Any:
    """An arm's default locked joints, with the user's positions over them."""
    if given is None:
        return dict(defaults) or None
    if not isinstance(given, dict):
        return given  # KinematicModel refuses it, saying what it takes
    return {**defaults, **given} or None
