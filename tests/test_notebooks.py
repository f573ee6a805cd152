"""Every notebook runs top to bottom (headless), and they are stored without outputs."""

import time
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))
EXPECTED = {  # the course, in the order of the notes
    "01_poses",
    "02_time_and_motion",
    "03_mobile_robots",
    "04_sensors_and_dead_reckoning",
    "05_navigation",
    "06_kalman_filters_and_slam",
    "07_dh_and_forward_kinematics",
    "08_inverse_kinematics",
    "09_trajectories",
    "10_jacobians_and_manipulability",
    "11_collision_and_planning",
}


def test_the_course_is_complete():
    assert {p.stem for p in NOTEBOOKS} == EXPECTED


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_is_stored_without_outputs(path):
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert not cell.outputs and cell.execution_count is None, (
                f"{path.name} has stored outputs"
            )


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_runs(path, tmp_path):
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(
        nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    t0 = time.perf_counter()
    client.execute()
    assert time.perf_counter() - t0 < 120


TOPICS = {  # the topic list, as words a reader of the notes looks for
    "poses": [
        "homogeneous",
        "not commutative",
        "exercise 1",
        "eigenvector",
        "Cardan",
        "gimbal lock",
        "Rodrigues",
        "quaternion",
        "exponential",
    ],
    "time and motion": ["Exercise 2", "Exercise 3", "velocity transform", "trajectory"],
    "mobile robots": [
        "bicycle",
        "ICR",
        "differential drive",
        "move to a point",
        "phase portrait",
        "line following",
        "pure pursuit",
    ],
    "sensors and navigation": [
        "odometer",
        "inclination",
        "declination",
        "dead reckoning",
        "reactive",
        "plan-based",
    ],
    "Kalman filters": [
        "Gaussian",
        "pessimistic",
        "overconfident",
        "NEES",
        "W = 0",
        "invertible",
        "Exercise 4",
        "range-bearing",
        "Y_z",
        "SLAM",
        "particle filter",
    ],
    "arm kinematics": [
        "DH",
        "modified",
        "Exercise 5",
        "elbow",
        "spherical wrist",
        "A(\\Gamma)",
        "singular",
        "manipulability",
        "v^\\top (J J^\\top)^{-1} v = 1",
        "Resolved-rate",
        "Cartesian",
        "collision",
    ],
}


@pytest.mark.parametrize("topic", TOPICS)
def test_every_topic_of_the_notes_is_in_a_notebook(topic):
    text = " ".join(  # whitespace collapsed: a phrase may wrap across lines
        " ".join(
            cell.source
            for path in NOTEBOOKS
            for cell in nbformat.read(path, as_version=4).cells
            if cell.cell_type == "markdown"
        ).split()
    ).lower()
    missing = [w for w in TOPICS[topic] if w.lower() not in text]
    assert not missing, f"{topic}: no notebook explains {missing}"
