"""The built documentation site opens offline in a real browser, its figures and Meshcat
scenes drawn (headless Chromium on the file:// page the docs build wrote).

``.ci/run`` builds the site before the tests; elsewhere the test is skipped until it is built
(the README's ci:docs command).
"""

import os
import shutil
import subprocess
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

pytestmark = pytest.mark.browser

SITE = Path(__file__).resolve().parents[2] / "docs" / "_build" / "html"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if not (SITE / "index.html").is_file() or CHROMIUM is None:
    if os.environ.get("CI"):
        raise RuntimeError("CI must build the site (the README's ci:docs) and have chromium")
    pytest.skip("the documentation site is not built", allow_module_level=True)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    """A screenshot of the whole rendered poses notebook (a window as tall as the page)."""
    out = tmp_path_factory.mktemp("site") / "poses.png"
    url = (SITE / "notebooks" / "01_poses.html").as_uri()
    cmd = [
        CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader", "--disable-background-networking", "--no-first-run",
        f"--user-data-dir={out.parent / 'profile'}", "--hide-scrollbars",
        "--window-size=1000,14000", "--virtual-time-budget=20000", f"--screenshot={out}", url,
    ]  # fmt: skip
    subprocess.run(cmd, capture_output=True, timeout=180, check=False)
    assert out.is_file(), "chromium wrote no screenshot"
    return mpimg.imread(str(out))[..., :3]


def near(img, rgb, tol=0.06):
    return np.all(np.abs(img - np.asarray(rgb)) < tol, axis=-1)


def test_the_page_is_built_from_the_notebook_with_its_outputs():
    html = (SITE / "notebooks" / "01_poses.html").read_text(encoding="utf-8")
    assert "Euler" in html and "Rodrigues" in html and "<img" in html
    assert "armkit-scene" in html  # the embedded Meshcat scene
    assert "https://" not in html.split("<body")[0].replace("https://www.w3.org", "")  # no CDN


def test_a_figure_is_drawn(page):
    # the 2-D frames figure: matplotlib's tab:blue and tab:red arrows
    blue = near(page, (0.122, 0.467, 0.706)).sum()
    red = near(page, (0.839, 0.153, 0.157)).sum()
    assert blue > 150 and red > 150, (blue, red)


def test_a_meshcat_scene_is_drawn(page):
    sky = (page[..., 2] > 0.8) & (page[..., 1] > 0.6) & (page[..., 0] < 0.6)
    rows = np.flatnonzero(sky.mean(axis=1) > 0.2)
    assert len(rows) > 40, "no Meshcat background on the page"
    scene = page[rows[0] : rows[0] + 360]
    green = (scene[..., 1] > 0.6) & (scene[..., 0] < 0.45) & (scene[..., 2] < 0.45)
    assert green.sum() > 20, "the scene's frames (green y axes) are not drawn"
