import subprocess
import sys

import armkit


def test_every_exported_name_resolves():
    missing = [n for n in armkit.__all__ if not hasattr(armkit, n)]
    assert not missing, f"__all__ names that do not resolve: {missing}"
    assert len(set(armkit.__all__)) == len(armkit.__all__)


def test_version():
    assert isinstance(armkit.__version__, str) and armkit.__version__.count(".") >= 2


def test_errors_share_one_root():
    import inspect

    from armkit import errors

    classes = [
        c for _, c in inspect.getmembers(errors, inspect.isclass) if c.__module__ == errors.__name__
    ]
    assert classes
    assert all(issubclass(c, armkit.ArmkitError) for c in classes)
    assert armkit.ArmkitError is errors.ArmkitError


def test_unknown_attribute_is_attribute_error():
    try:
        armkit.does_not_exist  # noqa: B018
    except AttributeError as e:
        assert "does_not_exist" in str(e)
    else:
        raise AssertionError("expected AttributeError")


HEAVY = ("meshcat", "ruckig", "matplotlib", "qpsolvers")


def test_import_is_lazy():
    code = (
        "import sys, armkit\n"
        f"heavy = [m for m in {HEAVY!r} if m in sys.modules]\n"
        "print(','.join(heavy))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "", f"import armkit imported {out.stdout.strip()}"


def test_py_typed_shipped():
    from importlib.resources import files

    assert (files("armkit") / "py.typed").is_file()
