"""Mesh files are read only from the URDF's directory and the package dirs (issue 24).

A hostile URDF must not make armkit open (or reveal the existence of) files elsewhere.
"""

import pytest

from armkit import ModelError, Robot

CUBE = """solid c
facet normal 0 0 1
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 1 0
 endloop
endfacet
endsolid c
"""


def urdf_with_mesh(directory, filename):
    path = directory / "arm.urdf"
    path.write_text(
        f"""<robot name="m">
  <link name="base"/>
  <link name="arm"><visual><geometry><mesh filename="{filename}"/></geometry></visual>
    <collision><geometry><mesh filename="{filename}"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""
    )
    return path


@pytest.fixture
def layout(tmp_path):
    """robot/arm.urdf with robot/meshes/cube.stl inside, and secret.stl beside robot/."""
    robot = tmp_path / "robot"
    (robot / "meshes").mkdir(parents=True)
    (robot / "meshes" / "cube.stl").write_text(CUBE)
    (tmp_path / "secret.stl").write_text(CUBE)
    return robot


@pytest.mark.parametrize(
    "name",
    ["meshes/cube.stl", "./meshes/../meshes/cube.stl", "{robot}/meshes/cube.stl",
     "file://{robot}/meshes/cube.stl"],
)  # fmt: skip
def test_meshes_inside_the_urdf_directory_load(layout, name):
    robot = Robot.from_urdf(urdf_with_mesh(layout, name.format(robot=layout)))
    assert len(robot.collision.geometry_names) == 1
    assert len(robot.model.visual_model().geometryObjects) == 1


@pytest.mark.parametrize(
    "name",
    ["../secret.stl", "meshes/../../secret.stl", "{top}/secret.stl", "file://{top}/secret.stl",
     "package://../secret.stl", "package://robot/../../secret.stl", "/etc/passwd"],
)  # fmt: skip
def test_meshes_outside_are_refused_without_saying_whether_they_exist(layout, name):
    name = name.format(top=layout.parent)
    with pytest.raises(ModelError, match="outside the URDF's directory") as there:
        Robot.from_urdf(urdf_with_mesh(layout, name))
    gone = name.replace("secret.stl", "absent.stl").replace("passwd", "absent")
    with pytest.raises(ModelError) as absent:
        Robot.from_urdf(urdf_with_mesh(layout, gone))
    assert str(there.value).replace("secret.stl", "X").replace("passwd", "X") == str(
        absent.value
    ).replace("absent.stl", "X").replace("absent", "X")


def test_the_caller_can_opt_in(layout):
    path = urdf_with_mesh(layout, "../secret.stl")
    robot = Robot.from_urdf(path, allow_meshes_outside=True)
    assert len(robot.collision.geometry_names) == 1
