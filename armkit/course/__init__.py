"""Exercises for the course notebooks, with checkers a student can call.

>>> from armkit import course
>>> course.exercise("dh_2link_fk")          # the statement and the numbers given
>>> course.check("dh_2link_fk", [x, y])     # a Feedback: right, or what looks wrong

A wrong answer (wrong values, a wrong shape, a string) is never an exception: the
:class:`Feedback` says what was expected and, where the mistake is a common one (degrees for
radians, a transposed matrix, the operands of a product swapped), which one it looks like.
"""

from .checker import Feedback, check, exercise, exercises

__all__ = ["Feedback", "check", "exercise", "exercises"]
