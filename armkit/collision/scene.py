"""Scenes: named obstacles (boxes, spheres, cylinders, meshes) with poses, some held by the robot.

A :class:`Scene` is plain data: what each object is, where it is (``T_world_object``), and, for
an object the robot holds, the link it is attached to (``T_link_object``), as in MoveIt's
planning scene. :meth:`Scene.from_moveit_yaml` reads MoveIt's planning-scene files
(``world.collision_objects`` with BOX / SPHERE / CYLINDER primitives: the format of
MotionBenchMaker's problems); :meth:`Scene.to_dict` / :meth:`Scene.from_dict` round-trip.
The collision model turns a scene into coal geometry when it checks against it.
"""

from __future__ import annotations

import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_array, as_scalar, as_vector
from ..errors import InvalidInput, ModelError
from ..spatial import SE3, SO3
from ..spatial.se3 import as_se3
from .yaml_safe import load_yaml

SHAPES = ("box", "sphere", "cylinder", "mesh")
#: Largest object size accepted [m].
MAX_SIZE = 1e4
#: Longest scene file read (YAML or JSON) [bytes].
MAX_TEXT_BYTES = 16 * 2**20


@dataclass(frozen=True)
class SceneObject:
    """One obstacle.

    Attributes:
        name: Unique name in its scene.
        shape: "box", "sphere", "cylinder" or "mesh".
        size: Box (x, y, z) edge lengths; sphere (radius,); cylinder (radius, length) along
            its z axis; mesh (scale,) [m].
        pose: ``T_world_object`` for a free object, ``T_link_object`` for an attached one.
        attached_to: The robot link holding it, or None.
        path: The mesh file, for meshes.
        touch_links: Robot links it may touch without counting as a collision (an attached
            object always may touch its own link).
    """

    name: str
    shape: str
    size: tuple[float, ...]
    pose: SE3
    attached_to: str | None = None
    path: str | None = None
    touch_links: tuple[str, ...] = field(default_factory=tuple)


def _size(value: object, n: int, name: str) -> tuple[float, ...]:
    v = as_vector(value, n, name) if n > 1 else np.array([as_scalar(value, name)])
    if not np.all(v > 0) or not np.all(v <= MAX_SIZE):
        raise InvalidInput(f"{name} must be > 0 and <= {MAX_SIZE:g} m, got {v.tolist()}")
    return tuple(float(x) for x in v)


_pose = as_se3

#: Scene states, unique in the process: a new scene or a changed one never shares a number with
#: another (an ``id()`` can be reused once its scene is gone).
_STATES = itertools.count()


class Scene:
    """A set of named obstacles; objects can be attached to robot links.

    Example:
        ``scene = Scene(); scene.add_box("table", (1.0, 0.8, 0.05), SE3.Trans(0.5, 0, 0.2))``
    """

    def __init__(self) -> None:
        self._objects: dict[str, SceneObject] = {}
        self._state = next(_STATES)  # new on every change (collision models cache by it)

    # ----------------------------------------------------------------- building
    def _add(self, obj: SceneObject) -> SceneObject:
        if not isinstance(obj.name, str) or not obj.name:
            raise InvalidInput(f"object name must be a non-empty string, got {obj.name!r}")
        if obj.name in self._objects:
            raise InvalidInput(f"the scene already has an object {obj.name!r}; remove it first")
        self._objects[obj.name] = obj
        self._state = next(_STATES)
        return obj

    def add_box(
        self, name: str, size: ArrayLike, pose: SE3 | ArrayLike | None = None
    ) -> SceneObject:
        """A box of edge lengths ``size`` (x, y, z) [m], centred at ``pose``.

        Raises:
            InvalidInput: A duplicate or empty name, sizes not in (0, 1e4] m, a bad pose.
        """
        return self._add(SceneObject(name, "box", _size(size, 3, "size"), _pose(pose, "pose")))

    def add_sphere(
        self, name: str, radius: float, pose: SE3 | ArrayLike | None = None
    ) -> SceneObject:
        """A sphere of ``radius`` [m] centred at ``pose``.

        Raises:
            InvalidInput: A duplicate or empty name, a radius not in (0, 1e4] m, a bad pose.
        """
        return self._add(
            SceneObject(name, "sphere", _size(radius, 1, "radius"), _pose(pose, "pose"))
        )

    def add_cylinder(
        self, name: str, radius: float, length: float, pose: SE3 | ArrayLike | None = None
    ) -> SceneObject:
        """A cylinder of ``radius`` and ``length`` [m] along the z axis of ``pose``, centred.

        Raises:
            InvalidInput: A duplicate or empty name, sizes not in (0, 1e4] m, a bad pose.
        """
        size = _size(radius, 1, "radius") + _size(length, 1, "length")
        return self._add(SceneObject(name, "cylinder", size, _pose(pose, "pose")))

    def add_mesh(
        self, name: str, path: str | Path, pose: SE3 | ArrayLike | None = None, scale: float = 1.0
    ) -> SceneObject:
        """A mesh from a file (STL, OBJ, DAE, ... as coal reads them), scaled by ``scale``.

        Raises:
            InvalidInput: A duplicate or empty name, a file that does not exist, a bad scale
                or pose.
        """
        if not isinstance(path, (str, Path)) or not Path(path).is_file():
            raise InvalidInput(f"mesh path must name an existing file, got {path!r}")
        obj = SceneObject(
            name, "mesh", _size(scale, 1, "scale"), _pose(pose, "pose"), path=str(path)
        )
        return self._add(obj)

    def remove(self, name: str) -> None:
        """Remove an object.

        Raises:
            InvalidInput: No object of that name.
        """
        if name not in self._objects:
            raise InvalidInput(f"no object {name!r} in the scene; objects: {sorted(self._objects)}")
        del self._objects[name]
        self._state = next(_STATES)

    def attach(
        self,
        name: str,
        link: str,
        pose_in_link: object = None,
        touch_links: tuple[str, ...] = (),
    ) -> SceneObject:
        """Attach an object to a robot link: it then moves with the link (a grasped part).

        Args:
            name: The object.
            link: The robot link (frame name) that holds it.
            pose_in_link: ``T_link_object``; None keeps its current pose numbers as that
                (use :meth:`armkit.Robot.attach` to keep it where it is in the world).
            touch_links: Links besides ``link`` it may touch (the fingers of a gripper).

        Raises:
            InvalidInput: No object of that name, or bad arguments.
        """
        obj = self[name]
        if not isinstance(link, str) or not link:
            raise InvalidInput(f"link must be a frame name, got {link!r}")
        if isinstance(touch_links, str) or not all(isinstance(t, str) for t in touch_links):
            raise InvalidInput("touch_links must be a sequence of link names")
        pose = obj.pose if pose_in_link is None else _pose(pose_in_link, "pose_in_link")
        new = SceneObject(obj.name, obj.shape, obj.size, pose, link, obj.path, tuple(touch_links))
        self._objects[name] = new
        self._state = next(_STATES)
        return new

    def detach(self, name: str, pose: SE3 | ArrayLike) -> SceneObject:
        """Detach an object, leaving it at ``pose`` (``T_world_object``).

        Raises:
            InvalidInput: No such object, not attached, or a bad pose.
        """
        obj = self[name]
        if obj.attached_to is None:
            raise InvalidInput(f"object {name!r} is not attached to the robot")
        new = SceneObject(obj.name, obj.shape, obj.size, _pose(pose, "pose"), None, obj.path)
        self._objects[name] = new
        self._state = next(_STATES)
        return new

    # ----------------------------------------------------------------- access
    def __setstate__(self, state: dict[str, Any]) -> None:
        # a copy (copy, deepcopy, pickle into another process) gets a state number of its own
        self.__dict__.update(state)
        self._objects = dict(self._objects)  # its own objects: changing one changes not both
        self._state = next(_STATES)

    def __getitem__(self, name: str) -> SceneObject:
        obj = self._objects.get(name) if isinstance(name, str) else None
        if obj is None:
            raise InvalidInput(f"no object {name!r} in the scene; objects: {sorted(self._objects)}")
        return obj

    def __contains__(self, name: object) -> bool:
        return name in self._objects

    def __len__(self) -> int:
        return len(self._objects)

    def __iter__(self):
        return iter(self._objects.values())

    @property
    def names(self) -> list[str]:
        """Object names, in insertion order."""
        return list(self._objects)

    def __repr__(self) -> str:
        kinds = ", ".join(f"{o.name}:{o.shape}" for o in self._objects.values())
        return f"Scene({len(self)} objects: {kinds})"

    # ----------------------------------------------------------------- files
    def to_dict(self) -> dict[str, Any]:
        """Plain data (lists, numbers, strings): :meth:`from_dict` rebuilds the scene."""
        out = []
        for o in self._objects.values():
            xyz, rpy = o.pose.as_xyz_rpy()
            d: dict[str, Any] = {
                "name": o.name,
                "shape": o.shape,
                "size": list(o.size),
                "xyz": xyz.tolist(),
                "rpy": rpy.tolist(),
            }
            if o.attached_to is not None:
                d["attached_to"] = o.attached_to
                d["touch_links"] = list(o.touch_links)
            if o.path is not None:
                d["path"] = o.path
            out.append(d)
        return {"objects": out}

    @classmethod
    def from_dict(cls, data: object) -> Scene:
        """The scene of a :meth:`to_dict` dictionary.

        Raises:
            InvalidInput: Not such a dictionary (the message says which entry is wrong).
        """
        if not isinstance(data, dict) or not isinstance(data.get("objects"), list):
            raise InvalidInput("a scene dictionary has a list under 'objects'")
        scene = cls()
        for k, d in enumerate(data["objects"]):
            if not isinstance(d, dict):
                raise InvalidInput(f"objects[{k}] must be a dictionary")
            try:
                name, shape, size = d["name"], d["shape"], d["size"]
                pose = SE3.from_xyz_rpy(d.get("xyz", (0, 0, 0)), d.get("rpy", (0, 0, 0)))
            except KeyError as e:
                raise InvalidInput(f"objects[{k}] lacks {e}") from e
            if shape == "box":
                scene.add_box(name, size, pose)
            elif shape == "sphere":
                scene.add_sphere(name, _one(size, "size"), pose)
            elif shape == "cylinder":
                r, length = as_vector(size, 2, "size")
                scene.add_cylinder(name, r, length, pose)
            elif shape == "mesh":
                scene.add_mesh(name, d.get("path", ""), pose, _one(size, "size"))
            else:
                raise InvalidInput(f"objects[{k}]: shape must be one of {list(SHAPES)}")
            if d.get("attached_to"):
                scene.attach(name, d["attached_to"], pose, tuple(d.get("touch_links", ())))
        return scene

    @classmethod
    def from_json(cls, source: str | Path) -> Scene:
        """A scene from a JSON file (or its text) holding a :meth:`to_dict` dictionary.

        Raises:
            InvalidInput: Not JSON, not a scene dictionary, more than ``MAX_TEXT_BYTES``, or
                nested deeper than Python's JSON reader goes.
            ModelError: The file cannot be read.
        """
        text = _source_text(source, "from_json", "scene", "JSON")
        try:
            data = json.loads(text)
        except RecursionError:
            raise InvalidInput("the scene JSON nests too deeply to be a scene") from None
        except ValueError as e:
            raise InvalidInput(f"not JSON: {e}") from e
        return cls.from_dict(data)

    @classmethod
    def from_moveit_yaml(cls, source: str | Path) -> Scene:
        """A scene from a MoveIt planning-scene YAML file (or its text).

        Reads ``world.collision_objects``: each object's ``primitives`` (BOX with dimensions
        (x, y, z), SPHERE (radius,), CYLINDER (height, radius); by name or by MoveIt's numbers
        1, 2, 3) at their ``primitive_poses`` (position, orientation as a quaternion x, y, z, w),
        relative to the object's ``pose`` where there is one. An object with several
        primitives becomes objects named ``id``, ``id/1``, ``id/2``, ...

        Raises:
            InvalidInput: Not a planning scene, an unsupported primitive (the message says
                which object), more than ``MAX_TEXT_BYTES``, YAML aliases that expand beyond
                ``yaml_safe.MAX_NODES`` nodes, or nesting deeper than ``yaml_safe.MAX_DEPTH``.
            ModelError: The file cannot be read.
        """
        text = _source_text(source, "from_moveit_yaml", "planning scene", "YAML")
        doc = load_yaml(text)
        world = doc.get("world") if isinstance(doc, dict) else None
        objs = world.get("collision_objects") if isinstance(world, dict) else None
        if not isinstance(objs, list):
            raise InvalidInput("a MoveIt planning scene has a list under world.collision_objects")
        scene = cls()
        for k, o in enumerate(objs):
            _add_moveit_object(scene, o, k)
        return scene


def _source_text(source: object, caller: str, what: str, kind: str) -> str:
    """The text of a file path or of the text itself, at most ``MAX_TEXT_BYTES``.

    Raises:
        InvalidInput: Neither a path nor text, or too long.
        ModelError: The file cannot be read.
    """
    p = source if isinstance(source, Path) else None
    if isinstance(source, str) and "\n" not in source and len(source) < 4096:
        p = Path(source) if Path(source).is_file() else None
    if p is not None:
        try:
            if p.stat().st_size > MAX_TEXT_BYTES:
                raise InvalidInput(
                    f"the {what} file {str(p)!r} has {p.stat().st_size:,} bytes; at most "
                    f"{MAX_TEXT_BYTES:,} are read (MAX_TEXT_BYTES)"
                )
            return p.read_text(encoding="utf-8")
        except UnicodeDecodeError as e:
            raise InvalidInput(f"the {what} file {str(p)!r} is not UTF-8 text: {e}") from e
        except OSError as e:
            raise ModelError(f"cannot read the {what} {str(p)!r}: {e}") from e
    if not isinstance(source, str):
        raise InvalidInput(f"{caller} takes a path or {kind} text, got {source!r:.80}")
    if len(source) > MAX_TEXT_BYTES:
        raise InvalidInput(f"the {what} text is longer than {MAX_TEXT_BYTES:,} characters")
    return source


def _one(size: ArrayLike, name: str) -> float:
    v = as_array(size, name).ravel()  # refuses strings, dicts, None and other objects
    if v.size != 1:
        raise InvalidInput(f"{name} must be one number, got {size!r}")
    return float(v[0])


_MOVEIT_TYPES = {
    1: "box",
    2: "sphere",
    3: "cylinder",
    "box": "box",
    "sphere": "sphere",
    "cylinder": "cylinder",
    "BOX": "box",
    "SPHERE": "sphere",
    "CYLINDER": "cylinder",
}


def _moveit_pose(p: object, where: str) -> SE3:
    if p is None:
        return SE3.identity()
    if not isinstance(p, dict):
        raise InvalidInput(f"{where}: a pose is a dictionary of position and orientation")
    pos = p.get("position", {}) or {}
    ori = p.get("orientation", {}) or {}
    try:
        t = [float(pos.get(c, 0.0)) for c in "xyz"]
        qxyzw = [float(ori.get(c, 0.0)) for c in "xyz"] + [float(ori.get("w", 1.0))]
    except (TypeError, ValueError, AttributeError) as e:
        raise InvalidInput(f"{where}: position and orientation must be numbers") from e
    if not all(math.isfinite(v) for v in t + qxyzw):
        raise InvalidInput(f"{where}: position and orientation must be finite")
    R = SO3.from_quaternion_xyzw(qxyzw, normalize=True)
    return SE3.from_rotation_translation(R, t)


def _add_moveit_object(scene: Scene, o: object, k: int) -> None:
    where = f"world.collision_objects[{k}]"
    if not isinstance(o, dict) or "id" not in o:
        raise InvalidInput(f"{where}: an object needs an id")
    name = str(o["id"])
    base = _moveit_pose(o.get("pose"), f"{where}.pose")
    prims = o.get("primitives") or []
    poses = o.get("primitive_poses") or []
    if not isinstance(prims, list) or not isinstance(poses, list) or len(prims) != len(poses):
        raise InvalidInput(f"{where} ({name!r}): primitives and primitive_poses must pair up")
    if o.get("meshes"):
        raise InvalidInput(
            f"{where} ({name!r}): mesh objects in planning scenes are not read; "
            "add them with Scene.add_mesh"
        )
    for i, (prim, pose) in enumerate(zip(prims, poses, strict=True)):
        pname = name if i == 0 else f"{name}/{i}"
        kind = _MOVEIT_TYPES.get(prim.get("type")) if isinstance(prim, dict) else None
        if kind is None:
            raise InvalidInput(
                f"{where} ({name!r}): primitive type must be BOX, SPHERE or CYLINDER (1-3), "
                f"got {prim!r}"
            )
        dims = prim.get("dimensions")
        T = base @ _moveit_pose(pose, f"{where}.primitive_poses[{i}]")
        if kind == "box":
            scene.add_box(pname, dims, T)
        elif kind == "sphere":
            scene.add_sphere(pname, _one(dims, "sphere dimensions"), T)
        else:
            h, r = as_vector(dims, 2, "cylinder dimensions (height, radius)")
            scene.add_cylinder(pname, r, h, T)
