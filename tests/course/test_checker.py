"""The exercise checkers: right answers worked by hand are accepted, each known mistake is
named, and malformed answers get a message instead of a traceback."""

import math

import numpy as np
import pytest

from armkit import InvalidInput, course


def given(name):
    return course.exercise(name)["given"]


def by_hand(name):
    """Each answer from the notes' formulas, written out here without armkit."""
    g = given(name)
    if name == "rotation_z":
        c, s = math.cos(g["theta"]), math.sin(g["theta"])
        return [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    if name in ("rpy_to_matrix", "rotate_vector", "incremental_rotation"):
        cr, sr = math.cos(g["roll"]), math.sin(g["roll"])
        cp, sp = math.cos(g["pitch"]), math.sin(g["pitch"])
        cy, sy = math.cos(g["yaw"]), math.sin(g["yaw"])
        Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
        Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
        Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
        R = Rz @ Ry @ Rx
        if name == "rpy_to_matrix":
            return R
        if name == "rotate_vector":
            return R @ np.array(g["v"])
        wx, wy, wz = g["omega"]
        S = np.array([[0, -wz, wy], [wz, 0, -wx], [-wy, wx, 0]])
        return R + g["dt"] * R @ S
    if name == "compose":

        def T(d):
            (x, y, z), (_, _, yaw) = d["xyz"], d["rpy"]
            roll = d["rpy"][0]
            Rz = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0],
                           [0, 0, 1]])  # fmt: skip
            Rx = np.array([[1, 0, 0], [0, math.cos(roll), -math.sin(roll)],
                           [0, math.sin(roll), math.cos(roll)]])  # fmt: skip
            M = np.eye(4)
            M[:3, :3], M[:3, 3] = Rz @ Rx, (x, y, z)  # both given poses have pitch 0
            return M

        return T(g["T_a_b"]) @ T(g["T_b_c"])
    if name == "angle_axis":
        R = np.array(g["R"])
        theta = math.acos((np.trace(R) - 1) / 2)
        k = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        return np.r_[theta, k / np.linalg.norm(k)]
    if name == "velocity_transform":
        return [2, 0, 0, 0, 0, 1]  # the notes' own result
    if name == "turning_radius":
        return g["L"] / math.tan(g["gamma"])
    if name == "kalman_1d_dead_reckoning":
        return [g["x"] + g["delta_d"], g["P"] + g["sigma_d"] ** 2]
    if name == "kalman_1d_localisation":
        v = g["z"] - (g["x_i"] - g["x_pred"])
        S = g["P_pred"] + g["sigma_r"] ** 2
        K = -g["P_pred"] / S  # H = -1
        return [g["x_pred"] + K * v, g["P_pred"] - g["P_pred"] ** 2 / S]
    if name in ("dh_2link_fk", "manipulability_2link"):
        a1, a2, q1, q2 = g["a1"], g["a2"], g["q1"], g["q2"]
        if name == "manipulability_2link":
            return abs(a1 * a2 * math.sin(q2))
        return [a1 * math.cos(q1) + a2 * math.cos(q1 + q2),
                a1 * math.sin(q1) + a2 * math.sin(q1 + q2)]  # fmt: skip
    if name == "dh_2link_ik":
        a1, a2, x, y = g["a1"], g["a2"], g["x"], g["y"]
        q2 = math.acos((x * x + y * y - a1 * a1 - a2 * a2) / (2 * a1 * a2))
        q1 = math.atan2(y, x) - math.atan2(a2 * math.sin(q2), a1 + a2 * math.cos(q2))
        return [q1, q2]
    raise AssertionError(f"no hand solution for {name}")


@pytest.mark.parametrize("name", course.exercises())
def test_the_hand_worked_answer_is_accepted(name):
    fb = course.check(name, by_hand(name))
    assert fb and fb.correct, fb.message


@pytest.mark.parametrize("name", course.exercises())
def test_each_known_mistake_is_named(name):
    from armkit.course.catalogue import EXERCISES

    for mistake, value in EXERCISES[name].mistakes():
        fb = course.check(name, value)
        assert not fb and mistake in fb.message


@pytest.mark.parametrize("name", course.exercises())
def test_malformed_answers_get_a_message_not_a_traceback(name):
    for bad in ("forty-two", [1.0] * 17, [float("nan")] * np.size(by_hand(name)), None, {}):
        fb = course.check(name, bad)
        assert not fb.correct and "answer" in fb.message and "Expected" in fb.message
    off = np.asarray(by_hand(name), float) + 0.37
    fb = course.check(name, off)
    assert not fb and "off by up to" in fb.message


def test_both_elbows_are_right_and_the_exercises_are_listed():
    g = given("dh_2link_ik")
    q1, q2 = by_hand("dh_2link_ik")
    other = [q1 + 2 * math.atan2(0.5 * math.sin(q2), 0.8 + 0.5 * math.cos(q2)), -q2]
    assert course.check("dh_2link_ik", other)
    x = g["a1"] * math.cos(other[0]) + g["a2"] * math.cos(other[0] + other[1])
    assert x == pytest.approx(g["x"])
    info = course.exercise("velocity_transform")
    assert info["statement"] and "6-vector" in info["answer"]
    assert "✘" in repr(course.check("turning_radius", 1.0))
    assert "✔" in course.check("turning_radius", by_hand("turning_radius"))._repr_markdown_()
    with pytest.raises(InvalidInput, match="dh_2link_fk"):
        course.check("dh_2link", [0, 0])
