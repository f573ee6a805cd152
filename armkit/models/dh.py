r"""Denavit-Hartenberg tables: :class:`DHLink` and :class:`DHRobot`.

Standard DH (Denavit & Hartenberg 1955; Corke, *RVC* §7.1):

.. math:: A_j = R_z(\theta_j)\, T_z(d_j)\, T_x(a_j)\, R_x(\alpha_j)

Modified DH (Craig, *Introduction to Robotics*, §3.4), where :math:`a, \alpha` describe the link
*before* joint j:

.. math:: A_j = R_x(\alpha_{j-1})\, T_x(a_{j-1})\, R_z(\theta_j)\, T_z(d_j)

The joint variable is ``q + offset`` (``-q + offset`` when ``flip``), in θ for a revolute joint
and in d for a prismatic one. :meth:`DHRobot.fk` is a plain NumPy product
``base · A_1 ⋯ A_n · tool``, written independently of the URDF/Pinocchio path so the two can be
tested against each other.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_vector
from ..errors import InvalidInput
from ..spatial import SE3
from ..spatial.se3 import as_se3
from .urdf import dh_to_urdf


def _finite(value: object, name: str, where: str) -> float:
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError) as e:
        raise InvalidInput(f"{where}: {name} must be a number, got {value!r}") from e
    if not math.isfinite(v):
        raise InvalidInput(f"{where}: {name} must be finite, got {v}")
    return v


@dataclass(frozen=True, eq=True)
class DHLink:
    """One row of a DH table. All arguments are keyword-only.

    Args:
        theta: Constant joint angle [rad] of a prismatic joint (for a revolute joint θ is the
            joint variable; use ``offset`` for a constant angle).
        d: Link offset along z [m] (for a prismatic joint d is the variable; use ``offset``).
        a: Link length along x [m].
        alpha: Link twist about x [rad].
        offset: Constant added to the joint variable (θ for "R", d for "P") [rad or m].
        joint: ``"R"`` (revolute) or ``"P"`` (prismatic).
        flip: The joint turns (slides) the other way: the variable is ``-q + offset``.
        qlim: ``(lower, upper)`` joint limits [rad or m], lower < upper. ``None`` for a
            revolute joint means unlimited (a continuous joint); prismatic joints need limits.
        qd_max: Optional joint speed limit [rad/s or m/s], written to the URDF.
        m: Optional link mass [kg].
        r: Optional centre of mass (3,) in the link frame [m].
        I: Optional inertia about the centre of mass in the link frame, as
            ``(Ixx, Iyy, Izz)`` or ``(Ixx, Iyy, Izz, Ixy, Iyz, Ixz)`` [kg m²].
    """

    theta: float = 0.0
    d: float = 0.0
    a: float = 0.0
    alpha: float = 0.0
    offset: float = 0.0
    joint: str = "R"
    flip: bool = False
    qlim: tuple[float, float] | None = None
    qd_max: float | None = None
    m: float | None = None
    r: tuple[float, float, float] | None = None
    I: tuple[float, ...] | None = None

    def __init__(
        self,
        *,
        theta: float = 0.0,
        d: float = 0.0,
        a: float = 0.0,
        alpha: float = 0.0,
        offset: float = 0.0,
        joint: str = "R",
        flip: bool = False,
        qlim: Sequence[float] | None = None,
        qd_max: float | None = None,
        m: float | None = None,
        r: Sequence[float] | None = None,
        I: Sequence[float] | None = None,
    ):
        where = "DHLink"
        set_ = object.__setattr__
        if joint not in ("R", "P"):
            raise InvalidInput(
                f"{where}: joint must be 'R' (revolute) or 'P' (prismatic), got {joint!r}"
            )
        if not isinstance(flip, (bool, np.bool_)):
            raise InvalidInput(f"{where}: flip must be True or False, got {flip!r}")
        theta_v = _finite(theta, "theta", where)
        d_v = _finite(d, "d", where)
        if joint == "R" and theta_v != 0.0:
            raise InvalidInput(
                f"{where}: theta is the variable of a revolute joint and must be 0, got {theta_v}; "
                "put a constant angle in offset"
            )
        if joint == "P" and d_v != 0.0:
            raise InvalidInput(
                f"{where}: d is the variable of a prismatic joint and must be 0, got {d_v}; "
                "put a constant length in offset"
            )
        set_(self, "theta", theta_v)
        set_(self, "d", d_v)
        set_(self, "a", _finite(a, "a", where))
        set_(self, "alpha", _finite(alpha, "alpha", where))
        set_(self, "offset", _finite(offset, "offset", where))
        set_(self, "joint", joint)
        set_(self, "flip", bool(flip))
        if qlim is None:
            if joint == "P":
                raise InvalidInput(
                    f"{where}: a prismatic joint needs qlim=(lower, upper) in metres"
                )
            set_(self, "qlim", None)
        else:
            try:
                lo_raw, hi_raw = qlim
            except (TypeError, ValueError) as e:
                raise InvalidInput(f"{where}: qlim must be (lower, upper), got {qlim!r}") from e
            lo = _finite(lo_raw, "qlim lower", where)
            hi = _finite(hi_raw, "qlim upper", where)
            if not lo < hi:
                raise InvalidInput(f"{where}: qlim must have lower < upper, got ({lo}, {hi})")
            set_(self, "qlim", (lo, hi))
        if qd_max is not None:
            v = _finite(qd_max, "qd_max", where)
            if v <= 0:
                raise InvalidInput(f"{where}: qd_max must be > 0, got {v}")
            qd_max = v
        set_(self, "qd_max", qd_max)
        if m is not None:
            mv = _finite(m, "m", where)
            if mv < 0:
                raise InvalidInput(f"{where}: mass m must be >= 0, got {mv}")
            m = mv
        set_(self, "m", m)
        set_(self, "r", None if r is None else tuple(as_vector(r, 3, f"{where}: r").tolist()))
        if I is not None:
            Iv = as_vector(I, None, f"{where}: I")
            if Iv.shape[0] not in (3, 6):
                raise InvalidInput(
                    f"{where}: I must be (Ixx, Iyy, Izz) or 6 values, got {Iv.shape[0]}"
                )
            I = tuple(Iv.tolist())
        set_(self, "I", I)

    @property
    def is_revolute(self) -> bool:
        """True for a revolute joint."""
        return self.joint == "R"

    @property
    def is_continuous(self) -> bool:
        """True for a revolute joint without limits."""
        return self.joint == "R" and self.qlim is None

    def variable(self, q: float) -> float:
        """The DH joint variable (θ for R, d for P) for joint coordinate ``q``."""
        return (-q if self.flip else q) + self.offset

    def A(self, q: float, mdh: bool = False) -> np.ndarray:
        """The 4x4 link transform for joint coordinate ``q`` (standard or modified DH)."""
        v = self.variable(q)
        theta, d = (v, self.d) if self.joint == "R" else (self.theta, v)
        ct, st = math.cos(theta), math.sin(theta)
        ca, sa = math.cos(self.alpha), math.sin(self.alpha)
        a = self.a
        if not mdh:
            return np.array(
                [
                    [ct, -st * ca, st * sa, a * ct],
                    [st, ct * ca, -ct * sa, a * st],
                    [0.0, sa, ca, d],
                    [0.0, 0.0, 0.0, 1.0],
                ]
            )
        return np.array(
            [
                [ct, -st, 0.0, a],
                [st * ca, ct * ca, -sa, -d * sa],
                [st * sa, ct * sa, ca, d * ca],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )


class DHRobot:
    """A serial robot described by a DH table.

    Args:
        links: The DH rows, base to tip.
        name: Robot name (used for the URDF and in messages).
        mdh: True for modified (Craig) DH, False for standard DH.
        base: ``T_world_link0``, the pose of DH frame 0 in the world.
        tool: ``T_linkN_tool``, the tool frame relative to the last DH frame.

    Raises:
        InvalidInput: Empty table, rows that are not :class:`DHLink`, or base/tool that are not
            SE3 (4x4 arrays are accepted and validated).
    """

    def __init__(
        self,
        links: Sequence[DHLink],
        *,
        name: str = "dh_robot",
        mdh: bool = False,
        base: SE3 | None = None,
        tool: SE3 | None = None,
    ):
        if isinstance(links, (str, bytes, DHLink)) or not hasattr(links, "__iter__"):
            raise InvalidInput(
                f"DHRobot takes a sequence of DHLink rows, got {type(links).__name__}"
            )
        try:
            links = tuple(links)
        except TypeError as e:
            raise InvalidInput(
                f"DHRobot takes a sequence of DHLink rows, got {type(links).__name__}"
            ) from e
        if not links:
            raise InvalidInput("DHRobot needs at least one DHLink")
        for i, link in enumerate(links):
            if not isinstance(link, DHLink):
                raise InvalidInput(f"DHRobot: row {i} must be a DHLink, got {type(link).__name__}")
        if not isinstance(name, str) or not name or not all(c.isalnum() or c in "_-" for c in name):
            raise InvalidInput(
                f"DHRobot: name must be a non-empty [A-Za-z0-9_-] string, got {name!r}"
            )
        self.links: tuple[DHLink, ...] = links
        self.name = name
        self.mdh = bool(mdh)
        self.base = _as_se3(base, "base")
        self.tool = _as_se3(tool, "tool")

    # ----------------------------------------------------------------- properties
    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.links)

    @property
    def joint_types(self) -> str:
        """Joint types as a string, e.g. ``"RRPRRR"``."""
        return "".join(link.joint for link in self.links)

    @property
    def qlim(self) -> np.ndarray:
        """(2, n) array of lower and upper limits; ±inf for continuous joints."""
        lo = [link.qlim[0] if link.qlim else -np.inf for link in self.links]
        hi = [link.qlim[1] if link.qlim else np.inf for link in self.links]
        return np.array([lo, hi])

    # ----------------------------------------------------------------- kinematics
    def _q(self, q: ArrayLike) -> np.ndarray:
        return as_vector(q, self.n, "q")

    def fk(self, q: ArrayLike) -> SE3:
        """Tool pose ``base · A_1(q_1) ⋯ A_n(q_n) · tool`` as a plain NumPy product.

        Raises:
            InvalidInput: ``q`` is not a finite (n,) vector.
        """
        qv = self._q(q)
        T = self.base.as_matrix()
        for link, qi in zip(self.links, qv, strict=True):
            T = T @ link.A(float(qi), self.mdh)
        return SE3._trusted(T @ self.tool.as_matrix())

    def fk_all(self, q: ArrayLike) -> list[SE3]:
        """Poses of DH frames 0..n in the world (n + 1 poses; the tool is not included)."""
        qv = self._q(q)
        T = self.base.as_matrix()
        out = [SE3._trusted(T.copy())]
        for link, qi in zip(self.links, qv, strict=True):
            T = T @ link.A(float(qi), self.mdh)
            out.append(SE3._trusted(T.copy()))
        return out

    def to_urdf(self) -> str:
        """The URDF text of this robot (see :func:`armkit.models.urdf.dh_to_urdf`)."""
        return dh_to_urdf(self)

    # ----------------------------------------------------------------- display
    def table(self) -> str:
        """The DH table as text, as the textbooks print it."""
        fmt = _num
        if self.mdh:
            header = ["j", "a(j-1)", "alpha(j-1)", "theta_j", "d_j", "qlim"]
        else:
            header = ["j", "theta_j", "d_j", "a_j", "alpha_j", "qlim"]
        rows = []
        for j, link in enumerate(self.links, start=1):
            var = f"{'-' if link.flip else ''}q{j}"
            if link.offset:
                var += f" {'+' if link.offset > 0 else '-'} {fmt(abs(link.offset))}"
            theta = var if link.joint == "R" else fmt(link.theta)
            d = var if link.joint == "P" else fmt(link.d)
            if link.qlim is None:
                qlim = "continuous"
            elif link.joint == "R":
                qlim = f"[{math.degrees(link.qlim[0]):.6g}°, {math.degrees(link.qlim[1]):.6g}°]"
            else:
                qlim = f"[{link.qlim[0]:.6g}, {link.qlim[1]:.6g}] m"
            if self.mdh:
                rows.append([str(j), fmt(link.a), fmt(link.alpha), theta, d, qlim])
            else:
                rows.append([str(j), theta, d, fmt(link.a), fmt(link.alpha), qlim])
        widths = [max(len(r[c]) for r in [header, *rows]) for c in range(len(header))]
        line = "+" + "+".join("-" * (w + 2) for w in widths) + "+"

        def render(cells: list[str]) -> str:
            return "| " + " | ".join(c.rjust(w) for c, w in zip(cells, widths, strict=True)) + " |"

        kind = "modified DH (Craig)" if self.mdh else "standard DH"
        out = [f"DHRobot {self.name!r}: {self.n} joints ({self.joint_types}), {kind}", line]
        out += [render(header), line, *(render(r) for r in rows), line]
        if not self.base.isclose(SE3.identity(), atol=0.0):
            out.append(f"base = {self.base!r}")
        if not self.tool.isclose(SE3.identity(), atol=0.0):
            out.append(f"tool = {self.tool!r}")
        return "\n".join(out)

    def __str__(self) -> str:
        return self.table()

    def __repr__(self) -> str:
        kind = "mdh=True" if self.mdh else "mdh=False"
        return f"DHRobot(name={self.name!r}, n={self.n}, joints={self.joint_types!r}, {kind})"


def _num(x: float) -> str:
    """Compact number display; multiples of π/12 are shown as fractions of pi."""
    if x == 0:
        return "0"
    k = x / (math.pi / 12)
    if abs(k - round(k)) < 1e-12 and round(k) != 0:
        f = Fraction(round(k), 12)
        sign = "-" if f < 0 else ""
        f = abs(f)
        num = "" if f.numerator == 1 else f"{f.numerator}"
        s = f"{num}pi" if f.denominator == 1 else f"{num}pi/{f.denominator}"
        return sign + s
    return f"{x:.6g}"


def _as_se3(T: object, name: str) -> SE3:
    return as_se3(T, f"DHRobot: {name}")
