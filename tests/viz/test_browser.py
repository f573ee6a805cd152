"""A real browser draws the scene: headless Chromium (Debian's package), served and static.

Run in CI (``.ci/run`` installs chromium); skipped elsewhere when no chromium is installed.
"""

import os
import shutil
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np
import pytest

from armkit import Robot
from armkit.viz import Viewer

pytestmark = pytest.mark.browser

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if CHROMIUM is None:
    if os.environ.get("CI"):
        raise RuntimeError(
            "CI must run the browser tests: install Debian's chromium (.ci/run does)"
        )
    pytest.skip("chromium is not installed", allow_module_level=True)

Q = np.array([0.0, -0.5, 0.6, 0.0, 0.7, 0.0])


def screenshot(url, out, profile):
    cmd = [
        CHROMIUM,
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        "--disable-quic",
        f"--user-data-dir={profile}",
        "--window-size=640,480",
        "--virtual-time-budget=10000",
        f"--screenshot={out}",
        url,
    ]
    subprocess.run(cmd, capture_output=True, timeout=120, check=False)
    assert out.is_file(), "chromium wrote no screenshot"
    return mpimg.imread(str(out))[..., :3]


def robot_pixels(img):
    """Pixels of the generated arm's orange joint hubs in the middle of the picture."""
    h, w, _ = img.shape
    mid = img[h // 5 : 4 * h // 5, w // 5 : 4 * w // 5]
    r, g, b = mid[..., 0], mid[..., 1], mid[..., 2]
    return int(np.sum((r > 0.7) & (g > 0.3) & (g < 0.75) & (b < 0.45)))


@pytest.fixture(scope="module")
def scene():
    robot = Robot.load("puma560")
    v = Viewer(robot)
    v.show(Q)
    v.camera("iso", target=(0.0, 0.0, 0.3))
    yield v
    v.close()


def test_served_scene_draws_the_robot(scene, tmp_path):
    img = screenshot(scene.url, tmp_path / "served.png", tmp_path / "p1")
    assert robot_pixels(img) > 40


def test_static_html_draws_the_robot_offline(scene, tmp_path):
    page = scene.save_html(tmp_path / "scene.html")
    img = screenshot(page.as_uri(), tmp_path / "static.png", tmp_path / "p2")
    assert robot_pixels(img) > 40


def test_empty_scene_has_no_robot(tmp_path):
    with Viewer() as v:
        page = v.save_html(tmp_path / "empty.html")
    img = screenshot(page.as_uri(), tmp_path / "empty.png", tmp_path / "p3")
    assert robot_pixels(img) < 5


def robot_share(img):
    """Share of the picture that is not background: Meshcat's background is a vertical
    gradient, so a pixel is foreground when it differs from its row's median colour."""
    body = img[24:]  # below the "Open Controls" bar
    bg = np.median(body, axis=1, keepdims=True)
    return float(np.mean(np.abs(body - bg).max(axis=2) > 0.12))


def test_demo_page_frames_its_robot(tmp_path):
    # the Puma560 used to fill about 1 % of the demo's picture (0.6 % by this measure)
    page = tmp_path / "demo.html"
    out = subprocess.run(
        [sys.executable, "-m", "armkit", "demo", "--no-viewer", "--html", str(page)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    img = screenshot(page.as_uri(), tmp_path / "demo.png", tmp_path / "p4")
    assert robot_share(img) > 0.05


@pytest.mark.parametrize(
    "name, preset",
    [("puma560", "front"), ("puma560", "top"), pytest.param("panda", "iso", marks=pytest.mark.erd)],
)
def test_camera_presets_fit_the_robot(name, preset, tmp_path):
    robot = Robot.load(name)
    with Viewer(robot) as v:
        v.show(robot.neutral())
        v.camera(preset)
        page = v.save_html(tmp_path / "fit.html")
    img = screenshot(page.as_uri(), tmp_path / "fit.png", tmp_path / "p5")
    assert robot_share(img) > 0.04


def viridis_pixels(img):
    """Pixels close to the green-yellow half of viridis (the cloud's colours, not the sky's)."""
    from matplotlib import colormaps

    ref = colormaps["viridis"](np.linspace(0.5, 1.0, 64))[:, :3]
    flat = img.reshape(-1, 3)
    near = np.min(np.linalg.norm(flat[:, None, :] - ref[None], axis=2), axis=1) < 0.06
    saturated = flat.max(axis=1) - flat.min(axis=1) > 0.3
    return int(np.sum(near & saturated))


def test_static_html_draws_a_reachability_cloud(tmp_path):
    from armkit.workspace import reachability_map

    rmap = reachability_map(
        Robot.load("puma560"), resolution=0.15, n_orientations=4, progress=False
    )
    with Viewer() as v:
        v.reachability(rmap)
        v.camera("iso", distance=3.0)
        page = v.save_html(tmp_path / "cloud.html")
    with Viewer() as v:
        empty = v.save_html(tmp_path / "empty.html")
    img = screenshot(page.as_uri(), tmp_path / "cloud.png", tmp_path / "p6")
    blank = screenshot(empty.as_uri(), tmp_path / "blank.png", tmp_path / "p7")
    assert viridis_pixels(img) > 5000 and viridis_pixels(blank) < 50
