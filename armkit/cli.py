"""The ``armkit`` command line.

User mistakes (unknown robot, bad numbers, ...) end with one line on stderr and exit status 2,
never a traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from functools import partial

import numpy as np

from . import __version__
from .errors import ArmkitError


def _fmt(v: np.ndarray, digits: int = 4) -> str:
    a = np.asarray(v, dtype=float)
    a = np.where(np.abs(a) < 0.5 * 10.0**-digits, 0.0, a)  # no "-0." for round-off
    return np.array2string(a, precision=digits, suppress_small=True, separator=", ")


def _demo(args: argparse.Namespace) -> int:
    from .spatial import SE3, SO3

    out = sys.stdout
    out.write(f"armkit {__version__}: a short tour of the pose types\n\n")

    R = SO3.from_rpy(0.1, 0.2, 0.3)
    out.write("R = SO3.from_rpy(roll=0.1, pitch=0.2, yaw=0.3)   # Rz(yaw) Ry(pitch) Rx(roll)\n")
    out.write(f"{R}\n")
    out.write(f"  as_rpy()             = {_fmt(R.as_rpy())}\n")
    out.write(f"  as_quaternion_wxyz() = {_fmt(R.as_quaternion_wxyz())}\n")
    theta, axis = R.as_angle_axis()
    out.write(f"  as_angle_axis()      = {theta:.4f} rad about {_fmt(axis)}\n")
    out.write(f"  as_euler('ZYZ')      = {_fmt(R.as_euler('ZYZ'))}\n\n")

    T_world_base = SE3.Trans(1.0, 0.0, 0.5) @ SE3.Rz(np.pi / 2)
    T_base_tool = SE3.Trans(0.0, 0.2, 0.0) @ SE3.Rx(np.pi / 4)
    T_world_tool = T_world_base @ T_base_tool
    out.write("T_world_base = SE3.Trans(1, 0, 0.5) @ SE3.Rz(pi/2)\n")
    out.write("T_base_tool  = SE3.Trans(0, 0.2, 0) @ SE3.Rx(pi/4)\n")
    out.write(f"T_world_tool = T_world_base @ T_base_tool = {T_world_tool!r}\n")
    p_tool = np.array([0.0, 0.0, 0.1])
    out.write(f"  the point {_fmt(p_tool)} of the tool, in world: {_fmt(T_world_tool @ p_tool)}\n")
    swapped = T_base_tool @ T_world_base
    out.write(f"  composition is not commutative: T_base_tool @ T_world_base = {swapped!r}\n\n")

    # The twist example from the course notes: {B} relative to {C}.
    T_C_B = SE3.from_rotation_translation(SO3.Rz(np.pi / 4), [0.0, 3.0, 0.0])
    v_B = np.array([-np.sqrt(2) / 2, np.sqrt(2) / 2, 0.0, 0.0, 0.0, 1.0])
    out.write(
        "Twist of {B} seen in {C}:  T_C_B = (Rz(pi/4), [0, 3, 0]),  "
        "v_B = [-√2/2, √2/2, 0, 0, 0, 1]\n"
    )
    out.write(f"  T_C_B.adjoint() @ v_B = {_fmt(T_C_B.adjoint() @ v_B)}   # [v; ω]\n\n")

    from .robot import Robot

    robot = Robot.load(args.robot)
    out.write(f"{robot!r}\n")
    if robot.dh is not None:
        out.write(f"{robot.dh}\n")
    q = robot.neutral()
    if robot.nq >= 3:  # a bent arm, away from the singular stretched pose
        q[1] += 0.3
        q[2] -= 0.4
    if robot.nq >= 5:
        q[4] += 0.6
    T = robot.fk(q)
    out.write(f"q = {_fmt(q)}\n")
    out.write(f"robot.fk(q)   = {T!r}\n")
    J = robot.jacobian(q)
    out.write(f"robot.jacobian(q)   # (6, {robot.nv}), rows [v; ω], world axes\n{_fmt(J, 3)}\n")
    m = robot.manipulability(q, axes="trans")
    out.write(f"robot.manipulability(q, axes='trans') = {m:.4g}\n")
    E = robot.velocity_ellipsoid(q)
    out.write(f"velocity ellipsoid radii [m/s per rad/s] = {_fmt(E.radii)}\n\n")

    # an IK request: 5 cm along world x and a 0.3 rad twist about the tool's z axis
    target = SE3.Trans(0.05, 0.0, 0.0) @ T @ SE3.Rz(0.3)
    res = robot.ik(target, q)
    out.write(f"robot.ik(target, q0=q) -> {res!r}\n")
    if not res.success:
        out.write("  (the target is out of reach; stopping the tour here)\n")
        return 0

    from . import trajectory as tj

    ct = tj.cartesian(
        robot,
        q,
        target,
        max_linear_velocity=0.1,
        max_linear_acceleration=0.5,
        max_linear_jerk=5.0,
        max_angular_velocity=0.5,
        max_angular_acceleration=2.0,
        max_angular_jerk=20.0,
    )
    out.write(
        f"trajectory.cartesian(...): {ct.duration:.3f} s, {len(ct.t)} samples, IK at each; "
        f"max IK error {ct.position_error.max():.2g} m / {ct.rotation_error.max():.2g} rad\n"
    )
    if args.no_viewer and not args.html:
        return 0
    from .viz import Viewer

    viewer = Viewer(robot)
    try:
        viewer.show(q)
        viewer.target(target)
        viewer.frame("goal", target, 0.08)
        viewer.play(ct)
        viewer.camera("iso")  # fitted to the robot's bounding box
        if args.html:
            path = viewer.save_html(args.html)
            out.write(f"static scene written to {path} (opens offline in any browser)\n")
        if not args.no_viewer:
            out.write(f"viewer: {viewer.url}\n")
            if sys.stdin is not None and sys.stdin.isatty():
                input("press Enter to stop the viewer... ")
    finally:
        viewer.close()
    return 0


def _urdf(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .errors import InvalidInput
    from .models.library import BUNDLED

    if args.all:
        if args.name:
            raise InvalidInput("give either a robot NAME or --all, not both")
        outdir = Path(args.output or "urdf")
        outdir.mkdir(parents=True, exist_ok=True)
        for name, factory in BUNDLED.items():
            path = outdir / f"{name}.urdf"
            path.write_text(factory().to_urdf(), encoding="utf-8")
            print(f"wrote {path}")
        return 0
    if not args.name:
        raise InvalidInput(f"give a robot NAME (one of {sorted(BUNDLED)}) or --all")
    found = BUNDLED.get(args.name.lower())
    if found is None:
        from .errors import RobotNotFound

        raise RobotNotFound(args.name, BUNDLED)
    text = found().to_urdf()
    if args.output in (None, "-"):
        sys.stdout.write(text)
    else:
        Path(args.output).write_text(text, encoding="utf-8")
        print(f"wrote {args.output}")
    return 0


def _robots(args: argparse.Namespace) -> int:
    from .models import erd
    from .models.library import BUNDLED

    print("bundled DH robots:")
    for name, factory in BUNDLED.items():
        dh = factory()
        kind = "modified DH" if dh.mdh else "standard DH"
        print(f"  {name:<12} {dh.n} joints ({dh.joint_types}), {kind}")
    arms = erd.available()
    print("example-robot-data arms (loaded offline from the installed data):")
    print("  " + (", ".join(arms) if arms else "(example-robot-data is not installed)"))
    return 0


def _load(name: str):
    from .robot import Robot

    return Robot.load(name)


def _show(args: argparse.Namespace) -> int:
    robot = _load(args.name)
    if robot.dh is not None:
        print(robot.dh)
    print(robot)
    print(f"tool frame: {robot.tool_frame}")
    return 0


def _q_arg(robot, values: list[float], what: str = "q") -> np.ndarray:
    from .errors import InvalidInput

    if len(values) != robot.nq:
        raise InvalidInput(
            f"{robot.name} has {robot.nq} joints ({', '.join(robot.joint_names)}); "
            f"got {len(values)} value(s) for {what}"
        )
    return np.array(values, dtype=float)


def _pose_dict(T) -> dict:
    xyz, rpy = T.as_xyz_rpy()
    return {
        "xyz": xyz.tolist(),
        "rpy": rpy.tolist(),
        "quaternion_wxyz": T.rotation.as_quaternion_wxyz().tolist(),
        "matrix": T.as_matrix().tolist(),
    }


def _fk(args: argparse.Namespace) -> int:
    import json

    robot = _load(args.name)
    q = _q_arg(robot, args.q)
    T = robot.fk(q, frame=args.frame)
    if args.json:
        print(
            json.dumps(
                {
                    "robot": robot.name,
                    "frame": args.frame or robot.tool_frame,
                    "q": q.tolist(),
                    **_pose_dict(T),
                }
            )
        )
        return 0
    xyz, rpy = T.as_xyz_rpy()
    print(f"{robot.name} frame {args.frame or robot.tool_frame!r} at q = {_fmt(q)}")
    print(f"  xyz [m]   = {_fmt(xyz, 6)}")
    print(f"  rpy [rad] = {_fmt(rpy, 6)}   (R = Rz(yaw) Ry(pitch) Rx(roll))")
    print(T)
    return 0


def _ik(args: argparse.Namespace) -> int:
    import json

    from .spatial import SE3

    robot = _load(args.name)
    target = SE3.from_xyz_rpy(args.xyz, args.rpy or [0.0, 0.0, 0.0])
    q0 = _q_arg(robot, args.q0, "--q0") if args.q0 else None
    mask = "position" if args.rpy is None else None
    res = robot.ik(target, q0, mask=mask, timeout=args.timeout)
    if args.json:
        print(
            json.dumps(
                {
                    "robot": robot.name,
                    "success": res.success,
                    "reason": res.reason,
                    "q": res.q.tolist(),
                    "position_error": res.position_error,
                    "rotation_error": res.rotation_error,
                    "iterations": res.iterations,
                    "restarts": res.restarts,
                    "duration": res.duration,
                }
            )
        )
    else:
        print(f"q          = {_fmt(res.q, 6)}")
        print(f"success    = {res.success} ({res.reason})")
        print(f"errors     = {res.position_error:.3g} m, {res.rotation_error:.3g} rad")
        print(
            f"iterations = {res.iterations}, restarts = {res.restarts}, {1e3 * res.duration:.2f} ms"
        )
    if not res.success:
        print(f"armkit: the target was not reached: {res.reason}", file=sys.stderr)
        return 1
    return 0


def _plan(args: argparse.Namespace) -> int:
    import json

    from .collision import Scene
    from .errors import InvalidInput
    from .planning import plan
    from .spatial import SE3

    robot = _load(args.name)
    scene = None
    if args.scene:
        from pathlib import Path

        path = Path(args.scene)
        if not path.is_file():
            raise InvalidInput(f"--scene: no file {args.scene!r}")
        scene = Scene.from_json(path) if path.suffix == ".json" else Scene.from_moveit_yaml(path)
    start = _q_arg(robot, args.start, "--start") if args.start else robot.neutral()
    if (args.goal is None) == (args.xyz is None):
        raise InvalidInput("give the goal as --goal q... (joint values) or --xyz X Y Z [--rpy]")
    goal = (
        _q_arg(robot, args.goal, "--goal")
        if args.goal is not None
        else SE3.from_xyz_rpy(args.xyz, args.rpy or [0.0, 0.0, 0.0])
    )
    res = plan(
        robot, start, goal, scene=scene, planner=args.planner, timeout=args.timeout, rng=args.seed
    )
    if args.html and res.success:
        from .viz import Viewer

        with Viewer(robot) as viewer:
            if scene is not None:
                viewer.scene(scene)
            viewer.show(start)
            viewer.play(res.trajectory)
            viewer.camera("iso")
            viewer.save_html(args.html)
    if args.json:
        print(
            json.dumps(
                {
                    "robot": robot.name,
                    "success": res.success,
                    "reason": res.reason,
                    "path": res.path.tolist(),
                    "duration": res.trajectory.duration if res.trajectory is not None else None,
                    "planning_time": res.planning_time,
                    "checks": res.checks,
                    "planner": res.planner,
                    "retimed": res.retimed,
                }
            )
        )
    else:
        print(f"success       = {res.success} ({res.reason})")
        print(
            f"planner       = {res.planner}, {1e3 * res.planning_time:.1f} ms, "
            f"{res.checks} collision checks"
        )
        if res.success:
            print(
                f"waypoints     = {len(res.path)}; trajectory {res.trajectory.duration:.3f} s"
                + (" (re-timed to stop at the waypoints)" if res.retimed else "")
            )
            for q in res.path:
                print(f"  {_fmt(q, 4)}")
            if args.html:
                print(f"animation written to {args.html}")
    if not res.success:
        print(f"armkit: no plan: {res.reason}", file=sys.stderr)
        return 1
    return 0


def _bench(args: argparse.Namespace) -> int:
    import time
    import timeit

    print("quick benchmark (full tables: python benchmarks/*.py in the repository)")
    print(f"{'robot':<10}{'fk [µs]':>9}{'jacobian [µs]':>15}{'ik mean [ms]':>14}{'ik success':>12}")
    for name in args.robots:
        robot = _load(name)
        rng = np.random.default_rng(0)
        q = robot.random_q(rng)
        n = 5000
        fk, jac = robot.fk, robot.jacobian
        t_fk = min(timeit.repeat(partial(fk, q), number=n, repeat=5)) / n * 1e6
        t_j = min(timeit.repeat(partial(jac, q), number=n, repeat=5)) / n * 1e6
        targets = [robot.fk(robot.random_q(rng)) for _ in range(args.n)]
        seeds = [robot.random_q(rng) for _ in range(args.n)]
        robot.ik(targets[0], seeds[0])
        ok, t0 = 0, time.perf_counter()
        for k, (T, s) in enumerate(zip(targets, seeds, strict=True)):
            r = robot.ik(T, s, rng=k, timeout=0.02)
            ok += r.success and bool(np.linalg.norm((T.inverse() @ robot.fk(r.q)).log()) <= 1e-6)
        t_ik = (time.perf_counter() - t0) / args.n * 1e3
        print(f"{name:<10}{t_fk:>9.2f}{t_j:>15.2f}{t_ik:>14.3f}{100 * ok / args.n:>11.1f}%")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``armkit`` command."""
    parser = argparse.ArgumentParser(
        prog="armkit",
        description="Robot-arm kinematics on Pinocchio, with mobile-robot estimation.",
    )
    parser.add_argument("--version", action="version", version=f"armkit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    demo = sub.add_parser("demo", help="a short tour of armkit (the README's main job)")
    demo.add_argument("--robot", default="puma560", help="robot to show (default: puma560)")
    demo.add_argument("--no-viewer", action="store_true", help="do not start the Meshcat viewer")
    demo.add_argument("--html", metavar="FILE", help="write the scene as a static HTML page")
    demo.set_defaults(func=_demo)
    urdf = sub.add_parser(
        "urdf",
        help="write the URDF of a bundled DH robot",
        description="Write the URDF generated from a bundled robot's DH table.",
    )
    urdf.add_argument("name", nargs="?", help="bundled robot name (e.g. puma560)")
    urdf.add_argument(
        "-o", "--output", help="output file ('-' or absent: stdout); with --all a folder"
    )
    urdf.add_argument("--all", action="store_true", help="write every bundled robot into a folder")
    urdf.set_defaults(func=_urdf)

    rb = sub.add_parser(
        "robots",
        help="list the robots armkit can load",
        description="List the bundled and example-robot-data robots.",
    )
    rb.set_defaults(func=_robots)

    sh = sub.add_parser(
        "show",
        help="print a robot's DH table, joints and limits",
        description="Print a robot's DH table (if any), joints and limits.",
    )
    sh.add_argument("name", help="robot name (see `armkit robots`)")
    sh.set_defaults(func=_show)

    fk = sub.add_parser(
        "fk",
        help="forward kinematics at a configuration",
        description="Pose of the tool (or --frame) at joint values q [rad, m].",
    )
    fk.add_argument("name", help="robot name")
    fk.add_argument("q", nargs="*", type=float, help="one value per joint [rad or m]")
    fk.add_argument("--frame", help="frame name (default: the tool frame)")
    fk.add_argument("--json", action="store_true", help="print JSON")
    fk.set_defaults(func=_fk)

    ik = sub.add_parser(
        "ik",
        help="inverse kinematics of a target pose",
        description="Joint values that put the tool at --xyz (and --rpy if given; "
        "position only otherwise).",
    )
    ik.add_argument("name", help="robot name")
    ik.add_argument(
        "--xyz",
        nargs=3,
        type=float,
        required=True,
        metavar=("X", "Y", "Z"),
        help="target position [m]",
    )
    ik.add_argument(
        "--rpy",
        nargs=3,
        type=float,
        metavar=("ROLL", "PITCH", "YAW"),
        help="target roll, pitch, yaw [rad]",
    )
    ik.add_argument("--q0", nargs="*", type=float, help="start configuration (default: neutral)")
    ik.add_argument("--timeout", type=float, default=0.1, help="time budget [s] (default 0.1)")
    ik.add_argument("--json", action="store_true", help="print JSON")
    ik.set_defaults(func=_ik)

    pl = sub.add_parser(
        "plan",
        help="a collision-free, timed motion (OMPL planners, Ruckig timing)",
        description="Plan from --start (default: neutral) to --goal joint values, or to a "
        "tool pose --xyz [--rpy], among the obstacles of --scene (a MoveIt planning-scene YAML "
        "or an armkit scene .json).",
    )
    pl.add_argument("name", help="robot name")
    pl.add_argument("--scene", metavar="FILE", help="obstacles: MoveIt YAML or armkit JSON")
    pl.add_argument("--start", nargs="*", type=float, help="start configuration")
    pl.add_argument("--goal", nargs="*", type=float, help="goal configuration")
    pl.add_argument("--xyz", nargs=3, type=float, metavar=("X", "Y", "Z"), help="goal position")
    pl.add_argument(
        "--rpy",
        nargs=3,
        type=float,
        metavar=("ROLL", "PITCH", "YAW"),
        help="goal orientation [rad] (default 0 0 0)",
    )
    pl.add_argument("--planner", default="rrtconnect", help="planner (default rrtconnect)")
    pl.add_argument("--timeout", type=float, default=5.0, help="planning budget [s] (default 5)")
    pl.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    pl.add_argument("--html", metavar="FILE", help="write the animation as a static HTML page")
    pl.add_argument("--json", action="store_true", help="print JSON")
    pl.set_defaults(func=_plan)

    bench = sub.add_parser(
        "bench",
        help="run the quick benchmark tables",
        description="Time FK, Jacobians and IK on a few robots.",
    )
    bench.add_argument(
        "robots",
        nargs="*",
        default=["puma560", "panda_mdh"],
        help="robots (default: puma560 panda_mdh)",
    )
    bench.add_argument("-n", type=int, default=100, help="IK targets per robot (default 100)")
    bench.set_defaults(func=_bench)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args))
    except ArmkitError as e:
        print(f"armkit: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("armkit: interrupted", file=sys.stderr)
        return 130
