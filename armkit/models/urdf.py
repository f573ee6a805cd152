"""URDF writing (DH -> URDF, through yourdfpy) and the structural checks armkit adds.

This is the only module that writes URDF. yourdfpy's own ``validate()`` does not notice
duplicate links, dangling parents/children, links with two parents, cycles, zero or non-unit
axes or non-rigid origin matrices (it silently writes the Euler angles of whatever 4x4 it is
given), so :func:`check_structure` checks these before writing and :func:`prepare_for_pinocchio`
checks URDF text before it is loaded.

Every link's ``<collision>`` elements repeat its drawn links (bones, booms, pedestal; not
the joint housings). The URDF of a DH robot
has one link per DH frame (``link0`` … ``linkN``), plus, for standard DH,
one moving body per joint (``rotorJ``: frame j-1 turned by the joint) because the joint motion
``Rz(θ)`` comes first in ``A_j``; modified DH joint frames are the DH frames themselves. The root
link is ``base_link``; ``base`` and ``tool`` are fixed joints to ``link0`` and ``tool``.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import ModelError
from ..spatial import SE3, SO3

if TYPE_CHECKING:
    from .dh import DHLink, DHRobot

#: Tolerance for "unit axis" and "rigid origin" in the strict (writer) checks.
STRICT_TOL = 1e-12
#: The most movable (revolute, continuous, prismatic) joints a URDF may have.
MAX_JOINTS = 100

_LINK_RGBA = (0.62, 0.66, 0.72, 1.0)
_JOINT_RGBA = (0.95, 0.55, 0.15, 1.0)
_TOOL_RGBA = (0.25, 0.55, 0.85, 1.0)
_BASE_RGBA = (0.35, 0.35, 0.38, 1.0)


# --------------------------------------------------------------------------- DH -> URDF
def _Tz(d: float) -> np.ndarray:
    return SE3.Trans(0.0, 0.0, d).as_matrix()


def _Tx(a: float) -> np.ndarray:
    return SE3.Trans(a, 0.0, 0.0).as_matrix()


def _Rz(t: float) -> np.ndarray:
    return SE3.Rz(t).as_matrix()


def _Rx(t: float) -> np.ndarray:
    return SE3.Rx(t).as_matrix()


@dataclass
class _Body:
    """A moving body of the generated URDF, for drawing: its name and where the chain goes next."""

    name: str
    next_origin: np.ndarray  # (3,) next joint (or tool) origin in this body's frame
    prismatic: bool = False
    extra: list[Any] = field(default_factory=list)
    # prismatic bodies: the z range, in the body's frame, where the previous joint's frame can
    # be over the joint's travel (a boom drawn over it bridges the gap at any q)
    travel: tuple[float, float] = (0.0, 0.0)


def _segment_visual(yd: Any, name: str, p0: np.ndarray, p1: np.ndarray, radius: float, rgba) -> Any:
    """A cylinder from p0 to p1 (both in the link frame), or None when they coincide."""
    d = p1 - p0
    length = float(np.linalg.norm(d))
    if length < 1e-9:
        return None
    z = d / length
    # rotation taking +z onto z
    axis = np.cross([0.0, 0.0, 1.0], z)
    s = float(np.linalg.norm(axis))
    c = float(z[2])
    if s < 1e-12:
        R = np.eye(3) if c > 0 else SO3.Rx(math.pi).as_matrix()
    else:
        R = SO3.from_angle_axis(math.atan2(s, c), axis).as_matrix()
    origin = np.eye(4)
    origin[:3, :3] = R
    origin[:3, 3] = 0.5 * (p0 + p1)
    return yd.Visual(
        name=name,
        origin=origin,
        geometry=yd.Geometry(cylinder=yd.Cylinder(radius=_r6(radius), length=length)),
        material=yd.Material(name=_material_name(rgba)),
    )


def _r6(x: float) -> float:
    """Visual sizes are rounded to the micrometre, so the files read cleanly."""
    return round(float(x), 6)


def _material_name(rgba) -> str:
    return {
        _LINK_RGBA: "armkit_link",
        _JOINT_RGBA: "armkit_joint",
        _TOOL_RGBA: "armkit_tool",
        _BASE_RGBA: "armkit_base",
    }[rgba]


def dh_to_urdf(dh: DHRobot) -> str:
    """Write the URDF of a DH robot (with yourdfpy) and check it.

    Joints carry their limits (continuous joints for unlimited revolute rows), ``qd_max`` as the
    URDF velocity limit (0 when unknown) and the inertial parameters when the table has them.
    Every link gets simple visual geometry: a cylinder on each joint axis and cylinders along
    the common normals, so a viewer shows a recognisable arm.

    Returns:
        The URDF document as text.

    Raises:
        ModelError: If the generated description fails :func:`check_structure`, or an origin
            does not survive the round trip through the URDF text to 1e-12.
    """
    import yourdfpy as yd

    ylinks, yjoints, bodies = _kinematic_chain(yd, dh)
    _add_inertials(yd, dh, ylinks)
    _add_visuals(yd, ylinks, bodies, _drawing_radius(dh))
    _add_collisions(yd, ylinks)
    materials = [
        yd.Material(name=_material_name(rgba), color=yd.Color(rgba=np.array(rgba)))
        for rgba in (_LINK_RGBA, _JOINT_RGBA, _TOOL_RGBA, _BASE_RGBA)
    ]
    robot = yd.Robot(name=dh.name, links=list(ylinks.values()), joints=yjoints, materials=materials)
    check_structure(robot)
    text = _urdf_text(yd, robot)
    _check_origins_round_trip(text, {jt.name: jt.origin for jt in yjoints})
    return text


def _joint_origin(dh: DHRobot, i: int) -> np.ndarray:
    """Origin of joint i (0-based) relative to its parent link in the generated URDF.

    Standard DH: the joint motion comes first in ``A_i = Rz(θ) Tz(d) Tx(a) Rx(α)``, so the
    origin holds only the offset; modified DH: ``Rx(α) Tx(a)`` precede it.
    """
    lk = dh.links[i]
    if not dh.mdh:
        if lk.joint == "R":
            return _Rz(lk.offset)
        return _Rz(lk.theta) @ _Tz(lk.offset)
    pre = _Rx(lk.alpha) @ _Tx(lk.a)
    if lk.joint == "R":
        return pre @ _Rz(lk.offset) @ _Tz(lk.d)
    return pre @ _Rz(lk.theta) @ _Tz(lk.offset)


def _after_joint(lk: DHLink) -> np.ndarray:
    """Standard DH only: the fixed part of A_i after the joint motion."""
    if lk.joint == "R":
        return _Tz(lk.d) @ _Tx(lk.a) @ _Rx(lk.alpha)
    return _Tx(lk.a) @ _Rx(lk.alpha)


def _joint(yd: Any, dh: DHRobot, i: int, parent: str, child: str) -> Any:
    """The URDF joint of DH row i (0-based): its type, limits, origin and axis."""
    lk = dh.links[i]
    velocity = lk.qd_max if lk.qd_max is not None else 0.0
    if lk.is_continuous:
        jtype = "continuous"
        limit = yd.Limit(effort=0.0, velocity=velocity)
    else:
        lo, hi = lk.qlim or (0.0, 0.0)  # DHLink guarantees limits for non-continuous rows
        jtype = "revolute" if lk.joint == "R" else "prismatic"
        limit = yd.Limit(effort=0.0, velocity=velocity, lower=lo, upper=hi)
    return yd.Joint(
        name=f"joint{i + 1}",
        type=jtype,
        parent=parent,
        child=child,
        origin=_joint_origin(dh, i),
        axis=np.array([0.0, 0.0, -1.0 if lk.flip else 1.0]),
        limit=limit,
    )


def _body(dh: DHRobot, i: int, name: str) -> _Body:
    """The moving body of DH row i: where the chain continues in its frame, and its travel."""
    lk, n = dh.links[i], dh.n
    following = _joint_origin(dh, i + 1) if i + 1 < n else dh.tool.as_matrix()
    T_next = following if dh.mdh else _after_joint(lk) @ following
    travel = (0.0, 0.0)
    if lk.joint == "P":
        lo, hi = lk.qlim or (0.0, 0.0)
        s = -1.0 if lk.flip else 1.0
        ends = (lk.offset + s * lo, lk.offset + s * hi)  # the body moves this far along z
        travel = (-max(*ends, 0.0), -min(*ends, 0.0))
    return _Body(name, T_next[:3, 3], prismatic=lk.joint == "P", travel=travel)


def _kinematic_chain(yd: Any, dh: DHRobot) -> tuple[dict[str, Any], list[Any], list[_Body]]:
    """The links (by name), the joints and the moving bodies of the generated URDF.

    ``base_link`` -> ``link0`` (the base transform) -> one joint per row -> ``tool``. A
    standard-DH row j moves ``rotor{j}``, which carries ``link{j}`` through the fixed part of
    ``A_j``; a modified-DH row moves ``link{j}`` itself.
    """
    ylinks: dict[str, Any] = {}
    yjoints: list[Any] = []

    def add_link(name: str) -> None:
        ylinks[name] = yd.Link(name=name)

    def add_fixed(name: str, parent: str, child: str, origin: np.ndarray) -> None:
        yjoints.append(yd.Joint(name=name, type="fixed", parent=parent, child=child, origin=origin))

    add_link("base_link")
    add_link("link0")
    add_fixed("base_fixed", "base_link", "link0", dh.base.as_matrix())
    bodies = []
    for i, lk in enumerate(dh.links):
        j = i + 1
        child = f"rotor{j}" if not dh.mdh else f"link{j}"
        add_link(child)
        yjoints.append(_joint(yd, dh, i, f"link{j - 1}", child))
        if not dh.mdh:
            add_link(f"link{j}")
            add_fixed(f"link{j}_fixed", child, f"link{j}", _after_joint(lk))
        bodies.append(_body(dh, i, child))
    add_link("tool")
    add_fixed("tool_fixed", f"link{dh.n}", "tool", dh.tool.as_matrix())
    return ylinks, yjoints, bodies


def _add_inertials(yd: Any, dh: DHRobot, ylinks: dict[str, Any]) -> None:
    """The rows' mass, centre of mass and inertia, in DH link frame j (Corke's convention).

    ``I`` is ``(Ixx, Iyy, Izz)`` or ``(Ixx, Iyy, Izz, Ixy, Iyz, Ixz)`` about the centre of mass.
    """
    for j, lk in enumerate(dh.links, start=1):
        if lk.m is None and lk.I is None:
            continue
        inertia = np.zeros((3, 3))
        if lk.I is not None:
            Iv = lk.I
            inertia = np.diag(Iv[:3])
            if len(Iv) == 6:
                ixy, iyz, ixz = Iv[3], Iv[4], Iv[5]
                inertia[0, 1] = inertia[1, 0] = ixy
                inertia[1, 2] = inertia[2, 1] = iyz
                inertia[0, 2] = inertia[2, 0] = ixz
        origin = np.eye(4)
        if lk.r is not None:
            origin[:3, 3] = lk.r
        ylinks[f"link{j}"].inertial = yd.Inertial(
            origin=origin, mass=float(lk.m or 0.0), inertia=inertia
        )


def _drawing_radius(dh: DHRobot) -> float:
    """The radius [m] the drawing uses: 3.5 % of the arm's length, in [1, 5] cm."""
    length = sum(
        abs(lk.a) + abs(lk.d) + (abs(lk.offset) if lk.joint == "P" else 0.0) for lk in dh.links
    )
    length += float(np.linalg.norm(dh.tool.translation))
    return round(float(np.clip(0.035 * length, 0.01, 0.05)), 4)


def _add_visuals(yd: Any, ylinks: dict[str, Any], bodies: list[_Body], radius: float) -> None:
    """A pedestal, a hub on each joint axis, bones along the common normals, a tool tip."""
    ylinks["link0"].visuals.append(
        yd.Visual(
            name="pedestal",
            origin=SE3.Trans(0.0, 0.0, _r6(-radius)).as_matrix(),
            geometry=yd.Geometry(
                cylinder=yd.Cylinder(radius=_r6(2.0 * radius), length=_r6(2.0 * radius))
            ),
            material=yd.Material(name=_material_name(_BASE_RGBA)),
        )
    )
    for body in bodies:
        ylinks[body.name].visuals += _body_visuals(yd, body, radius)
    ylinks["tool"].visuals.append(
        yd.Visual(
            name="tool_tip",
            origin=np.eye(4),
            geometry=yd.Geometry(box=yd.Box(size=np.round(np.array([1.2, 1.2, 0.6]) * radius, 6))),
            material=yd.Material(name=_material_name(_TOOL_RGBA)),
        )
    )


def _body_visuals(yd: Any, body: _Body, radius: float) -> list[Any]:
    """One body's drawing: its hub, a prismatic joint's boom, and two bones to the next origin."""
    hub = yd.Geometry(cylinder=yd.Cylinder(radius=_r6(1.2 * radius), length=_r6(2.6 * radius)))
    if body.prismatic:
        hub = yd.Geometry(box=yd.Box(size=np.round(np.array([1.8, 1.8, 2.6]) * radius, 6)))
    out = [
        yd.Visual(
            name=f"{body.name}_hub",
            origin=np.eye(4),
            geometry=hub,
            material=yd.Material(name=_material_name(_JOINT_RGBA)),
        )
    ]
    if body.prismatic:  # the sliding boom, from the previous frame to the body
        z0, z1 = body.travel
        a, b = np.array([0.0, 0.0, z0]), np.array([0.0, 0.0, z1])
        boom = _segment_visual(yd, f"{body.name}_boom", a, b, 0.55 * radius, _LINK_RGBA)
        if boom is not None:
            out.append(boom)
    p = body.next_origin
    foot = np.array([0.0, 0.0, p[2]])
    for k, (a, b) in enumerate(((np.zeros(3), foot), (foot, p))):
        v = _segment_visual(yd, f"{body.name}_bone{k}", a, b, 0.8 * radius, _LINK_RGBA)
        if v is not None:
            out.append(v)
    return out


def _add_collisions(yd: Any, ylinks: dict[str, Any]) -> None:
    """Collision geometry: the links as drawn (bones, booms, pedestal), without the hubs.

    The hubs of neighbouring and co-located joints (a spherical wrist's three) overlap by
    construction, while the links themselves only meet where the arm folds.
    """
    for link in ylinks.values():
        link.collisions = [
            yd.Collision(name=v.name, origin=v.origin, geometry=v.geometry)
            for v in link.visuals
            if "_bone" in v.name or "_boom" in v.name or v.name == "pedestal"
        ]


def _urdf_text(yd: Any, robot: Any) -> str:
    """The URDF document of a yourdfpy robot, as pretty-printed UTF-8 text."""
    from lxml import etree

    urdf = yd.URDF(robot=robot, build_scene_graph=False, load_meshes=False)
    text = etree.tostring(
        urdf.write_xml(), pretty_print=True, xml_declaration=True, encoding="utf-8"
    )
    return text.decode("utf-8")


def _check_origins_round_trip(text: str, intended: dict[str, np.ndarray]) -> None:
    root = ET.fromstring(text)
    for el in root.findall("joint"):
        name = el.get("name", "")
        T = _origin_of(el, f"joint {name!r}")
        err = float(np.max(np.abs(T - intended[name])))
        if err > STRICT_TOL:
            raise ModelError(
                f"joint {name!r}: the written origin differs from the intended transform by "
                f"{err:.3g} (allowed {STRICT_TOL:g})"
            )


# --------------------------------------------------------------------------- structure checks
def check_structure(robot: Any) -> None:
    """Check a ``yourdfpy.Robot`` before it is written; raise :class:`ModelError` listing problems.

    Checks what yourdfpy's ``validate()`` lets through: duplicate link or joint names, joints whose
    parent or child link does not exist, links with two parents, cycles and disconnected parts
    (exactly one root), zero or non-unit axes, non-rigid or non-finite origin matrices, and
    revolute/prismatic limits that are missing, non-finite or not ``lower < upper``.

    Raises:
        ModelError: The robot description is malformed (every problem found is listed).
    """
    problems: list[str] = []
    link_names = [lk.name for lk in robot.links]
    problems += [f"duplicate link {n!r}" for n in _duplicates(link_names)]
    problems += [f"duplicate joint {n!r}" for n in _duplicates([jt.name for jt in robot.joints])]
    edges = []
    for jt in robot.joints:
        axis = None if jt.axis is None else np.asarray(jt.axis, dtype=float)
        lim = jt.limit
        edges.append(
            _JointInfo(
                name=jt.name,
                type=jt.type,
                parent=jt.parent,
                child=jt.child,
                axis=axis,
                origin=None if jt.origin is None else np.asarray(jt.origin, dtype=float),
                lower=None if lim is None else lim.lower,
                upper=None if lim is None else lim.upper,
            )
        )
    problems += _graph_problems(set(link_names), edges)
    for e in edges:
        where = f"joint {e.name!r}"
        if e.origin is not None:
            T = e.origin
            if T.shape != (4, 4) or not np.all(np.isfinite(T)):
                problems.append(f"{where}: origin must be a finite 4x4 matrix")
            else:
                R = T[:3, :3]
                err = float(np.max(np.abs(R.T @ R - np.eye(3))))
                det = float(np.linalg.det(R))
                bottom = float(np.max(np.abs(T[3] - [0, 0, 0, 1])))
                if err > STRICT_TOL or abs(det - 1) > STRICT_TOL or bottom > 0:
                    problems.append(
                        f"{where}: origin is not a rigid transform (max|RᵀR - I| = {err:.3g}, "
                        f"det = {det:.12g}, bottom row {T[3].tolist()})"
                    )
        if e.type in ("revolute", "continuous", "prismatic"):
            if e.axis is None:
                problems.append(f"{where}: a {e.type} joint needs an explicit unit axis")
            else:
                nrm = float(np.linalg.norm(e.axis))
                if not math.isfinite(nrm) or abs(nrm - 1.0) > STRICT_TOL:
                    problems.append(
                        f"{where}: axis {e.axis.tolist()} is not a unit vector (norm {nrm:.12g})"
                    )
        problems += _limit_problems(e)
    if problems:
        raise ModelError("invalid URDF description:\n  - " + "\n  - ".join(problems))


@dataclass
class _JointInfo:
    name: str
    type: str
    parent: str
    child: str
    axis: np.ndarray | None
    origin: np.ndarray | None
    lower: float | None
    upper: float | None


def _duplicates(names: Iterable[str]) -> list[str]:
    seen: set[str] = set()
    dup: list[str] = []
    for n in names:
        if n in seen and n not in dup:
            dup.append(n)
        seen.add(n)
    return dup


def _limit_problems(e: _JointInfo) -> list[str]:
    where = f"joint {e.name!r}"
    if e.type not in ("revolute", "prismatic"):
        return []
    if e.lower is None or e.upper is None:
        return [f"{where}: a {e.type} joint needs lower and upper limits"]
    lo, hi = float(e.lower), float(e.upper)
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return [f"{where}: limits must be finite, got ({lo}, {hi})"]
    if not lo <= hi:
        return [f"{where}: lower limit {lo} is above upper limit {hi}"]
    return []


def _graph_problems(links: set[str], edges: list[_JointInfo]) -> list[str]:
    problems = []
    parent_of: dict[str, str] = {}
    children: dict[str, list[str]] = {}
    for e in edges:
        for role, lk in (("parent", e.parent), ("child", e.child)):
            if lk not in links:
                problems.append(f"joint {e.name!r}: {role} link {lk!r} does not exist")
        if e.child in parent_of:
            problems.append(
                f"link {e.child!r} has two parents (joints to it from {parent_of[e.child]!r} and "
                f"{e.parent!r}); a URDF must be a tree"
            )
        parent_of.setdefault(e.child, e.parent)
        children.setdefault(e.parent, []).append(e.child)
    roots = sorted(lk for lk in links if lk not in parent_of)
    if len(roots) != 1:
        problems.append(
            f"a URDF needs exactly one root link, found {len(roots)}: {roots or 'none (a cycle)'}"
        )
    # reachability from the roots detects cycles and disconnected parts
    reached: set[str] = set()
    stack = list(roots)
    while stack:
        lk = stack.pop()
        if lk in reached:
            continue
        reached.add(lk)
        stack.extend(children.get(lk, []))
    unreached = sorted(links - reached)
    if unreached and roots:
        problems.append(f"links not connected to the root (a cycle?): {unreached}")
    return problems


# --------------------------------------------------------------------------- loading
def _floats(text: str | None, n: int, where: str, default: str) -> np.ndarray:
    raw = (text if text is not None else default).split()
    try:
        vals = np.array([float(v) for v in raw])
    except ValueError as e:
        raise ModelError(f"{where}: cannot read numbers from {text!r}") from e
    if vals.shape != (n,):
        raise ModelError(f"{where}: expected {n} numbers, got {text!r}")
    if not np.all(np.isfinite(vals)):
        raise ModelError(f"{where}: numbers must be finite, got {text!r}")
    return vals


def _origin_of(el: ET.Element, where: str) -> np.ndarray:
    o = el.find("origin")
    if o is None:
        return np.eye(4)
    xyz = _floats(o.get("xyz"), 3, f"{where} origin xyz", "0 0 0")
    rpy = _floats(o.get("rpy"), 3, f"{where} origin rpy", "0 0 0")
    return SE3.from_xyz_rpy(xyz, rpy).as_matrix()


@dataclass
class PreparedURDF:
    """URDF text ready for Pinocchio, and what armkit changed on the way.

    Attributes:
        text: The URDF to give to Pinocchio.
        name: The robot name.
        continuous: Names of continuous joints (loaded as revolute joints without limits).
        root: Name of the root link.
        link_parent: For each link, the joint that has it as its child (root: absent).
        joint_names: Every joint's name, in document order.
        meshes: The ``filename`` of every ``<mesh>`` (visual and collision), in order.
    """

    text: str
    name: str
    continuous: list[str]
    root: str
    link_parent: dict[str, str]
    joint_names: tuple[str, ...] = ()
    meshes: tuple[str, ...] = ()


def prepare_for_pinocchio(text: str) -> PreparedURDF:
    """Check URDF text and rewrite it for Pinocchio.

    The checks are :func:`check_structure`'s, on the XML. Non-unit (non-zero) axes are
    normalized, as the URDF specification intends. Continuous joints become revolute joints
    so that a joint coordinate is its angle (Pinocchio would use (cos, sin) pairs); their
    limits are set to ±inf afterwards by the model loader.

    Raises:
        ModelError: Not XML, no ``<robot>``, more than ``MAX_JOINTS`` movable joints (refused
            before anything else is read), or a structural problem (all are listed).
    """
    root = _robot_element(text)
    link_names = [el.get("name", "") for el in root.findall("link")]
    if not link_names:
        raise ModelError("not a valid URDF: it has no <link>")
    joint_els = root.findall("joint")
    _check_joint_count(joint_els)
    problems = [f"duplicate link {n!r}" for n in _duplicates(link_names)]
    problems += [
        f"duplicate joint {n!r}" for n in _duplicates([el.get("name", "") for el in joint_els])
    ]
    edges: list[_JointInfo] = []
    continuous: list[str] = []
    changed = False  # the text is written anew only if something was rewritten
    for el in joint_els:
        edge, rewritten, was_continuous = _read_joint(el, problems)
        edges.append(edge)
        changed |= rewritten
        if was_continuous:
            continuous.append(edge.name)
    for edge in edges:
        limited = edge.type in ("revolute", "prismatic") and edge.name not in continuous
        if limited and edge.lower is not None:
            problems += _limit_problems(edge)
    problems += _graph_problems(set(link_names), edges)
    if problems:
        raise ModelError("invalid URDF:\n  - " + "\n  - ".join(problems))
    parents = {e.child for e in edges}
    return PreparedURDF(
        text=ET.tostring(root, encoding="unicode") if changed else text,
        name=root.get("name", "robot"),
        continuous=continuous,
        root=next(lk for lk in link_names if lk not in parents),
        link_parent={e.child: e.name for e in edges},
        joint_names=tuple(e.name for e in edges),
        meshes=tuple(el.get("filename", "") for el in root.iter("mesh")),
    )


def _robot_element(text: str) -> ET.Element:
    """The ``<robot>`` root of URDF text.

    Raises:
        ModelError: Not XML, or another root element.
    """
    try:
        root = ET.fromstring(text)
    except ET.ParseError as e:
        raise ModelError(f"not a valid URDF (XML parse error: {e})") from e
    if root.tag != "robot":
        raise ModelError(f"not a URDF: the root element is <{root.tag}>, expected <robot>")
    return root


def _check_joint_count(joint_els: list[ET.Element]) -> None:
    """Refuse more than ``MAX_JOINTS`` movable joints, before anything else is read.

    Raises:
        ModelError: Too many movable joints.
    """
    movable = sum(el.get("type", "") in ("revolute", "continuous", "prismatic") for el in joint_els)
    if movable > MAX_JOINTS:
        raise ModelError(
            f"the URDF has {movable} movable joints; armkit loads at most {MAX_JOINTS} "
            "(MAX_JOINTS: Pinocchio's work space grows with the cube of the joint count, "
            "about 70 MB at 100 joints and 0.5 GB at 200)"
        )


def _read_joint(el: ET.Element, problems: list[str]) -> tuple[_JointInfo, bool, bool]:
    """One ``<joint>``: (its edge of the tree, rewritten?, was it continuous?).

    Its problems are appended to ``problems``; a continuous joint is rewritten as revolute.
    """
    name, jtype = el.get("name", ""), el.get("type", "")
    where = f"joint {name!r}"
    p, c = el.find("parent"), el.find("child")
    parent = "" if p is None else p.get("link", "")
    child = "" if c is None else c.get("link", "")
    try:
        _origin_of(el, where)
    except ModelError as e:
        problems.append(str(e))
    axis: np.ndarray | None = None
    lower = upper = None
    changed = False
    if jtype in ("revolute", "continuous", "prismatic"):
        axis, changed = _unit_axis(el, where, problems)
        lower, upper, rewritten = _joint_limits(el, jtype, where, problems)
        changed |= rewritten
    elif jtype not in ("fixed",):
        problems.append(
            f"{where}: joint type {jtype!r} is not supported (armkit loads serial chains of "
            "revolute, continuous, prismatic and fixed joints)"
        )
    kind = "revolute" if jtype == "continuous" else jtype
    edge = _JointInfo(name, kind, parent, child, axis, None, lower, upper)
    return edge, changed, jtype == "continuous"


def _unit_axis(el: ET.Element, where: str, problems: list[str]) -> tuple[np.ndarray | None, bool]:
    """(the joint's axis, normalized?): a non-unit axis is scaled to length 1 in the XML.

    None when it cannot be read; a zero axis is a problem.
    """
    ax_el = el.find("axis")
    try:
        axis = _floats(None if ax_el is None else ax_el.get("xyz"), 3, f"{where} axis", "1 0 0")
    except ModelError as e:
        problems.append(str(e))
        return None, False
    nrm = float(np.linalg.norm(axis))
    if nrm < 1e-9:
        problems.append(f"{where}: axis {axis.tolist()} is zero; a joint needs a direction")
        return axis, False
    if abs(nrm - 1.0) <= 1e-15:
        return axis, False
    axis = axis / nrm
    if ax_el is None:
        ax_el = ET.SubElement(el, "axis")
    ax_el.set("xyz", " ".join(repr(float(v)) for v in axis))
    return axis, True


def _joint_limits(
    el: ET.Element, jtype: str, where: str, problems: list[str]
) -> tuple[float | None, float | None, bool]:
    """(lower, upper, rewritten?) of a movable joint's ``<limit>``.

    A continuous joint becomes revolute on [-π, π] (the loader widens it to ±inf); a missing
    effort or velocity is written as 0, which Pinocchio's parser requires.
    """
    lower = upper = None
    lim = el.find("limit")
    if lim is not None:
        try:
            lower = float(lim.get("lower", "0"))
            upper = float(lim.get("upper", "0"))
        except ValueError:
            problems.append(f"{where}: limits must be numbers")
    elif jtype != "continuous":
        problems.append(
            f"{where}: a {jtype} joint needs a <limit> (lower, upper, effort, velocity)"
        )
    if jtype == "continuous":
        el.set("type", "revolute")
        if lim is None:
            lim = ET.SubElement(el, "limit")
        lim.set("lower", "-3.141592653589793")
        lim.set("upper", "3.141592653589793")
    elif lim is None or (lim.get("effort") is not None and lim.get("velocity") is not None):
        return lower, upper, False
    lim.set("effort", lim.get("effort", "0"))
    lim.set("velocity", lim.get("velocity", "0"))
    return lower, upper, True
