"""The optional compiled core: one list of kernels, each used, and never older than its sources."""

import hashlib
import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import armkit._native as native

ROOT = Path(__file__).resolve().parents[1]


def core_list():
    """The kernels native/core.cpp adds to armkit._core (the one list)."""
    return re.findall(r'^\s*add\(m, "(\w+)"', (ROOT / "native" / "core.cpp").read_text(), re.M)


def test_every_kernel_is_used_by_the_module_that_asks_for_it():
    asked = set()
    for path in (ROOT / "armkit").rglob("*.py"):
        asked |= set(re.findall(r'\bkernel\("(\w+)"\)', path.read_text()))
    assert asked == set(core_list())


def test_compiled_reports_the_kernels_in_use(monkeypatch):
    if native._CORE is not None and not native._DISABLED:
        assert set(native.compiled()) == set(core_list())
    monkeypatch.setattr(native, "_DISABLED", True)  # as ARMKIT_NO_NATIVE=1 at import
    assert native.compiled() == ()
    assert native.kernel("spheres") is None


def test_the_core_is_built_where_there_is_a_compiler():
    """A core that did not build only warns at install time (pip hides it without -v);
    on a machine with a C and C++ compiler, this test is where that shows."""
    if native._DISABLED:
        pytest.skip("ARMKIT_NO_NATIVE is set: the Python paths run on purpose")
    if shutil.which(os.environ.get("CXX", "c++")) is None:
        pytest.skip("no C++ compiler here: armkit runs its Python paths")
    assert native._CORE is not None, "armkit._core is not built; see `pip install -v -e .`"


@pytest.mark.skipif(native._CORE is None, reason="the compiled core is not built")
def test_the_core_knows_the_digest_of_each_source_it_was_built_from():
    files = sorted(f"native/{p.name}" for p in (ROOT / "native").iterdir() if p.is_file())
    assert sorted(native._CORE.sources) == files
    for name in files:
        digest = hashlib.sha256((ROOT / name).read_bytes()).hexdigest()
        assert native._CORE.sources[name] == digest, name


@pytest.mark.skipif(native._CORE is None, reason="the compiled core is not built")
def test_an_edited_source_makes_the_import_refuse_and_say_what_to_run(tmp_path):
    """A copy of native/ with one file changed stands for an editable checkout after an edit."""
    changed = tmp_path / "native"
    shutil.copytree(ROOT / "native", changed)
    (changed / "spheres.c").write_text((changed / "spheres.c").read_text() + "\n/* edit */\n")
    (changed / "new_kernel.cpp").write_text("// a file the core was not built from\n")
    assert native.stale_sources(native._CORE, ROOT / "native") == []
    assert native.stale_sources(native._CORE, changed) == [
        "native/new_kernel.cpp",
        "native/spheres.c",
    ]
    script = textwrap.dedent(
        f"""
        import pathlib
        import armkit._native as n
        n._checkout_sources = lambda: pathlib.Path({str(changed)!r})
        try:
            n._load()
        except ImportError as e:
            print(type(e).__name__, e)
        """
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    assert out.stdout.startswith("NativeBuildError"), out
    assert "native/spheres.c" in out.stdout and "pip install -e ." in out.stdout
    assert "ARMKIT_NO_NATIVE=1" in out.stdout
