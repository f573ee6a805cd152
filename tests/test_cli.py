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
