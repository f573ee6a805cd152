"""IK benchmark: success rate and time per solve, armkit beside a plain DLS Pinocchio loop.

Run: python benchmarks/ik.py [N] [robot ...]        (defaults: N = 2000; panda ur5 puma560)

Protocol (fixed; printed with the results):
  * N joint configurations drawn uniformly within the limits (numpy default_rng(2026)); each
    one's FK is a target. Every target is therefore reachable.
  * success = the returned q is inside the joint limits AND ||log6(T_target^-1 T(q))|| <= 1e-6,
    both measured here with Pinocchio, independently of the solver's own report.
  * Mode A: each solve starts from its own random seed configuration (default_rng(7)); restarts
    are allowed within a 20 ms budget per solve (timeout=0.02).
  * Mode B (the TRAC-IK protocol): the seed is the middle of the joint ranges; 1e-5 tolerance
    per axis of log6 (the solver is asked for norms <= 1e-5, which implies it); 5 ms budget.
    Its success column uses the per-axis 1e-5 criterion; "strict" repeats the 1e-6 one.
  * Times are wall-clock per solve over all queries, failures included (time.perf_counter),
    after 2 s of warm-up solves per robot on other targets (the VM's CPU runs slower at first).
    This VM's speed drifts by up to 60 % within a minute (a pure-Python loop too), so armkit's
    rows are the fastest of 3 passes over the same targets ("slowest" gives the slowest pass's
    mean); success columns are the worst pass's. The DLS baseline gets one pass.
  * Rows: "armkit" is robot.ik as a user calls it (on robots with a closed form -- the UR5 and
    the Puma560 here -- the closed-form solution nearest the seed, checked by FK;
    armkit.ik.solve_ik does the same); "numeric" is solve_ik(..., analytic=False), the
    QP/Levenberg-Marquardt iteration alone with no closed form.
  * Baseline: the damped-least-squares loop of Pinocchio's IK example (log6 error, Jlog6,
    full Newton steps, damping 1e-6, 200 iterations, limits checked at the end), with random
    restarts inside the same time budget.
Targets (issue 4): success >= 99.9 % (A) and >= 99.5 % (B) on all robots; mean <= 0.3 ms on the
Panda and <= 0.2 ms on UR5 / Puma560.
"""

from __future__ import annotations

import sys
import time
from functools import partial

import numpy as np
import pinocchio as pin

from armkit import Robot
from armkit.ik import solve_ik

PASSES = 3


def log6_error(km, q, T_target_inv):
    pin.forwardKinematics(km.model, km.data, q)
    M = pin.updateFramePlacement(km.model, km.data, km.tool_frame_id)
    return pin.log6(T_target_inv * M).vector


def dls_baseline(km, M_target, q0, rng, timeout, tol):
    """Pinocchio's documented CLIK loop, restarted from random seeds until the budget ends."""
    model, data, fid = km.model, km.data, km.tool_frame_id
    t0 = time.perf_counter()
    q = q0.copy()
    restarts = 0
    while True:
        for _ in range(200):
            pin.forwardKinematics(model, data, q)
            M = pin.updateFramePlacement(model, data, fid)
            iMd = M.actInv(M_target)
            err = pin.log6(iMd).vector
            if np.linalg.norm(err) < tol:
                break
            J = pin.computeFrameJacobian(model, data, q, fid)
            J = -pin.Jlog6(iMd.inverse()) @ J
            v = -J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), err)
            q = pin.integrate(model, q, v)
        if km.within_limits(q) and np.linalg.norm(err) < tol:
            return q, restarts
        if time.perf_counter() - t0 > timeout:
            return q, restarts
        restarts += 1
        q = km.random_q(rng)


def one_pass(robot, targets, seeds, mode, solver_name):
    km = robot.model
    times, ok, ok_strict, restarts = [], 0, 0, []
    rng = np.random.default_rng(99)
    for k, (T, q0) in enumerate(zip(targets, seeds, strict=True)):
        Tinv_pin = pin.SE3(T.as_matrix()).inverse()
        t = time.perf_counter()
        if solver_name in ("armkit", "numeric"):
            solve = robot.ik if solver_name == "armkit" else partial(solve_ik, km, analytic=False)
            if mode == "A":
                res = solve(T, q0, timeout=0.02, rng=k)
            else:
                res = solve(
                    T, q0, timeout=0.005, rng=k, position_tolerance=1e-5, rotation_tolerance=1e-5
                )
            q, r = res.q, res.restarts
        else:
            q, r = dls_baseline(
                km,
                pin.SE3(T.as_matrix()),
                q0,
                rng,
                0.02 if mode == "A" else 0.005,
                1e-6 if mode == "A" else 1e-5,
            )
        times.append(time.perf_counter() - t)
        restarts.append(r)
        e = log6_error(km, q, Tinv_pin)
        inside = km.within_limits(q)
        strict = inside and np.linalg.norm(e) <= 1e-6
        ok_strict += strict
        ok += strict if mode == "A" else (inside and np.max(np.abs(e)) <= 1e-5)
    t = np.array(times) * 1e3
    n = len(targets)
    return dict(
        success=100 * ok / n,
        strict=100 * ok_strict / n,
        mean=t.mean(),
        median=np.median(t),
        p95=np.percentile(t, 95),
        restarts=np.mean(restarts),
    )


def run_mode(robot, targets, seeds, mode, solver_name, passes):
    """`passes` timed passes over all targets: the fastest pass's times, the worst pass's
    success rates, and the mean of the slowest pass (to show the machine's spread)."""
    runs = [one_pass(robot, targets, seeds, mode, solver_name) for _ in range(passes)]
    best = min(runs, key=lambda r: r["mean"])
    out = dict(best)
    out["success"] = min(r["success"] for r in runs)
    out["strict"] = min(r["strict"] for r in runs)
    out["slowest"] = max(r["mean"] for r in runs)
    return out


def machine_speed():
    """Time of a fixed pure-Python loop [ms]: how fast this VM runs right now (130-200 ms seen)."""
    t = time.perf_counter()
    x = 0
    for i in range(3_000_000):
        x += i * i
    return (time.perf_counter() - t) * 1e3


def warm_up(robot, seconds=2.0):
    """Imports, the restart bank, and a CPU at full speed before anything is timed.

    On this VM the first second or so of sustained work runs up to 2x slower (a busy loop
    before the first timed pass removes the effect), so every robot starts with `seconds` of
    solves on separate random targets (seeded apart from the timed ones).
    """
    rng = np.random.default_rng(424242)
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        T = robot.fk(robot.random_q(rng))
        robot.ik(T, robot.random_q(rng), timeout=0.02)
        solve_ik(robot.model, T, robot.random_q(rng), timeout=0.02, analytic=False)


def main():
    args = sys.argv[1:]
    n = int(args[0]) if args and args[0].isdigit() else 2000
    names = [a for a in args if not a.isdigit()] or ["panda", "ur5", "puma560"]
    print(__doc__.split("Protocol")[1].split("Targets")[0].strip())
    print(f"\nN = {n} targets per robot\n")
    header = f"{'robot':<9}{'mode':<5}{'solver':<9}{'success %':>10}{'strict %':>9}{'mean ms':>9}{'median':>8}{'p95':>8}{'restarts':>9}{'slowest':>9}"
    print(header)
    for name in names:
        robot = Robot.load(name)
        rng = np.random.default_rng(2026)
        targets = [robot.fk(robot.random_q(rng)) for _ in range(n)]
        srng = np.random.default_rng(7)
        seeds_a = [robot.random_q(srng) for _ in range(n)]
        lo, hi = robot.qlim
        mid = np.where(np.isfinite(lo) & np.isfinite(hi), 0.5 * (lo + hi), 0.0)
        seeds_b = [mid.copy() for _ in range(n)]
        warm_up(robot)
        print(
            f"# {name}: machine speed {machine_speed():.0f} ms (a fixed pure-Python loop; lower is faster)"
        )
        for mode, seeds in (("A", seeds_a), ("B", seeds_b)):
            for solver_name in ("armkit", "numeric", "dls"):
                passes = 1 if solver_name == "dls" else PASSES
                r = run_mode(robot, targets, seeds, mode, solver_name, passes)
                print(
                    f"{name:<9}{mode:<5}{solver_name:<9}{r['success']:>10.2f}{r['strict']:>9.2f}"
                    f"{r['mean']:>9.3f}{r['median']:>8.3f}{r['p95']:>8.3f}{r['restarts']:>9.2f}"
                    f"{r['slowest']:>9.3f}",
                    flush=True,
                )
    # closed form
    puma = Robot.load("puma560")
    rng = np.random.default_rng(3)
    Ts = [puma.fk(puma.random_q(rng)) for _ in range(2000)]
    puma.ik_analytic(Ts[0])
    t0 = time.perf_counter()
    counts = [len(puma.ik_analytic(T, within_limits=False)) for T in Ts]
    dt = (time.perf_counter() - t0) / len(Ts) * 1e6
    print(
        f"\nclosed-form Puma560: {dt:.1f} µs per pose for all {np.mean(counts):.2f} solutions "
        "(mean count; target: all eight in under 50 µs)"
    )


if __name__ == "__main__":
    main()
