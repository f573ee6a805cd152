"""armkit's directory in the user's cache: results derived once per machine and kept.

``$ARMKIT_CACHE_DIR`` if set, else the platform's user cache directory: ``$XDG_CACHE_HOME``
or ``~/.cache`` on Linux, ``~/Library/Caches`` on macOS, ``%LOCALAPPDATA%`` on Windows, each
with an ``armkit`` folder. Everything kept there can be derived again: a cache that cannot be
read or written is skipped, never an error.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
from pathlib import Path
from typing import Any


def cache_dir() -> Path:
    """The directory (not created here)."""
    mine = os.environ.get("ARMKIT_CACHE_DIR")
    if mine:
        return Path(mine)
    if sys.platform == "win32":
        base = Path(os.environ.get("LOCALAPPDATA") or Path.home() / "AppData" / "Local")
    elif sys.platform == "darwin":
        base = Path.home() / "Library" / "Caches"
    else:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "armkit"


def load(kind: str, key: str) -> Any | None:
    """The JSON kept under ``kind/key.json``, or None (absent or unreadable)."""
    try:
        return json.loads((cache_dir() / kind / f"{key}.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def store(kind: str, key: str, value: Any) -> None:
    """Keep ``value`` (JSON) under ``kind/key.json``; skipped where that cannot be written.

    Written whole, then renamed into place, so that a reader never sees half a file.
    """
    folder = cache_dir() / kind
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(value, f)
        os.replace(tmp, folder / f"{key}.json")
    except OSError:
        pass
