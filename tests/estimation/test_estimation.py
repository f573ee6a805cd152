"""Filters against hand-derived closed forms, the plain Kalman equations, and statistics."""

import math

import numpy as np
import pytest
from scipy.stats import chi2

from armkit import InvalidInput
from armkit.estimation import (
    EKFSLAM,
    DeadReckoning,
    KalmanFilter,
    MapBuilding,
    MapLocalization,
    ParticleFilter,
    dead_reckoning_1d,
    ekf_update,
    localization_1d,
    mapping_1d,
    nees,
    slam_1d,
    uncertainty,
)
from armkit.mobile import LandmarkMap, RangeBearingSensor, Unicycle, f

V = np.diag([0.02, math.radians(0.5)]) ** 2
W = np.diag([0.1, math.radians(1.0)]) ** 2


# ----------------------------------------------------------------------------- 1-D exercises
def test_dead_reckoning_1d_closed_form():
    run = dead_reckoning_1d(0.5, 0.01, [0.1] * 50, sigma_d=0.05)
    for k in range(51):
        assert run.P[k][0, 0] == pytest.approx(0.01 + k * 0.05**2, abs=1e-15)
        assert run.x[k][0] == pytest.approx(0.5 + 0.1 * k, abs=1e-12)


def test_localization_1d_step_by_step():
    rng = np.random.default_rng(0)
    xi, sd, sr = 10.0, 0.05, 0.2
    odo = rng.uniform(0.05, 0.15, 30)
    ranges = [None if k % 3 else float(10.0 - 0.1 * k + rng.normal(0, sr)) for k in range(30)]
    run = localization_1d(0.0, 0.1, odo, ranges, xi, sd, sr)
    x, P = 0.0, 0.1
    j = 0
    for k in range(30):
        x, P = x + odo[k], P + sd**2  # a) prediction
        if ranges[k] is not None:  # b) update, the notes' equations with H = -1
            nu = ranges[k] - (xi - x)
            S = P + sr**2
            K = -P / S
            x, P = x + K * nu, P - (-K) * P  # P - K H P
            assert run.nu[j] == pytest.approx(nu) and run.S[j] == pytest.approx(S)
            j += 1
        assert run.x[k + 1][0] == pytest.approx(x, abs=1e-12)
        assert run.P[k + 1][0, 0] == pytest.approx(P, abs=1e-12)


def test_mapping_1d_is_a_running_mean():
    # perfect localisation, one landmark seen k times: the estimate is the mean, variance σ²/k
    rng = np.random.default_rng(1)
    xv = rng.uniform(0, 5, 40)
    z = 12.0 - xv + rng.normal(0, 0.3, 40)
    run, index = mapping_1d(xv, [[(7, zk)] for zk in z], 0.3)
    assert index == {7: 0}
    for k in range(1, 41):
        assert run.x[k][0] == pytest.approx(np.mean(xv[:k] + z[:k]), abs=1e-12)
        assert run.P[k][0, 0] == pytest.approx(0.3**2 / k, abs=1e-15)


def test_slam_1d_augmentation_and_updates():
    rng = np.random.default_rng(2)
    sd, sr = 0.05, 0.1
    odo = [0.1] * 20
    readings = [
        [(0, 3.0 - 0.1 * (k + 1) + rng.normal(0, sr))]
        + ([(1, 5.0 - 0.1 * (k + 1))] if k >= 5 else [])
        for k in range(20)
    ]
    run, index = slam_1d(0.0, 0.0, odo, readings, sd, sr)
    assert index == {0: 1, 1: 2}
    # first step: predict then augment with Yz: P = [[Pvv, Pvv], [Pvv, Pvv + σr²]]
    Pvv = sd**2
    np.testing.assert_allclose(run.P[1], [[Pvv, Pvv], [Pvv, Pvv + sr**2]], atol=1e-15)
    # then the plain Kalman equations with H = (-1, 1) reproduce every step
    x, P = run.x[1].copy(), run.P[1].copy()
    for k in range(1, 20):
        x[0] += 0.1
        P[0, 0] += sd**2
        for i, z in readings[k]:
            if len(x) - 1 <= i:  # new landmark
                n = len(x)
                x = np.r_[x, x[0] + z]
                P2 = np.zeros((n + 1, n + 1))
                P2[:n, :n] = P
                P2[n, :n] = P[0, :n]
                P2[:n, n] = P[:n, 0]
                P2[n, n] = P[0, 0] + sr**2
                P = P2
                continue
            Hm = np.zeros(len(x))
            Hm[0], Hm[index[i]] = -1.0, 1.0
            S = Hm @ P @ Hm + sr**2
            K = P @ Hm / S
            x = x + K * (z - (x[index[i]] - x[0]))
            P = P - np.outer(K, Hm @ P)
        np.testing.assert_allclose(run.x[k + 1], x, atol=1e-10)
        np.testing.assert_allclose(run.P[k + 1], P, atol=1e-10)


# ----------------------------------------------------------------------------- linear KF
def test_kalman_filter_matches_the_plain_equations():
    dt = 0.1
    F = np.array([[1, dt], [0, 1]])
    G = np.array([[0.5 * dt**2], [dt]])
    Hm = np.array([[1.0, 0.0]])
    Vk, Wk = np.diag([1e-4, 1e-3]), np.array([[0.05]])
    kf = KalmanFilter(F, G, Hm, Vk, Wk, [0, 0], np.eye(2))
    x, P = np.zeros(2), np.eye(2)
    rng = np.random.default_rng(3)
    for _ in range(100):
        u = rng.normal(size=1)
        z = rng.normal(size=1)
        kf.predict(u)
        kf.update(z)
        x, P = F @ x + G @ u, F @ P @ F.T + Vk
        S = Hm @ P @ Hm.T + Wk
        K = P @ Hm.T @ np.linalg.inv(S)
        x, P = x + K @ (z - Hm @ x), (np.eye(2) - K @ Hm) @ P
        np.testing.assert_allclose(kf.x, x, atol=1e-10)
        np.testing.assert_allclose(kf.P, P, atol=1e-10)
    assert len(kf.history) == 200 and kf.history[-1].K is not None
    with pytest.raises(InvalidInput, match="symmetric"):
        KalmanFilter(F, G, Hm, np.array([[1, 2], [0, 1.0]]), Wk, [0, 0], np.eye(2))
    with pytest.raises(InvalidInput, match="finite"):
        kf.update([np.nan])


def test_uncertainty_is_sqrt_det():
    P = np.array([[0.04, 0.01], [0.01, 0.09]])
    assert uncertainty(P) == pytest.approx(math.sqrt(0.04 * 0.09 - 0.01**2))


# ----------------------------------------------------------------------------- helpers
def drive(T, rng, n_landmarks=20, size=10.0, max_readings=None):
    """The truth moves by the odometry model itself (the filters' model); the filter gets the
    odometry corrupted by N(0, V) and range-bearing readings corrupted by N(0, W)."""
    lm = LandmarkMap.random(n_landmarks, size, rng=rng)
    sensor = RangeBearingSensor(lm, W, range=8.0, rng=rng, max_readings=max_readings)
    x = np.array([0.0, 0.0, 0.0])
    steps = []
    for k in range(T):
        odo_true = np.array([0.1, 0.05 * math.sin(0.05 * k)])
        x = f(x, odo_true)
        odo = odo_true + rng.multivariate_normal(np.zeros(2), V)
        steps.append((x, odo, sensor.reading(x)))
    return lm, sensor, steps


def test_localization_consistency_monte_carlo():
    runs, T = 50, 80
    nees_all = np.zeros((runs, T))
    nis_sum, nis_n = 0.0, 0
    for r in range(runs):
        rng = np.random.default_rng(100 + r)
        lm, sensor, steps = drive(T, rng, max_readings=2)
        P0 = np.diag([1e-4, 1e-4, 1e-4])
        x0 = rng.multivariate_normal(np.zeros(3), P0)  # the initial estimate is N(x_true, P0)
        ekf = MapLocalization(V, RangeBearingSensor(lm, W), x0, P0)
        for k, (x, odo, readings) in enumerate(steps):
            n_hist = len(ekf.history)
            ekf.step(odo, readings)
            for st in ekf.history[n_hist + 1 :]:
                nis_sum += float(st.innovation @ np.linalg.solve(st.S, st.innovation))
                nis_n += 1
            nees_all[r, k] = nees(x, ekf.x, ekf.P)
    lo, hi = chi2.ppf([0.025, 0.975], runs * 3) / runs
    mean_nees = nees_all.mean(axis=0)
    assert np.mean((mean_nees > lo) & (mean_nees < hi)) >= 0.9
    assert lo < mean_nees.mean() < hi
    lo2, hi2 = chi2.ppf([0.025, 0.975], nis_n * 2) / nis_n
    assert lo2 < nis_sum / nis_n < hi2


def test_slam_consistency_and_sparse_update():
    runs, T = 50, 60
    nees_v = np.zeros((runs, T))
    nis_sum, nis_n = 0.0, 0
    for r in range(runs):
        rng = np.random.default_rng(200 + r)
        lm, sensor, steps = drive(T, rng, n_landmarks=12, max_readings=2)
        P0 = np.diag([1e-6, 1e-6, 1e-6])
        slam = EKFSLAM(V, RangeBearingSensor(lm, W), rng.multivariate_normal(np.zeros(3), P0), P0)
        for k, (x, odo, readings) in enumerate(steps):
            slam.step(odo, readings)
            nees_v[r, k] = nees(x, slam.x[:3], slam.P[:3, :3])
            for _, nu, S in slam.history[-1].innovations:
                nis_sum += float(nu @ np.linalg.solve(S, nu))
                nis_n += 1
    lo, hi = chi2.ppf([0.025, 0.975], runs * 3) / runs
    m = nees_v.mean(axis=0)
    assert np.mean((m > lo) & (m < hi)) >= 0.85
    assert lo < m.mean() < hi
    lo2, hi2 = chi2.ppf([0.025, 0.975], nis_n * 2) / nis_n
    assert lo2 < nis_sum / nis_n < hi2
    # P stays symmetric positive definite
    assert np.allclose(slam.P, slam.P.T) and np.min(np.linalg.eigvalsh(slam.P)) > 0


def test_sparse_slam_update_equals_the_dense_joseph_form():
    rng = np.random.default_rng(5)
    lm, sensor, steps = drive(30, rng, n_landmarks=8)
    slam = EKFSLAM(V, RangeBearingSensor(lm, W), np.zeros(3), np.eye(3) * 1e-4)
    for x, odo, readings in steps[:29]:
        slam.step(odo, readings)
    x, odo, readings = steps[29]
    slam.predict(odo)
    i, z = next((i, z) for i, z in readings if i in slam.index)
    k = slam.index[i]
    x0, P0 = slam.x.copy(), slam.P.copy()
    s = slam.sensor
    Hm = np.zeros((2, len(x0)))
    Hm[:, :3] = s.Hx(x0[:3], x0[k : k + 2])
    Hm[:, k : k + 2] = s.Hp(x0[:3], x0[k : k + 2])
    x_ref, P_ref, *_ = ekf_update(
        x0, P0, z, s.h(x0[:3], x0[k : k + 2]), Hm, W, residual=RangeBearingSensor.residual
    )
    slam.update([(i, z)])
    np.testing.assert_allclose(slam.P, P_ref, atol=1e-12)
    np.testing.assert_allclose(slam.x[3:], x_ref[3:], atol=1e-12)


def test_nearest_neighbour_association_builds_the_same_map():
    rng = np.random.default_rng(6)
    lm, sensor, steps = drive(150, rng, n_landmarks=6, size=6.0)
    known = EKFSLAM(V, RangeBearingSensor(lm, W), np.zeros(3), np.eye(3) * 1e-6)
    nn = EKFSLAM(V, RangeBearingSensor(lm, W), np.zeros(3), np.eye(3) * 1e-6, association="nearest")
    for x, odo, readings in steps:
        known.step(odo, readings)
        nn.step(odo, readings)
    assert nn.n_landmarks == known.n_landmarks
    # every estimated landmark is near a true one
    for p in nn.landmarks:
        assert np.min(np.hypot(*(lm.landmarks - p).T)) < 0.3


def test_map_building_with_known_pose():
    rng = np.random.default_rng(7)
    lm, sensor, steps = drive(200, rng, n_landmarks=10)
    mb = MapBuilding(RangeBearingSensor(None, W))
    for x, odo, readings in steps:
        mb.update(x, readings)
    for i in mb.index:
        p, C = mb.landmark(i)
        e = p - lm[i]
        assert float(e @ np.linalg.solve(C, e)) < chi2.ppf(0.999, 2)


def test_particle_filter_localizes():
    rng = np.random.default_rng(8)
    lm, sensor, steps = drive(120, rng, n_landmarks=20, max_readings=3)
    pf = ParticleFilter(lm, V * 4, W * 4, 500, np.zeros(3), np.diag([0.01, 0.01, 0.001]), rng=1)
    for x, odo, readings in steps:
        pf.step(odo, readings)
    assert np.hypot(*(pf.x[:2] - steps[-1][0][:2])) < 0.2


@pytest.mark.slow
def test_covariance_stays_spd_for_1e5_steps():
    lm = LandmarkMap([[5.0, 0.0], [0.0, 5.0], [-5.0, 0.0], [0.0, -5.0]])
    sensor = RangeBearingSensor(lm, W)
    ekf = MapLocalization(V, sensor, np.zeros(3), np.eye(3) * 0.01)
    x = np.zeros(3)
    veh = Unicycle()
    for k in range(100_000):
        x = veh.step(x, (0.5, 0.2), 0.1)
        ekf.predict((0.05, 0.02))
        ekf.update([(k % 4, sensor.h(x, k % 4))])
        ekf.history.clear()
    assert np.array_equal(ekf.P, ekf.P.T)
    assert np.min(np.linalg.eigvalsh(ekf.P)) > 0


def test_dead_reckoning_uncertainty_grows():
    dr = DeadReckoning(V, np.zeros(3), np.eye(3) * 1e-6)
    u = [uncertainty(dr.P)]
    for _ in range(100):
        dr.predict((0.1, 0.01))
        u.append(uncertainty(dr.P))
    assert all(b > a for a, b in zip(u, u[1:], strict=False))


def test_bad_input_raises():
    lm = LandmarkMap([[1.0, 2.0]])
    with pytest.raises(InvalidInput, match="unknown landmark id 3"):
        MapLocalization(V, RangeBearingSensor(lm, W), np.zeros(3), np.eye(3)).update(
            [(3, np.array([1.0, 0.0]))]
        )
    with pytest.raises(InvalidInput, match="finite"):
        DeadReckoning(V, [0, np.nan, 0], np.eye(3))
    with pytest.raises(InvalidInput, match="association"):
        EKFSLAM(V, RangeBearingSensor(lm, W), np.zeros(3), np.eye(3), association="best")
