"""The Meshcat viewer: in a notebook cell, in a browser tab, or as a static HTML file.

A :class:`Viewer` starts its own Meshcat server, listening on 127.0.0.1 only
(:mod:`armkit.viz._server`; or it connects to one already running on localhost), draws the
robot with its URDF visual geometry (meshes for example-robot-data robots, the generated
cylinders and boxes for DH robots), and adds frames, targets, velocity ellipsoids, paths and
trajectory animations with a scrubbable timeline. ``close()`` stops the server it started;
so does the end of the Python process that started it, however it ends (``kill -9``
included): the server exits when its standard input, held by this process, closes.
"""

from __future__ import annotations

import contextlib
import io
import ipaddress
import math
import re
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import urlparse

import numpy as np
from numpy.typing import ArrayLike

from .._deprecation import by_keyword
from .._validation import as_matrix, as_scalar, as_vector
from ..collision import Scene
from ..errors import InvalidInput, ModelError
from ..estimation.plots import ellipse_points
from ..spatial import SE2, SE3
from ..workspace import ReachabilityMap
from ..workspace.placement import check_candidates

if TYPE_CHECKING:
    from ..robot import Robot

#: Camera presets: where the camera looks from, as (azimuth of the viewpoint about the
#: vertical, measured from +x [rad], elevation above the horizontal [rad]).
CAMERA_PRESETS: dict[str, tuple[float, float]] = {
    "iso": (-math.pi / 4, math.atan2(1.0, 1.6)),
    "front": (0.0, math.atan2(0.5, 2.0)),
    "side": (-math.pi / 2, math.atan2(0.5, 2.0)),
    "back": (math.pi, math.atan2(0.5, 2.0)),
    "top": (0.0, math.pi / 2 - 1e-3),
}
#: Meshcat's perspective camera: vertical field of view [rad].
_FOV = math.radians(75.0)
#: The fitted view leaves this much room around the bounding box.
_FIT_MARGIN = 1.1
#: Scene nodes moved together to put the look-at point at Meshcat's origin (see ``camera``).
_SCENE_ROOTS = ("armkit", "/Grid", "/Axes", "/Lights")
_LOCAL_HOSTS = ("127.0.0.1", "localhost", "::1")


def _mesh_geometry(path: str) -> Any:
    import meshcat.geometry as g

    ext = Path(path).suffix.lower()
    loader = {".stl": g.StlMeshGeometry, ".obj": g.ObjMeshGeometry, ".dae": g.DaeMeshGeometry}
    if ext not in loader:
        raise InvalidInput(f"the viewer draws STL, OBJ and DAE meshes, got {path!r}")
    return loader[ext].from_file(path)


def _fit_distance(
    points: np.ndarray, center: np.ndarray, azimuth: float, elevation: float
) -> float:
    """Camera distance [m] from ``center`` at which all ``points`` (N, 3) are in view.

    In camera axes (right u, up v, and w, the depth beyond the look-at point, seen from the
    preset direction) a point appears at angle atan(|v| / (d + w)) off the axis; it is inside
    a field of view φ when d ≥ |v| / tan(φ / 2) - w, and likewise for |u| (a landscape window
    is at least as wide as it is tall). The nearest d that keeps every point inside, times a
    small margin, frames them.
    """
    P = points - center
    ce, se = math.cos(elevation), math.sin(elevation)
    ca, sa = math.cos(azimuth), math.sin(azimuth)
    back = np.array([ce * ca, ce * sa, se])  # from the look-at point toward the camera
    right = np.array([-sa, ca, 0.0])
    up = np.cross(back, right)
    w = -(P @ back)
    spread = np.maximum(np.abs(P @ right), np.abs(P @ up))
    d = float(np.max(spread / math.tan(0.5 * _FOV) - w))
    return _FIT_MARGIN * max(d, 0.1)


def _as_host(host: object) -> str:
    """``host`` as an address for the server to listen on, or raise InvalidInput."""
    ok = isinstance(host, str) and 0 < len(host) <= 255
    if isinstance(host, str) and ok:
        try:
            address = ipaddress.ip_address(host)
        except ValueError:  # a host name
            ok = re.fullmatch(r"[A-Za-z0-9](?:[A-Za-z0-9.-]*[A-Za-z0-9])?", host) is not None
        else:
            if address.version == 6:
                raise InvalidInput(
                    f"host {host!r}: Meshcat's server writes its addresses as host:port, "
                    "which IPv6 cannot use; give an IPv4 address or a host name"
                )
    if not ok:
        raise InvalidInput(
            "host must be an address string such as '127.0.0.1' (the default: this machine "
            f"only) or '0.0.0.0' (every interface: see Viewer's risk note), got {host!r:.80}"
        )
    return str(host)


def _start_server(host: str) -> tuple[subprocess.Popen, str]:
    """Start :mod:`armkit.viz._server` on ``host``: (its process, its ZeroMQ address).

    Its standard input is a pipe this process holds: when this process ends, however it
    ends, the pipe closes and the server exits. It runs in a session of its own, so that
    interrupting a notebook cell does not stop it.

    Raises:
        ModelError: The server exits before it says where it listens.
    """
    err = tempfile.TemporaryFile()  # not a pipe: nothing has to drain it
    proc = subprocess.Popen(
        [sys.executable, "-u", "-m", "armkit.viz._server", "--host", host],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=err,
        start_new_session=True,
    )
    out = proc.stdout
    if out is None:  # pragma: no cover - stdout=PIPE gives one
        raise ModelError("the Meshcat server started without an output pipe")
    line = b""
    while not line.startswith(b"zmq_url="):
        line = out.readline()
        if not line and proc.poll() is not None:
            err.seek(0)
            message = err.read().decode("utf-8", "replace")[-2000:]
            raise ModelError(
                f"the Meshcat server on {host!r} exited with code {proc.returncode}: {message}"
            )
    out.readline()  # web_url=...
    err.close()
    return proc, line.decode().strip().split("=", 1)[1]


def _hex(rgb: Sequence[float] | np.ndarray) -> int:
    r, g, b = (round(255 * float(np.clip(c, 0, 1))) for c in rgb[:3])
    return (r << 16) + (g << 8) + b


class Viewer:
    """A Meshcat scene, optionally with a robot.

    Args:
        robot: The robot to draw (None: an empty scene, e.g. for mobile-robot drawings).
        zmq_url: Connect to a running Meshcat server at this ``tcp://127.0.0.1:PORT`` address
            instead of starting one. Only local servers are accepted.
        open: Open the scene in the default web browser.
        host: The address the started server listens on, for its web page (port 7000 or
            the next free one) and its ZeroMQ commands (6000 or the next free one). The
            default, 127.0.0.1, lets only this machine see the scene. Another address
            (e.g. ``"0.0.0.0"``, every interface) is an explicit opt-in with a risk:
            Meshcat has no authentication and no encryption, so anyone who can reach that
            address sees the whole scene and can send it drawing commands. Prefer an SSH
            tunnel (``ssh -L 7000:127.0.0.1:7000 host``) to reach a remote viewer.

    Raises:
        InvalidInput: A ``zmq_url`` that is not on localhost, or a ``host`` that is not an
            address string.
        ModelError: The robot's visual geometry cannot be loaded, or the server does not
            start (the message has its error output).
    """

    def __init__(
        self,
        robot: Robot | None = None,
        *,
        zmq_url: str | None = None,
        open: bool = False,
        host: str = "127.0.0.1",
    ):
        import meshcat

        self._closed = True  # until there is something to close
        self._server: subprocess.Popen | None = None
        if zmq_url is not None:
            zmq_host = urlparse(zmq_url).hostname
            if zmq_host not in _LOCAL_HOSTS:
                raise InvalidInput(
                    "zmq_url must point to a Meshcat server on this machine "
                    f"({', '.join(_LOCAL_HOSTS)}), "
                    f"got {zmq_url!r}"
                )
        else:
            self._server, zmq_url = _start_server(_as_host(host))
        self._closed = False  # from here on, close() (or __del__) stops what was started
        with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL itself
            self._vis = meshcat.Visualizer(zmq_url=zmq_url)
        self._owns_server = self._server is not None
        self.robot = robot
        self._viz: Any = None
        self._n_targets = 0
        if robot is not None:
            self._load_robot(robot)
        if open:
            self._vis.open()

    # ----------------------------------------------------------------- robot
    def _load_robot(self, robot: Robot) -> None:
        import pinocchio as pin
        from pinocchio.visualize import MeshcatVisualizer

        km = robot.model
        geom = km.visual_model()
        viz = MeshcatVisualizer(km.model, pin.GeometryModel(), geom)  # visuals only
        with contextlib.redirect_stdout(io.StringIO()):
            viz.initViewer(viewer=self._vis)
            viz.loadViewerModel(rootNodeName="armkit/robot")
        self._viz = viz
        self._q = km.neutral()
        viz.display(self._q)
        self.camera("iso")

    def show(
        self, q: ArrayLike, *positional: Any, scene: Any = None, highlight: bool = False
    ) -> None:
        """Draw the robot at configuration ``q``.

        With ``highlight`` the links in collision (with themselves, or with ``scene``) are
        marked by red boxes around their visuals.

        Raises:
            InvalidInput: Bad ``q`` or scene.
        """
        if positional:
            scene, highlight = by_keyword(
                positional, "Viewer.show", scene=(scene, None), highlight=(highlight, False)
            )
        robot = self._need_robot()
        self._q = np.array(robot.model.check_q(q))
        self._viz.display(self._q)
        if highlight:
            hit = {n for pair in robot.collisions(self._q, scene=scene) for n in pair}
            self._colour_links(hit)

    def _colour_links(self, links: set[str]) -> None:
        """Red translucent boxes around the visuals of ``links``; earlier ones are removed.

        (Meshcat 0.3 cannot recolour a mesh it has loaded.)
        """
        import meshcat.geometry as g
        import pinocchio as pin

        viz = self._viz
        root = self._vis["armkit/highlight"]
        root.delete()
        if not links:
            return
        pin.forwardKinematics(viz.model, viz.data, self._q)
        pin.updateGeometryPlacements(viz.model, viz.data, viz.visual_model, viz.visual_data)
        red = g.MeshLambertMaterial(color=0xE01A1A, opacity=0.45, transparent=True)
        for k, obj in enumerate(viz.visual_model.geometryObjects):
            if viz.model.frames[obj.parentFrame].name not in links:
                continue
            geom = obj.geometry
            geom.computeLocalAABB()
            lo = np.asarray(geom.aabb_local.min_)  # coal's geometry is scaled already
            hi = np.asarray(geom.aabb_local.max_)
            T = viz.visual_data.oMg[k].homogeneous.copy()
            T[:3, 3] = T[:3, :3] @ (0.5 * (lo + hi)) + T[:3, 3]
            node = root[f"g{k}"]
            node.set_object(g.Box(list(np.maximum(hi - lo, 1e-3) * 1.02)), red)
            node.set_transform(T)

    def scene(self, scene: Any, color: Sequence[float] = (0.55, 0.6, 0.7), opacity: float = 0.6):
        """Draw a :class:`~armkit.Scene`'s obstacles (attached parts move with their links).

        Replaces what an earlier call drew. Attached objects are drawn where they are at the
        configuration last shown.

        Raises:
            InvalidInput: Not a Scene, or a bad colour or opacity.
        """
        import meshcat.geometry as g

        self._check_open()
        if not isinstance(scene, Scene):
            raise InvalidInput(f"scene must be an armkit Scene, got {type(scene).__name__}")
        alpha = as_scalar(opacity, "opacity")
        if not 0.0 < alpha <= 1.0:
            raise InvalidInput(f"opacity must be in (0, 1], got {alpha}")
        material = g.MeshLambertMaterial(
            color=_hex(as_vector(color, 3, "color")), opacity=alpha, transparent=alpha < 1.0
        )
        root = self._vis["armkit/scene"]
        root.delete()
        for obj in scene:
            node = root[obj.name.replace("/", "_")]
            if obj.shape == "box":
                node.set_object(g.Box(list(obj.size)), material)
                extra = np.eye(4)
            elif obj.shape == "sphere":
                node.set_object(g.Sphere(obj.size[0]), material)
                extra = np.eye(4)
            elif obj.shape == "cylinder":  # meshcat's cylinders run along y
                node.set_object(g.Cylinder(obj.size[1], obj.size[0]), material)
                extra = SE3.Rx(math.pi / 2).as_matrix()
            else:
                node.set_object(_mesh_geometry(obj.path), material)
                extra = np.diag([obj.size[0]] * 3 + [1.0])
            T = obj.pose.as_matrix()
            if obj.attached_to is not None and self.robot is not None:
                T = self.robot.fk(self._q, frame=obj.attached_to).as_matrix() @ T
            node.set_transform(T @ extra)

    def _need_robot(self) -> Robot:
        if self._closed:
            raise InvalidInput("the viewer is closed")
        if self._viz is None or self.robot is None:
            raise InvalidInput("this viewer has no robot; create it as Viewer(robot)")
        return self.robot

    def _geometry_transforms(self, q: np.ndarray) -> list[tuple[str, np.ndarray]]:
        import pinocchio as pin

        viz = self._viz
        pin.forwardKinematics(viz.model, viz.data, q)
        pin.updateGeometryPlacements(viz.model, viz.data, viz.visual_model, viz.visual_data)
        out = []
        for obj in viz.visual_model.geometryObjects:
            gid = viz.visual_model.getGeometryId(obj.name)
            T = viz.visual_data.oMg[gid].homogeneous.copy()
            T[:3, :3] = T[:3, :3] * np.asarray(obj.meshScale)[None, :]
            out.append((viz.getViewerNodeName(obj, pin.GeometryType.VISUAL), T))
        return out

    # ----------------------------------------------------------------- markers
    def frame(self, name: str, T: SE3, length: float = 0.1) -> None:
        """A coordinate triad (x red, y green, z blue) of ``length`` [m] at pose ``T``.

        Raises:
            InvalidInput: Bad ``name``, ``T`` or ``length`` (the message says which, and what is
                allowed).
        """
        import meshcat.geometry as g

        self._check_open()
        if not isinstance(T, SE3):
            raise InvalidInput(f"T must be an SE3, got {type(T).__name__}")
        L = as_scalar(length, "length")
        node = self._vis["armkit/frames"][str(name)]
        node.set_object(g.triad(L))
        node.set_transform(T.as_matrix())

    def target(self, T: SE3, name: str | None = None, radius: float = 0.015) -> str:
        """A target marker (sphere and triad) at pose ``T``; returns its name.

        Raises:
            InvalidInput: Bad ``T``, ``name`` or ``radius`` (the message says which, and what is
                allowed).
        """
        import meshcat.geometry as g

        self._check_open()
        if not isinstance(T, SE3):
            raise InvalidInput(f"T must be an SE3, got {type(T).__name__}")
        if name is None:
            name = f"target{self._n_targets}"
            self._n_targets += 1
        node = self._vis["armkit/targets"][name]
        node["sphere"].set_object(
            g.Sphere(as_scalar(radius, "radius")),
            g.MeshLambertMaterial(color=0xE8501A, opacity=0.7, transparent=True),
        )
        node["triad"].set_object(g.triad(4 * radius))
        node.set_transform(T.as_matrix())
        return name

    def ellipsoid(
        self, q: ArrayLike, axes: str = "trans", scale: float = 0.2, name: str = "ellipsoid"
    ) -> None:
        """The velocity ellipsoid at the tool for configuration ``q``, radii scaled by ``scale``."""
        import meshcat.geometry as g

        robot = self._need_robot()
        E = robot.velocity_ellipsoid(q, axes)
        radii = np.maximum(E.radii * as_scalar(scale, "scale"), 1e-4)
        R = E.axes.copy()
        if np.linalg.det(R) < 0:
            R[:, 2] *= -1
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = E.center
        node = self._vis["armkit/ellipsoids"][name]
        node.set_object(
            g.Ellipsoid(radii),
            g.MeshLambertMaterial(color=0x3C8DDE, opacity=0.35, transparent=True),
        )
        node.set_transform(T)

    def path(
        self, points: ArrayLike, name: str = "path", color: Sequence[float] = (0.9, 0.2, 0.2)
    ) -> None:
        """A polyline through (N, 3) points [m] (or (N, 2) points on the ground plane).

        Raises:
            InvalidInput: Bad ``points``, ``name`` or ``color`` (the message says which, and what is
                allowed).
        """
        import meshcat.geometry as g

        self._check_open()
        P = np.asarray(points, dtype=float)
        if P.ndim == 2 and P.shape[1] == 2:
            P = np.c_[P, np.zeros(len(P))]
        P = as_matrix(P, (None, 3), "points")
        if len(P) < 2:
            raise InvalidInput("a path needs at least two points")
        self._vis["armkit/paths"][name].set_object(
            g.Line(
                g.PointsGeometry(P.T.astype(np.float32)),
                g.LineBasicMaterial(color=_hex(color), linewidth=2),
            )
        )

    def delete(self, name: str = "") -> None:
        """Remove drawn objects: one group ("frames", "targets", "paths", ...) or all of them."""
        self._check_open()
        node = self._vis["armkit"]
        if name:
            node = node[name]
        node.delete()
        if self.robot is not None and not name:
            self._load_robot(self.robot)

    # ----------------------------------------------------------------- animation
    def play(
        self, trajectory: Any, fps: float = 30.0, repetitions: int = 1, draw_path: bool = True
    ) -> None:
        """Animate a joint trajectory (or a CartesianTrajectory) on a scrubbable timeline.

        The animation is part of the scene, so :meth:`save_html` keeps it.

        Raises:
            InvalidInput: Bad ``trajectory``, ``fps``, ``repetitions`` or ``draw_path`` (the message
                says which, and what is allowed).
        """
        from meshcat.animation import Animation

        robot = self._need_robot()
        tr = getattr(trajectory, "joint", trajectory)
        if not hasattr(tr, "sample") or not hasattr(tr, "duration"):
            raise InvalidInput("play takes a Trajectory or a CartesianTrajectory")
        f = as_scalar(fps, "fps")
        if f <= 0:
            raise InvalidInput(f"fps must be > 0, got {f}")
        n_frames = max(2, math.ceil(tr.duration * f) + 1)
        times = np.minimum(np.arange(n_frames) / f, tr.duration)
        Q = tr.sample_many(times)[0]
        anim = Animation(default_framerate=f)
        tool = []
        for k, q in enumerate(Q):
            with anim.at_frame(self._vis, k) as frame:
                for node, T in self._geometry_transforms(q):
                    frame[node].set_transform(T)
            tool.append(robot.fk(q).translation)
        if draw_path:
            self.path(np.array(tool), name="trajectory")
        self._vis.set_animation(anim, play=True, repetitions=int(repetitions))
        self._q = np.array(Q[-1])
        self._viz.display(self._q)

    # ----------------------------------------------------------------- workspace
    def reachability(
        self,
        rmap: Any,
        name: str = "reachability",
        min_index: float = 0.0,
        mask: ArrayLike | None = None,
        point_size: float | None = None,
    ) -> int:
        """A reachability map as a cloud of points coloured by index (viridis, 0-100).

        Draws the voxels whose index is above ``min_index`` (and, with a (M,) boolean
        ``mask``, only where it is true: e.g. ``rmap.centers[:, 1] <= 0`` cuts the cloud open),
        each as a square point ``point_size`` [m] wide (default 0.6 of the resolution), in
        the robot's base frame. Returns the number of points drawn.

        Raises:
            InvalidInput: Not a ReachabilityMap, or a bad mask or size.
        """
        import meshcat.geometry as g
        from matplotlib import colormaps

        self._check_open()
        if not isinstance(rmap, ReachabilityMap):
            raise InvalidInput(f"rmap must be a ReachabilityMap, got {type(rmap).__name__}")
        keep = rmap.index > as_scalar(min_index, "min_index")
        if mask is not None:
            m = np.asarray(mask)
            if m.shape != keep.shape or m.dtype != bool:
                raise InvalidInput(f"mask must be a boolean array of shape {keep.shape}")
            keep &= m
        size = 0.6 * rmap.resolution if point_size is None else as_scalar(point_size, "point_size")
        if size <= 0:
            raise InvalidInput(f"point_size must be > 0 [m], got {size}")
        colour = colormaps["viridis"](rmap.index[keep] / 100.0)[:, :3]
        node = self._vis["armkit/workspace"][name]
        node.delete()
        if keep.any():
            node.set_object(
                g.PointCloud(
                    rmap.centers[keep].T.astype(np.float32),
                    colour.T.astype(np.float32),
                    size=size,
                )
            )
        return int(keep.sum())

    def base_placement(
        self, candidates: Sequence[Any], task_poses: Sequence[SE3], q: ArrayLike | None = None
    ) -> None:
        """Base-placement candidates with the robot, drawn in the best candidate's base frame.

        The robot stands at the scene origin on the first (best) candidate's base, posed at
        ``q`` (default: its IK solution of the first task pose it reaches); the task poses
        are drawn as targets, every candidate base as a triad on the floor (the best one
        larger), and the world origin as a triad named ``world``. The targets and frames
        drawn before are replaced.

        Raises:
            InvalidInput: No candidates, not base_placement's candidates or SE3 task poses,
                or a bad ``q``.
        """
        robot = self._need_robot()
        candidates, task_poses = check_candidates(candidates, task_poses)
        T_base_world = candidates[0].base.inverse()
        self.delete("targets")
        self.delete("frames")
        for k, T in enumerate(task_poses):
            self.target(T_base_world @ T, name=f"task{k}")
        for k, c in enumerate(candidates):
            self.frame(f"base{k}", T_base_world @ c.base, length=0.25 if k == 0 else 0.1)
        self.frame("world", T_base_world, length=0.15)
        if q is None:
            solved = (robot.ik(T_base_world @ T) for T in task_poses)
            q = next((r.q for r in solved if r.success), robot.neutral())
        self.show(q)

    # ----------------------------------------------------------------- camera
    def bounding_box(self, q: ArrayLike | None = None) -> tuple[np.ndarray, np.ndarray]:
        """World-axis bounding box (lower, upper corners, (3,) each [m]) of the robot's visuals.

        At ``q``, or at the configuration last drawn. Each geometry's own box (coal's local
        AABB, scaled by its mesh scale) is placed at its pose and its eight corners bound.

        Raises:
            InvalidInput: This viewer has no robot, or a bad ``q``.
        """
        P = self._visual_corners(q)
        return P.min(axis=0), P.max(axis=0)

    def _visual_corners(self, q: ArrayLike | None = None) -> np.ndarray:
        """(8 G, 3): the corners of each visual geometry's box, in world axes, at q."""
        import pinocchio as pin

        robot = self._need_robot()
        q = self._q if q is None else robot.model.check_q(q)
        viz = self._viz
        pin.forwardKinematics(viz.model, viz.data, q)
        pin.updateGeometryPlacements(viz.model, viz.data, viz.visual_model, viz.visual_data)
        corners = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], float)
        pts = []
        for gid, obj in enumerate(viz.visual_model.geometryObjects):
            geom = obj.geometry
            geom.computeLocalAABB()
            lo = np.asarray(geom.aabb_local.min_)  # coal's geometry is scaled already
            hi = np.asarray(geom.aabb_local.max_)
            M = viz.visual_data.oMg[gid]
            pts.append((lo + corners * (hi - lo)) @ M.rotation.T + M.translation)
        if not pts:  # a robot without visual geometry: its joint origins
            pts = [np.array([robot.fk(q, frame=f).translation for f in robot.frames])]
        return np.vstack(pts)

    def camera(
        self,
        preset: str = "iso",
        target: Sequence[float] | None = None,
        distance: float | None = None,
    ) -> None:
        """Look at ``target`` from a preset direction ("iso", "front", "side", "back", "top").

        With no ``target`` the camera looks at the centre of the robot's bounding box (see
        :meth:`bounding_box`), and with no ``distance`` it backs off just far enough for the
        box of every visual geometry to be inside Meshcat's 75° field of view, so the robot
        fills the picture whatever its size. A viewer without a robot looks at the origin from
        ``distance`` (default 2 m). Mouse orbiting then turns about the look-at point.

        Meshcat 0.3's orbit controls always aim at the scene origin, so the look-at point is
        brought there: every node armkit draws, the grid, the axes and the lights move
        together by ``-target`` (what the picture shows is the same as moving the camera).

        Raises:
            InvalidInput: Unknown preset, a bad target, or a distance that is not > 0.
        """
        self._check_open()
        if preset not in CAMERA_PRESETS:
            raise InvalidInput(
                f"camera preset must be one of {list(CAMERA_PRESETS)}, got {preset!r}"
            )
        corners = self._visual_corners() if self.robot is not None else None
        if target is not None:
            c = as_vector(target, 3, "target")
        elif corners is not None:
            c = 0.5 * (corners.min(axis=0) + corners.max(axis=0))
        else:
            c = np.zeros(3)
        if distance is not None:
            d = as_scalar(distance, "distance")
            if d <= 0:
                raise InvalidInput(f"distance must be > 0 [m], got {d}")
        elif corners is not None:
            d = _fit_distance(corners, c, *CAMERA_PRESETS[preset])
        else:
            d = 2.0
        azimuth, elevation = CAMERA_PRESETS[preset]
        offset = SE3.Trans(-c).as_matrix()
        for root in _SCENE_ROOTS:
            self._vis[root].set_transform(offset)
        self._vis["/Cameras/default"].set_transform(np.eye(4))
        # the camera object lives in Meshcat's y-up frame: (x, y, z)_z-up = (x, -z, y)_y-up
        ce, se = math.cos(elevation), math.sin(elevation)
        x, y, z = d * ce * math.cos(azimuth), d * ce * math.sin(azimuth), d * se
        self._vis["/Cameras/default/rotated/<object>"].set_property("position", [x, z, -y])

    # ----------------------------------------------------------------- mobile robots (ground plane)
    def vehicle(
        self,
        pose: SE2,
        name: str = "vehicle",
        length: float = 0.4,
        color: Sequence[float] = (0.2, 0.5, 0.9),
    ) -> None:
        """A planar vehicle (a box with a nose) at ``pose`` on the ground plane."""
        import meshcat.geometry as g

        self._check_open()
        if not isinstance(pose, SE2):
            pose = SE2.from_vector(pose)
        L = as_scalar(length, "length")
        node = self._vis["armkit/mobile"][name]
        node["body"].set_object(
            g.Box([L, 0.6 * L, 0.2 * L]), g.MeshLambertMaterial(color=_hex(color))
        )
        T = np.eye(4)
        T[:3, 3] = [0.35 * L, 0.0, 0.1 * L]
        node["nose"].set_object(g.Sphere(0.12 * L), g.MeshLambertMaterial(color=0xFFFFFF))
        node["nose"].set_transform(T)
        node.set_transform(pose.to_se3().as_matrix() @ SE3.Trans(0, 0, 0.1 * L).as_matrix())

    def occupancy(
        self,
        grid: Any,
        name: str = "map",
        height: float = 0.2,
        color: Sequence[float] = (0.35, 0.35, 0.4),
    ) -> None:
        """An occupancy grid's occupied cells as blocks on the ground plane (one mesh).

        ``grid`` is an :class:`armkit.navigation.OccupancyGrid`; each horizontal run of
        occupied cells becomes one box of ``height`` [m].
        """
        import meshcat.geometry as g

        self._check_open()
        occ = np.asarray(grid.occupied, dtype=bool)
        c, (ox, oy) = float(grid.cell_size), np.asarray(grid.origin, dtype=float)
        hgt = as_scalar(height, "height")
        verts: list[list[float]] = []
        faces: list[np.ndarray] = []
        cube = np.array(
            [[0, 1, 2], [0, 2, 3], [4, 6, 5], [4, 7, 6], [0, 4, 5], [0, 5, 1],
             [1, 5, 6], [1, 6, 2], [2, 6, 7], [2, 7, 3], [3, 7, 4], [3, 4, 0]]
        )  # fmt: skip
        for y in range(occ.shape[0]):
            row = np.r_[False, occ[y], False]
            starts = np.flatnonzero(row[1:] & ~row[:-1])
            ends = np.flatnonzero(~row[1:] & row[:-1])
            for x0, x1 in zip(starts, ends, strict=True):
                a, b = ox + (x0 - 0.5) * c, ox + (x1 - 0.5) * c
                lo, hi = oy + (y - 0.5) * c, oy + (y + 0.5) * c
                k = len(verts)
                verts += [[a, lo, 0], [b, lo, 0], [b, hi, 0], [a, hi, 0]]
                verts += [[a, lo, hgt], [b, lo, hgt], [b, hi, hgt], [a, hi, hgt]]
                faces.append(cube + k)
        node = self._vis["armkit/mobile"][name]
        node.delete()
        if faces:
            node.set_object(
                g.TriangularMeshGeometry(np.array(verts), np.vstack(faces)),
                g.MeshLambertMaterial(color=_hex(color)),
            )

    def landmarks(self, points: ArrayLike, name: str = "landmarks", radius: float = 0.05) -> None:
        """Landmarks as small spheres at (N, 2) ground-plane positions [m]."""
        import meshcat.geometry as g

        self._check_open()
        P = as_matrix(points, (None, 2), "points")
        node = self._vis["armkit/mobile"][name]
        node.delete()
        for i, p in enumerate(P):
            s = node[f"L{i}"]
            s.set_object(
                g.Sphere(as_scalar(radius, "radius")), g.MeshLambertMaterial(color=0x2E8B57)
            )
            s.set_transform(SE3.Trans(p[0], p[1], radius).as_matrix())

    def covariance_ellipse(
        self,
        mean: ArrayLike,
        P: ArrayLike,
        name: str = "cov",
        confidence: float = 0.95,
        color: Sequence[float] = (0.9, 0.4, 0.1),
    ) -> None:
        """The ``confidence`` ellipse of a 2-D Gaussian (mean (2,), P (2, 2)) on the ground."""
        import meshcat.geometry as g

        self._check_open()
        pts = ellipse_points(mean, P, confidence, n=64)
        P3 = np.c_[pts, np.full(len(pts), 0.005)]
        self._vis["armkit/mobile"][name].set_object(
            g.LineLoop(
                g.PointsGeometry(P3.T.astype(np.float32)), g.LineBasicMaterial(color=_hex(color))
            )
        )

    # ----------------------------------------------------------------- output and lifecycle
    @property
    def url(self) -> str:
        """The scene's address in a web browser (on localhost)."""
        return self._vis.url()

    def jupyter(self, height: int = 420) -> Any:
        """The live scene as a notebook cell output (an iframe onto the local server)."""
        return self._vis.jupyter_cell(height=height)

    def embed(self, height: int = 420) -> StaticScene:
        """The scene as it is now, as a notebook output that needs no server.

        The static page (:meth:`static_html`, animation included) in an iframe: it turns in
        the notebook, and in the notebook's rendered page on the documentation site, after
        the kernel and the Meshcat server are gone.

        Raises:
            InvalidInput: A height that is not a positive number of pixels.
        """
        h = as_scalar(height, "height")
        if not 50 <= h <= 5000:
            raise InvalidInput(f"height must be in [50, 5000] pixels, got {h:g}")
        return StaticScene(self.static_html(), int(h))

    def static_html(self) -> str:
        """The whole scene, animation included, as one self-contained HTML page."""
        self._check_open()
        return self._vis.static_html()

    def save_html(self, path: str | Path) -> Path:
        """Write :meth:`static_html` to ``path``: it opens offline, without a kernel or server."""
        p = Path(path)
        p.write_text(self.static_html(), encoding="utf-8")
        return p

    def _check_open(self) -> None:
        if self._closed:
            raise InvalidInput("the viewer is closed")

    @property
    def server_process(self) -> Any:
        """The Meshcat server process this viewer started (None if it connected to one)."""
        return self._server

    def close(self) -> None:
        """Disconnect, and stop the Meshcat server if this viewer started it."""
        if self._closed:
            return
        self._closed = True
        vis = self.__dict__.get("_vis")
        if vis is not None:
            with contextlib.suppress(Exception):
                vis.window.zmq_socket.close(linger=0)  # the zmq context is process-wide
        proc = self._server
        if proc is not None and proc.poll() is None:
            with contextlib.suppress(OSError):
                if proc.stdin is not None:
                    proc.stdin.close()  # the server's watchdog ends it ...
            proc.terminate()  # ... and so does this, at once
            try:
                proc.wait(timeout=5)
            except Exception:
                proc.kill()
                proc.wait(timeout=5)

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        with contextlib.suppress(Exception):
            self.close()

    def __repr__(self) -> str:
        state = "closed" if self._closed else self.url
        name = self.robot.name if self.robot is not None else "no robot"
        return f"Viewer({name}, {state})"


class StaticScene:
    """A Meshcat scene frozen into one self-contained HTML page (see :meth:`Viewer.embed`).

    Attributes:
        html: The page.
        height: The height [px] of the frame it is shown in.
    """

    def __init__(self, html: str, height: int = 420):
        self.html = html
        self.height = height

    def _repr_html_(self) -> str:
        import html

        return (
            f'<iframe class="armkit-scene" srcdoc="{html.escape(self.html, quote=True)}" '
            f'style="width: 100%; height: {self.height}px; border: none"></iframe>'
        )

    def __repr__(self) -> str:
        return f"StaticScene({len(self.html):,} characters, height={self.height})"
