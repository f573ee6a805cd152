"""IKResult behaves as the frozen dataclass it documents (its methods are written by hand)."""

import dataclasses
import pickle

import numpy as np
import pytest

from armkit import Robot
from armkit.ik import IKResult


@pytest.fixture(scope="module")
def result():
    r = Robot.load("ur5_dh")
    return r.ik(r.fk([0.3, -1.1, 1.2, -0.4, 0.9, 0.2]), r.neutral())


def test_fields_and_replace(result):
    names = [f.name for f in dataclasses.fields(result)]
    assert names == ["q", "success", "position_error", "rotation_error", "iterations",
                     "restarts", "reason", "duration", "collisions"]  # fmt: skip
    other = dataclasses.replace(result, collisions=(("link_1", "table"),))
    assert other.collisions == (("link_1", "table"),) and other.q is result.q
    assert dataclasses.replace(result) == result


def test_frozen(result):
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.success = False
    with pytest.raises(dataclasses.FrozenInstanceError):
        del result.reason
    with pytest.raises(ValueError, match="read-only"):
        result.q[0] = 1.0


def test_equality_compares_every_field(result):
    copy = pickle.loads(pickle.dumps(result))
    assert copy == result and copy is not result
    assert dataclasses.replace(result, q=result.q + 1e-12) != result
    assert dataclasses.replace(result, iterations=result.iterations + 1) != result
    assert result != "IKResult" and result != dataclasses.astuple(result)
    with pytest.raises(TypeError):
        hash(result)


def test_keyword_construction():
    res = IKResult(q=np.zeros(2), success=False, position_error=0.1, rotation_error=0.0,
                   iterations=3, restarts=1, reason="max_iterations", duration=1e-3)  # fmt: skip
    assert res.collisions == () and not res.q.flags.writeable
