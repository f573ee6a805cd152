"""A lock per object, for the stateful objects whose methods must not interleave.

Used by the planners that keep state between queries (a roadmap, a D* Lite search, a
generator): ``@serialized`` methods of one object run one at a time, from any thread. The
locks live beside the objects (weakly keyed), so the objects pickle as before.
"""

from __future__ import annotations

import functools
import threading
import weakref
from collections.abc import Callable
from typing import Any, TypeVar

_F = TypeVar("_F", bound=Callable[..., Any])
_LOCKS: weakref.WeakKeyDictionary[Any, threading.RLock] = weakref.WeakKeyDictionary()
_GUARD = threading.Lock()


def object_lock(obj: Any) -> threading.RLock:
    """The re-entrant lock of ``obj`` (made on first use; gone with the object)."""
    with _GUARD:
        lock = _LOCKS.get(obj)
        if lock is None:
            lock = _LOCKS[obj] = threading.RLock()
        return lock


def serialized(method: _F) -> _F:
    """``method`` run under its object's :func:`object_lock`."""

    @functools.wraps(method)
    def locked(self: Any, *args: Any, **kwargs: Any) -> Any:
        with object_lock(self):
            return method(self, *args, **kwargs)

    return locked  # type: ignore[return-value]
