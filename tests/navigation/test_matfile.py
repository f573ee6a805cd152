"""armkit's .mat reader against scipy's loadmat (the reference) on the files scipy writes."""

import numpy as np
import pytest
from scipy.io import loadmat, savemat

from armkit import InvalidInput
from armkit.navigation.matfile import mat_arrays


@pytest.mark.parametrize("compressed", [False, True])
def test_numeric_and_logical_matrices_equal_loadmat(tmp_path, compressed):
    rng = np.random.default_rng(0)
    arrays = {
        "a": rng.random((7, 5)),
        "b": rng.random((4, 9)) > 0.5,
        "c": rng.integers(0, 3, (3, 3)).astype(np.uint8),
        "d": rng.integers(-5, 5, (2, 6)).astype(np.int16),
        "e": rng.random((3, 2)).astype(np.float32),
        "big": rng.integers(0, 2, (300, 200)).astype(float),  # stored by MATLAB as uint8
        "s": "text",
        "cell": np.array([[1, 2]], dtype=object),
    }
    path = tmp_path / "m.mat"
    savemat(path, arrays, do_compression=compressed)
    mine = mat_arrays(path, 10**7)
    ref = {k: v for k, v in loadmat(path).items() if not k.startswith("__")}
    assert sorted(mine) == ["a", "b", "big", "c", "d", "e"]  # no text, no cells
    for k, v in mine.items():
        np.testing.assert_array_equal(v, ref[k].astype(v.dtype))
        assert v.dtype == (bool if k == "b" else ref[k].dtype)


def test_format_7_3_and_other_files_are_named(tmp_path):
    path = tmp_path / "h.mat"
    path.write_bytes(b"MATLAB 7.3 MAT-file, Platform: x" + bytes(200))
    with pytest.raises(InvalidInput, match=r"7\.3"):
        mat_arrays(path, 100)
    path.write_bytes(b"not a mat file at all")
    with pytest.raises(InvalidInput, match="format-5"):
        mat_arrays(path, 100)


def test_a_declared_giant_is_refused_before_it_is_read(tmp_path):
    path = tmp_path / "g.mat"
    savemat(path, {"g": np.zeros((50, 50))}, do_compression=True)
    with pytest.raises(InvalidInput, match="more than the 100"):
        mat_arrays(path, 100)
