"""Closed-form IK on joint ranges that reach past ±π, are wider than a turn, shifted or narrow.

The generating configuration must be among the returned solutions, compared angle by angle
(not modulo 2π), and every returned solution must be inside the limits and reach the target by
an independent DH product.
"""

import numpy as np
import pytest

from armkit import DHLink, DHRobot, Robot
from armkit.models.library import BUNDLED
from tests.helpers import dh_fk_ref_batch

deg = np.pi / 180


def with_limits(dh: DHRobot, qlims, name: str) -> DHRobot:
    links = [
        DHLink(
            theta=lk.theta,
            d=lk.d,
            a=lk.a,
            alpha=lk.alpha,
            offset=lk.offset,
            joint=lk.joint,
            flip=lk.flip,
            qlim=lim,
        )
        for lk, lim in zip(dh.links, qlims, strict=True)
    ]
    return DHRobot(links, name=name, mdh=dh.mdh, base=dh.base, tool=dh.tool)


# Corke's textbook Puma560 limits: q2 in [-45°, 225°], q3 in [-225°, 45°].
PUMA_TEXTBOOK = [(-160, 160), (-45, 225), (-225, 45), (-110, 170), (-100, 100), (-266, 266)]
CASES = {
    "puma_textbook": ("puma560", [(a * deg, b * deg) for a, b in PUMA_TEXTBOOK]),
    "puma_wide": ("puma560", [(-400 * deg, 400 * deg)] * 6),
    "puma_shifted": (
        "puma560",
        [
            (100 * deg, 300 * deg),
            (-45 * deg, 225 * deg),
            (-300 * deg, -100 * deg),
            (0.0, 340 * deg),
            (-100 * deg, 100 * deg),
            (-500 * deg, -200 * deg),
        ],
    ),
    "puma_narrow": ("puma560", [(-30 * deg, 30 * deg)] * 6),
    "ur5_wide": ("ur5_dh", [(-2 * np.pi, 2 * np.pi)] * 6),
    "ur5_shifted": (
        "ur5_dh",
        [(0.5, 5.5), (-4.0, 1.0), (1.0, 6.0), (-6.0, -1.0), (2.0, 7.0), (-7.0, 0.0)],
    ),
    "ur5_narrow": ("ur5_dh", [(-0.6, 0.6)] * 6),
    "planar2_shifted": ("planar2", [(2.0, 6.0), (-5.5, -0.5)]),
    "planar2_wide": ("planar2", [(-9.0, 9.0), (-7.0, 7.0)]),
    "planar3_shifted": ("planar3", [(1.0, 5.0), (-6.0, -2.0), (3.5, 7.0)]),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_generating_q_is_among_the_closed_form_solutions(case):
    base_name, qlims = CASES[case]
    dh = with_limits(BUNDLED[base_name](), qlims, case)
    robot = Robot.from_dh(dh)
    rng = np.random.default_rng(7)
    lo, hi = robot.qlim
    for _ in range(60):
        q = rng.uniform(lo, hi)
        T = robot.fk(q)
        sols = robot.ik_analytic(T)
        Q = np.array([s.q for s in sols])
        assert len(Q), f"no solution for q = {q}"
        # exact angles, not modulo 2π
        assert np.min(np.max(np.abs(Q - q), axis=1)) < 1e-7, (q, Q)
        assert np.all(Q >= lo) and np.all(Q <= hi)
        T_ref = dh_fk_ref_batch(dh, Q)  # every solution, one stacked DH product
        if base_name == "planar2":  # two joints fix the position only
            np.testing.assert_allclose(
                T_ref[:, :3, 3], np.broadcast_to(T.translation, (len(Q), 3)), atol=1e-8
            )
        else:
            np.testing.assert_allclose(
                T_ref, np.broadcast_to(T.as_matrix(), T_ref.shape), atol=1e-8
            )


def test_every_copy_inside_a_range_wider_than_a_turn_is_listed():
    dh = with_limits(BUNDLED["planar2"](), [(-3 * np.pi, 3 * np.pi), (-1.0, 1.0)], "p2_wide")
    robot = Robot.from_dh(dh)
    q = np.array([0.3, 0.5])
    sols = [s.q for s in robot.ik_analytic(robot.fk(q)) if abs(s.q[1] - 0.5) < 1e-9]
    # joint 1 reaches 0.3 - 2π, 0.3, 0.3 + 2π inside ±3π: three copies of the one elbow
    np.testing.assert_allclose(
        sorted(s[0] for s in sols), [0.3 - 2 * np.pi, 0.3, 0.3 + 2 * np.pi], atol=1e-9
    )


def test_ik_returns_the_copy_past_pi_nearest_q0():
    dh = with_limits(
        BUNDLED["puma560"](), [(a * deg, b * deg) for a, b in PUMA_TEXTBOOK], "puma_tb"
    )
    robot = Robot.from_dh(dh)
    q = np.array([0.2, 3.5, -3.6, 0.3, 0.4, 0.5])  # q2 > π, q3 < -π: inside the limits
    res = robot.ik(robot.fk(q), q + 0.05)
    assert res.success
    np.testing.assert_allclose(res.q, q, atol=1e-7)
