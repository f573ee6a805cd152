"""The old spellings kept for one release, each with a ``DeprecationWarning``.

armkit 0.2 made ``frame``, ``reference`` and ``scene`` (and the parameters that followed them)
keyword-only wherever they appear. A function keeps accepting them by position until 0.3
through a ``*positional`` parameter placed where they were, and :func:`by_keyword`.
"""

from __future__ import annotations

import warnings
from typing import Any

from .errors import InvalidInput

#: The release that removes the old spellings.
REMOVED_IN = "0.3"


def by_keyword(
    positional: tuple[object, ...], where: str, **params: tuple[object, object]
) -> tuple[Any, ...]:
    """The values of keyword-only parameters, some of them passed by position (deprecated).

    Args:
        positional: The extra positional arguments, in the order the parameters had.
        where: The function's name, for the messages.
        **params: Each parameter, in its old positional order: ``(value given by keyword,
            its default)``.

    Returns:
        The parameters' values, in ``params``' order.

    Raises:
        InvalidInput: More positional arguments than the parameters, or one given both ways.
    """
    names = list(params)
    if len(positional) > len(names):
        raise InvalidInput(
            f"{where} takes {', '.join(names)} by keyword; got {len(positional)} extra positional "
            f"arguments"
        )
    values = [value for value, _ in params.values()]
    for k, value in enumerate(positional):
        given, default = params[names[k]]
        if given is not default:
            raise InvalidInput(f"{where} got {names[k]} twice: by position and by keyword")
        values[k] = value
    moved = names[: len(positional)]
    warnings.warn(
        f"{where}: pass {', '.join(f'{n}=...' for n in moved)} by keyword; passing "
        f"{' and '.join(moved)} by position is deprecated and stops working in armkit "
        f"{REMOVED_IN}",
        DeprecationWarning,
        stacklevel=3,
    )
    return tuple(values)
