"""Trajectory benchmark: armkit's Ruckig wrapper beside raw Ruckig, and a Cartesian move.

Run: python benchmarks/trajectory.py

Protocol:
  1. Joint: a 7-DoF rest-to-rest motion between two fixed random Panda configurations
     (default_rng(0)), limits v = 1 rad/s, a = 3 rad/s², j = 20 rad/s³, sampled every 1 ms.
     raw = ruckig.Ruckig.calculate plus Trajectory.at_time at every sample into NumPy arrays
     (what a user of Ruckig writes to get sampled q, qd, qdd); armkit = trajectory.joint(...)
     (validation, the same Ruckig call, vectorised sampling, the Trajectory object).
     Best of 20 runs each. Target: armkit <= 2x raw.
  2. Cartesian: a 2 s straight-line + slerp move of the bundled Panda, sampled at 1 kHz with IK
     at every sample (warm-started); wall time of trajectory.cartesian(...), best of 5.
     Target: under 50 ms total.
"""

import time

import numpy as np
import ruckig

from armkit import SE3, Robot
from armkit import trajectory as tj


def best(f, n):
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return min(out)


def main():
    robot = Robot.load("panda_mdh")
    rng = np.random.default_rng(0)
    p0, p1 = robot.random_q(rng), robot.random_q(rng)
    vmax, amax, jmax, dt = 1.0, 3.0, 20.0, 0.001

    def raw():
        inp = ruckig.InputParameter(7)
        inp.current_position, inp.target_position = p0.tolist(), p1.tolist()
        inp.current_velocity = inp.current_acceleration = [0.0] * 7
        inp.target_velocity = inp.target_acceleration = [0.0] * 7
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [vmax] * 7, [amax] * 7, [jmax] * 7
        tr = ruckig.Trajectory(7)
        ruckig.Ruckig(7).calculate(inp, tr)
        t = np.arange(int(tr.duration / dt) + 1) * dt
        q, qd, qdd = np.empty((len(t), 7)), np.empty((len(t), 7)), np.empty((len(t), 7))
        for k, tk in enumerate(t):
            q[k], qd[k], qdd[k] = tr.at_time(tk)
        return tr.duration, q

    def ours():
        tr = tj.joint(p0, p1, max_velocity=vmax, max_acceleration=amax, max_jerk=jmax, dt=dt)
        return tr.duration, tr.q

    d_raw, q_raw = raw()
    d_ours, q_ours = ours()
    assert abs(d_raw - d_ours) < 1e-12
    m = min(len(q_raw), len(q_ours))
    assert np.max(np.abs(q_raw[:m] - q_ours[:m])) < 1e-9
    t_raw, t_ours = best(raw, 20), best(ours, 20)
    print(__doc__.split("Protocol:")[1].strip())
    print(f"\n7-DoF joint trajectory, {d_ours:.3f} s, {len(q_ours)} samples")
    print(f"  raw Ruckig + at_time sampling : {1e3 * t_raw:8.3f} ms")
    print(
        f"  armkit trajectory.joint       : {1e3 * t_ours:8.3f} ms   ratio {t_ours / t_raw:.2f} (target <= 2)"
    )

    q0 = robot.neutral()
    T0 = robot.fk(q0)
    Tg = T0 @ SE3.Trans(0.3, -0.2, 0.1) @ SE3.Rx(0.3)
    lim = dict(
        max_linear_jerk=10.0,
        max_angular_velocity=1.0,
        max_angular_acceleration=3.0,
        max_angular_jerk=30.0,
    )
    # choose the linear speed/acceleration that make this a 2 s move (within 1 %)
    vlin = 0.25
    for _ in range(30):
        ct = tj.cartesian(
            robot, q0, Tg, max_linear_velocity=vlin, max_linear_acceleration=4 * vlin, **lim
        )
        if abs(ct.duration - 2.0) < 0.02:
            break
        vlin *= ct.duration / 2.0
    args = dict(max_linear_velocity=vlin, max_linear_acceleration=4 * vlin, **lim)
    t_cart = best(lambda: tj.cartesian(robot, q0, Tg, **args), 5)
    print(
        f"\nCartesian move {ct.duration:.3f} s at 1 kHz ({len(ct.t)} IK samples, max IK error "
        f"{ct.position_error.max():.2g} m / {ct.rotation_error.max():.2g} rad)"
    )
    print(
        f"  trajectory.cartesian          : {1e3 * t_cart:8.3f} ms total, "
        f"{1e6 * t_cart / len(ct.t):.1f} µs per sample (target: < 50 ms)"
    )


if __name__ == "__main__":
    main()
