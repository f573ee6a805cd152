import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from armkit.cli import main


def armkit_cmd():
    exe = shutil.which(
        "armkit", path=str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", "")
    )
    if exe is None:
        pytest.skip("armkit console script not installed")
    return exe


def test_demo_runs_from_the_console_script():
    out = subprocess.run([armkit_cmd(), "demo"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "as_quaternion_wxyz" in out.stdout
    assert "[2., 0., 0., 0., 0., 1.]" in out.stdout.replace(" -0.", " 0.")


def test_help_and_version():
    out = subprocess.run([armkit_cmd(), "--help"], capture_output=True, text=True)
    assert out.returncode == 0 and "demo" in out.stdout
    out = subprocess.run([armkit_cmd(), "demo", "--help"], capture_output=True, text=True)
    assert out.returncode == 0
    out = subprocess.run([armkit_cmd(), "--version"], capture_output=True, text=True)
    assert out.returncode == 0 and "armkit" in out.stdout


def test_unknown_command_is_one_clear_line():
    out = subprocess.run([armkit_cmd(), "frobnicate"], capture_output=True, text=True)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr and "invalid choice" in out.stderr


def test_main_without_command_prints_help(capsys):
    assert main([]) == 2
    assert "usage" in capsys.readouterr().out


def run(*args, timeout=180):
    return subprocess.run([armkit_cmd(), *args], capture_output=True, text=True, timeout=timeout)


@pytest.mark.parametrize("sub", ["demo", "urdf", "robots", "show", "fk", "ik", "plan", "bench"])
def test_every_subcommand_has_help(sub):
    out = run(sub, "--help")
    assert out.returncode == 0 and "usage" in out.stdout


def test_robots_and_show():
    out = run("robots")
    assert out.returncode == 0 and "puma560" in out.stdout and "panda" in out.stdout
    out = run("show", "stanford")
    assert out.returncode == 0 and "RRPRRR" in out.stdout and "theta_j" in out.stdout


def test_fk_happy_and_json():
    import json

    out = run("fk", "planar2", "0.3", "0.5", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    import numpy as np

    np.testing.assert_allclose(
        data["xyz"][:2], [np.cos(0.3) + np.cos(0.8), np.sin(0.3) + np.sin(0.8)], atol=1e-12
    )
    out = run("fk", "puma560", "0", "0", "0", "0", "0", "0")
    assert out.returncode == 0 and "xyz" in out.stdout


def test_ik_happy_and_json():
    import json

    out = run("ik", "puma560", "--xyz", "0.4", "0.1", "0.3", "--rpy", "0", "1.57", "0", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["success"] and len(data["q"]) == 6 and data["position_error"] < 1e-6


def test_urdf_to_file(tmp_path):
    path = tmp_path / "p.urdf"
    out = run("urdf", "panda_mdh", "-o", str(path))
    assert out.returncode == 0 and path.read_text().startswith("<?xml")


@pytest.mark.parametrize(
    "args, message",
    [
        (("show", "puma561"), "unknown robot 'puma561'"),
        (("fk", "puma560", "0", "0"), "has 6 joints"),
        (("fk", "nosuch", "0"), "unknown robot"),
        (("ik", "puma560", "--xyz", "5", "0", "0", "--timeout", "0.02"), "not reached"),
        (("urdf", "nosuch"), "unknown robot"),
        (("ik", "puma560", "--xyz", "0.4", "0.1", "0.3", "--q0", "0", "0"), "has 6 joints"),
    ],
)
def test_bad_input_is_one_clear_line(args, message):
    out = run(*args)
    assert out.returncode != 0
    assert "Traceback" not in out.stderr
    assert message in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


def test_demo_headless_and_html(tmp_path):
    page = tmp_path / "demo.html"
    out = run("demo", "--no-viewer", "--html", str(page))
    assert out.returncode == 0, out.stderr
    assert "robot.ik(target" in out.stdout and "trajectory.cartesian" in out.stdout
    assert page.stat().st_size > 100_000


@pytest.mark.slow
def test_bench_runs():
    out = run("bench", "planar2", "-n", "5")
    assert out.returncode == 0 and "planar2" in out.stdout


def test_plan_around_an_obstacle_from_a_moveit_scene(tmp_path):
    import json

    scene = tmp_path / "scene.yaml"
    scene.write_text(
        "world:\n  collision_objects:\n    - id: post\n      primitives:\n"
        "        - {type: sphere, dimensions: [0.25]}\n      primitive_poses:\n"
        "        - position: {x: 1.2, y: 0.9, z: 0.0}\n"
        "          orientation: {x: 0, y: 0, z: 0, w: 1}\n"
    )
    page = tmp_path / "plan.html"
    out = run(
        "plan",
        "planar2",
        "--scene",
        str(scene),
        "--start",
        "-2",
        "0.5",
        "--goal",
        "2",
        "-0.5",
        "--json",
        "--html",
        str(page),
    )
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["success"] and data["path"][0] == [-2.0, 0.5] and data["path"][-1] == [2.0, -0.5]
    assert page.is_file() and page.stat().st_size > 100_000
    bad = run("plan", "planar2", "--goal", "1", "2", "3")
    assert bad.returncode != 0 and "joints" in bad.stderr
