"""The pairs a robot without an SRDF does not check (armkit.collision.allowed).

Checked against what the pairs do in configurations the method never saw: other seeds, and
the corners of the joint box, with Pinocchio's own forward kinematics and coal on the meshes.
"""

import itertools
import json
import re

import numpy as np
import pinocchio as pin
import pytest

from armkit import Robot
from armkit.collision import CollisionModel, allowed
from armkit.collision.model import _adjacent
from armkit.models.model import KinematicModel

DH = ["puma560", "kr5", "stanford"]


def every_pair(cm):
    """Every pair of geometries on bodies not joined by one joint: what could be checked."""
    n, model = len(cm.geometry_links), cm.km.model
    joint = [o.parentJoint for o in cm.geometry.geometryObjects]
    return [
        (i, j)
        for i in range(n)
        for j in range(i + 1, n)
        if not _adjacent(model, joint[i], joint[j])
    ]


def hits(cm, pairs, Q, margin=0.0):
    """(len(Q), len(pairs)) bool: each pair in collision on the meshes at each q (coal), or
    closer than ``margin``."""
    geom = pin.GeometryModel()
    for o in cm.geometry.geometryObjects:
        geom.addGeometryObject(o)
    for i, j in pairs:
        geom.addCollisionPair(pin.CollisionPair(i, j))
    model, data, gdata = cm.km.model, cm.km.model.createData(), geom.createData()
    for request in gdata.collisionRequests:
        request.security_margin = margin
    out = []
    for q in Q:
        pin.computeCollisions(model, data, geom, gdata, q, False)
        out.append([r.isCollision() for r in gdata.collisionResults])
    return np.array(out, dtype=bool)


def box_samples(robot, n, seed):
    """n random configurations and every corner of the joint box (limits, ±π if continuous)."""
    lo = np.where(np.isfinite(robot.qlim[0]), robot.qlim[0], -np.pi)
    hi = np.where(np.isfinite(robot.qlim[1]), robot.qlim[1], np.pi)
    rng = np.random.default_rng(seed)
    corners = np.array(list(itertools.product(*zip(lo, hi, strict=True))))
    return np.vstack([lo + rng.random((n, robot.nq)) * (hi - lo), corners])


@pytest.mark.parametrize("name", DH)
def test_no_pair_seen_colliding_is_disabled_unless_it_always_collides(name):
    robot = Robot.load(name)
    cm = robot.collision
    assert robot.srdf_path is None and cm.sampled.proven
    disabled = set(every_pair(cm)) - set(cm.pair_indices)
    always = {
        (cm.geometry_links.index(a), cm.geometry_links.index(b)) for a, b in cm.sampled.always
    }
    Q = box_samples(robot, 3000, seed=99)
    seen = hits(cm, sorted(disabled), Q).any(axis=0)
    for pair, hit in zip(sorted(disabled), seen, strict=True):
        assert not hit or pair in always, f"{pair} collides somewhere but was disabled"


@pytest.mark.parametrize("name", DH)
def test_pairs_proven_apart_keep_their_spheres_apart(name):
    """Pinocchio's FK places every sphere of each proven pair apart everywhere sampled."""
    robot = Robot.load(name)
    cm = robot.collision
    sm, model = cm.spheres, robot.model.model
    apart = allowed.unneeded(cm)[1]  # as geometry indices (from the cache)
    assert len(apart) == len(cm.sampled.never) > 0
    data = model.createData()
    for q in box_samples(robot, 2000, seed=98):
        pin.forwardKinematics(model, data, q)
        world = np.array(
            [data.oMi[int(j)].act(c) for j, c in zip(sm.joint, sm.centres, strict=True)]
        )
        for ga, gb in apart:
            ia, ib = np.flatnonzero(sm.owner == ga), np.flatnonzero(sm.owner == gb)
            gaps = np.linalg.norm(world[ia][:, None] - world[ib][None], axis=2)
            assert (gaps > sm.radii[ia][:, None] + sm.radii[ib][None]).all()


def test_always_pairs_collide_in_new_samples_and_proofs_fail_for_pairs_that_meet():
    robot = Robot.load("kr5")
    cm = robot.collision
    always = [
        (cm.geometry_links.index(a), cm.geometry_links.index(b)) for a, b in cm.sampled.always
    ]
    assert always  # the KR5's wrist housings overlap by construction
    assert hits(cm, always, box_samples(robot, 500, seed=97), allowed.TOUCHING).all()
    for ga, gb in cm.pair_indices:  # still checked: not provable
        assert not allowed.proven_apart(cm, ga, gb)


def test_the_result_is_cached_per_urdf_and_recomputed_when_it_changes(tmp_path, monkeypatch):
    monkeypatch.setenv("ARMKIT_CACHE_DIR", str(tmp_path))
    robot = Robot.load("puma560")
    first = CollisionModel(robot.model)
    removed = first.disable_unneeded_pairs()
    (entry,) = (tmp_path / "allowed-pairs").glob("*.json")
    assert entry.stem == allowed.digest(first)

    def recomputed(*args):
        raise AssertionError("computed again")

    with monkeypatch.context() as m:  # from the cache: nothing is computed
        m.setattr(allowed, "always_colliding", recomputed)
        m.setattr(allowed, "proven_apart", recomputed)
        again = CollisionModel(robot.model)
        assert again.disable_unneeded_pairs() == removed
        assert again.pair_indices == first.pair_indices
    # another URDF (a wider limit on one joint): another digest, so computed again
    lower = re.search(r'lower="([^"]+)"', robot.model.urdf)
    text = robot.model.urdf.replace(lower[0], f'lower="{float(lower[1]) - 0.1!r}"', 1)
    assert allowed.digest(CollisionModel(KinematicModel(text))) != entry.stem
    entry.write_text("{not json")  # a damaged entry is computed again and rewritten
    fresh = CollisionModel(robot.model)
    assert fresh.disable_unneeded_pairs() == removed
    assert json.loads(entry.read_text())["apart"] == [list(p) for p in allowed.unneeded(fresh)[1]]


def test_write_srdf_saves_them_for_moveit_and_reads_back_the_same_pairs(tmp_path):
    robot = Robot.load("kr5")
    cm = robot.collision
    path = cm.write_srdf(tmp_path / "kr5.srdf")
    text = path.read_text()
    assert 'reason="Always"' in text and 'reason="Never"' in text and 'reason="Adjacent"' in text
    back = CollisionModel(robot.model, srdf=str(path))
    assert sorted(back.pairs) == sorted(cm.pairs)
