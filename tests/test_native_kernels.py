"""The optional C kernels: the build's list and armkit's agree, and each has its source."""

import ast
from pathlib import Path

import armkit._native as native

ROOT = Path(__file__).resolve().parents[1]


def build_kernels():
    """hatch_build.KERNELS, read from the file (hatchling is not installed at run time)."""
    tree = ast.parse((ROOT / "hatch_build.py").read_text())
    for node in tree.body:
        if isinstance(node, ast.AnnAssign) and getattr(node.target, "id", "") == "KERNELS":
            return ast.literal_eval(node.value)
        if isinstance(node, ast.Assign) and any(
            getattr(t, "id", "") == "KERNELS" for t in node.targets
        ):
            return ast.literal_eval(node.value)
    raise AssertionError("hatch_build.py has no KERNELS")


def test_the_build_and_armkit_list_the_same_kernels_and_their_sources_exist():
    kernels = build_kernels()
    assert set(kernels) == set(native.KERNELS)
    for name, source in kernels.items():
        assert (ROOT / source).is_file(), source
        assert source.removesuffix(".c").replace("/", ".") == name


def test_compiled_reports_every_kernel(monkeypatch):
    status = native.compiled()
    assert set(status) == set(native.KERNELS)
    assert status == {name: native.kernel(name) is not None for name in native.KERNELS}
    monkeypatch.setattr(native, "_DISABLED", True)  # as ARMKIT_NO_NATIVE=1 at import
    assert not any(native.compiled().values())


def test_every_kernel_is_compiled_where_there_is_a_compiler():
    """A kernel that did not compile only warns at install time (pip hides it without -v);
    on a machine with Python's C compiler, this test is where that shows."""
    import os
    import shlex
    import shutil
    import sysconfig

    import pytest

    if os.environ.get("ARMKIT_NO_NATIVE"):
        pytest.skip("ARMKIT_NO_NATIVE is set: the Python loops run on purpose")
    cc = os.environ.get("CC") or (sysconfig.get_config_var("CC") or "cc")
    if shutil.which(shlex.split(cc)[0]) is None:
        pytest.skip(f"no C compiler ({cc}) here: armkit runs its Python loops")
    missing = [name for name, ok in native.compiled().items() if not ok]
    assert not missing, (
        f"not compiled: {missing}; see `pip install -v -e .` for the compiler's message"
    )
