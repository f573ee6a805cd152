"""The documentation's code: every ```python block of the site's pages runs as written."""

import re
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

DOCS = Path(__file__).resolve().parents[1] / "docs"
PAGES = sorted(
    p for p in DOCS.rglob("*.md") if not ({"_build", "notebooks", "api"} & set(p.parts))
)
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
