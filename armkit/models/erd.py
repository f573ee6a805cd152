"""example-robot-data robots, found on disk (never downloaded).

The data come with the ``example-robot-data-loaders`` package. armkit reads only the loader
classes' file locations (URDF path, package directory) and builds its own model from the URDF,
so meshes resolve offline through the package directory.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from os.path import exists, join
from typing import Any

from ..errors import ModelError, NotSupported, RobotNotFound


@dataclass(frozen=True)
class ERDArm:
    """How armkit loads one example-robot-data arm.

    Attributes:
        tool_frame: Default frame for FK/IK.
        locked: Joints fixed at a value (e.g. the Panda's fingers), name -> position.
        urdf_filename: The URDF file to read instead of the loader's own (see ``ur3``).
        fixed_base: Load as a fixed-base arm although the loader marks it free-flyer (the
            SO-ARM desk arms: their URDFs are fixed-base).
        approach_axis: The tool frame's approach (pointing) axis, 0/1/2 for x/y/z: the
            rotation axis that IK's ``mask="pointing"`` leaves free.
        srdf_path: The SRDF shipped with the robot (its disabled collision pairs), if any.
    """

    tool_frame: str | None = None
    locked: dict[str, float] = field(default_factory=dict)
    urdf_filename: str | None = None
    fixed_base: bool = False
    approach_axis: int = 2
    srdf_path: str | None = None


#: The arms armkit knows how to present (others may still load by their ERD name).
ARMS: dict[str, ERDArm] = {
    "panda": ERDArm("panda_hand_tcp", {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}),
    # example-robot-data-loaders 5.0.0 maps "ur3" to its UR5 loader; the UR3's own URDF is
    # in the data next to the UR5's
    "ur3": ERDArm("tool0", urdf_filename="ur3_robot.urdf"),
    "ur5": ERDArm("tool0"),
    "ur10": ERDArm("tool0"),
    "ur3_limited": ERDArm("tool0"),
    "ur5_limited": ERDArm("tool0"),
    "ur10_limited": ERDArm("tool0"),
    # the end-effector frame between the two fingers, not a finger tip (the deepest leaf)
    "kinova": ERDArm("j2s6s200_end_effector"),
    # the gripper's fixed part; its jaw joint is locked (closed), so z1 is the 6-DoF arm
    "z1": ERDArm("gripperStator", {"jointGripper": 0.0}),
    # LeRobot's SO-ARM desk arms: 5-DoF, jaw locked closed. SO-101's gripper frame sits
    # between the jaws with z along the approach; SO-100 has no such frame, so its tool is the
    # gripper body, whose y axis is the wrist-roll (approach) axis.
    "so101": ERDArm("gripper_frame_link", {"gripper": 0.0}, fixed_base=True),
    "so100": ERDArm("gripper", {"gripper": 0.0}, fixed_base=True, approach_axis=1),
    "xarm7": ERDArm(),
    "double_pendulum": ERDArm(),
}


def _loaders() -> dict[str, Any]:
    try:
        from example_robot_data import robots_loader
    except ImportError as e:  # pragma: no cover - it is a dependency
        raise ModelError(
            "example-robot-data is not installed (pip install example-robot-data-loaders)"
        ) from e
    return dict(robots_loader.ROBOTS)


def available() -> list[str]:
    """Names of the example-robot-data arms armkit presents (see ``ARMS``)."""
    try:
        loaders = _loaders()
    except ModelError:
        return []
    return sorted(n for n in ARMS if n in loaders)


def locate(name: str) -> tuple[str, str, ERDArm]:
    """``(urdf_path, package_dir, settings)`` of an example-robot-data robot.

    Raises:
        RobotNotFound: Not an example-robot-data name.
        NotSupported: A floating-base or SDF robot (armkit models fixed-base serial arms).
    """
    loaders = _loaders()
    cls = loaders.get(name)
    if cls is None:
        raise RobotNotFound(name, loaders)
    arm = ARMS.get(name, ERDArm())
    floating = getattr(cls, "free_flyer", False) and not arm.fixed_base
    if floating or not getattr(cls, "urdf_filename", ""):
        raise NotSupported(
            f"example-robot-data robot {name!r} has a floating base or no URDF; armkit loads "
            f"fixed-base arms such as {sorted(ARMS)}"
        )
    from example_robot_data.robots_loader import getModelPath

    rel = join(cls.path, cls.urdf_subpath, arm.urdf_filename or cls.urdf_filename)
    try:
        model_path = cls.model_path or getModelPath(rel)
    except OSError as e:
        raise ModelError(f"example-robot-data files for {name!r} are not on disk: {e}") from e
    urdf_path = join(model_path, rel)
    if not exists(urdf_path):
        raise ModelError(f"example-robot-data URDF for {name!r} not found at {urdf_path}")
    package_dir = join(model_path, "..", "..")
    srdf = getattr(cls, "srdf_filename", "") or ""
    if srdf:
        srdf_file = join(model_path, cls.path, cls.srdf_subpath, srdf)
        arm = replace(arm, srdf_path=srdf_file if exists(srdf_file) else None)
    return urdf_path, package_dir, arm
