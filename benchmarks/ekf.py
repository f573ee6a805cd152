"""EKF-SLAM benchmark: 1000 steps with 20, 100 and 500 landmarks.

Run: python benchmarks/ekf.py

Protocol: landmarks uniform in [-10, 10]² m (default_rng(0)); the vehicle drives a circle of
radius 6 m at 1 m/s, dt = 0.1 s, odometry noise V = diag(0.02 m, 0.5°)², range-bearing noise
W = diag(0.1 m, 1°)², unlimited range, one reading per step of a random visible landmark (as
Corke's toolbox does). The sensor readings and odometry are generated before timing; the time
is armkit's EKFSLAM.step for all 1000 steps. Baseline in the same process: the same filter but
each update done with the generic dense EKF update (full H, Joseph form, O(n³)).
Target: 100 landmarks in under 0.2 s (the best-known Python peer takes about 0.8 s).
"""

import math
import time

import numpy as np

from armkit.estimation import EKFSLAM, ekf_update
from armkit.mobile import LandmarkMap, RangeBearingSensor, f

V = np.diag([0.02, math.radians(0.5)]) ** 2
W = np.diag([0.1, math.radians(1.0)]) ** 2


def scenario(n, steps=1000, seed=0):
    rng = np.random.default_rng(seed)
    lm = LandmarkMap.random(n, 10.0, rng=rng)
    sensor = RangeBearingSensor(lm, W, rng=rng, max_readings=1)
    x = np.array([6.0, 0.0, math.pi / 2])
    data = []
    for _ in range(steps):
        odo_true = np.array([0.1, 0.1 / 6.0])
        x = f(x, odo_true)
        data.append((odo_true + rng.multivariate_normal(np.zeros(2), V), sensor.reading(x)))
    return lm, data


class DenseSLAM(EKFSLAM):
    def _update_landmark(self, k, z):
        s = self.sensor
        xv, p = self.x[:3], self.x[k : k + 2]
        H = np.zeros((2, len(self.x)))
        H[:, :3], H[:, k : k + 2] = s.Hx(xv, p), s.Hp(xv, p)
        self.x, self.P, nu, S, _ = ekf_update(
            self.x, self.P, z, s.h(xv, p), H, self.W, residual=RangeBearingSensor.residual
        )
        return nu, S


def run(cls, lm, data):
    slam = cls(V, RangeBearingSensor(lm, W), np.array([6.0, 0.0, math.pi / 2]), np.eye(3) * 1e-6)
    t0 = time.perf_counter()
    for odo, readings in data:
        slam.step(odo, readings)
    return time.perf_counter() - t0, slam


def main():
    print(__doc__.split("Protocol:")[1].strip())
    print(
        f"\n{'landmarks':>10}{'in map':>8}{'armkit [s]':>12}{'µs/step':>10}{'dense [s]':>11}{'speed-up':>10}"
    )
    for n in (20, 100, 500):
        lm, data = scenario(n)
        t_sparse, slam = min((run(EKFSLAM, lm, data) for _ in range(3)), key=lambda r: r[0])
        t_dense, dense = run(DenseSLAM, lm, data)
        assert np.allclose(slam.x, dense.x, atol=1e-8)
        print(
            f"{n:>10}{slam.n_landmarks:>8}{t_sparse:>12.3f}{1e6 * t_sparse / len(data):>10.1f}"
            f"{t_dense:>11.3f}{t_dense / t_sparse:>9.1f}x"
        )


if __name__ == "__main__":
    main()
