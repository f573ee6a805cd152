"""IK against independent checks: FK of the answer, the joint limits, closed forms, definitions."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from armkit import SE3, SO3, FrameNotFound, InvalidInput, NotSupported, Robot
from armkit.ik import REASONS, IKResult
from armkit.models.library import BUNDLED
from tests.helpers import dh_fk_ref

ROBOTS = {name: Robot.load(name) for name in BUNDLED}


def fk_error(robot, q, T):
    """Position [m] and rotation [rad] error of q against T, from our own FK call."""
    M = T.inverse() @ robot.fk(q)
    return float(np.linalg.norm(M.translation)), M.rotation.angle()


def log6_norm(robot, q, T):
    return float(np.linalg.norm((T.inverse() @ robot.fk(q)).log()))


# ----------------------------------------------------------------------------- round trips
SIX_DOF_PLUS = ["puma560", "stanford", "ur5_dh", "kr5", "panda_mdh"]


@pytest.mark.parametrize("method", ["auto", "numerical"])
@pytest.mark.parametrize("name", SIX_DOF_PLUS)
def test_fk_ik_round_trip(name, method):
    robot = ROBOTS[name]
    rng = np.random.default_rng(10)
    for k in range(25):
        q_true = robot.random_q(rng)
        T = robot.fk(q_true)
        analytic = method == "auto"  # "numerical": the iteration alone, no closed-form seeds
        res = robot.ik(T, robot.random_q(rng), rng=k, timeout=0.2, method=method, analytic=analytic)
        assert res.success, res
        assert robot.within_limits(res.q)
        assert log6_norm(robot, res.q, T) <= 1e-6
        # also against the independent DH product
        T_ref = dh_fk_ref(robot.dh, res.q)[1]
        np.testing.assert_allclose(T_ref, T.as_matrix(), atol=2e-6)


def test_round_trip_planar_and_scara_with_masks():
    p3 = ROBOTS["planar3"]
    rng = np.random.default_rng(11)
    for _ in range(10):
        T = p3.fk(p3.random_q(rng))
        # a planar arm controls x, y and the heading: the rest of the pose follows by itself
        res = p3.ik(T, p3.random_q(rng), mask=[1, 1, 0, 0, 0, 1])
        assert res.success and fk_error(p3, res.q, T)[0] < 1e-6 and fk_error(p3, res.q, T)[1] < 1e-6
    cobra = ROBOTS["cobra600"]  # RRPR with a continuous last joint
    for _ in range(10):
        T = cobra.fk(cobra.random_q(rng))
        res = cobra.ik(T, cobra.random_q(rng), mask=[1, 1, 1, 0, 0, 1])
        assert res.success and cobra.within_limits(res.q)
        assert -np.pi <= res.q[3] < np.pi  # continuous joint wrapped
        assert fk_error(cobra, res.q, T)[0] < 1e-6


def test_result_record():
    robot = ROBOTS["puma560"]
    T = robot.fk(np.array([0.1, -0.5, 0.6, 0.2, 0.7, -0.3]))
    res = robot.ik(T, np.zeros(6), method="numerical")  # the iterative record
    assert isinstance(res, IKResult) and res.reason == "converged" and res.reason in REASONS
    pe, re = fk_error(robot, res.q, T)
    assert res.position_error == pytest.approx(pe, abs=1e-12)
    assert res.rotation_error == pytest.approx(re, abs=1e-9)
    assert res.iterations >= 1 and res.restarts >= 0 and res.duration > 0
    with pytest.raises(AttributeError):
        res.q = np.zeros(6)
    with pytest.raises(ValueError):
        res.q[0] = 1.0
    assert "converged" in repr(res)


# ----------------------------------------------------------------------------- limits
@settings(max_examples=60)
@given(seed=st.integers(0, 2**31 - 1), solver=st.sampled_from(["daqp", "osqp"]))
def test_limits_never_violated(seed, solver):
    robot = ROBOTS["panda_mdh"]
    rng = np.random.default_rng(seed)
    # targets inside and outside the workspace, seeds anywhere within the limits
    T = robot.fk(robot.random_q(rng))
    if rng.random() < 0.3:
        T = SE3.Trans(rng.uniform(-2, 2, 3)) @ T
    res = robot.ik(T, robot.random_q(rng), solver=solver, rng=seed, timeout=0.01, max_restarts=3)
    lo, hi = robot.qlim
    assert np.all(np.isfinite(res.q))
    assert np.all(res.q >= lo) and np.all(res.q <= hi)
    pe, re = fk_error(robot, res.q, T)
    assert res.success == (pe <= 1e-6 and re <= 1e-6)


def test_osqp_solves_too():
    robot = ROBOTS["puma560"]
    rng = np.random.default_rng(12)
    for k in range(5):
        T = robot.fk(robot.random_q(rng))
        res = robot.ik(T, robot.random_q(rng), solver="osqp", rng=k, timeout=0.5)
        assert res.success and robot.within_limits(res.q)


def test_solution_with_active_limit():
    """A target whose only solutions put a joint on its limit is reached without crossing it."""
    robot = ROBOTS["planar2"]
    lo, hi = robot.qlim
    q_true = np.array([hi[0], 0.5])  # joint 1 exactly at its upper limit
    T = robot.fk(q_true)
    res = robot.ik(T, np.array([1.0, 0.3]), mask="position")
    assert res.success and np.all(res.q <= hi) and np.all(res.q >= lo)


# ----------------------------------------------------------------------------- unreachable
def test_unreachable_target_reports_instead_of_raising():
    robot = ROBOTS["puma560"]
    T = SE3.Trans(5.0, 0.0, 0.0)
    res = robot.ik(T, np.zeros(6), timeout=0.05)
    assert not res.success
    assert res.reason in ("unreachable-looking", "timeout", "max_restarts")
    assert res.reason in REASONS
    assert np.all(np.isfinite(res.q)) and robot.within_limits(res.q)
    assert res.position_error > 3.5  # the best found is the arm stretched toward it
    res = robot.ik(T, np.zeros(6), timeout=None, max_restarts=3)
    assert res.reason == "unreachable-looking"


def test_timeout_is_respected():
    robot = ROBOTS["panda_mdh"]
    res = robot.ik(SE3.Trans(3.0, 0, 0), robot.neutral(), timeout=0.01, max_restarts=10**6)
    assert res.reason in ("timeout", "unreachable-looking")
    assert res.duration < 0.01 + 0.005


# ----------------------------------------------------------------------------- masks, posture
def test_position_only_and_orientation_only():
    robot = ROBOTS["panda_mdh"]
    rng = np.random.default_rng(13)
    T = robot.fk(robot.random_q(rng))
    target = SE3.from_rotation_translation(SO3.sample_uniform(rng), T.translation)
    res = robot.ik(target, robot.neutral(), mask="position")
    assert res.success and np.linalg.norm(robot.fk(res.q).translation - T.translation) < 1e-6
    res = robot.ik(T, robot.neutral(), mask="orientation")
    assert res.success and robot.fk(res.q).rotation.isclose(T.rotation, atol=1e-6)


def test_five_dof_target_leaves_the_spin_free():
    robot = ROBOTS["puma560"]
    q = np.array([0.3, -0.4, 0.5, 0.1, 0.8, 0.2])
    T = robot.fk(q) @ SE3.Rz(1.0)  # spun about the tool's z axis: a 6-DoF target that q misses
    res = robot.ik(T, q, mask="5dof")
    assert res.success
    Tq = robot.fk(res.q)
    np.testing.assert_allclose(Tq.translation, T.translation, atol=1e-6)
    z_q, z_t = Tq.rotation.as_matrix()[:, 2], T.rotation.as_matrix()[:, 2]
    assert np.arccos(np.clip(z_q @ z_t, -1, 1)) < 1e-6


def test_posture_changes_the_redundant_solution_not_the_pose():
    robot = ROBOTS["panda_mdh"]
    rng = np.random.default_rng(14)
    q_true = robot.random_q(rng)
    T = robot.fk(q_true)
    lo, hi = robot.qlim
    postures = [0.7 * lo + 0.3 * hi, 0.3 * lo + 0.7 * hi]
    sols = []
    for p in postures:
        res = robot.ik(T, q_true, posture=p)
        assert res.success and robot.within_limits(res.q)
        assert log6_norm(robot, res.q, T) <= 1e-6
        sols.append(res.q)
    assert np.max(np.abs(sols[0] - sols[1])) > 0.05
    # each posture pulls its solution toward itself
    assert np.linalg.norm(sols[0] - postures[0]) < np.linalg.norm(sols[1] - postures[0])


def test_joint_weights_shape_the_redundant_motion():
    robot = ROBOTS["panda_mdh"]
    q0 = robot.neutral() + 0.1
    T = robot.fk(q0) @ SE3.Trans(0.03, 0.02, 0.0)
    heavy = np.ones(7)
    heavy[0] = 1e4
    res = robot.ik(T, q0, joint_weights=heavy)
    light = robot.ik(T, q0)
    assert res.success and light.success
    assert abs(res.q[0] - q0[0]) < abs(light.q[0] - q0[0])


# ----------------------------------------------------------------------------- invalid input
def test_invalid_requests_raise():
    robot = ROBOTS["puma560"]
    T = robot.fk(np.zeros(6))
    with pytest.raises(InvalidInput, match="SE3"):
        robot.ik(np.eye(4), np.zeros(6))
    with pytest.raises(InvalidInput, match=r"shape \(6,\)"):
        robot.ik(T, np.zeros(5))
    with pytest.raises(InvalidInput, match="finite"):
        robot.ik(T, np.full(6, np.nan))
    with pytest.raises(InvalidInput, match="outside the joint limits"):
        robot.ik(T, np.array([0, 0, 0, 0, 3.0, 0]))
    res = robot.ik(T, np.array([0, 0, 0, 0, 3.0, 0]), allow_q0_outside_limits=True)
    assert res.success
    with pytest.raises(InvalidInput, match="mask"):
        robot.ik(T, mask="xyz")
    with pytest.raises(InvalidInput, match="no task rows"):
        robot.ik(T, mask=[0] * 6)
    with pytest.raises(InvalidInput, match="solver"):
        robot.ik(T, solver="cvxopt")
    with pytest.raises(InvalidInput, match="not installed"):
        robot.ik(T, solver="quadprog")
    with pytest.raises(InvalidInput, match="timeout"):
        robot.ik(T, timeout=-1)
    with pytest.raises(InvalidInput, match="tolerances"):
        robot.ik(T, position_tolerance=0)
    with pytest.raises(InvalidInput, match="rng"):
        robot.ik(T, rng="seed")
    with pytest.raises(InvalidInput, match="joint_weights"):
        robot.ik(T, joint_weights=[1, 1, 1, 1, 1, -1])
    with pytest.raises(FrameNotFound):
        robot.ik(T, frame="gripper")


def test_an_accepted_option_does_not_let_an_equal_invalid_one_through():
    robot = ROBOTS["puma560"]
    T = robot.fk(np.zeros(6))
    assert robot.ik(T, np.zeros(6), max_iterations=50).success  # validated, then remembered
    with pytest.raises(InvalidInput, match="max_iterations"):
        robot.ik(T, np.zeros(6), max_iterations=50.0)  # equal to 50, but not an integer
    assert robot.ik(T, np.zeros(6), max_restarts=0).success
    with pytest.raises(InvalidInput, match="max_restarts"):
        robot.ik(T, np.zeros(6), max_restarts=0.0)


def test_reproducible_with_the_same_seed():
    robot = ROBOTS["panda_mdh"]
    rng = np.random.default_rng(15)
    T = robot.fk(robot.random_q(rng))
    q0 = robot.random_q(rng)
    a = robot.ik(T, q0, rng=3, timeout=None)
    b = robot.ik(T, q0, rng=3, timeout=None)
    np.testing.assert_array_equal(a.q, b.q)


# ----------------------------------------------------------------------------- closed form
def test_planar2_closed_form_both_elbows():
    robot = ROBOTS["planar2"]
    rng = np.random.default_rng(16)
    for _ in range(50):
        q = robot.random_q(rng)
        T = robot.fk(q)
        sols = robot.ik_analytic(T, within_limits=False)
        assert {s.name for s in sols} == {"elbow_up", "elbow_down"}
        for s in sols:
            x, y = T.translation[:2]
            q1, q2 = s.q
            # the notes' FK
            assert np.cos(q1) + np.cos(q1 + q2) == pytest.approx(x, abs=1e-12)
            assert np.sin(q1) + np.sin(q1 + q2) == pytest.approx(y, abs=1e-12)
        assert any(np.allclose(s.q, q, atol=1e-9) for s in sols)
        up = next(s for s in sols if s.name == "elbow_up")
        assert up.q[1] < 0
    assert robot.ik_analytic(SE3.Trans(2.5, 0, 0)) == []


def test_planar3_closed_form_with_heading():
    robot = ROBOTS["planar3"]
    rng = np.random.default_rng(17)
    for _ in range(30):
        T = robot.fk(robot.random_q(rng))
        sols = robot.ik_analytic(T, within_limits=False)
        assert len(sols) == 2
        for s in sols:
            assert robot.fk(s.q).isclose(T, atol=1e-12)


def test_puma_eight_solutions():
    robot = ROBOTS["puma560"]
    rng = np.random.default_rng(18)
    for _ in range(50):
        q = robot.random_q(rng)
        if abs(np.sin(q[4])) < 0.05:
            continue  # wrist singular: infinitely many
        T = robot.fk(q)
        sols = robot.ik_analytic(T, within_limits=False)
        assert len(sols) == 8
        assert len({s.name for s in sols}) == 8
        for s in sols:
            np.testing.assert_allclose(dh_fk_ref(robot.dh, s.q)[1], T.as_matrix(), atol=1e-9)
        # the configuration we started from is one of them (joint angles modulo 2π)
        d = [np.abs(np.angle(np.exp(1j * (s.q - q)))).max() for s in sols]
        assert min(d) < 1e-8
        inside = robot.ik_analytic(T)
        assert all(robot.within_limits(s.q) for s in inside)
        # every 2π copy inside the limits is listed (q4, q6 span ±266°: up to two copies each)
        lo, hi = robot.qlim
        count = 0
        for s in sols:
            n = 1
            for j in range(6):
                n *= sum(lo[j] <= s.q[j] + 2 * np.pi * k <= hi[j] for k in range(-3, 4))
            count += n
        assert len(inside) == count >= 1


def test_no_closed_form_raises():
    with pytest.raises(NotSupported, match="no closed-form IK"):
        ROBOTS["kr5"].ik_analytic(SE3())
    with pytest.raises(InvalidInput):
        ROBOTS["puma560"].ik_analytic(np.eye(4))


# ----------------------------------------------------------------------------- paths, batches
def test_ik_path_stays_on_one_branch():
    robot = ROBOTS["puma560"]
    q_a = np.array([0.2, -0.6, 0.7, 0.3, 0.9, -0.2])
    q_b = np.array([0.8, -0.3, 0.4, -0.4, 1.2, 0.5])
    s = np.linspace(0, 1, 60)
    poses = [robot.fk(q_a + si * (q_b - q_a)) for si in s]
    res = robot.ik_path(poses, q_a)
    assert res.all_success and res.jumps == ()
    assert np.max(np.abs(np.diff(res.q, axis=0))) < 0.1
    np.testing.assert_allclose(res.q[-1], q_b, atol=1e-5)


def test_ik_path_reports_jumps():
    robot = ROBOTS["planar2"]
    # the same point twice, then the mirror elbow: force a branch change with a tiny threshold
    T = robot.fk(np.array([0.3, 1.0]))
    res = robot.ik_path([T, T], np.array([0.3, 1.0]), mask="position", jump_threshold=1e-3)
    assert res.jumps == ()
    # a pose far from the previous one: the warm-started solution moves joint 1 by 1.2 rad
    res = robot.ik_path(
        [T, robot.fk(np.array([1.5, 1.0]))],
        np.array([0.3, 1.0]),
        mask="position",
        jump_threshold=0.5,
    )
    assert res.all_success and res.jumps == (1,)


def test_ik_batch_matches_single_solves():
    robot = ROBOTS["ur5_dh"]
    rng = np.random.default_rng(19)
    Ts = [robot.fk(robot.random_q(rng)) for _ in range(12)]
    q0 = robot.neutral()
    batch = robot.ik_batch(Ts, q0, rng=5, timeout=None)
    for k, (T, r) in enumerate(zip(Ts, batch, strict=True)):
        single = robot.ik(T, q0, rng=5 + k, timeout=None)
        np.testing.assert_array_equal(single.q, r.q)
        assert r.success


@pytest.mark.slow
def test_ik_batch_with_workers_gives_the_same_answers(capsys):
    robot = ROBOTS["ur5_dh"]
    rng = np.random.default_rng(20)
    Ts = [robot.fk(robot.random_q(rng)) for _ in range(8)]
    a = robot.ik_batch(Ts, robot.neutral(), rng=1, timeout=None)
    b = robot.ik_batch(Ts, robot.neutral(), rng=1, timeout=None, workers=2, progress=True)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x.q, y.q)
    assert "8/8" in capsys.readouterr().err


# ----------------------------------------------------------------------------- resolved rate
def test_resolved_rate_arrives_with_separate_thresholds():
    robot = ROBOTS["puma560"]
    q0 = np.array([0.0, -0.5, 0.6, 0.0, 0.7, 0.0])
    goal = robot.fk(q0) @ SE3.Trans(0.05, -0.04, 0.03) @ SE3.Rx(0.3)
    ctl = robot.resolved_rate(goal, position_tolerance=1e-4, rotation_tolerance=1e-3, dt=0.01)
    out = ctl.run(q0, max_steps=3000)
    assert out.arrived
    assert out.position_error[-1] <= 1e-4 and out.rotation_error[-1] <= 1e-3
    assert np.all(out.manipulability > 0)
    T = robot.fk(out.q[-1])
    assert np.linalg.norm(T.translation - goal.translation) <= 1e-4
    # the error decays: the law closes a fixed fraction per second
    assert out.position_error[len(out.position_error) // 2] < out.position_error[0]


def test_resolved_rate_damps_near_singularities():
    robot = ROBOTS["puma560"]
    q_sing = np.array([0.0, -0.5, 0.6, 0.0, 1e-4, 0.0])  # wrist nearly singular (q5 ≈ 0)
    goal = robot.fk(q_sing) @ SE3.Trans(0.01, 0, 0)
    ctl = robot.resolved_rate(goal, manipulability_threshold=0.05, max_damping=0.01)
    st = ctl.step(q_sing)
    assert st.damping > 0 and np.all(np.isfinite(st.qd))
    assert st.manipulability < 0.05
    with pytest.raises(InvalidInput):
        robot.resolved_rate(goal, gain=0)


# ----------------------------------------------------------------------------- UR-type closed form
def _distinct_numerical_solutions(robot, T, rng, n_starts):
    """Every distinct solution the numerical solver finds from n_starts random starts."""
    from armkit.ik import solve_ik

    found = []
    for _ in range(n_starts):
        res = solve_ik(
            robot.model, T, robot.random_q(rng), max_restarts=0, timeout=None, analytic=False
        )
        if res.success:
            w = np.angle(np.exp(1j * res.q))
            if not any(np.abs(np.angle(np.exp(1j * (w - f)))).max() < 1e-4 for f in found):
                found.append(w)
    return found


def check_three_parallel_solutions(robot, rng, n_poses=40, n_complete=3):
    """FK of every closed-form solution is on the target (DH product or Pinocchio), the
    solutions are distinct, the generating configuration is among them, and every solution
    the numerical solver finds from many starts is one of them (completeness)."""
    from armkit.kinematics import fk

    complete_checked = 0
    for _ in range(n_poses):
        q = robot.random_q(rng)
        T = robot.fk(q)
        sols = robot.ik_analytic(T, within_limits=False)
        assert len(sols) in (2, 4, 6, 8)
        assert len({s.name for s in sols}) == len(sols)
        for s in sols:
            if robot.dh is not None:
                np.testing.assert_allclose(dh_fk_ref(robot.dh, s.q)[1], T.as_matrix(), atol=1e-9)
            err = (T.inverse() @ fk(robot.model, s.q)).log()
            assert np.abs(err).max() < 1e-9
        d = [np.abs(np.angle(np.exp(1j * (s.q - q)))).max() for s in sols]
        assert min(d) < 1e-7
        W = np.array([s.q for s in sols])
        for i in range(len(W)):
            for j in range(i):
                assert np.abs(np.angle(np.exp(1j * (W[i] - W[j])))).max() > 1e-6
        if complete_checked < n_complete and abs(np.sin(q[4])) > 0.1:
            complete_checked += 1
            for f in _distinct_numerical_solutions(robot, T, rng, 60):
                assert min(np.abs(np.angle(np.exp(1j * (W - f)))).max(axis=1)) < 1e-4


def test_ur_type_closed_form_from_dh_table():
    check_three_parallel_solutions(ROBOTS["ur5_dh"], np.random.default_rng(40))


def test_ur_type_closed_form_with_base_tool_and_generic_geometry():
    """A UR-type arm with unusual lengths, offsets, flipped joints, a base and a tool."""
    from armkit.models.dh import DHLink, DHRobot

    pi = np.pi
    links = [
        DHLink(d=0.2, a=0.0, alpha=pi / 2, offset=0.3),
        DHLink(d=0.05, a=-0.5, alpha=0.0, flip=True),
        DHLink(d=-0.03, a=-0.35, alpha=0.0, offset=-0.4),
        DHLink(d=0.12, a=0.0, alpha=pi / 2),
        DHLink(d=0.1, a=0.0, alpha=-pi / 2, flip=True),
        DHLink(d=0.08, a=0.0, alpha=0.0, offset=1.0),
    ]
    dh = DHRobot(
        links,
        name="ur_like",
        base=SE3.Trans(0.1, -0.2, 0.3) @ SE3.Rx(0.4),
        tool=SE3.Trans(0.0, 0.02, 0.15) @ SE3.Ry(0.3),
    )
    robot = Robot.from_dh(dh)
    check_three_parallel_solutions(robot, np.random.default_rng(41))


def test_arm_that_is_not_ur_type_has_no_three_parallel_solver():
    from armkit.ik.analytic import ThreeParallelSolver

    for name in ("kr5", "stanford", "panda_mdh", "puma560", "planar3"):
        km = ROBOTS[name].model
        assert ThreeParallelSolver.from_model(km, km.tool_frame_id) is None


def test_nearest_row_is_the_first_of_nearest_copies():
    from armkit.ik.copies import nearest_copies, nearest_row

    robot = ROBOTS["puma560"]
    km = robot.model
    rng = np.random.default_rng(43)
    for _ in range(200):
        ref = robot.random_q(rng)
        Q = rng.uniform(-2 * np.pi, 2 * np.pi, (int(rng.integers(1, 9)), 6))
        want = nearest_copies(km, Q, ref)
        got = nearest_row(km, [tuple(r) for r in Q], ref)
        if len(want) == 0:
            assert got is None
        else:
            np.testing.assert_allclose(got, want[0], atol=1e-12)


def test_nearest_copies_against_brute_force():
    from armkit.ik.numerical import nearest_copies

    robot = ROBOTS["puma560"]  # q4, q6 have a range over 2π: several copies inside
    km = robot.model
    rng = np.random.default_rng(42)
    for _ in range(100):
        ref = robot.random_q(rng)
        Q = rng.uniform(-np.pi, np.pi, (6, 6))
        got = nearest_copies(km, Q, ref)
        want = []
        for row in Q:
            best = []
            for j in range(6):
                cands = [row[j] + 2 * np.pi * k for k in range(-3, 4)]
                cands = [c for c in cands if km.lower[j] <= c <= km.upper[j]]
                best.append(min(cands, key=lambda c: abs(c - ref[j])) if cands else None)
            if None not in best:
                want.append(np.array(best))
        want.sort(key=lambda w: float(((w - ref) ** 2).sum()))
        assert len(got) == len(want)
        for g, w in zip(got, want, strict=True):
            np.testing.assert_allclose(g, w, atol=1e-12)
            assert robot.within_limits(g)


def test_ik_uses_the_closed_form_solution_nearest_q0():
    for name in ("puma560", "ur5_dh"):
        robot = ROBOTS[name]
        rng = np.random.default_rng(43)
        for _ in range(20):
            T = robot.fk(robot.random_q(rng))
            q0 = robot.random_q(rng)
            res = robot.ik(T, q0)
            assert res.success and res.iterations == 0 and res.reason == "converged"
            assert robot.within_limits(res.q) and log6_norm(robot, res.q, T) < 1e-9
            # brute force: every closed-form solution, every 2π copy inside the limits
            best = np.inf
            for s in robot.ik_analytic(T, within_limits=False):
                qs = []
                for j in range(robot.nq):
                    c = [s.q[j] + 2 * np.pi * k for k in range(-3, 4)]
                    c = [x for x in c if robot.qlim[0][j] <= x <= robot.qlim[1][j]]
                    qs.append(min(c, key=lambda x: abs(x - q0[j])) if c else np.nan)
                if not np.isnan(qs).any():
                    best = min(best, float(((np.array(qs) - q0) ** 2).sum()))
            assert float(((res.q - q0) ** 2).sum()) == pytest.approx(best, abs=1e-12)


def test_ik_numerical_method_iterates_from_q0():
    robot = ROBOTS["puma560"]
    q = np.array([0.1, -0.5, 0.6, 0.2, 0.7, -0.3])
    T = robot.fk(q)
    res = robot.ik(T, q + 0.05, method="numerical")
    assert res.success and res.iterations >= 1
    np.testing.assert_allclose(res.q, q, atol=1e-6)  # the nearby solution, by iterating
    with pytest.raises(InvalidInput, match="method"):
        robot.ik(T, q, method="closed")
    with pytest.raises(InvalidInput, match="outside the joint limits"):
        robot.ik(T, np.full(6, 3.0))  # q0 is checked on the closed-form path too


def test_ik_closed_form_path_only_for_plain_requests():
    robot = ROBOTS["puma560"]
    q = np.array([0.1, -0.5, 0.6, 0.2, 0.7, -0.3])
    T = robot.fk(q)
    for opts in ({"joint_weights": np.ones(6)}, {"max_step": 0.2}, {"posture": q}):
        res = robot.ik(T, q + 0.05, **opts)
        assert res.success and res.iterations >= 1
    res = robot.ik(T, q + 0.05, mask="position")
    assert res.success and res.iterations >= 1
    # an unreachable target falls through to the numerical solver and reports it
    res = robot.ik(SE3.Trans(3.0, 0, 0), q, timeout=0.05)
    assert not res.success and res.reason != "converged" and robot.within_limits(res.q)


def test_ik_batch_uses_the_closed_form_like_ik():
    robot = ROBOTS["ur5_dh"]
    rng = np.random.default_rng(44)
    Ts = [robot.fk(robot.random_q(rng)) for _ in range(6)]
    q0 = robot.neutral()
    batch = robot.ik_batch(Ts, q0, workers=2)
    for T, r in zip(Ts, batch, strict=True):
        single = robot.ik(T, q0)
        np.testing.assert_array_equal(single.q, r.q)
        assert r.success and r.iterations == 0


# ----------------------------------------------------------------------------- solver internals
@pytest.mark.parametrize("name", ["panda_mdh", "cobra600", "stanford"])
def test_common_case_loop_matches_the_general_one(name):
    """The common-case loop runs on a length-scaled copy of the model (prismatic coordinates
    scaled too); the general loop weighs the error rows explicitly. Identity joint weights send
    a request down the general loop without changing the problem, so both must agree."""
    robot = ROBOTS[name]
    rng = np.random.default_rng(45)
    for k in range(15):
        T = robot.fk(robot.random_q(rng))
        q0 = robot.random_q(rng)
        a = robot.ik(T, q0, rng=k, timeout=None, method="numerical")
        b = robot.ik(T, q0, rng=k, timeout=None, joint_weights=np.ones(robot.nq))
        assert a.success and b.success
        assert a.iterations == b.iterations and a.restarts == b.restarts
        np.testing.assert_allclose(a.q, b.q, atol=1e-8)


def test_a_start_near_the_target_keeps_its_branch():
    robot = ROBOTS["ur5_dh"]
    rng = np.random.default_rng(46)
    same = 0
    for k in range(50):
        q = robot.random_q(rng)
        q0 = np.clip(q + rng.normal(0.0, 0.1, 6), *robot.qlim)
        res = robot.ik(robot.fk(q), q0, rng=k, method="numerical")
        assert res.success
        same += np.abs(res.q - q).max() < 1e-4
    assert same >= 47  # 98 % measured; a restart from the bank would land on another branch


def test_the_function_uses_the_models_closed_form_like_robot_ik():
    from armkit.ik import solve_ik

    robot = ROBOTS["puma560"]
    q = np.array([0.1, -0.5, 0.6, 0.2, 0.7, -0.3])
    T = robot.fk(q)
    q0 = robot.neutral()
    a = solve_ik(robot.model, T, q0)
    b = robot.ik(T, q0)
    assert a.iterations == 0 and b.iterations == 0
    np.testing.assert_array_equal(a.q, b.q)
    c = solve_ik(robot.model, T, q0, analytic=False, rng=1)
    assert c.success and c.iterations >= 1
