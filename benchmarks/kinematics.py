"""Per-call cost of armkit's FK and Jacobians beside the raw Pinocchio calls they wrap.

Run: python benchmarks/kinematics.py
Protocol: each figure is the best of 15 repeats of a timed loop (timeit), per call, in µs, on
fixed random configurations within the limits (seed 0). "raw" is the shortest Pinocchio call
sequence that gives the same result as a NumPy array:
  fk:       forwardKinematics + updateFramePlacement(...).homogeneous
  jacobian: computeFrameJacobian(..., LOCAL_WORLD_ALIGNED)
  batch:    the same calls in a Python loop writing into a preallocated array (per row).
Targets (issue 3): armkit <= 2x raw, and robot.fk (returning an SE3) under 3 µs.
"""

import sys
import timeit

import numpy as np
import pinocchio as pin

from armkit import Robot


def best(f, number):
    return min(timeit.repeat(f, number=number, repeat=15)) / number * 1e6


def main():
    names = sys.argv[1:] or ["panda", "puma560"]
    n = 20000
    rows = []
    for name in names:
        robot = Robot.load(name)
        km = robot.model
        m, d, fid = km.model, km.data, km.tool_frame_id
        rng = np.random.default_rng(0)
        q = robot.random_q(rng)
        Q = np.array([robot.random_q(rng) for _ in range(1000)])
        LWA = pin.LOCAL_WORLD_ALIGNED

        def raw_fk():
            pin.forwardKinematics(m, d, q)
            return pin.updateFramePlacement(m, d, fid).homogeneous

        def raw_fk_batch():
            out = np.empty((len(Q), 4, 4))
            for i, qi in enumerate(Q):
                pin.forwardKinematics(m, d, qi)
                out[i] = pin.updateFramePlacement(m, d, fid).homogeneous
            return out

        def raw_jac_batch():
            out = np.empty((len(Q), 6, m.nv))
            for i, qi in enumerate(Q):
                out[i] = pin.computeFrameJacobian(m, d, qi, fid, LWA)
            return out

        np.testing.assert_allclose(robot.fk(q).as_matrix(), raw_fk(), atol=0)
        np.testing.assert_allclose(
            robot.jacobian(q), pin.computeFrameJacobian(m, d, q, fid, LWA), atol=0
        )
        cases = [
            ("fk -> SE3", best(lambda: robot.fk(q), n), best(raw_fk, n)),
            (
                "jacobian",
                best(lambda: robot.jacobian(q), n),
                best(lambda: pin.computeFrameJacobian(m, d, q, fid, LWA), n),
            ),
            (
                "fk_batch (per row)",
                best(lambda: robot.fk_batch(Q), 20) / len(Q),
                best(raw_fk_batch, 20) / len(Q),
            ),
            (
                "jacobian_batch (per row)",
                best(lambda: robot.jacobian_batch(Q), 20) / len(Q),
                best(raw_jac_batch, 20) / len(Q),
            ),
        ]
        for case, a, r in cases:
            rows.append((name, case, a, r))
    print(f"{'robot':<10}{'call':<26}{'armkit [µs]':>12}{'raw pin [µs]':>14}{'ratio':>8}")
    for name, case, a, r in rows:
        print(f"{name:<10}{case:<26}{a:>12.2f}{r:>14.2f}{a / r:>8.2f}")
    worst = max(a / r for _, _, a, r in rows)
    fk_max = max(a for _, c, a, _ in rows if c == "fk -> SE3")
    print(
        f"worst ratio {worst:.2f} (target <= 2.00); slowest robot.fk {fk_max:.2f} µs (target < 3)"
    )


if __name__ == "__main__":
    main()
