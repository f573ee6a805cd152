"""YAML read in bounded time and memory: no alias expansion bombs, no unbounded nesting.

``yaml.safe_load`` builds no objects but plain ones, yet a few hundred bytes of anchors and
aliases (``&a [*b, *b, ...]``, ten deep) stand for 10^10 nodes: whatever walks or prints the
result then runs for hours, and 5,000 nested brackets overflow the composer's recursion.
:func:`load_yaml` counts the text's bracket nesting first, composes the document with
PyYAML's safe loader, refuses nesting deeper than ``MAX_DEPTH`` as it goes, counts the
nodes the document stands for with its aliases expanded (in time linear in its size: each
node's count is computed once) and refuses more than ``MAX_NODES``, then builds it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import yaml

from ..errors import InvalidInput

#: Deepest nesting of sequences and mappings read (a planning scene needs about 8).
MAX_DEPTH = 64
#: Most nodes a document may stand for with its aliases expanded.
MAX_NODES = 1_000_000


class _BoundedLoader(yaml.SafeLoader):
    """PyYAML's safe loader with a nesting limit and an expanded-size limit."""

    def __init__(self, stream: str):
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise InvalidInput(
                    f"the YAML nests deeper than {MAX_DEPTH} levels (MAX_DEPTH); a planning "
                    "scene needs far fewer"
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def compose_document(self) -> Any:
        node = super().compose_document()
        total = _expanded(node, {})
        if total > MAX_NODES:
            raise InvalidInput(
                f"the YAML's aliases expand it to {total:,} nodes, more than the "
                f"{MAX_NODES:,} read (MAX_NODES): an alias bomb, not a planning scene"
            )
        return node


def _expanded(node: Any, seen: dict[int, int]) -> int:
    """Nodes under ``node`` with aliases expanded; each node counted once (``seen``)."""
    key = id(node)
    if key in seen:
        return seen[key]
    seen[key] = 1  # a cycle (an alias of an ancestor) counts once
    total = 1
    if isinstance(node, yaml.SequenceNode):
        total += sum(_expanded(child, seen) for child in node.value)
    elif isinstance(node, yaml.MappingNode):
        total += sum(_expanded(k, seen) + _expanded(v, seen) for k, v in node.value)
    seen[key] = min(total, 10 * MAX_NODES)
    return seen[key]


def _flow_depth(text: str) -> int:
    """The deepest nesting of ``[`` and ``{`` in ``text`` (quotes not read: an upper bound).

    PyYAML's scanner looks ahead through a whole nest of flow brackets before the composer
    sees the first one, in time growing with the square of the depth (0.6 s for 5,000):
    this vectorised count refuses such a nest first.
    """
    raw = np.frombuffer(text.encode("utf-8", "replace"), dtype=np.uint8)
    step = np.isin(raw, _OPEN).astype(np.int64) - np.isin(raw, _CLOSE)
    return int(np.cumsum(step).max(initial=0))


_OPEN = np.frombuffer(b"[{", dtype=np.uint8)
_CLOSE = np.frombuffer(b"]}", dtype=np.uint8)


def load_yaml(text: str) -> Any:
    """The document of ``text`` (plain Python objects), bounded as the module says.

    Raises:
        InvalidInput: Not YAML, nested deeper than ``MAX_DEPTH``, or expanding beyond
            ``MAX_NODES`` nodes.
    """
    if _flow_depth(text) > MAX_DEPTH:
        raise InvalidInput(
            f"the YAML nests brackets deeper than {MAX_DEPTH} levels (MAX_DEPTH); a planning "
            "scene needs far fewer"
        )
    try:
        loader = _BoundedLoader(text)  # the reader checks the characters here
        try:
            return loader.get_single_data()
        finally:
            loader.dispose()
    except yaml.YAMLError as e:
        raise InvalidInput(f"not YAML: {e}") from e
    except RecursionError:
        raise InvalidInput("the YAML nests too deeply to be a planning scene") from None
