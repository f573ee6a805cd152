"""The bundled classic robots, as DH tables.

Each function returns a fresh :class:`~armkit.models.dh.DHRobot`; ``BUNDLED`` maps the names
accepted by ``Robot.load`` to them. The tables are the published ones; the docstrings cite the
source and say which values (limits, mostly) armkit had to choose.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

from ..errors import RobotNotFound
from ..spatial import SE3
from .dh import DHLink, DHRobot

pi = math.pi
deg = pi / 180.0


def puma560() -> DHRobot:
    """Unimation Puma 560, standard DH, with link masses and inertias.

    Kinematics and dynamics as in Corke's Robotics Toolbox (``models/DH/Puma560.py``, after
    Armstrong, Khatib & Burdick, "The explicit dynamic model and inertial parameters of the
    PUMA 560 arm", ICRA 1986; Corke & Armstrong-Hélouvry, ICRA 1994). Joint limits as in the
    toolbox: ±160°, ±110°, ±135°, ±266°, ±100°, ±266°. Masses [kg], centres of mass [m] and
    inertias [kg m²] are in the DH link frames.
    """
    links = [
        DHLink(
            d=0.0,
            a=0.0,
            alpha=pi / 2,
            qlim=(-160 * deg, 160 * deg),
            m=0.0,
            r=(0, 0, 0),
            I=(0, 0.35, 0),
        ),
        DHLink(
            d=0.0,
            a=0.4318,
            alpha=0.0,
            qlim=(-110 * deg, 110 * deg),
            m=17.4,
            r=(-0.3638, 0.006, 0.2275),
            I=(0.13, 0.524, 0.539),
        ),
        DHLink(
            d=0.15005,
            a=0.0203,
            alpha=-pi / 2,
            qlim=(-135 * deg, 135 * deg),
            m=4.8,
            r=(-0.0203, -0.0141, 0.070),
            I=(0.066, 0.086, 0.0125),
        ),
        DHLink(
            d=0.4318,
            a=0.0,
            alpha=pi / 2,
            qlim=(-266 * deg, 266 * deg),
            m=0.82,
            r=(0, 0.019, 0),
            I=(1.8e-3, 1.3e-3, 1.8e-3),
        ),
        DHLink(
            d=0.0,
            a=0.0,
            alpha=-pi / 2,
            qlim=(-100 * deg, 100 * deg),
            m=0.34,
            r=(0, 0, 0),
            I=(0.3e-3, 0.4e-3, 0.3e-3),
        ),
        DHLink(
            d=0.0,
            a=0.0,
            alpha=0.0,
            qlim=(-266 * deg, 266 * deg),
            m=0.09,
            r=(0, 0, 0.032),
            I=(0.15e-3, 0.15e-3, 0.04e-3),
        ),
    ]
    return DHRobot(links, name="puma560")


def stanford() -> DHRobot:
    """Stanford arm (RRPRRR), standard DH.

    Table from Corke's Robotics Toolbox (``mdl_stanford`` / ``models/DH/Stanford.py``, after
    Paul, *Robot Manipulators*, 1981): the third joint slides 12 to 48 inches
    (0.3048-1.2192 m) with θ₃ = -90°. The source gives no revolute limits; armkit uses ±170°
    (±90° for joint 5).
    """
    lim = (-170 * deg, 170 * deg)
    links = [
        DHLink(d=0.412, a=0.0, alpha=-pi / 2, qlim=lim),
        DHLink(d=0.154, a=0.0, alpha=pi / 2, qlim=lim),
        DHLink(joint="P", theta=-pi / 2, a=0.0203, alpha=0.0, qlim=(12 * 0.0254, 48 * 0.0254)),
        DHLink(d=0.0, a=0.0, alpha=-pi / 2, qlim=lim),
        DHLink(d=0.0, a=0.0, alpha=pi / 2, qlim=(-90 * deg, 90 * deg)),
        DHLink(d=0.0, a=0.0, alpha=0.0, qlim=lim),
    ]
    return DHRobot(links, name="stanford")


def ur5() -> DHRobot:
    """Universal Robots UR5, standard DH.

    Universal Robots' published DH parameters ("DH parameters for calculations of kinematics
    and dynamics", UR support article; also Corke's ``models/DH/UR5.py``):
    a = [0, -0.425, -0.39225, 0, 0, 0] m, d = [0.089159, 0, 0, 0.10915, 0.09465, 0.0823] m,
    α = [π/2, 0, 0, π/2, -π/2, 0]. Every joint turns ±360° at up to 180°/s (UR5 data sheet).
    """
    a = [0.0, -0.42500, -0.39225, 0.0, 0.0, 0.0]
    d = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823]
    alpha = [pi / 2, 0.0, 0.0, pi / 2, -pi / 2, 0.0]
    links = [
        DHLink(d=d[i], a=a[i], alpha=alpha[i], qlim=(-2 * pi, 2 * pi), qd_max=pi) for i in range(6)
    ]
    return DHRobot(links, name="ur5_dh")


def kr5() -> DHRobot:
    """KUKA KR5, standard DH.

    Table and limits from Corke's Robotics Toolbox (``models/DH/KR5.py``, contributed by Gautam
    Sinha): a = [0.18, 0.6, 0.12, 0, 0, 0] m, d = [0.4, 0, 0, -0.62, 0, -0.115] m,
    α = [-π/2, 0, π/2, -π/2, π/2, π].
    """
    lims = [(-155, 155), (-180, 65), (-15, 158), (-350, 350), (-130, 130), (-350, 350)]
    a = [0.18, 0.6, 0.12, 0.0, 0.0, 0.0]
    d = [0.4, 0.0, 0.0, -0.62, 0.0, -0.115]
    alpha = [-pi / 2, 0.0, pi / 2, -pi / 2, pi / 2, pi]
    links = [
        DHLink(d=d[i], a=a[i], alpha=alpha[i], qlim=(lims[i][0] * deg, lims[i][1] * deg))
        for i in range(6)
    ]
    return DHRobot(links, name="kr5")


def cobra600() -> DHRobot:
    """Adept Cobra 600 SCARA (RRPR), standard DH.

    From Corke's Robotics Toolbox (``models/DH/Cobra600.py``): d₁ = 0.387 m, a₁ = 0.325 m,
    a₂ = 0.275 m with α₂ = π, a 0-0.210 m quill. The fourth (roll) joint has no limits in the
    source and is loaded as a continuous joint.
    """
    links = [
        DHLink(d=0.387, a=0.325, qlim=(-50 * deg, 50 * deg)),
        DHLink(a=0.275, alpha=pi, qlim=(-88 * deg, 88 * deg)),
        DHLink(joint="P", qlim=(0.0, 0.210)),
        DHLink(),
    ]
    return DHRobot(links, name="cobra600")


def planar2() -> DHRobot:
    """Two-link planar arm with unit links (a₁ = a₂ = 1 m), the course notes' example.

    FK: ``x = a₁ cos q₁ + a₂ cos(q₁ + q₂)``, ``y = a₁ sin q₁ + a₂ sin(q₁ + q₂)``. Limits ±π.
    """
    return DHRobot([DHLink(a=1.0, qlim=(-pi, pi)), DHLink(a=1.0, qlim=(-pi, pi))], name="planar2")


def planar3() -> DHRobot:
    """Three-link planar arm with unit links (a = 1 m each), limits ±π."""
    return DHRobot([DHLink(a=1.0, qlim=(-pi, pi)) for _ in range(3)], name="planar3")


def panda_mdh() -> DHRobot:
    """Franka Emika Panda, modified (Craig) DH, to the flange.

    Franka's published parameters ("Robot and interface specifications", Franka Control
    Interface documentation; also Corke's ``models/DH/Panda.py``): d₁ = 0.333, d₃ = 0.316,
    a₄ = 0.0825, a₅ = -0.0825, d₅ = 0.384, a₇ = 0.088 m, flange 0.107 m along z₇ (the tool).
    Limits and speed limits from the same document.
    """
    lims = [
        (-2.8973, 2.8973),
        (-1.7628, 1.7628),
        (-2.8973, 2.8973),
        (-3.0718, -0.0698),
        (-2.8973, 2.8973),
        (-0.0175, 3.7525),
        (-2.8973, 2.8973),
    ]
    qd = [2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100]
    a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088]
    d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0]
    alpha = [0.0, -pi / 2, pi / 2, pi / 2, -pi / 2, pi / 2, pi / 2]
    links = [DHLink(a=a[i], d=d[i], alpha=alpha[i], qlim=lims[i], qd_max=qd[i]) for i in range(7)]
    return DHRobot(links, name="panda_mdh", mdh=True, tool=SE3.Trans(0.0, 0.0, 0.107))


#: name -> factory of every bundled DH robot.
BUNDLED: dict[str, Callable[[], DHRobot]] = {
    "puma560": puma560,
    "stanford": stanford,
    "ur5_dh": ur5,
    "kr5": kr5,
    "cobra600": cobra600,
    "planar2": planar2,
    "planar3": planar3,
    "panda_mdh": panda_mdh,
}


def urdf_path(name: str):
    """Path of the checked-in / shipped URDF of a bundled robot (``urdf/NAME.urdf``).

    In an installed wheel the files live in ``armkit/urdf/``; in a source checkout (editable
    install) in the repository's ``urdf/`` folder. Both are found from this file's location
    (wheels install unpacked, so no ``importlib.resources`` is needed).

    Raises:
        RobotNotFound: ``name`` is not a bundled robot.
    """
    if name not in BUNDLED:
        raise RobotNotFound(name, BUNDLED)
    here = Path(__file__).resolve().parents[1]  # the armkit package
    shipped = here / "urdf" / f"{name}.urdf"
    if shipped.is_file():
        return shipped
    return here.parent / "urdf" / f"{name}.urdf"
