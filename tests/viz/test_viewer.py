"""The viewer's Python side (no browser): scene commands, static HTML, server lifecycle."""

import base64
import os
import re
import time

import numpy as np
import pytest
import umsgpack

from armkit import SE2, SE3, InvalidInput, Robot
from armkit import trajectory as tj
from armkit.viz import Viewer

PUMA = Robot.load("puma560")
Q = np.array([0.0, -0.5, 0.6, 0.0, 0.7, 0.0])


def html_commands(html):
    """Decode the msgpack commands a static meshcat page replays."""
    out = []
    for b64 in re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html):
        out.append(umsgpack.unpackb(base64.b64decode(b64)))
    return out


def geometry_types(cmds):
    types = []
    for c in cmds:
        obj = c.get("object") if isinstance(c, dict) else None
        if isinstance(obj, dict):
            for g in obj.get("geometries", []):
                types.append(g.get("type"))
            inner = obj.get("object")
            if isinstance(inner, dict) and inner.get("type", "").startswith("_meshfile"):
                types.append(inner["type"])
    return types


@pytest.fixture
def viewer():
    v = Viewer(PUMA)
    yield v
    v.close()


@pytest.fixture
def recorded(viewer):
    sent = []
    window = viewer._vis.window
    original = window.send

    def send(command):
        sent.append(command.lower())
        return original(command)

    window.send = send
    return viewer, sent


def test_show_and_markers_send_the_expected_scene_commands(recorded):
    v, sent = recorded
    v.show(Q)
    n_geoms = len(v._viz.visual_model.geometryObjects)
    transforms = [
        c
        for c in sent
        if c["type"] == "set_transform" and c["path"].startswith("/meshcat/armkit/robot")
    ]
    assert len(transforms) == n_geoms >= 2 * PUMA.nq
    # the transforms are the Pinocchio geometry placements at Q
    v.frame("tool", PUMA.fk(Q), 0.1)
    v.target(PUMA.fk(Q))
    v.ellipsoid(Q)
    v.path(np.array([[0, 0, 0], [0.1, 0.2, 0.3], [0.2, 0.2, 0.2]]))
    paths = {c["path"] for c in sent}
    for p in (
        "/meshcat/armkit/frames/tool",
        "/meshcat/armkit/targets/target0/sphere",
        "/meshcat/armkit/ellipsoids/ellipsoid",
        "/meshcat/armkit/paths/path",
    ):
        assert p in paths


def test_play_sends_an_animation(recorded):
    v, sent = recorded
    tr = tj.joint(Q, Q + 0.3, max_velocity=1, max_acceleration=2, max_jerk=10)
    v.play(tr, fps=20)
    anims = [c for c in sent if c["type"] == "set_animation"]
    assert len(anims) == 1
    clips = anims[0]["animations"]
    n_geoms = len(v._viz.visual_model.geometryObjects)
    assert len(clips) == n_geoms
    n_frames = int(np.ceil(tr.duration * 20)) + 1
    keys = clips[0]["clip"]["tracks"][0]["keys"]
    assert len(keys) == n_frames and clips[0]["clip"]["fps"] == 20


def test_static_html_embeds_geometry_and_animation(viewer, tmp_path):
    viewer.show(Q)
    viewer.play(tj.joint(Q, Q + 0.2, max_velocity=1, max_acceleration=2, max_jerk=10), fps=10)
    path = viewer.save_html(tmp_path / "scene.html")
    html = path.read_text()
    assert 100_000 < len(html) < 20_000_000
    assert "<html" in html.lower() and "three" in html.lower()  # the viewer itself is inlined
    assert "http://" not in re.sub(r"https?://(www\.)?w3\.org[^\"']*", "", html).split("<script")[0]
    cmds = html_commands(html)
    kinds = geometry_types(cmds)
    assert kinds.count("CylinderGeometry") >= PUMA.nq  # the generated DH geometry
    assert any(c.get("type") == "set_animation" for c in cmds)


def test_camera_presets_and_errors(viewer):
    for preset in ("iso", "front", "side", "top", "back"):
        viewer.camera(preset)
    with pytest.raises(InvalidInput, match="preset"):
        viewer.camera("fisheye")
    with pytest.raises(InvalidInput):
        viewer.frame("x", np.eye(4))
    with pytest.raises(InvalidInput):
        viewer.path([[0, 0, 0]])


def test_mobile_drawings(recorded):
    v, sent = recorded
    v.vehicle(SE2(1.0, 2.0, 0.5))
    v.landmarks(np.array([[0, 1], [2, 3]]))
    v.covariance_ellipse([1, 2], np.diag([0.04, 0.01]))
    v.path(np.array([[0, 0], [1, 1], [2, 1]]), name="route")
    from armkit.navigation import OccupancyGrid

    occ = np.zeros((4, 5), dtype=bool)
    occ[1, 1:4] = occ[3, 0] = True  # two runs of cells: two boxes in one mesh
    v.occupancy(OccupancyGrid(occ, cell_size=0.5))
    paths = {c["path"] for c in sent}
    assert "/meshcat/armkit/mobile/map" in paths
    assert "/meshcat/armkit/mobile/vehicle/body" in paths
    assert "/meshcat/armkit/mobile/landmarks/l1" in {p.lower() for p in paths}
    assert "/meshcat/armkit/mobile/cov" in paths
    with pytest.raises(InvalidInput, match="semi-definite"):
        v.covariance_ellipse([0, 0], np.diag([1.0, -1.0]))


def test_server_lifecycle_leaves_no_process():
    v = Viewer()
    proc = v.server_process
    assert proc.poll() is None and v.url.startswith("http://127.0.0.1:")
    v.close()
    assert proc.poll() is not None
    with pytest.raises(ProcessLookupError):
        os.kill(proc.pid, 0)
    v.close()  # idempotent
    with pytest.raises(InvalidInput, match="closed"):
        v.frame("x", SE3())
    with Viewer() as w:
        p2 = w.server_process
    time.sleep(0.05)
    assert p2.poll() is not None


def test_only_local_servers():
    with pytest.raises(InvalidInput, match="this machine"):
        Viewer(zmq_url="tcp://10.1.2.3:6000")


def test_viewer_without_robot_refuses_robot_calls():
    with Viewer() as v, pytest.raises(InvalidInput, match="no robot"):
        v.show(Q)


@pytest.mark.erd
def test_meshes_of_example_robot_data_are_embedded(tmp_path):
    panda = Robot.load("panda")
    with Viewer(panda) as v:
        v.show(panda.neutral())
        html = v.static_html()
    kinds = geometry_types(html_commands(html))
    assert kinds.count("_meshfile_object") >= 8  # the Panda's link meshes, read from disk


def test_bounding_box_holds_every_link_frame(viewer):
    viewer.show(Q)
    lo, hi = viewer.bounding_box()
    for j in range(PUMA.nq + 1):  # the DH frames carry geometry: each origin is inside the box
        p = PUMA.fk(Q, frame=f"link{j}").translation
        assert np.all(p >= lo - 1e-9) and np.all(p <= hi + 1e-9)
    with pytest.raises(InvalidInput):
        Viewer().bounding_box()


@pytest.mark.parametrize("preset", ["iso", "front", "side", "back", "top"])
def test_fitted_camera_keeps_every_point_inside_the_field_of_view(preset):
    from armkit.viz.meshcat_viewer import _FOV, CAMERA_PRESETS, _fit_distance

    rng = np.random.default_rng(1)
    P = rng.normal(size=(50, 3)) * [0.3, 0.5, 0.8] + [0.2, -0.1, 0.4]
    c = P.mean(axis=0)
    az, el = CAMERA_PRESETS[preset]
    d = _fit_distance(P, c, az, el)
    eye = c + d * np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    fwd = (c - eye) / np.linalg.norm(c - eye)
    # every point is in front of the camera and within the half field of view, on both axes
    right = (
        np.cross(fwd, [0.0, 0.0, 1.0])
        if abs(fwd[2]) < 0.99
        else np.array([-np.sin(az), np.cos(az), 0.0])
    )
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    rel = P - eye
    depth = rel @ fwd
    assert np.all(depth > 0)
    half = np.tan(_FOV / 2)
    assert np.all(np.abs(rel @ up) / depth <= half + 1e-12)
    assert np.all(np.abs(rel @ right) / depth <= half + 1e-12)
    # and the view is tight: some point is near an edge (within the 10 % margin)
    worst = np.max(np.maximum(np.abs(rel @ up), np.abs(rel @ right)) / depth)
    assert worst > 0.8 * half


def test_scene_obstacles_and_highlights_are_in_the_page():
    from armkit import Scene

    scene = Scene()
    scene.add_box("block", (0.3, 0.3, 0.3), SE3.Trans(0.3, 0.0, 0.2))
    scene.add_sphere("ball", 0.1, SE3.Trans(-1.0, 0.0, 0.5))
    scene.add_cylinder("post", 0.05, 0.8, SE3.Trans(0.0, -1.0, 0.4))
    with Viewer(PUMA) as v:
        v.scene(scene)
        q = PUMA.neutral()
        q[1] = 0.6  # the upper arm swings into the block
        assert PUMA.collisions(q, scene=scene)
        v.show(q, scene=scene, highlight=True)
        html = v.static_html()
        with pytest.raises(InvalidInput):
            v.scene("not a scene")
        with pytest.raises(InvalidInput):
            v.scene(scene, opacity=0.0)
    cmds = html_commands(html)
    paths = [c.get("path", "") for c in cmds if isinstance(c, dict)]
    assert any("armkit/scene/block" in p for p in paths)
    assert any("armkit/scene/post" in p for p in paths)
    assert any("armkit/highlight" in p for p in paths)
    kinds = geometry_types(cmds)
    assert "SphereGeometry" in kinds and "CylinderGeometry" in kinds
