r"""The exercises, in the order of the notes; each answer is computed by armkit itself.

Every exercise gives fixed numbers (``given``), says what shape of answer it wants, computes
the accepted answers with armkit (``expected``: several when several are right, e.g. both
elbows) and lists common mistakes as the values they would produce (``mistakes``), so that a
wrong answer can be named.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..estimation import ekf_update, kf_predict
from ..models.dh import DHLink, DHRobot
from ..robot import Robot
from ..spatial import SE3, SO3


@dataclass(frozen=True)
class Exercise:
    """One exercise (see the module docstring)."""

    statement: str
    given: dict[str, Any]
    answer_format: str
    solve: Callable[..., list[Any]]
    wrong: Callable[..., list[tuple[str, Any]]] = lambda **g: []
    hint: str = ""
    atol: float = 1e-6
    praise: str = "right."

    def expected(self) -> list[Any]:
        """The accepted answers, computed by armkit from the given numbers."""
        return self.solve(**self.given)

    def mistakes(self) -> list[tuple[str, Any]]:
        """(what the mistake is, the value it gives) for each known mistake."""
        return self.wrong(**self.given)


def _skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _two_link(a1: float, a2: float):
    return DHRobot([DHLink(a=a1), DHLink(a=a2)], name="two_link")


def _two_link_ik(a1, a2, x, y):
    robot = Robot.from_dh(_two_link(a1, a2))
    return [s.q for s in robot.ik_analytic(SE3.Trans(x, y, 0.0))]


def _two_link_m(a1, a2, q1, q2):
    J = Robot.from_dh(_two_link(a1, a2)).jacobian([q1, q2])[:2]  # the planar (x, y) rows
    return math.sqrt(np.linalg.det(J @ J.T))


_RPY = {"roll": 0.3, "pitch": -0.5, "yaw": 1.1}
_TAB = {"xyz": [0.5, 0.0, 0.2], "rpy": [0.0, 0.0, math.pi / 2]}
_TBC = {"xyz": [0.1, 0.3, 0.0], "rpy": [math.pi / 6, 0.0, 0.0]}


def _T(d):
    return SE3.from_xyz_rpy(d["xyz"], d["rpy"]).as_matrix()


EXERCISES: dict[str, Exercise] = {
    "rotation_z": Exercise(
        "The 3x3 rotation matrix Rz(theta) about the z axis.",
        {"theta": 0.4},
        "a 3x3 matrix",
        lambda theta: [SO3.Rz(theta).as_matrix()],
        lambda theta: [
            (
                "the transpose (the rotation by -theta): the minus sign belongs above the "
                "diagonal, R = [cos -sin 0; sin cos 0; 0 0 1]",
                SO3.Rz(-theta).as_matrix(),
            ),
            ("theta read in degrees", SO3.Rz(math.radians(theta)).as_matrix()),
            ("a rotation about x", SO3.Rx(theta).as_matrix()),
            ("a rotation about y", SO3.Ry(theta).as_matrix()),
        ],
        "Angles are in radians; the columns of R are the rotated frame's axes.",
    ),
    "compose": Exercise(
        "T_a_c from T_a_b and T_b_c (4x4 homogeneous transforms, given as xyz [m] and RPY "
        "[rad]: T = Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)).",
        {"T_a_b": _TAB, "T_b_c": _TBC},
        "a 4x4 matrix",
        lambda T_a_b, T_b_c: [_T(T_a_b) @ _T(T_b_c)],
        lambda T_a_b, T_b_c: [
            (
                "the product in the other order, T_b_c T_a_b: composition is not commutative, "
                "and the inner frame names must cancel (a_b then b_c)",
                _T(T_b_c) @ _T(T_a_b),
            ),
            ("T_a_b inverted", np.linalg.inv(_T(T_a_b)) @ _T(T_b_c)),
        ],
        "Read the product from the left: T_a_c = T_a_b T_b_c.",
    ),
    "rotate_vector": Exercise(
        "Rotate v by R = Rz(yaw) Ry(pitch) Rx(roll) (answer R v). Its length should not "
        "change (the notes' exercise 1: ||R v|| = sqrt(vᵀ Rᵀ R v) = ||v||).",
        {**_RPY, "v": [1.0, 2.0, -0.5]},
        "a 3-vector",
        lambda roll, pitch, yaw, v: [SO3.from_rpy(roll, pitch, yaw).as_matrix() @ v],
        lambda roll, pitch, yaw, v: [
            ("Rᵀ v (the inverse rotation)", SO3.from_rpy(roll, pitch, yaw).as_matrix().T @ v),
            (
                "the rotations in XYZ order, Rx Ry Rz",
                (SO3.Rx(roll) @ SO3.Ry(pitch) @ SO3.Rz(yaw)).as_matrix() @ v,
            ),
            ("v itself", v),
        ],
        "RPY here is R = Rz(yaw) Ry(pitch) Rx(roll) (ZYX, as URDF).",
    ),
    "rpy_to_matrix": Exercise(
        "The rotation matrix of roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll).",
        dict(_RPY),
        "a 3x3 matrix",
        lambda roll, pitch, yaw: [SO3.from_rpy(roll, pitch, yaw).as_matrix()],
        lambda roll, pitch, yaw: [
            (
                "the XYZ order, Rx(roll) Ry(pitch) Rz(yaw)",
                (SO3.Rx(roll) @ SO3.Ry(pitch) @ SO3.Rz(yaw)).as_matrix(),
            ),
            ("the transpose", SO3.from_rpy(roll, pitch, yaw).as_matrix().T),
            ("angles read in degrees", SO3.from_rpy(*np.radians([roll, pitch, yaw])).as_matrix()),
        ],
        "Yaw (about z) is applied last, on the left.",
    ),
    "angle_axis": Exercise(
        "The angle theta (in [0, pi]) and unit axis k of R (the eigenvector of eigenvalue 1, "
        "theta from trace R = 1 + 2 cos theta). Answer [theta, kx, ky, kz].",
        {"R": SO3.from_angle_axis(2.0, [1.0, 2.0, 2.0]).as_matrix().round(12).tolist()},
        "a 4-vector [theta, kx, ky, kz]",
        lambda R: [np.r_[SO3(R).as_angle_axis()[0], SO3(R).as_angle_axis()[1]]],
        lambda R: [
            (
                "the axis of the inverse rotation: the sign of k comes from the skew part, "
                "k ~ [R32 - R23, R13 - R31, R21 - R12]",
                np.r_[SO3(R).as_angle_axis()[0], -SO3(R).as_angle_axis()[1]],
            ),
            (
                "theta in degrees",
                np.r_[math.degrees(SO3(R).as_angle_axis()[0]), SO3(R).as_angle_axis()[1]],
            ),
        ],
        "Normalise k to unit length.",
        atol=1e-5,
    ),
    "incremental_rotation": Exercise(
        "R(t + dt) to first order, for a body turning at omega (in its own frame {B}): the "
        "notes' exercise 2, R(t + dt) ≈ R(t) (I + dt [omega]x).",
        {**_RPY, "omega": [0.2, -0.1, 0.5], "dt": 0.05},
        "a 3x3 matrix",
        lambda roll, pitch, yaw, omega, dt: [
            SO3.from_rpy(roll, pitch, yaw).as_matrix() @ (np.eye(3) + dt * _skew(omega))
        ],
        lambda roll, pitch, yaw, omega, dt: [
            (
                "omega taken in the world frame, (I + dt [omega]x) R(t)",
                (np.eye(3) + dt * _skew(omega)) @ SO3.from_rpy(roll, pitch, yaw).as_matrix(),
            ),
            (
                "the exact rotation R(t) exp(dt [omega]x); the exercise asks for the first-order "
                "term of the series",
                (SO3.from_rpy(roll, pitch, yaw) @ SO3.exp(dt * np.asarray(omega))).as_matrix(),
            ),
        ],
        "Keep the first two terms of exp(dt [omega]x) = I + dt [omega]x + ...",
    ),
    "velocity_transform": Exercise(
        "The notes' worked example: {B} sits in {C} at C_R_B = Rz(pi/4), C_t_B = [0, 3, 0]; "
        "its spatial velocity in {B} is B_v = [v; omega]. Give C_v = [v; omega] in {C}.",
        {
            "C_R_B": SO3.Rz(math.pi / 4).as_matrix().tolist(),
            "C_t_B": [0.0, 3.0, 0.0],
            "B_v": [-math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0, 0.0, 1.0],
        },
        "a 6-vector [vx, vy, vz, wx, wy, wz]",
        lambda C_R_B, C_t_B, B_v: [
            SE3.from_rotation_translation(C_R_B, C_t_B).adjoint() @ np.asarray(B_v)
        ],
        lambda C_R_B, C_t_B, B_v: [
            (
                "both halves rotated but the [t]x R omega term left out (that is the transform of "
                "a velocity between frames with the same origin)",
                np.kron(np.eye(2), np.asarray(C_R_B)) @ np.asarray(B_v),
            ),
        ],
        "v_C = R v_B + t x (R omega_B), omega_C = R omega_B (the adjoint of C_T_B).",
    ),
    "turning_radius": Exercise(
        "The turning radius R_B of the bicycle model with wheelbase L and steering angle "
        "gamma (the ICR is where the wheel axles meet).",
        {"L": 2.5, "gamma": 0.3},
        "a number [m]",
        lambda L, gamma: [L / math.tan(gamma)],
        lambda L, gamma: [
            (
                "L / sin(gamma): that is the distance from the ICR to the front wheel",
                L / math.sin(gamma),
            ),
            ("L tan(gamma)", L * math.tan(gamma)),
            ("gamma read in degrees", L / math.tan(math.radians(gamma))),
        ],
        "R_B = L / tan(gamma), and the heading rate is v / R_B.",
    ),
    "kalman_1d_dead_reckoning": Exercise(
        "Exercise 4.1: one prediction step of dead reckoning on a line, x<k+1> = x<k> + δd + "
        "v_d with var(v_d) = σd². Answer [x_pred, P_pred].",
        {"x": 1.0, "P": 0.04, "delta_d": 0.5, "sigma_d": 0.1},
        "a 2-vector [x_pred, P_pred]",
        lambda x, P, delta_d, sigma_d: [_kf1(x, P, delta_d, sigma_d**2)],
        lambda x, P, delta_d, sigma_d: [
            (
                "sigma_d added instead of its square: P grows by the variance σd²",
                [x + delta_d, P + sigma_d],
            ),
            (
                "P left unchanged: without a measurement the uncertainty only grows",
                [x + delta_d, P],
            ),
        ],
        "x_pred = x + δd, P_pred = P + σd².",
    ),
    "kalman_1d_localisation": Exercise(
        "Exercise 4.2: the update step with a landmark at x_i and the sensor z = x_i - x_v + "
        "w_r, var(w_r) = σr². Answer [x, P] after the update.",
        {"x_pred": 1.5, "P_pred": 0.05, "x_i": 4.0, "z": 2.4, "sigma_r": 0.2},
        "a 2-vector [x, P]",
        lambda x_pred, P_pred, x_i, z, sigma_r: [
            _kf1_update(x_pred, P_pred, z, x_i - x_pred, -1.0, sigma_r**2)
        ],
        lambda x_pred, P_pred, x_i, z, sigma_r: [
            (
                "the innovation's sign flipped (H = -1 here: z falls as x_v grows)",
                _kf1_update(x_pred, P_pred, z, x_i - x_pred, 1.0, sigma_r**2),
            ),
            (
                "sigma_r used instead of its square in S",
                _kf1_update(x_pred, P_pred, z, x_i - x_pred, -1.0, sigma_r),
            ),
        ],
        "v = z - (x_i - x_pred), S = P_pred + σr², K = -P_pred / S with H = -1 "
        "(the notes write it with the sign folded into v).",
    ),
    "dh_2link_fk": Exercise(
        "Exercise 5: the end-effector position (x, y) of the 2-link planar arm with link "
        "lengths a1, a2 at joint angles q1, q2.",
        {"a1": 0.8, "a2": 0.5, "q1": 0.3, "q2": 0.7},
        "a 2-vector [x, y] [m]",
        lambda a1, a2, q1, q2: [_two_link(a1, a2).fk([q1, q2]).translation[:2]],
        lambda a1, a2, q1, q2: [
            (
                "the second link at angle q2 from the x axis; it is at q1 + q2 (its joint turns "
                "relative to link 1)",
                [a1 * math.cos(q1) + a2 * math.cos(q2), a1 * math.sin(q1) + a2 * math.sin(q2)],
            ),
            (
                "the angles read in degrees",
                _two_link(a1, a2).fk(np.radians([q1, q2])).translation[:2],
            ),
            ("x and y swapped", _two_link(a1, a2).fk([q1, q2]).translation[1::-1]),
        ],
        "x = a1 cos q1 + a2 cos(q1 + q2), y = a1 sin q1 + a2 sin(q1 + q2).",
    ),
    "dh_2link_ik": Exercise(
        "Exercise 5 (inverse): joint angles (q1, q2) that put the 2-link arm's end effector "
        "at (x, y). Either elbow is right.",
        {"a1": 0.8, "a2": 0.5, "x": 0.9, "y": 0.4},
        "a 2-vector [q1, q2] [rad]",
        _two_link_ik,
        lambda a1, a2, x, y: [
            ("a right answer in degrees", np.degrees(q)) for q in _two_link_ik(a1, a2, x, y)
        ],
        "cos q2 = (x² + y² - a1² - a2²) / (2 a1 a2); q1 = atan2(y, x) - atan2(a2 sin q2, "
        "a1 + a2 cos q2).",
    ),
    "manipulability_2link": Exercise(
        "The manipulability m = sqrt(det(J Jᵀ)) of the 2-link arm's 2x2 position Jacobian at "
        "(q1, q2).",
        {"a1": 0.8, "a2": 0.5, "q1": 0.3, "q2": 0.7},
        "a number",
        lambda a1, a2, q1, q2: [_two_link_m(a1, a2, q1, q2)],
        lambda a1, a2, q1, q2: [
            ("det(J Jᵀ) without the square root", _two_link_m(a1, a2, q1, q2) ** 2),
        ],
        "For this arm det J = a1 a2 sin q2, so m = |a1 a2 sin q2|: zero when the arm is "
        "straight or folded.",
    ),
}


def _kf1(x, P, u, V):
    xp, Pp = kf_predict([x], [[P]], [[1.0]], [[V]], G=[[1.0]], u=[u])
    return [float(xp[0]), float(Pp[0, 0])]


def _kf1_update(x, P, z, z_hat, H, W):
    xn, Pn, *_ = ekf_update([x], [[P]], [z], [z_hat], [[H]], [[W]])
    return [float(xn[0]), float(Pn[0, 0])]
