"""The optional compiled core: one list of kernels, each used, and never older than its sources."""

import hashlib
import os
import re
import shutil
import subprocess
import sys
import textwrap
import zipfile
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


@pytest.mark.skipif(
    native._CORE is None,
    reason="the compiled core is not in use (not built, or ARMKIT_NO_NATIVE is set)",
)
def test_the_core_knows_the_digest_of_each_source_it_was_built_from():
    files = sorted(f"native/{p.name}" for p in (ROOT / "native").iterdir() if p.is_file())
    assert sorted(native._CORE.sources) == files
    for name in files:
        digest = hashlib.sha256((ROOT / name).read_bytes()).hexdigest()
        assert native._CORE.sources[name][0] == digest, name
        assert native._CORE.sources[name][1] == (ROOT / name).stat().st_size, name


@pytest.mark.skipif(
    native._CORE is None,
    reason="the compiled core is not in use (not built, or ARMKIT_NO_NATIVE is set)",
)
def test_an_edited_source_makes_the_import_refuse_and_say_what_to_run(tmp_path):
    """A copy of native/ with one file changed stands for an editable checkout after an edit."""
    changed = tmp_path / "native"
    shutil.copytree(ROOT / "native", changed)
    (changed / "spheres.cpp").write_text((changed / "spheres.cpp").read_text() + "\n/* edit */\n")
    (changed / "new_kernel.cpp").write_text("// a file the core was not built from\n")
    os.utime(changed / "core.cpp")  # a new time, the same content: not stale
    assert native.stale_sources(native._CORE, ROOT / "native") == []
    assert native.stale_sources(native._CORE, changed) == [
        "native/new_kernel.cpp",
        "native/spheres.cpp",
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
    assert "native/spheres.cpp" in out.stdout and "pip install -e ." in out.stdout
    assert "ARMKIT_NO_NATIVE=1" in out.stdout


@pytest.mark.slow
def test_without_a_compiler_the_package_builds_without_its_core(tmp_path):
    """What a machine with no C++ compiler gets: a wheel without armkit._core, and a
    warning that says what is missing (the build tools come with the [test] extra)."""
    pytest.importorskip("scikit_build_core")
    env = {**os.environ, "CC": "/bin/false", "CXX": "/bin/false"}
    env.pop("ARMKIT_NO_NATIVE", None)
    pip = [sys.executable, "-m", "pip", "wheel", "--no-build-isolation", "--no-deps", "-v"]
    out = subprocess.run(
        [*pip, "--no-index", "-w", str(tmp_path), str(ROOT)],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    assert "no working C++ compiler" in out.stdout + out.stderr
    (wheel,) = tmp_path.glob("armkit-*.whl")
    with zipfile.ZipFile(wheel) as zf:
        names = zf.namelist()
    assert "armkit/__init__.py" in names and "armkit/urdf/puma560.urdf" in names
    assert not [n for n in names if n.startswith("armkit/_core")]


def test_a_core_that_does_not_load_is_a_warning_and_the_python_paths_run():
    """A core that is there but fails to load (an undefined symbol, say) is not silent."""
    script = textwrap.dedent(
        """
        import sys, warnings

        class Broken:
            def find_spec(self, name, path=None, target=None):
                if name == "armkit._core":
                    raise ImportError("undefined symbol: armkit_init_spheres")

        sys.meta_path.insert(0, Broken())
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            import armkit._native as n
        print(n.compiled(), [str(w.message) for w in caught])
        """
    )
    env = {k: v for k, v in os.environ.items() if k != "ARMKIT_NO_NATIVE"}
    out = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True, env=env
    )
    assert out.stdout.startswith("()"), out
    assert "undefined symbol" in out.stdout and "does not load" in out.stdout
