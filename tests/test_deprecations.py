"""The spellings before 0.2 still work for one release, each with a DeprecationWarning."""

import numpy as np
import pytest

from armkit import SE3, InvalidInput, Robot, Scene
from armkit import kinematics as kin

PUMA = Robot.load("puma560")
Q = np.array([0.1, -0.4, 0.3, 0.2, 0.5, -0.3])


def scene():
    s = Scene()
    s.add_box("block", (0.2, 0.2, 0.2), SE3.Trans(0.6, 0.0, 0.5))
    return s


def test_frame_and_reference_by_position_warn_and_give_the_keyword_result():
    cases = [
        (lambda: PUMA.fk(Q, "link3"), lambda: PUMA.fk(Q, frame="link3")),
        (
            lambda: PUMA.jacobian(Q, "link4", "local"),
            lambda: PUMA.jacobian(Q, frame="link4", reference="local"),
        ),
        (
            lambda: kin.jacobian(PUMA.model, Q, None, "local"),
            lambda: kin.jacobian(PUMA.model, Q, reference="local"),
        ),
        (lambda: kin.fk(PUMA.model, Q, "link2"), lambda: kin.fk(PUMA.model, Q, frame="link2")),
        (
            lambda: PUMA.manipulability(Q, "yoshikawa", "all", "link6"),
            lambda: PUMA.manipulability(Q, frame="link6"),
        ),
    ]
    for old, new in cases:
        with pytest.warns(DeprecationWarning, match="by keyword"):
            got = old()
        want = new()
        np.testing.assert_array_equal(
            np.asarray(getattr(got, "_T", got)), getattr(want, "_T", want)
        )


def test_scene_by_position_warns_and_gives_the_keyword_result():
    s = scene()
    rng = np.random.default_rng(3)
    for q in [PUMA.random_q(rng) for _ in range(10)]:
        with pytest.warns(DeprecationWarning, match="scene=..."):
            old = PUMA.in_collision(q, s)
        assert old == PUMA.in_collision(q, scene=s)
        with pytest.warns(DeprecationWarning, match="scene=..."):
            old_pairs = PUMA.collisions(q, s)
        assert old_pairs == PUMA.collisions(q, scene=s)
    with pytest.warns(DeprecationWarning):
        m = PUMA.check_motion(Q, -Q, s, 0.02)
    n = PUMA.check_motion(Q, -Q, scene=s, resolution=0.02)
    assert (m.free, m.s, m.states, m.pairs) == (n.free, n.s, n.states, n.pairs)


def test_a_parameter_given_twice_or_too_many_positional_arguments_are_refused():
    with pytest.raises(InvalidInput, match="twice"):
        PUMA.fk(Q, "link3", frame="link2")
    with pytest.raises(InvalidInput, match="by keyword"):
        PUMA.fk(Q, "link3", "extra")


def test_distance_defaults_to_the_meshes_and_the_spheres_bound_it():
    s = scene()
    rng = np.random.default_rng(4)
    for q in [PUMA.random_q(rng) for _ in range(5)]:
        exact = PUMA.distance(q, scene=s)
        meshes = PUMA.distance(q, scene=s, model="meshes")  # coal's GJK: warm-started, to 1e-6
        assert exact.pair == meshes.pair
        assert exact.distance == pytest.approx(meshes.distance, abs=1e-6)
        assert PUMA.distance(q, scene=s, model="spheres").distance <= exact.distance + 1e-9
