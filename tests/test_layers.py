"""The package graph of STYLE.md §3.1, every import counted (those inside functions too).

import-linter's contracts in pyproject.toml: each layer imports only those below it (spatial
at the bottom of the domain, the base modules below it), and the modules of each subpackage
import each other without a circle.
"""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_the_import_contracts_hold():
    exe = shutil.which("lint-imports", path=str(Path(sys.executable).parent))
    if exe is None:
        pytest.skip("import-linter is not installed (it comes with the [test] extra)")
    out = subprocess.run([exe, "--no-cache"], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout[-4000:] + out.stderr[-2000:]
    assert "Contracts: 2 kept, 0 broken." in out.stdout
    assert "Warnings" not in out.stdout, out.stdout[-2000:]
