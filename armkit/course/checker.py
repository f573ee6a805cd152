"""check(name, answer): compare a student's answer with armkit's own computation.

The answer is compared with :func:`numpy.allclose` (``rtol=1e-6``, ``atol`` per exercise)
after it is read as a float array of the expected shape. When it is wrong, each of the
exercise's known mistakes (a function of the given numbers, computed the wrong way on
purpose) is tried, and a match is named in the message.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InvalidInput
from .catalogue import EXERCISES, Exercise


@dataclass(frozen=True)
class Feedback:
    """The verdict on one answer: true when right; ``message`` says why not.

    Attributes:
        name: The exercise.
        correct: Whether the answer is right.
        message: What was expected, and what the answer looks like when it is wrong.
    """

    name: str
    correct: bool
    message: str

    def __bool__(self) -> bool:
        return self.correct

    def __repr__(self) -> str:
        return ("✔ " if self.correct else "✘ ") + f"{self.name}: {self.message}"

    def _repr_markdown_(self) -> str:  # how a notebook shows it
        mark = "**✔ right**" if self.correct else "**✘ not yet**"
        return f"{mark} ({self.name}): {self.message}"


def exercises() -> list[str]:
    """The names of every exercise, in the order of the notes."""
    return list(EXERCISES)


def _find(name: object) -> Exercise:
    if not isinstance(name, str) or name not in EXERCISES:
        raise InvalidInput(f"no exercise named {name!r}; the exercises are {', '.join(EXERCISES)}")
    return EXERCISES[name]


def exercise(name: str) -> dict[str, Any]:
    """The statement of exercise ``name`` and the numbers it gives (a dict).

    Raises:
        InvalidInput: No exercise of that name (the message lists them).
    """
    ex = _find(name)
    return {"name": name, "statement": ex.statement, "given": dict(ex.given),
            "answer": ex.answer_format}  # fmt: skip


def _as_answer(answer: object, shape: tuple[int, ...]) -> tuple[np.ndarray | None, str]:
    """The answer as a float array of ``shape``, or None and what is wrong with it."""
    if answer is None:
        return None, "no answer yet (replace None with yours)"
    try:
        raw = np.asarray(getattr(answer, "as_matrix", lambda: answer)())
    except (TypeError, ValueError):  # ragged lists
        raw = np.asarray([None])
    if raw.dtype.kind == "c":
        return None, "the answer should be real numbers, got complex ones"
    if raw.dtype.kind not in "biuf":
        return None, f"the answer should be numbers, got {type(answer).__name__} {answer!r:.60}"
    a = raw.astype(float)
    if a.shape != shape:
        if a.size == int(np.prod(shape)):
            a = a.reshape(shape)
        else:
            want = "a number" if shape == () else f"shape {shape}"
            return None, f"the answer should have {want}, got shape {a.shape}"
    if not np.all(np.isfinite(a)):
        return None, "the answer has NaN or infinite entries"
    return a, ""


def check(name: str, answer: object) -> Feedback:
    """Check ``answer`` to exercise ``name`` (see :func:`exercise` for what it asks).

    Never raises for a wrong answer: the :class:`Feedback` explains it.

    Raises:
        InvalidInput: No exercise of that name (the message lists them).
    """
    ex = _find(name)
    expected = [np.asarray(e, dtype=float) for e in ex.expected()]
    a, problem = _as_answer(answer, expected[0].shape)
    if a is None:
        return Feedback(name, False, f"{problem}. Expected {ex.answer_format}.")
    if any(np.allclose(a, e, rtol=1e-6, atol=ex.atol) for e in expected):
        return Feedback(name, True, ex.praise)
    for mistake, value in ex.mistakes():
        if np.allclose(a, np.asarray(value, dtype=float), rtol=1e-6, atol=ex.atol):
            return Feedback(name, False, f"this looks like {mistake}. {ex.hint}")
    err = float(np.max(np.abs(a - expected[0])))
    return Feedback(
        name, False, f"off by up to {err:.3g} from the right answer ({ex.answer_format}). {ex.hint}"
    )
