"""Vehicle, odometry and sensor models against hand-derived values and finite differences."""

import math

import numpy as np
import pytest

from armkit import SE2, InvalidInput
from armkit.mobile import (
    Bicycle,
    CompassSensor,
    DifferentialDrive,
    FollowLine,
    Fv,
    Fx,
    LandmarkMap,
    MoveToPoint,
    MoveToPose,
    PurePursuit,
    RangeBearingSensor,
    Unicycle,
    f,
    simulate,
)

H = 1e-6


def num_jac(fun, x, h=H):
    x = np.asarray(x, float)
    cols = []
    for i in range(len(x)):
        d = np.zeros_like(x)
        d[i] = h
        a, b = np.asarray(fun(x + d)), np.asarray(fun(x - d))
        diff = a - b
        cols.append(diff / (2 * h))
    return np.array(cols).T


def test_bicycle_turning_radius_and_icr():
    b = Bicycle(L=2.0, steer_max=0.6)
    g = 0.3
    assert b.turning_radius(g) == pytest.approx(2.0 / math.tan(g))
    # θ̇ = v tan γ / L
    np.testing.assert_allclose(
        b.deriv([0, 0, 0.4], [1.5, g]),
        [1.5 * math.cos(0.4), 1.5 * math.sin(0.4), 1.5 * math.tan(g) / 2.0],
    )
    # moving on the circle about the ICR: distance to it stays R
    x = np.array([1.0, -2.0, 0.7])
    c = b.icr(x, g)
    for _ in range(50):
        x = b.step(x, [1.0, g], 0.1)
        assert math.hypot(*(x[:2] - c)) == pytest.approx(b.turning_radius(g), rel=1e-12)
    with pytest.raises(InvalidInput, match="limits"):
        b.step(x, [1.0, 0.9], 0.1)
    assert b.limit([1.0, 0.9]) == (pytest.approx(np.array([1.0, 0.6])), True)


def test_differential_drive():
    d = DifferentialDrive(W=0.5)
    np.testing.assert_allclose(d.deriv([0, 0, 0], [0.4, 0.6]), [0.5, 0, (0.6 - 0.4) / 0.5])
    np.testing.assert_allclose(d.from_unicycle(*d.to_unicycle(np.array([0.3, 0.7]))), [0.3, 0.7])


@pytest.mark.parametrize("u", [(1.0, 0.8), (1.0, 1e-12), (0.5, -2.0), (0.0, 1.0)])
def test_exact_step_matches_fine_euler(u):
    uni = Unicycle()
    x0 = np.array([0.3, -0.1, 2.9])
    exact = uni.step(x0, u, 0.7)
    x = x0.copy()
    for _ in range(7000):
        x = uni.step(x, u, 1e-4, method="euler")
    np.testing.assert_allclose(exact[:2], x[:2], atol=1e-4)  # Euler's error is O(dt)
    assert abs(((exact[2] - x[2]) + math.pi) % (2 * math.pi) - math.pi) < 1e-9
    # the same with SE2 in, SE2 out
    assert isinstance(uni.step(SE2(0.3, -0.1, 2.9), u, 0.7), SE2)


def test_odometry_model_and_jacobians():
    x, odo = np.array([1.0, 2.0, 0.5]), np.array([0.3, -0.1])
    np.testing.assert_allclose(
        f(x, odo), [1 + 0.3 * math.cos(0.5), 2 + 0.3 * math.sin(0.5), 0.4], atol=1e-15
    )
    np.testing.assert_allclose(Fx(x, odo), num_jac(lambda s: f(s, odo), x), atol=1e-9)
    np.testing.assert_allclose(Fv(x, odo), num_jac(lambda o: f(x, o), odo), atol=1e-9)
    # odometry readings are (v dt, ω dt) plus seeded noise with covariance V
    V = np.diag([0.02, 0.01]) ** 2
    veh = Unicycle(V=V, rng=3)
    readings = np.array([veh.step_with_odometry(x, [1.0, 0.5], 0.1)[1] for _ in range(20000)])
    np.testing.assert_allclose(readings.mean(axis=0), [0.1, 0.05], atol=5e-4)
    np.testing.assert_allclose(np.cov(readings.T), V, atol=0.05 * V.max())


def test_range_bearing_model():
    m = LandmarkMap([[3.0, 4.0], [-1.0, 0.5]])
    s = RangeBearingSensor(m, np.diag([0.1, 0.01]) ** 2)
    x = np.array([1.0, 1.0, 0.3])
    dx, dy = 2.0, 3.0
    np.testing.assert_allclose(
        s.h(x, 0), [math.hypot(dx, dy), math.atan2(dy, dx) - 0.3], atol=1e-15
    )
    np.testing.assert_allclose(s.h(x, 0), s.h(x, np.array([3.0, 4.0])), atol=0)  # id or coordinates
    np.testing.assert_allclose(s.Hx(x, 0), num_jac(lambda v: s.h(v, 0), x), atol=1e-9)
    np.testing.assert_allclose(s.Hp(x, 0), num_jac(lambda p: s.h(x, p), m[0]), atol=1e-9)
    np.testing.assert_allclose(s.Hw(x, 0), np.eye(2))
    z = s.h(x, 1)
    np.testing.assert_allclose(s.g(x, z), m[1], atol=1e-12)  # g(h(x, p)) = p
    np.testing.assert_allclose(s.Gx(x, z), num_jac(lambda v: s.g(v, z), x), atol=1e-9)
    np.testing.assert_allclose(s.Gz(x, z), num_jac(lambda w: s.g(x, w), z), atol=1e-9)
    with pytest.raises(InvalidInput, match="unknown landmark id 7"):
        s.h(x, 7)
    with pytest.raises(InvalidInput):
        s.Hx(x, np.array([np.nan, 0.0]))


def test_readings_respect_range_and_field_of_view():
    rng = np.random.default_rng(4)
    m = LandmarkMap.random(200, 10.0, rng=1)
    s = RangeBearingSensor(
        m, np.diag([0.05, 0.01]) ** 2, range=(0.5, 4.0), angle=math.pi / 3, rng=2
    )
    x = np.array([0.0, 0.0, 0.7])
    ids = s.visible(x)
    assert ids
    for i in range(len(m)):
        r, b = s.h(x, i)
        assert (i in ids) == (0.5 <= r <= 4.0 and abs(b) <= math.pi / 3)
    for i, z in s.reading(x):
        assert i in ids and -math.pi <= z[1] < math.pi
    one = RangeBearingSensor(m, s.W, range=4.0, max_readings=1, rng=rng)
    assert len(one.reading(x)) == 1


def test_compass():
    c = CompassSensor(W=0.01**2, rng=0)
    assert c.h([0, 0, 3.5])[0] == pytest.approx(3.5 - 2 * math.pi)
    np.testing.assert_allclose(c.Hx(), [[0, 0, 1]])


STARTS = [
    (0.0, 0.0, 0.0),
    (2.0, -3.0, 1.0),
    (-4.0, 1.0, -2.5),
    (6.0, 6.0, math.pi),
    (1.0, 1.0, -1.2),
]


@pytest.mark.parametrize("start", STARTS)
def test_move_to_pose_converges_from_many_starts(start):
    goal = (3.0, 2.0, 0.5)
    out = simulate(
        Unicycle(), MoveToPose(goal, tolerance=0.02, heading_tolerance=0.05), start, 120, 0.02
    )
    assert out.arrived, out.x[-1]
    np.testing.assert_allclose(out.x[-1, :2], goal[:2], atol=0.02)


def test_move_to_pose_with_a_car_from_afar():
    # a car cannot turn on the spot: from far enough away the steering limit is not binding
    goal = (8.0, 5.0, 0.5)
    out = simulate(
        Bicycle(L=1.0, steer_max=1.2),
        MoveToPose(goal, tolerance=0.05, heading_tolerance=0.1),
        (0.0, 0.0, 0.0),
        120,
        0.02,
    )
    assert out.arrived


def test_move_to_pose_behind_the_robot_reverses():
    ctl = MoveToPose((-3.0, 0.0, 0.0))
    out = simulate(Unicycle(), ctl, (0.0, 0.0, 0.0), 60, 0.02)
    assert out.arrived and ctl.direction == -1
    assert np.all(out.u[:50, 0] < 0)  # drives backwards rather than turning round


def test_unstable_gains_are_refused_with_the_reason():
    with pytest.raises(InvalidInput, match="K_beta"):
        MoveToPose((1, 1, 0), K_beta=0.5)
    with pytest.raises(InvalidInput, match="K_alpha - K_rho"):
        MoveToPose((1, 1, 0), K_rho=3.0, K_alpha=2.0)


def test_move_to_point_follow_line_and_pure_pursuit():
    out = simulate(Unicycle(), MoveToPoint((4.0, -2.0), tolerance=0.01), (0, 0, 2.0), 60, 0.02)
    assert out.arrived
    fl = FollowLine((1.0, -2.0, 4.0), v=0.5)
    out = simulate(Unicycle(), fl, (0.0, 0.0, 0.0), 40, 0.02)
    assert abs(fl.distance(out.x[-1])) < 0.01
    path = np.c_[np.linspace(0, 6, 30), np.sin(np.linspace(0, 6, 30))]
    out = simulate(
        DifferentialDrive(W=0.4, speed_max=1.0),
        PurePursuit(path, lookahead=0.4, v=0.5),
        (0, 0, 0.5),
        60,
        0.02,
    )
    assert out.arrived
    d = np.min(np.hypot(*(out.x[:, None, :2] - path[None]).transpose(2, 0, 1)), axis=1)
    assert np.max(d[20:]) < 0.2
