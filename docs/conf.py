"""Sphinx configuration for the armkit documentation site.

Build (offline, warnings as errors; the README's ci:docs block):
    python -m sphinx -W --keep-going -b html docs docs/_build/html

Two things are generated here at every build, so that they cannot drift from the code:
``api/`` (one page per subpackage, every name in its ``__all__``) and ``notebooks/`` (the
repository's notebooks, copied in and executed by MyST-NB).
"""

from __future__ import annotations

import importlib
import inspect
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

import armkit  # noqa: E402

project = "armkit"
author = "armkit developers"
copyright = "2026, armkit developers"
release = version = armkit.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.viewcode",
    "myst_nb",
    "sphinx-mathjax-offline",  # MathJax 3 copied into _static: the site needs no network
]
# SVG output: no web fonts, which browsers refuse to load from file:// pages
mathjax_path = "mathjax/tex-svg.js"
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
exclude_patterns = ["_build", "**.ipynb_checkpoints", "jupyter_execute"]
templates_path: list[str] = []

# notebooks: executed at every build (their outputs are not stored in the repository)
nb_execution_mode = "force"
nb_execution_timeout = 900
nb_execution_raise_on_error = True
nb_merge_streams = True
nb_execution_show_tb = True

autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": True}
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_use_ivar = True  # "Attributes:" as fields: autodoc documents dataclass fields already
# A field's type named by a bare attribute name (``x``, ``q``) matches the attributes of
# several classes; Sphinx links the first and says so ("more than one target"): not an error.
suppress_warnings = ["ref.python"]

html_theme = "pydata_sphinx_theme"
html_title = f"armkit {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_static_path = ["_static"]
html_css_files = ["armkit.css"]

# --------------------------------------------------------------------------- generated pages
#: The API pages, in this order; a name is documented where it is first listed.
API = [
    ("armkit.spatial", "Poses: SO3, SE3, SE2"),
    ("armkit.models", "Robot models: DH tables, URDF, Pinocchio"),
    ("armkit.robot", "The Robot facade"),
    ("armkit.kinematics", "Kinematics"),
    ("armkit.ik", "Inverse kinematics"),
    ("armkit.trajectory", "Trajectories"),
    ("armkit.collision", "Collision"),
    ("armkit.planning", "Motion planning"),
    ("armkit.viz", "The Meshcat viewer"),
    ("armkit.mobile", "Mobile robots"),
    ("armkit.estimation", "Estimation"),
    ("armkit.navigation", "Navigation"),
    ("armkit.workspace", "Workspace and reachability"),
    ("armkit.course", "Course exercises"),
    ("armkit.errors", "Errors"),
]


def _public(module) -> list[str]:
    names = getattr(module, "__all__", None)
    if names is None:  # a module without __all__: its own classes and functions
        names = [
            n for n, v in vars(module).items()
            if not n.startswith("_") and getattr(v, "__module__", None) == module.__name__
            and (inspect.isclass(v) or inspect.isfunction(v))
        ]  # fmt: skip
    return [n for n in names if not n.startswith("__")]


def _entry(modname: str, name: str, obj) -> str:
    target = f"{modname}.{name}"
    if inspect.ismodule(obj):
        return ""
    if inspect.isclass(obj):
        return f".. autoclass:: {target}\n"
    if callable(obj):
        return f".. autofunction:: {target}\n"
    value = " ".join(repr(obj).split())
    value = value if len(value) <= 160 else value[:157] + "..."
    # the value, not its type's docstring; the name is short: ``.. module::`` gives the rest
    return f".. py:data:: {name}\n   :value: {value}\n"


def write_api() -> None:
    """One page per subpackage in ``api/``, each name documented where it is first listed."""
    out = HERE / "api"
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir()
    seen: dict[int, str] = {}
    toc = []
    for modname, title in API:
        module = importlib.import_module(modname)
        body = []
        for name in _public(module):
            obj = getattr(module, name)
            if id(obj) in seen or inspect.ismodule(obj):
                continue
            seen[id(obj)] = f"{modname}.{name}"
            body.append(_entry(modname, name, obj))
        doc = inspect.getdoc(module) or ""
        page = f"{title}\n{'=' * len(title)}\n\n.. module:: {modname}\n\n{doc}\n\n"
        (out / f"{modname}.rst").write_text(page + "\n".join(body), encoding="utf-8")
        toc.append(modname)
    top = []
    for name in armkit.__all__:
        obj = getattr(armkit, name)
        if id(obj) in seen:
            top.append(f"- ``armkit.{name}``: :py:obj:`{seen[id(obj)]}`")
    index = (
        "API reference\n=============\n\n"
        "Generated from the docstrings at every build: every name in each subpackage's "
        "``__all__``, with the errors it raises. The names ``import armkit`` gives directly:\n\n"
        + "\n".join(top)
        + "\n\n.. toctree::\n   :maxdepth: 1\n\n"
        + "".join(f"   {m}\n" for m in toc)
    )
    (out / "index.rst").write_text(index, encoding="utf-8")


def copy_notebooks() -> None:
    """The repository's notebooks into ``notebooks/``, where Sphinx can read them."""
    out = HERE / "notebooks"
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir()
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        shutil.copy2(nb, out / nb.name)


write_api()
copy_notebooks()
