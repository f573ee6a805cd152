"""The C closed forms (native/closedform.cpp) against their Python reference functions.

Both transcribe the same steps: the same solutions, by name and in order, equal to round-off
(the compiled kernel rounds its 3x3 and 4x4 products and hypot differently from NumPy and Python,
and the closed forms amplify it near their singularities), and the
same nearest copy inside the limits. Poses are random, with the singular and unreachable
cases among them; the Puma-type arm also with a base and a tool transform.
"""

import numpy as np
import pytest

import armkit.ik.analytic as analytic
import armkit.ik.copies as copies
from armkit import SE3, DHRobot, Robot
from armkit._native import kernel
from armkit.ik.analytic import closed_form_rows
from armkit.models.library import BUNDLED
from tests.ik.test_closed_form_limits import CASES, with_limits

C = kernel("closedform")
pytestmark = pytest.mark.skipif(
    C is None,
    reason="the compiled closed forms are not in use (not compiled, or ARMKIT_NO_NATIVE is set)",
)


@pytest.fixture
def python_only(monkeypatch):
    """Call ``python_only(fn)`` to run fn on the Python functions instead of the kernel."""

    def run(fn):
        with monkeypatch.context() as m:
            m.setattr(analytic, "_C", None)
            m.setattr(copies, "_C", None)
            return fn()

    return run


def robots():
    puma = BUNDLED["puma560"]()
    placed = DHRobot(
        puma.links,
        name="puma_placed",
        base=SE3.Trans(0.1, -0.2, 0.3) @ SE3.Rx(0.4),
        tool=SE3.Trans(0.0, 0.02, 0.15) @ SE3.Ry(0.3),
    )
    yield "puma560", Robot.from_dh(puma)
    yield "puma_placed", Robot.from_dh(placed)
    yield "ur5_dh", Robot.load("ur5_dh")
    yield "ur5_urdf", Robot.from_urdf(Robot.load("ur5_dh").urdf)


def poses(robot, rng, n):
    """FK of random configurations, then singular ones (q5 = 0), then far out of reach."""
    km = robot.model
    out = [robot.fk(km.random_q(rng))._T for _ in range(n)]
    for _ in range(10):
        q = km.random_q(rng)
        q[4] = 0.0
        out.append(robot.fk(q)._T)
    out.append(SE3.Trans(5.0, 0.0, 0.0)._T)
    return out


@pytest.mark.parametrize("name", ["puma560", "puma_placed", "ur5_dh", "ur5_urdf"])
def test_c_and_python_closed_forms_give_the_same_solutions(name, python_only):
    robot = dict(robots())[name]
    rows = closed_form_rows(robot.model)
    rng = np.random.default_rng(3)
    counts = []
    for M in poses(robot, rng, 300):
        names_c, rows_c = rows(M)
        names_py, rows_py = python_only(lambda M=M: rows(M))
        assert names_c == names_py
        counts.append(len(rows_c))
        for a, b in zip(np.array(rows_c), np.array(rows_py), strict=True):
            # equal to round-off, which the closed forms amplify near their singularities (a
            # stretched arm: acos near ±1), most of all q4 and q6 near the wrist singularity
            # (only their sum is defined at q5 = 0): there by 1 / |sin q5|; both solutions
            # put the tool at the same pose in any case
            s5 = abs(np.sin(a[4]))
            np.testing.assert_allclose(a[[0, 1, 2, 4]], b[[0, 1, 2, 4]], rtol=0, atol=1e-9)
            if s5 > 1e-6:
                np.testing.assert_allclose(a[[3, 5]], b[[3, 5]], rtol=0, atol=1e-12 / s5 + 1e-9)
            np.testing.assert_allclose(robot.fk(a)._T, robot.fk(b)._T, rtol=0, atol=1e-9)
    assert max(counts) == 8 and min(counts) == 0  # generic, and the pose out of reach


@pytest.mark.parametrize("case", sorted(k for k in CASES if not k.startswith("planar")))
def test_c_and_python_pick_the_same_nearest_copy(case, python_only):
    base, qlims = CASES[case]
    robot = Robot.from_dh(with_limits(BUNDLED[base](), qlims, case))
    km, rows = robot.model, closed_form_rows(robot.model)
    rng = np.random.default_rng(5)
    found = 0
    for _ in range(300):
        q = km.random_q(rng)
        ref = km.random_q(rng)
        _, R = rows(robot.fk(q)._T)
        R = [*R, (np.nan,) * km.nq, (np.inf,) * km.nq]  # never chosen
        best_c = copies.nearest_row(km, R, ref)
        best_py = python_only(lambda R=R, ref=ref: copies.nearest_row(km, R, ref))
        assert (best_c is None) == (best_py is None)
        if best_c is not None:
            found += 1
            np.testing.assert_allclose(best_c, best_py, rtol=0, atol=1e-12)
            assert km.within_limits(best_c)
    assert found > 0


def test_the_binding_refuses_malformed_constants_poses_and_rows():
    with pytest.raises(TypeError, match="62"):
        C.ur_rows(np.zeros(5), np.eye(4))
    with pytest.raises(TypeError, match="4, 4"):
        C.puma_rows(np.zeros(40), np.eye(3))
    with pytest.raises(TypeError):  # float32: refused, not silently copied
        C.puma_rows(np.zeros(40), np.eye(4, dtype=np.float32))
    with pytest.raises(TypeError):  # not C-contiguous
        C.puma_rows(np.zeros(40), np.asfortranarray(np.arange(16.0).reshape(4, 4)))
    with pytest.raises(ValueError, match="spec"):
        C.nearest_row([(0.0,) * 6], np.zeros(6), np.zeros((5, 3)))
    with pytest.raises(ValueError, match="6 joint values"):
        C.nearest_row([(0.0, 1.0)], np.zeros(6), np.zeros((6, 3)))
    with pytest.raises(TypeError):
        C.nearest_row([("a",) * 6], np.zeros(6), np.zeros((6, 3)))
