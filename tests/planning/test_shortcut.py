"""Shortcutting on a plane with a disk obstacle, checked by the closed-form segment-disk test."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from armkit.planning.shortcut import greedy, random_shortcuts

CENTRE, RADIUS = np.array([0.0, 0.0]), 1.0


def segment_clear(a, b):
    """The segment a-b stays outside the disk: its nearest point to the centre is outside."""
    d = b - a
    t = np.clip(np.dot(CENTRE - a, d) / max(np.dot(d, d), 1e-300), 0.0, 1.0)
    return np.linalg.norm(a + t * d - CENTRE) > RADIUS


def around(n):
    """A free polyline from (-3, 0) to (3, 0) over the top of the disk, n points on an arc."""
    t = np.linspace(np.pi, 0.0, n)
    return np.c_[2.0 * np.cos(t) * 1.5, 2.0 * np.sin(t)]


def length(P):
    return float(np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1)))


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 40), st.integers(0, 2**31 - 1))
def test_shortcuts_keep_the_ends_stay_free_and_never_lengthen(n, seed):
    P = around(n)
    assert all(segment_clear(a, b) for a, b in zip(P[:-1], P[1:], strict=True))
    asked = []

    def free(a, b):
        asked.append((a.copy(), b.copy()))
        return segment_clear(a, b)

    G = greedy(P, free)
    R = random_shortcuts(G, free, np.random.default_rng(seed), attempts=20)
    for S in (G, R):
        np.testing.assert_array_equal(S[0], P[0])
        np.testing.assert_array_equal(S[-1], P[-1])
        assert all(segment_clear(a, b) for a, b in zip(S[:-1], S[1:], strict=True))
    assert length(R) <= length(G) + 1e-12 <= length(P) + 2e-12
    again = random_shortcuts(G, segment_clear, np.random.default_rng(seed), attempts=20)
    np.testing.assert_array_equal(again, R)


def test_greedy_goes_straight_when_nothing_is_in_the_way():
    P = np.c_[np.linspace(0, 1, 9), np.linspace(5, 6, 9) ** 2]
    np.testing.assert_array_equal(greedy(P, lambda a, b: True), P[[0, -1]])
