"""The documentation's code: every ```python block of the site's pages runs as written."""

import re
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

DOCS = Path(__file__).resolve().parents[1] / "docs"
PAGES = sorted(p for p in DOCS.rglob("*.md") if not ({"_build", "notebooks", "api"} & set(p.parts)))
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def blocks():
    for page in PAGES:
        for k, code in enumerate(BLOCK.findall(page.read_text(encoding="utf-8"))):
            yield pytest.param(code, id=f"{page.relative_to(DOCS)}#{k}")


def test_there_are_pages_with_code():
    assert len(PAGES) >= 15 and len(list(blocks())) >= 15


@pytest.mark.parametrize("code", list(blocks()))
def test_a_code_block_runs(code):
    exec(compile(code, "<docs>", "exec"), {"__name__": "__docs__"})


SITE = DOCS / "_build" / "html"


def _api_pages():
    """The (module, title) pages docs/conf.py generates, read from its source (not run)."""
    import ast

    tree = ast.parse((DOCS / "conf.py").read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.AnnAssign | ast.Assign):
            targets = [node.target] if isinstance(node, ast.AnnAssign) else node.targets
            if any(getattr(t, "id", None) == "API" for t in targets):
                return ast.literal_eval(node.value)
    raise AssertionError("docs/conf.py defines no API list")


def test_the_api_reference_documents_every_public_name_with_its_errors():
    import importlib
    import inspect
    import os

    if not (SITE / "api" / "index.html").is_file():
        if os.environ.get("CI"):
            raise RuntimeError("CI builds the site before the tests (the README's ci:docs)")
        pytest.skip("the documentation site is not built")
    pages = {m: (SITE / "api" / f"{m}.html").read_text(encoding="utf-8") for m, _ in _api_pages()}
    first: dict[int, str] = {}  # each object is documented on the first page that lists it
    for modname in pages:
        module = importlib.import_module(modname)
        for name in getattr(module, "__all__", []):
            obj = getattr(module, name)
            if not inspect.ismodule(obj):
                first.setdefault(id(obj), f"{modname}.{name}")
    everything = "".join(pages.values())
    missing = [target for target in first.values() if f'id="{target}"' not in everything]
    assert not missing, f"not in the API reference: {missing}"
    # a function's Raises: section is rendered (napoleon), e.g. reachability_map's
    assert "Raises" in pages["armkit.workspace"] and "InvalidInput" in pages["armkit.workspace"]
