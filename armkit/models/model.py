"""The Pinocchio model wrapper: one ``pinocchio.Model`` + ``Data``, frame ids and limits.

Every kinematic function in :mod:`armkit.kinematics` takes a :class:`KinematicModel`. It is built
from URDF text (a DH robot's generated URDF, a URDF file, or an example-robot-data robot), after
:func:`armkit.models.urdf.prepare_for_pinocchio` has checked and normalised the text.

The joint coordinates ``q`` are one number per joint (an angle [rad] for revolute and
continuous joints, a length [m] for prismatic joints), so ``nq == nv``. Continuous joints are
loaded as revolute joints with infinite limits, so their coordinate is an angle too (Pinocchio
would use a (cos, sin) pair).
"""

from __future__ import annotations

import math
import threading
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .._validation import as_array, as_scalar
from ..errors import FrameNotFound, InvalidInput, ModelError
from .mesh_paths import check_mesh_paths
from .urdf import prepare_for_pinocchio

_ndarray = np.ndarray
_F64 = np.dtype(np.float64)


class KinematicModel:
    """A Pinocchio model of a serial robot, ready for kinematics.

    Attributes:
        model: The ``pinocchio.Model``.
        data: Its ``pinocchio.Data``: the work space of the thread that reads it (each thread
            gets its own on first use, so one model serves any number of threads).
        name: Robot name.
        urdf: The URDF text the model was built from (after armkit's normalisation).
        package_dirs: Directories used to resolve ``package://`` mesh paths.
        joint_names: Names of the joints, in ``q`` order.
        lower, upper: Joint limits, (nq,) each; ±inf for continuous joints.
        velocity_limit: Joint speed limits from the URDF, (nv,); inf where the URDF gives 0.
        continuous: (nq,) bool mask of continuous joints.
        tool_frame: Name of the default frame for FK/Jacobians/IK; setting it checks the
            name and moves ``tool_frame_id`` with it.
        tool_frame_id: Pinocchio frame index of ``tool_frame`` (kept in step by its setter;
            a plain attribute, read on every FK call).
        cache: The model's one cache of derived constants, keyed ``"module.name"`` (with the
            frame id or dtype where they depend on one): joint axes and the compiled kernels'
            arrays (:mod:`armkit.kinematics.batch`), joint-copy specs
            (:mod:`armkit.ik.copies`), closed-form solvers (:mod:`armkit.ik.analytic`), IK
            restart banks (:mod:`armkit.ik.seeds`). Each entry depends on the model alone,
            so threads share them (two racing builds build equal values).
        dh: The DH table the model was generated from (set by ``Robot.from_dh``), or None.
        approach_axis: The tool frame's approach (pointing) axis, 0/1/2 for x/y/z (default z);
            IK's ``mask="pointing"`` keeps the position and this axis' direction.
    """

    def __init__(
        self,
        urdf_text: str,
        *,
        tool_frame: str | None = None,
        package_dirs: Sequence[str | Path] = (),
        locked_joints: dict[str, float] | None = None,
        urdf_path: str | None = None,
        approach_axis: int = 2,
        allow_meshes_outside: bool = False,
    ):
        import pinocchio as pin

        if not isinstance(urdf_text, str):
            raise InvalidInput(
                f"KinematicModel takes the URDF text (str), got {type(urdf_text).__name__}; "
                "use Robot.from_urdf for a file"
            )
        if locked_joints is not None and not isinstance(locked_joints, dict):
            raise InvalidInput(
                "locked_joints must be a dict {joint name: position}, got "
                f"{type(locked_joints).__name__}"
            )
        dirs = tuple(str(p) for p in package_dirs)
        self._init_args: dict[str, Any] = {
            "urdf_text": urdf_text,
            "tool_frame": tool_frame,
            "package_dirs": dirs,
            "locked_joints": dict(locked_joints) if locked_joints else None,
            "urdf_path": urdf_path,
            "allow_meshes_outside": bool(allow_meshes_outside),
        }
        prepared = prepare_for_pinocchio(urdf_text)
        check_mesh_paths(prepared.meshes, dirs, allow_meshes_outside)
        if locked_joints:
            prepared.text, locked_joints = _rename_clashing_joints(prepared, locked_joints)
        try:
            model = pin.buildModelFromXML(prepared.text)
        except (ValueError, RuntimeError) as e:
            raise ModelError(f"Pinocchio could not load the URDF: {e}") from e
        # continuous joints: revolute with no limits
        for jname in prepared.continuous:
            jid = model.getJointId(jname)
            iq = model.joints[jid].idx_q
            model.lowerPositionLimit[iq] = -np.inf
            model.upperPositionLimit[iq] = np.inf
        self._full_model = model
        self._locked: tuple[list[int], np.ndarray] | None = None
        if locked_joints:
            model, self._locked = self._lock(model, locked_joints)
        for j in model.joints[1:]:
            if j.nq != 1 or j.nv != 1:
                raise ModelError(
                    f"joint type {j.shortname()} has nq={j.nq}, nv={j.nv}; armkit supports "
                    "serial chains of 1-DoF joints"
                )
        self.model = model
        self._per_thread = PerThreadData(model)
        self.name = prepared.name
        self.urdf = prepared.text
        self.urdf_path = urdf_path
        self.package_dirs = tuple(str(p) for p in package_dirs)
        self.joint_names: tuple[str, ...] = tuple(model.names[1:])
        self.lower = np.array(model.lowerPositionLimit, dtype=float)
        self.upper = np.array(model.upperPositionLimit, dtype=float)
        vel = np.array(model.velocityLimit, dtype=float)
        self.velocity_limit = np.where(vel > 0, vel, np.inf)
        cont = set(prepared.continuous)
        self.continuous = np.array([n in cont for n in self.joint_names], dtype=bool)
        self.any_continuous = bool(self.continuous.any())
        self.prismatic = np.array(
            [j.shortname().startswith("JointModelP") for j in model.joints[1:]], dtype=bool
        )
        self.lower.flags.writeable = False
        self.upper.flags.writeable = False
        self._lower_list, self._upper_list = self.lower.tolist(), self.upper.tolist()
        self.velocity_limit.flags.writeable = False
        self.continuous.flags.writeable = False
        self.prismatic.flags.writeable = False
        self.dh: Any = None
        if approach_axis not in (0, 1, 2) or isinstance(approach_axis, bool):
            raise InvalidInput(f"approach_axis must be 0, 1 or 2 (x, y, z), got {approach_axis!r}")
        self.approach_axis = int(approach_axis)
        self._frame_ids: dict[str, int] = {}
        for i, f in enumerate(model.frames):
            self._frame_ids.setdefault(f.name, i)
        self.frame_names: tuple[str, ...] = tuple(self._frame_ids)
        self.cache: dict[Any, Any] = {}
        self.tool_frame = tool_frame if tool_frame is not None else self._default_tool_frame()
        self.nq = int(model.nq)
        self.nv = int(model.nv)
        self._shape = (self.nq,)
        self._pin = pin

    @property
    def tool_frame(self) -> str:
        """Name of the default frame for FK, Jacobians and IK."""
        return self._tool_frame

    @tool_frame.setter
    def tool_frame(self, name: str) -> None:
        if not isinstance(name, str):
            raise InvalidInput(f"tool_frame must be a frame name (str), got {name!r:.80}")
        self.tool_frame_id = self.frame_id(name)  # raises FrameNotFound for a bad name
        self._tool_frame = name

    @property
    def data(self) -> Any:
        """The calling thread's ``pinocchio.Data`` of :attr:`model` (made on its first read)."""
        return self._per_thread.data

    def init_args(self) -> dict[str, Any]:
        """Keyword arguments that rebuild this model (e.g. in a worker process)."""
        args = dict(self._init_args)
        args["tool_frame"] = self.tool_frame
        args["approach_axis"] = self.approach_axis
        return args

    # ----------------------------------------------------------------- construction helpers
    @staticmethod
    def _lock(model: Any, locked: dict[str, float]) -> tuple[Any, tuple[list[int], np.ndarray]]:
        import pinocchio as pin

        names = list(model.names)
        ids = []
        q_ref = pin.neutral(model)
        for jname, value in locked.items():
            if jname not in names:
                raise FrameNotFound(jname, names[1:], kind="joint")
            jid = model.getJointId(jname)
            joint = model.joints[jid]
            if joint.nq != 1:
                raise InvalidInput(
                    f"locked joint {jname!r} has {joint.nq} position coordinates; only "
                    "revolute and prismatic joints with limits can be locked"
                )
            v = as_scalar(value, f"locked_joints[{jname!r}]")
            lo, hi = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
            if not lo - 1e-12 <= v <= hi + 1e-12:
                raise InvalidInput(
                    f"locked joint {jname!r} at {v:g} is outside its limits [{lo:g}, {hi:g}]"
                )
            ids.append(jid)
            q_ref[joint.idx_q] = v
        return pin.buildReducedModel(model, ids, q_ref), (ids, q_ref)

    def _default_tool_frame(self) -> str:
        """The leaf link deepest in the tree (ties: the first one)."""
        frames = self.model.frames
        import pinocchio as pin

        depth = [0] * len(frames)
        parents = {f.parentFrame for f in frames}
        for i, f in enumerate(frames):
            depth[i] = 0 if i == 0 else depth[f.parentFrame] + 1
        best, best_depth = None, -1
        for i, f in enumerate(frames):
            if f.type == pin.FrameType.BODY and i not in parents and depth[i] > best_depth:
                best, best_depth = f.name, depth[i]
        if best is None:
            raise ModelError("the model has no link frames to use as the tool frame")
        return best

    # ----------------------------------------------------------------- frames
    def frame_id(self, name: str | None) -> int:
        """Pinocchio frame index of ``name`` (None: the tool frame).

        Raises:
            FrameNotFound: The name is not a frame; the message lists the frames.
        """
        if name is None:
            return self.tool_frame_id
        fid = self._frame_ids.get(name) if isinstance(name, str) else None
        if fid is None:
            raise FrameNotFound(str(name), self.frame_names)
        return fid

    # ----------------------------------------------------------------- configurations
    def check_q(self, q: object, name: str = "q") -> np.ndarray:
        """Return q as a finite float (nq,) array, or raise :class:`InvalidInput` (fast path).

        Raises:
            InvalidInput: Not a finite (nq,) array of real numbers.
        """
        if type(q) is _ndarray and q.dtype is _F64 and q.shape == self._shape:
            arr = q
        else:
            arr = as_array(q, name)
            if arr.shape != (self.nq,):
                raise InvalidInput(
                    f"{name} must have shape ({self.nq},) for {self.name!r} "
                    f"(joints {list(self.joint_names)}), got shape {arr.shape}"
                )
        if not math.isfinite(sum(arr.tolist())):  # NaN/inf propagate; fastest test for small n
            bad = [self.joint_names[i] for i in np.flatnonzero(~np.isfinite(arr))]
            if not bad:
                raise InvalidInput(f"{name} has values too large to be joint coordinates")
            raise InvalidInput(f"{name} must be finite; non-finite values for joints {bad}")
        return arr

    def check_Q(self, Q: object, name: str = "Q") -> np.ndarray:
        """Return Q as a finite (N, nq) float array, or raise :class:`InvalidInput`.

        Raises:
            InvalidInput: Not a finite (N, nq) array of real numbers.
        """
        arr = as_array(Q, name)
        if arr.ndim != 2 or arr.shape[1] != self.nq:
            raise InvalidInput(f"{name} must have shape (N, {self.nq}), got shape {arr.shape}")
        if not np.all(np.isfinite(arr)):
            rows = np.flatnonzero(~np.all(np.isfinite(arr), axis=1))[:5].tolist()
            raise InvalidInput(f"{name} must be finite; rows {rows} hold NaN/inf")
        return arr

    def within_limits(self, q: np.ndarray, tol: float = 0.0) -> bool:
        """True if ``lower - tol <= q <= upper + tol`` for every joint."""
        if tol == 0.0:  # on floats: for a handful of joints, cheaper than two array passes
            for v, lo, hi in zip(q.tolist(), self._lower_list, self._upper_list):  # noqa: B905
                if not lo <= v <= hi:  # (NaN fails too)
                    return False
            return True
        return bool(np.all(q >= self.lower - tol) and np.all(q <= self.upper + tol))

    def random_q(self, rng: np.random.Generator) -> np.ndarray:
        """A configuration uniform within the limits; continuous joints uniform in [-π, π).

        Raises:
            InvalidInput: Bad ``rng`` (the message says which, and what is allowed).
        """
        if not isinstance(rng, np.random.Generator):
            raise InvalidInput(
                f"rng must be a numpy.random.Generator (np.random.default_rng(seed)), got "
                f"{type(rng).__name__}"
            )
        lo = np.where(self.continuous, -math.pi, self.lower)
        hi = np.where(self.continuous, math.pi, self.upper)
        return rng.uniform(lo, hi)

    def neutral(self) -> np.ndarray:
        """Zero where zero is inside the limits, else the middle of the range."""
        q = np.zeros(self.nq)
        outside = (q < self.lower) | (q > self.upper)
        q[outside] = 0.5 * (self.lower[outside] + self.upper[outside])
        return q

    def visual_model(self) -> Any:
        """The ``pinocchio.GeometryModel`` of the URDF's visual geometry, matching ``model``.

        Meshes resolve through ``package_dirs`` (offline). Built on first use.

        Raises:
            ModelError: Pinocchio cannot read the visual geometry (e.g. a missing mesh file).
        """
        cached = self.__dict__.get("_visual")
        if cached is None:
            cached = self._visual = self._geometry("visual")
        return cached

    def collision_geometry(self) -> Any:
        """A new ``pinocchio.GeometryModel`` of the URDF's ``<collision>`` geometry.

        Meshes resolve through ``package_dirs`` (offline); locked joints are folded in, as for
        the kinematic model. Each call builds a fresh one (a collision model owns its pairs).

        Raises:
            ModelError: Pinocchio cannot read the collision geometry (e.g. a missing mesh).
        """
        return self._geometry("collision")

    def _geometry(self, kind: str) -> Any:
        import pinocchio as pin

        gtype = pin.GeometryType.VISUAL if kind == "visual" else pin.GeometryType.COLLISION
        try:
            geom = pin.buildGeomFromUrdfString(
                self._full_model, self.urdf, gtype, package_dirs=list(self.package_dirs)
            )
        except (ValueError, RuntimeError, OSError) as e:
            raise ModelError(f"cannot load the {kind} geometry of {self.name!r}: {e}") from e
        if self._locked is not None:
            ids, q_ref = self._locked
            _, geom = pin.buildReducedModel(self._full_model, geom, ids, q_ref)
        return geom

    def has_inertia(self) -> bool:
        """True if the model has any mass or rotational inertia."""
        return any(
            inert.mass > 0 or np.any(inert.inertia != 0) for inert in self.model.inertias[1:]
        )


class PerThreadData(threading.local):
    """A ``pinocchio.Data`` per thread: ``__init__`` runs again in each thread that reads it."""

    def __init__(self, model: Any):
        self.data = model.createData()


def as_model(km: object) -> KinematicModel:
    """``km`` if it is a :class:`KinematicModel`, a Robot's model, or raise InvalidInput.

    Raises:
        InvalidInput: Anything else (the functions of :mod:`armkit.kinematics` and
            :mod:`armkit.ik` take ``robot.model``, or the Robot itself).
    """
    if km.__class__ is KinematicModel:
        return km
    inner = getattr(km, "_km", None)
    if isinstance(inner, KinematicModel):
        return inner
    if isinstance(km, KinematicModel):
        return km
    raise InvalidInput(
        f"expected a KinematicModel (robot.model) or a Robot, got {type(km).__name__}"
    )


def _rename_clashing_joints(
    prepared: Any, locked: dict[str, float]
) -> tuple[str, dict[str, float]]:
    """Rename locked joints that share a link's name (the SO-ARM's ``gripper``).

    Pinocchio's ``buildReducedModel`` finds frames by name and refuses a name that is both a
    joint and a link frame. A locked joint leaves the model, so renaming it (to
    ``<name>__locked``) changes nothing a user sees; the map of locked positions follows.
    """
    clash = [j for j in locked if j in prepared.link_parent or j == prepared.root]
    clash = [j for j in clash if j in prepared.joint_names]
    if not clash:
        return prepared.text, locked
    root = ET.fromstring(prepared.text)
    for el in root.iter("joint"):  # the joints, and references to them in <transmission>s
        if el.get("name") in clash:
            el.set("name", f"{el.get('name')}__locked")
    renamed = {(f"{j}__locked" if j in clash else j): v for j, v in locked.items()}
    return ET.tostring(root, encoding="unicode"), renamed


_WORKER_MODELS: dict[str, Any] = {}  # in each worker: the models rebuilt so far


def worker_model(init: dict[str, Any]) -> KinematicModel:
    """The kinematic model described by ``init`` (``KinematicModel.init_args``).

    Built once per process and reused by every chunk that process runs.
    """
    key = repr(sorted(init.items()))  # the URDF text and options: equal only for one model
    km = _WORKER_MODELS.get(key)
    if km is None:
        km = _WORKER_MODELS[key] = KinematicModel(**init)
    return km
