import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
import ruckig
from scipy.spatial.transform import Rotation, Slerp

from armkit import SE3, InvalidInput, Robot, TrajectoryError
from armkit import trajectory as tj

PANDA = Robot.load("panda_mdh")
LIM = dict(max_velocity=[1.0, 0.8, 1.2, 1.0, 2.0, 2.0, 2.5], max_acceleration=3.0, max_jerk=20.0)


def ruckig_reference(p0, p1, vmax, amax, jmax, v0=None, v1=None, a0=None, a1=None):
    n = len(p0)
    z = [0.0] * n
    inp = ruckig.InputParameter(n)
    inp.current_position, inp.target_position = list(p0), list(p1)
    inp.current_velocity = z if v0 is None else list(v0)
    inp.target_velocity = z if v1 is None else list(v1)
    inp.current_acceleration = z if a0 is None else list(a0)
    inp.target_acceleration = z if a1 is None else list(a1)
    inp.max_velocity = list(np.broadcast_to(vmax, (n,)))
    inp.max_acceleration = list(np.broadcast_to(amax, (n,)))
    inp.max_jerk = list(np.broadcast_to(jmax, (n,)))
    out = ruckig.Trajectory(n)
    ruckig.Ruckig(n).calculate(inp, out)
    return out


def within(tr, vmax, amax, jmax, rtol=1e-9):
    vmax, amax, jmax = (np.broadcast_to(np.asarray(x, float), (tr.n,)) for x in (vmax, amax, jmax))
    assert np.all(np.abs(tr.qd) <= vmax * (1 + rtol) + 1e-12)
    assert np.all(np.abs(tr.qdd) <= amax * (1 + rtol) + 1e-12)
    assert np.all(np.abs(tr.jerk) <= jmax * (1 + rtol) + 1e-12)


# ----------------------------------------------------------------------------- joint
def test_the_sample_grid_through_waypoints_matches_ruckig_segment_by_segment():
    """The grid (sorted times, a slice per piece) against Ruckig's at_time of each segment,
    and against the same times sampled in a shuffled order (a mask per piece)."""
    rng = np.random.default_rng(5)
    for _ in range(5):
        points = [PANDA.random_q(rng) for _ in range(4)]
        tr = tj.joint(points[0], points[-1], waypoints=points[1:-1], dt=0.01, **LIM)
        vias, starts = tr.info["via_velocities"], np.cumsum([0.0, *tr.info["segments"]])
        for k in range(3):
            ref = ruckig_reference(points[k], points[k + 1], LIM["max_velocity"], 3.0, 20.0,
                                   v0=vias[k] if k else None, v1=vias[k + 1] if k < 2 else None)  # fmt: skip
            inside = (tr.t > starts[k] + 1e-9) & (tr.t < starts[k + 1] - 1e-9)
            assert inside.sum() > 10
            for i in np.flatnonzero(inside):
                p, v, a = ref.at_time(tr.t[i] - starts[k])
                np.testing.assert_allclose(tr.q[i], p, atol=1e-10)
                np.testing.assert_allclose(tr.qd[i], v, atol=1e-10)
                np.testing.assert_allclose(tr.qdd[i], a, atol=1e-10)
        order = rng.permutation(len(tr.t))
        shuffled = tr.sample_many(tr.t[order])
        for grid, again in zip((tr.q, tr.qd, tr.qdd, tr.jerk), shuffled, strict=True):
            np.testing.assert_allclose(again, grid[order], atol=1e-12)


def test_state_to_state_matches_ruckig():
    rng = np.random.default_rng(0)
    for _ in range(20):
        p0, p1 = PANDA.random_q(rng), PANDA.random_q(rng)
        v1 = rng.uniform(-0.3, 0.3, 7)
        a0 = rng.uniform(-0.5, 0.5, 7)
        tr = tj.joint(p0, p1, v_goal=v1, a_start=a0, dt=0.002, **LIM)
        ref = ruckig_reference(p0, p1, LIM["max_velocity"], 3.0, 20.0, v1=v1, a0=a0)
        assert tr.duration == pytest.approx(ref.duration, rel=1e-12)
        # the vectorised evaluator against Ruckig's own at_time
        ts = rng.uniform(0, tr.duration, 50)
        q, qd, qdd, _ = tr.sample_many(ts)
        for k, t in enumerate(ts):
            p, v, a = ref.at_time(t)
            np.testing.assert_allclose(q[k], p, atol=1e-10)
            np.testing.assert_allclose(qd[k], v, atol=1e-10)
            np.testing.assert_allclose(qdd[k], a, atol=1e-10)
        # ends
        np.testing.assert_allclose(tr.q[0], p0, atol=1e-12)
        np.testing.assert_allclose(tr.qdd[0], a0, atol=1e-10)
        np.testing.assert_allclose(tr.q[-1], p1, atol=1e-9)
        np.testing.assert_allclose(tr.qd[-1], v1, atol=1e-9)
        within(tr, LIM["max_velocity"], 3.0, 20.0)
        # jerk is the derivative of acceleration (finite differences on a fine grid)
        fine = tr.resample(1e-4)
        same = fine.jerk[:-1] == fine.jerk[1:]  # skip the intervals where a phase switches
        fd = np.diff(fine.qdd, axis=0) / np.diff(fine.t)[:, None]
        np.testing.assert_allclose(fd[same], fine.jerk[:-1][same], atol=1e-6)


def test_dense_sampling_respects_limits():
    rng = np.random.default_rng(1)
    p0, p1 = PANDA.random_q(rng), PANDA.random_q(rng)
    tr = tj.joint(p0, p1, dt=1e-4, **LIM)
    within(tr, LIM["max_velocity"], 3.0, 20.0)
    assert tr.check_limits() == []


def test_time_base_is_true_seconds():
    tr = tj.joint(np.zeros(2), np.ones(2), max_velocity=1, max_acceleration=2, max_jerk=10, dt=0.01)
    assert tr.t[0] == 0.0 and tr.t[-1] == tr.duration
    k = np.arange(len(tr.t) - 1)
    np.testing.assert_array_equal(tr.t[:-1], k * 0.01)
    assert tr.q.shape == (len(tr.t), 2)


def test_sample_outside_range_raises():
    tr = tj.joint(np.zeros(2), np.ones(2), max_velocity=1, max_acceleration=2, max_jerk=10)
    q, qd, qdd = tr(tr.duration / 2)
    assert q.shape == qd.shape == qdd.shape == (2,)
    with pytest.raises(TrajectoryError, match="outside"):
        tr.sample(tr.duration + 0.01)
    with pytest.raises(TrajectoryError, match="outside"):
        tr.sample(-0.1)


def test_waypoints_are_passed_without_stopping():
    p0 = np.zeros(3)
    W = np.array([[0.5, 0.4, -0.2], [1.0, 0.9, -0.5]])
    p1 = np.array([1.5, 1.2, -0.6])
    tr = tj.joint(p0, p1, waypoints=W, max_velocity=1.0, max_acceleration=2.0, max_jerk=10.0)
    times = np.cumsum(tr.info["segments"])[:-1]
    for t, w in zip(times, W, strict=True):
        q, qd, _ = tr.sample(t)
        np.testing.assert_allclose(q, w, atol=1e-9)
        assert np.all(np.abs(qd) > 0.05)  # every joint keeps moving through the waypoint
    within(tr, 1.0, 2.0, 10.0)
    # stop_at_waypoints: zero velocity there, and it takes longer
    st = tj.joint(
        p0,
        p1,
        waypoints=W,
        stop_at_waypoints=True,
        max_velocity=1.0,
        max_acceleration=2.0,
        max_jerk=10.0,
    )
    for t in np.cumsum(st.info["segments"])[:-1]:
        np.testing.assert_allclose(st.sample(t)[1], 0, atol=1e-9)
    assert st.duration > tr.duration
    # continuity at the junctions
    fine = tr.resample(1e-4)
    assert np.max(np.abs(np.diff(fine.qd, axis=0))) < 2.0 * 1e-4 * 1.01


def test_joint_turning_back_stops_at_the_waypoint():
    tr = tj.joint([0.0], [0.0], waypoints=[[1.0]], max_velocity=1, max_acceleration=2, max_jerk=10)
    t = tr.info["segments"][0]
    np.testing.assert_allclose(tr.sample(t)[0], [1.0], atol=1e-9)
    np.testing.assert_allclose(tr.sample(t)[1], [0.0], atol=1e-9)


def test_robot_defaults_and_position_limits():
    tr = tj.joint(
        PANDA.neutral(), PANDA.neutral() + 0.2, robot=PANDA, max_acceleration=3, max_jerk=20
    )
    np.testing.assert_allclose(tr.limits["qd"], PANDA.velocity_limit)
    assert tr.joint_names == PANDA.joint_names
    _, hi = PANDA.qlim
    start = hi - 0.01
    start[3] = -0.5
    with pytest.raises(TrajectoryError, match="leaves the joint position limits") as e:
        tj.joint(
            start, start - 0.3, v_start=np.full(7, 1.0), robot=PANDA, max_acceleration=1, max_jerk=5
        )
    assert e.value.details
    with pytest.raises(TrajectoryError, match="outside the joint limits"):
        tj.joint(hi + 0.1, PANDA.neutral(), robot=PANDA, max_acceleration=1, max_jerk=5)


def test_infeasible_requests_raise():
    with pytest.raises(InvalidInput, match="max_velocity must be > 0"):
        tj.joint([0.0], [1.0], max_velocity=-1, max_acceleration=1, max_jerk=1)
    with pytest.raises(InvalidInput, match="required"):
        tj.joint([0.0], [1.0], max_acceleration=1, max_jerk=1)
    with pytest.raises(InvalidInput, match="finite"):
        tj.joint([np.nan], [1.0], max_velocity=1, max_acceleration=1, max_jerk=1)
    with pytest.raises(TrajectoryError, match="Ruckig"):
        tj.joint([0.0], [1.0], v_goal=[3.0], max_velocity=1, max_acceleration=1, max_jerk=1)
    with pytest.raises(InvalidInput, match="dt"):
        tj.joint([0.0], [1.0], max_velocity=1, max_acceleration=1, max_jerk=1, dt=0)


# ----------------------------------------------------------------------------- concatenation
def test_concatenate_is_continuous_and_checked():
    a = tj.joint(
        [0.0, 0.0], [1.0, 0.5], v_goal=[0.3, 0.1], max_velocity=1, max_acceleration=2, max_jerk=10
    )
    b = tj.joint(
        [1.0, 0.5], [0.0, 0.0], v_start=[0.3, 0.1], max_velocity=1, max_acceleration=2, max_jerk=10
    )
    c = a + b
    assert c.duration == pytest.approx(a.duration + b.duration)
    np.testing.assert_allclose(c.sample(a.duration + 0.3)[0], b.sample(0.3)[0], atol=1e-12)
    np.testing.assert_allclose(c.q[-1], [0, 0], atol=1e-9)
    with pytest.raises(TrajectoryError, match="does not start where"):
        a + tj.joint([0.0, 0.0], [1.0, 1.0], max_velocity=1, max_acceleration=2, max_jerk=10)


# ----------------------------------------------------------------------------- classic
def test_quintic_rest_to_rest_closed_form():
    q0, q1, T = np.array([0.0, 1.0]), np.array([2.0, -1.0]), 2.0
    tr = tj.quintic(q0, q1, T, dt=0.01)
    tau = tr.t / T
    ref = q0 + (q1 - q0) * (10 * tau**3 - 15 * tau**4 + 6 * tau**5)[:, None]
    np.testing.assert_allclose(tr.q, ref, atol=1e-12)
    np.testing.assert_allclose(tr.qd[[0, -1]], 0, atol=1e-12)
    np.testing.assert_allclose(tr.qdd[[0, -1]], 0, atol=1e-10)
    b = tj.quintic(q0, q1, T, v_start=[1, 0], a_goal=[0, 2])
    np.testing.assert_allclose(b.qd[0], [1, 0], atol=1e-12)
    np.testing.assert_allclose(b.qdd[-1], [0, 2], atol=1e-9)
    with pytest.raises(InvalidInput):
        tj.quintic(q0, q1, 0.0)


def test_trapezoidal_lspb_by_hand():
    tr = tj.trapezoidal(
        [0.0], [1.0], 2.0, dt=0.001
    )  # V = 1.5 * 1 / 2 = 0.75, tb = (0.75*2 - 1)/0.75
    V, tb = 0.75, (0.75 * 2 - 1) / 0.75
    a = V / tb
    for t in (0.1, 0.5, 1.0, 1.5, 1.9):
        q, qd, _ = tr.sample(t)
        if t <= tb:
            ref, vref = 0.5 * a * t**2, a * t
        elif t <= 2 - tb:
            ref, vref = 0.5 * a * tb**2 + V * (t - tb), V
        else:
            ref, vref = 1 - 0.5 * a * (2 - t) ** 2, a * (2 - t)
        assert q[0] == pytest.approx(ref, abs=1e-12) and qd[0] == pytest.approx(vref, abs=1e-12)
    assert np.max(tr.qd) == pytest.approx(V)
    with pytest.raises(InvalidInput, match="outside"):
        tj.trapezoidal([0.0], [1.0], 2.0, velocity=0.3)


def test_plot_draws_limits():
    tr = tj.joint(
        PANDA.neutral(), PANDA.neutral() + 0.2, robot=PANDA, max_acceleration=3, max_jerk=20
    )
    fig = tr.plot()
    assert len(fig.axes) == 3
    assert len(fig.axes[1].lines) > 7  # 7 velocity curves plus their dashed limits


# ----------------------------------------------------------------------------- Cartesian
CART = dict(
    max_linear_velocity=0.3,
    max_linear_acceleration=1.0,
    max_linear_jerk=10.0,
    max_angular_velocity=1.0,
    max_angular_acceleration=3.0,
    max_angular_jerk=30.0,
)


def test_cartesian_line_and_slerp():
    q0 = np.array([0.1, -0.3, 0.2, -2.0, 0.1, 1.8, 0.6])
    T0 = PANDA.fk(q0)
    Tg = SE3.Trans(0.12, -0.08, 0.1) @ T0 @ SE3.Rx(0.4)
    ct = tj.cartesian(PANDA, q0, Tg, **CART, dt=0.002)
    P = ct.positions
    p0, p1 = T0.translation, Tg.translation
    d = (p1 - p0) / np.linalg.norm(p1 - p0)
    off = (P - p0) - ((P - p0) @ d)[:, None] * d
    assert np.max(np.linalg.norm(off, axis=1)) < 1e-6  # on the straight line
    # on the slerp: compare with scipy's Slerp at the same path fraction
    s = ((P - p0) @ d) / np.linalg.norm(p1 - p0)
    slerp = Slerp([0, 1], Rotation.from_matrix([T0.rotation.as_matrix(), Tg.rotation.as_matrix()]))
    R_ref = slerp(np.clip(s, 0, 1)).as_matrix()
    R_cmd = np.array([T.rotation.as_matrix() for T in ct.poses])
    ang = Rotation.from_matrix(np.einsum("kji,kjl->kil", R_ref, R_cmd)).magnitude()
    assert np.max(ang) < 1e-6
    # ends, IK at every sample (our own FK of the joint samples), joint limits
    assert ct.poses[0].isclose(T0, atol=1e-12) and ct.poses[-1].isclose(Tg, atol=1e-12)
    for k in range(0, len(ct.t), 7):
        Tq = PANDA.fk(ct.joint.q[k])
        assert np.linalg.norm(Tq.translation - P[k]) < 1e-6
        assert (ct.poses[k].rotation.inverse() @ Tq.rotation).angle() < 1e-6
    assert all(PANDA.within_limits(q) for q in ct.joint.q)
    # linear and angular speed limits along the path
    v = np.linalg.norm(np.diff(P, axis=0), axis=1) / np.diff(ct.t)
    assert np.max(v) <= 0.3 * (1 + 1e-6)
    assert not ct.retimed and ct.slowdown == 1.0


def test_cartesian_waypoints_stop_at_corners():
    q0 = np.array([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.7])
    T0 = PANDA.fk(q0)
    W = [SE3.Trans(0.1, 0, 0) @ T0]
    Tg = SE3.Trans(0.1, 0.1, 0) @ T0
    ct = tj.cartesian(PANDA, q0, Tg, waypoints=W, **CART)
    assert len(ct.segments) == 2
    k = np.argmin(np.abs(ct.t - ct.segments[0]))
    np.testing.assert_allclose(ct.positions[k], W[0].translation, atol=1e-9)


def test_cartesian_retimes_for_joint_speed_limits():
    slow = Robot.from_dh(
        PANDA.dh.__class__(
            [
                type(lk)(a=lk.a, d=lk.d, alpha=lk.alpha, qlim=lk.qlim, qd_max=0.2)
                for lk in PANDA.dh.links
            ],
            name="slow_panda",
            mdh=True,
            tool=PANDA.dh.tool,
        )
    )
    q0 = np.array([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.7])
    Tg = SE3.Trans(0.15, 0.0, 0.0) @ slow.fk(q0)
    ct = tj.cartesian(slow, q0, Tg, **CART)
    assert ct.retimed and ct.slowdown > 1
    assert np.max(np.abs(np.gradient(ct.joint.q, ct.t, axis=0))) <= 0.2 * 1.0001


def test_cartesian_infeasible_raises():
    q0 = PANDA.neutral()
    with pytest.raises(TrajectoryError, match="IK fails"):
        tj.cartesian(PANDA, q0, SE3.Trans(2.0, 0, 0) @ PANDA.fk(q0), **CART)
    with pytest.raises(InvalidInput, match="max_linear_velocity"):
        tj.cartesian(PANDA, q0, PANDA.fk(q0), **{**CART, "max_linear_velocity": 0})
    with pytest.raises(InvalidInput, match="nothing to move"):
        tj.cartesian(PANDA, q0, PANDA.fk(q0), **CART)


def test_quintic_pieces_make_the_concatenated_quintics_sampled_once():
    """quintic_piece: the rest-to-rest quintic as a piece; pieces in one Trajectory = the
    concatenation of the quintics, at rest at every junction."""
    from armkit.trajectory.core import Trajectory
    from armkit.trajectory.joint_space import quintic_piece

    rng = np.random.default_rng(12)
    path, T = rng.uniform(-2.0, 2.0, (4, 3)), [0.7, 1.3, 0.4]
    starts = np.concatenate([[0.0], np.cumsum(T)[:-1]])
    pieces = [
        quintic_piece(a, b, d, s) for a, b, d, s in zip(path[:-1], path[1:], T, starts, strict=True)
    ]
    whole = Trajectory(pieces, 0.01)
    ref = tj.concatenate(
        [tj.quintic(a, b, d, dt=0.01) for a, b, d in zip(path[:-1], path[1:], T, strict=True)]
    )
    np.testing.assert_allclose(whole.t, ref.t)
    for x, y in ((whole.q, ref.q), (whole.qd, ref.qd), (whole.qdd, ref.qdd)):
        np.testing.assert_allclose(x, y, atol=1e-12)
    for s, q in zip([*starts, sum(T)], path, strict=True):
        q_at, v_at, a_at = whole.sample(s)
        np.testing.assert_allclose(q_at, q, atol=1e-12)
        np.testing.assert_allclose(v_at, 0.0, atol=1e-12)
        np.testing.assert_allclose(a_at, 0.0, atol=1e-9)
