"""A real browser draws the scene: headless Chromium (Debian's package), served and static.

Run in CI (``.ci/run`` installs chromium); skipped elsewhere when no chromium is installed.
"""

import os
import shutil
import subprocess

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
