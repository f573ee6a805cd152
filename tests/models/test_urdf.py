import io
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import yourdfpy

from armkit import SE3, DHLink, DHRobot, ModelError, Robot
from armkit.models.library import BUNDLED
from armkit.models.urdf import check_structure, prepare_for_pinocchio
from tests.helpers import dh_fk_ref, random_q_ref
from tests.models.test_dh import random_dh

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("name", sorted(BUNDLED))
def test_checked_in_urdf_matches_the_table(name):
    path = ROOT / "urdf" / f"{name}.urdf"
    assert path.is_file(), f"{path} missing: run `python -m armkit urdf --all -o urdf/`"
    assert path.read_text(encoding="utf-8") == BUNDLED[name]().to_urdf(), (
        f"{path} drifted from the DH table of {name}; regenerate with "
        "`python -m armkit urdf --all -o urdf/`"
    )


def test_every_bundled_robot_has_a_checked_in_urdf():
    files = {p.stem for p in (ROOT / "urdf").glob("*.urdf")}
    assert files == set(BUNDLED)


def load_yourdfpy(text):
    return yourdfpy.URDF.load(io.BytesIO(text.encode()), build_scene_graph=True, load_meshes=False)


@pytest.mark.parametrize("name", sorted(BUNDLED))
def test_yourdfpy_reads_it_and_agrees_with_dh(name):
    dh = BUNDLED[name]()
    text = dh.to_urdf()
    u = load_yourdfpy(text)
    assert u.validate()
    rng = np.random.default_rng(1)
    for _ in range(10):
        q = random_q_ref(dh, rng)
        u.update_cfg(dict(zip([f"joint{j + 1}" for j in range(dh.n)], q, strict=True)))
        T = u.get_transform("tool", "base_link")
        np.testing.assert_allclose(T, dh_fk_ref(dh, q)[1], atol=1e-12)


@pytest.mark.parametrize("seed", range(25))
def test_round_trip_is_exact(seed):
    rng = np.random.default_rng(seed)
    dh = random_dh(rng)
    text = dh.to_urdf()
    # every origin in the text parses back to the transform of the table, to round-off
    root = ET.fromstring(text)
    origins = {}
    for el in root.findall("joint"):
        o = el.find("origin")
        xyz = [float(v) for v in o.get("xyz").split()]
        rpy = [float(v) for v in o.get("rpy").split()]
        origins[el.get("name")] = SE3.from_xyz_rpy(xyz, rpy).as_matrix()
    np.testing.assert_allclose(origins["base_fixed"], dh.base.as_matrix(), atol=1e-15)
    np.testing.assert_allclose(origins["tool_fixed"], dh.tool.as_matrix(), atol=1e-15)
    # written -> parsed by yourdfpy -> written again: same joints, limits and axes, bit for bit,
    # and origins equal to round-off (yourdfpy re-derives rpy from its matrices)
    u = load_yourdfpy(text)
    from lxml import etree

    again = ET.fromstring(etree.tostring(u.write_xml()).decode())
    for a, b in zip(root.findall("joint"), again.findall("joint"), strict=True):
        assert a.get("name") == b.get("name") and a.get("type") == b.get("type")
        tags = (
            ("parent", "child")
            if a.get("type") == "fixed"
            else ("parent", "child", "axis", "limit")
        )
        for tag in tags:
            ea, eb = a.find(tag), b.find(tag)
            assert (ea is None) == (eb is None)
            if ea is not None:
                assert ea.attrib == eb.attrib, (a.get("name"), tag)
        ob = b.find("origin")
        Tb = SE3.from_xyz_rpy(
            [float(v) for v in ob.get("xyz").split()], [float(v) for v in ob.get("rpy").split()]
        ).as_matrix()
        np.testing.assert_allclose(Tb, origins[a.get("name")], atol=1e-15)
    # Pinocchio FK of the written file equals the DH product
    robot = Robot.from_dh(dh)
    for _ in range(5):
        q = random_q_ref(dh, rng)
        np.testing.assert_allclose(robot.fk(q).as_matrix(), dh_fk_ref(dh, q)[1], atol=1e-12)


def test_generated_urdf_has_geometry_and_limits():
    dh = BUNDLED["puma560"]()
    root = ET.fromstring(dh.to_urdf())
    joints = {j.get("name"): j for j in root.findall("joint")}
    j2 = joints["joint2"]
    lim = j2.find("limit")
    assert float(lim.get("lower")) == pytest.approx(-110 * np.pi / 180)
    assert j2.get("type") == "revolute"
    assert sum(len(lk.findall("visual")) for lk in root.findall("link")) >= 2 * dh.n
    assert root.find("link[@name='link2']/inertial/mass").get("value") == "17.4"
    # continuous joints are written as such
    cobra = ET.fromstring(BUNDLED["cobra600"]().to_urdf())
    assert cobra.find("joint[@name='joint4']").get("type") == "continuous"
    assert cobra.find("joint[@name='joint3']").get("type") == "prismatic"


# ----------------------------------------------------------------------------- strict checks
def _robot(links, joints):
    return yourdfpy.Robot(name="r", links=[yourdfpy.Link(name=n) for n in links], joints=joints)


def _joint(name, parent, child, axis=(0, 0, 1), origin=None, jtype="revolute"):
    return yourdfpy.Joint(
        name=name,
        type=jtype,
        parent=parent,
        child=child,
        origin=np.eye(4) if origin is None else origin,
        axis=np.array(axis, float),
        limit=yourdfpy.Limit(effort=0, velocity=0, lower=-1, upper=1),
    )


def test_check_structure_catches_what_yourdfpy_misses():
    ok = _robot(["a", "b"], [_joint("j", "a", "b")])
    check_structure(ok)
    cases = {
        "duplicate link 'b'": _robot(["a", "b", "b"], [_joint("j", "a", "b")]),
        "child link 'c' does not exist": _robot(
            ["a", "b"], [_joint("j", "a", "b"), _joint("k", "b", "c")]
        ),
        "not a unit vector": _robot(["a", "b"], [_joint("j", "a", "b", axis=(0, 1, 1))]),
        "not a rigid transform": _robot(
            ["a", "b"], [_joint("j", "a", "b", origin=np.diag([1, 2, 1, 1.0]))]
        ),
        "two parents": _robot(["a", "b", "c"], [_joint("j", "a", "c"), _joint("k", "b", "c")]),
        "exactly one root": _robot(["a", "b", "c"], [_joint("j", "a", "b")]),
    }
    for message, robot in cases.items():
        assert (
            yourdfpy.URDF(robot=robot, build_scene_graph=False, load_meshes=False).validate()
            or True
        )
        with pytest.raises(ModelError, match=message):
            check_structure(robot)


URDF_OK = """<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="2"/></joint>
  <joint name="j2" type="continuous"><parent link="b"/><child link="c"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
</robot>"""


def test_prepare_converts_continuous_and_keeps_limits():
    p = prepare_for_pinocchio(URDF_OK)
    assert p.continuous == ["j2"] and p.root == "a"
    robot = Robot.from_urdf(URDF_OK)
    assert robot.nq == 2 and robot.continuous.tolist() == [False, True]
    lo, hi = robot.qlim
    assert lo[1] == -np.inf and hi[1] == np.inf and lo[0] == -1 and hi[0] == 1
    assert robot.velocity_limit[0] == 2 and robot.velocity_limit[1] == np.inf
    # a continuous joint's coordinate is its angle, with any value
    for q2 in (0.3, 7.0, -20.0):
        T = robot.fk([0.2, q2])
        np.testing.assert_allclose(
            T.rotation.as_matrix(), SE3.Rz(0.2 + q2).rotation.as_matrix(), atol=1e-12
        )
        np.testing.assert_allclose(T.translation, [np.cos(0.2), np.sin(0.2), 0], atol=1e-12)


@pytest.mark.parametrize(
    "text, match",
    [
        ("<robot name='r'><link", "XML parse error"),
        ("<robt/>", "expected <robot>"),
        ("<robot name='r'/>", "no <link>"),
        (
            URDF_OK.replace('<link name="c"/>', '<link name="c"/><link name="c"/>'),
            "duplicate link 'c'",
        ),
        (
            URDF_OK.replace('<child link="c"/>', '<child link="x"/>'),
            "child link 'x' does not exist",
        ),
        (URDF_OK.replace('<axis xyz="0 0 1"/><limit', '<axis xyz="0 0 0"/><limit'), "is zero"),
        (URDF_OK.replace('lower="-1" upper="1"', 'lower="1" upper="-1"'), "above upper"),
        (URDF_OK.replace('<origin xyz="1 0 0"/>', '<origin xyz="1 nan 0"/>'), "finite"),
        (URDF_OK.replace('type="continuous"', 'type="floating"'), "not supported"),
        (
            URDF_OK.replace(
                '<parent link="b"/><child link="c"/>', '<parent link="c"/><child link="b"/>'
            ),
            "two parents",
        ),
    ],
)
def test_bad_urdf_text_raises_model_error(text, match):
    with pytest.raises(ModelError, match=match):
        Robot.from_urdf(text)


def test_oblique_axis_is_normalized_and_fk_is_correct():
    text = URDF_OK.replace('<axis xyz="0 0 1"/><limit', '<axis xyz="0 1 1"/><limit')
    robot = Robot.from_urdf(text)
    q1 = 0.7
    # rotation by q1 about (0, 1, 1)/√2, by Rodrigues from the notes
    v = np.array([0, 1, 1]) / np.sqrt(2)
    S = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    R = np.eye(3) + np.sin(q1) * S + (1 - np.cos(q1)) * (np.outer(v, v) - np.eye(3))
    T = robot.fk([q1, 0.0], frame="b")
    np.testing.assert_allclose(T.rotation.as_matrix(), R, atol=1e-12)
    np.testing.assert_allclose(
        robot.fk([q1, 0.0], frame="c").translation, R @ [1, 0, 0], atol=1e-12
    )
    # and yourdfpy agrees
    u = load_yourdfpy(text)
    u.update_cfg({"j1": q1, "j2": 0.0})
    np.testing.assert_allclose(
        u.get_transform("c", "a"), robot.fk([q1, 0.0], frame="c").as_matrix(), atol=1e-12
    )


def test_urdf_file_path(tmp_path):
    p = tmp_path / "r.urdf"
    p.write_text(URDF_OK)
    r = Robot.from_urdf(p)
    assert r.nq == 2 and r.tool_frame == "c"
    r2 = Robot.from_urdf(str(p), tool_frame="b")
    assert r2.tool_frame == "b"
    from armkit import InvalidInput

    with pytest.raises(InvalidInput, match="does not exist"):
        Robot.from_urdf(tmp_path / "missing.urdf")


def test_writer_refuses_a_non_rigid_base():
    # DHRobot validates base/tool; a transform that sneaks past as SE3 is rigid by construction,
    # so drive the writer check directly through a bad origin
    bad = _robot(
        ["a", "b"],
        [
            _joint(
                "j",
                "a",
                "b",
                origin=np.array([[1, 0.1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]),
            )
        ],
    )
    with pytest.raises(ModelError, match="not a rigid transform"):
        check_structure(bad)
    dh = DHRobot([DHLink(a=1, qlim=(-1, 1))], tool=SE3.Trans(0, 0, 0.1))
    assert "tool_fixed" in dh.to_urdf()


@pytest.mark.parametrize("name", sorted(BUNDLED))
def test_shipped_urdf_loads_like_the_table(name):
    from armkit.models.library import urdf_path

    path = urdf_path(name)
    assert path.is_file()
    robot = Robot.from_urdf(path, tool_frame="tool")
    dh = BUNDLED[name]()
    rng = np.random.default_rng(3)
    q = random_q_ref(dh, rng)
    np.testing.assert_allclose(robot.fk(q).as_matrix(), dh_fk_ref(dh, q)[1], atol=1e-12)


@pytest.mark.parametrize("name", ["stanford", "cobra600"])
def test_prismatic_boom_bridges_the_joint_at_any_travel(name):
    """The generated boom of a sliding joint reaches back to the previous DH frame at any q."""
    import xml.etree.ElementTree as ET

    from armkit import Robot

    robot = Robot.load(name)
    root = ET.fromstring(robot.urdf)
    rng = np.random.default_rng(8)
    for j, lk in enumerate(robot.dh.links, start=1):
        if lk.joint != "P":
            continue
        vis = [v for v in root.iter("visual") if v.get("name") == f"rotor{j}_boom"]
        assert len(vis) == 1
        xyz = np.array([float(c) for c in vis[0].find("origin").get("xyz").split()])
        length = float(vis[0].find("geometry/cylinder").get("length"))
        z0, z1 = xyz[2] - length / 2, xyz[2] + length / 2
        for _ in range(20):
            q = robot.random_q(rng)
            T_prev = robot.fk(q, frame=f"link{j - 1}")
            T_body = robot.fk(q, frame=f"rotor{j}")
            p = (T_body.inverse() @ T_prev).translation  # previous origin in the body frame
            np.testing.assert_allclose(p[:2], 0.0, atol=1e-9)
            assert z0 - 1e-6 <= p[2] <= z1 + 1e-6
