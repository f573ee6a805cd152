"""The README's code runs (so it cannot rot), and its commands are what .ci/run executes."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def test_python_blocks_run():
    blocks = re.findall(r"```python\n(.*?)```", README, flags=re.S)
    assert blocks
    namespace: dict = {}
    for code in blocks:
        exec(compile(code, "README.md", "exec"), namespace)


def test_two_commands_at_the_top_feed_ci():
    install = re.search(r"<!-- ci:install -->\n```bash\n(.+?)\n```", README)
    test = re.search(r"<!-- ci:test -->\n```bash\n(.+?)\n```", README)
    assert install and test
    assert "pip install -e" in install.group(1) and "armkit demo" in install.group(1)
    assert "pytest" in test.group(1)
    ci = (ROOT / ".ci" / "run").read_text()
    assert "readme_block install" in ci and "readme_block test" in ci


def test_the_docs_command_builds_the_site_with_warnings_as_errors():
    docs = re.search(r"<!-- ci:docs -->\n```bash\n(.+?)\n```", README)
    assert docs and "sphinx" in docs.group(1) and " -W " in docs.group(1)
    assert "docs docs/_build/html" in docs.group(1)
    assert "readme_block docs" in (ROOT / ".ci" / "run").read_text()
