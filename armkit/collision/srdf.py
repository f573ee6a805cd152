"""SRDF files: the ``<disable_collisions>`` pairs MoveIt's setup assistant writes, read and written.

MoveIt's SRDF names pairs of links whose collisions are not checked, each with a reason:
"Adjacent" (joined by one joint), "Always" or "Never" (in collision in every or in none of the
sampled configurations), "Default", or "User" (set by hand). armkit reads the pairs and writes
them with those reasons; the other elements of an SRDF (groups, named states, end effectors)
are not armkit's.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable
from pathlib import Path

from ..errors import InvalidInput, ModelError

REASONS = ("Adjacent", "Always", "Never", "Default", "User")


def disabled_pairs(path: str | Path) -> set[frozenset[str]]:
    """The link pairs of an SRDF's ``<disable_collisions link1= link2=>`` elements.

    Raises:
        ModelError: The file cannot be read or parsed.
    """
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise ModelError(f"cannot read the SRDF {str(path)!r}: {e}") from e
    return {
        frozenset((el.get("link1", ""), el.get("link2", "")))
        for el in root.iter("disable_collisions")
    }


def write_disabled(path: str | Path, robot: str, pairs: Iterable[tuple[str, str, str]]) -> Path:
    """Write ``(link1, link2, reason)`` pairs as an SRDF of ``<disable_collisions>`` elements.

    Raises:
        InvalidInput: A reason that is not one of ``REASONS``.
        ModelError: The file cannot be written.
    """
    root = ET.Element("robot", name=robot)
    root.append(ET.Comment(" link pairs whose collisions are not checked (written by armkit) "))
    for a, b, reason in pairs:
        if reason not in REASONS:
            raise InvalidInput(f"SRDF reason must be one of {REASONS}, got {reason!r}")
        ET.SubElement(root, "disable_collisions", link1=a, link2=b, reason=reason)
    ET.indent(root)
    out = Path(path)
    try:
        ET.ElementTree(root).write(out, encoding="utf-8", xml_declaration=True)
    except OSError as e:
        raise ModelError(f"cannot write the SRDF {str(out)!r}: {e}") from e
    return out
