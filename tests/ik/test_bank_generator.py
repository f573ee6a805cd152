"""The restart bank's configurations: SplitMix64 uniforms, without importing numpy.random.

SplitMix64 is checked against the published outputs for seed 1234567 (Rosetta Code,
"Pseudo-random numbers/Splitmix64", from Vigna's reference C code), and a fresh process's
first ``robot.ik`` for the module it must not load.
"""

import subprocess
import sys
import textwrap

import numpy as np

from armkit import Robot
from armkit.ik.seeds import SEED_BANK_SIZE, RandomStarts, _splitmix64, _uniform, seed_bank

ROSETTA_1234567 = [
    6457827717110365317,
    3203168211198807973,
    9817491932198370423,
    4593380528125082431,
    16408922859458223821,
]


def splitmix64_python(seed, n):
    """Vigna's splitmix64.c, line by line, on Python integers mod 2**64."""
    mask, x, out = (1 << 64) - 1, seed, []
    for _ in range(n):
        x = (x + 0x9E3779B97F4A7C15) & mask
        z = x
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
        out.append(z ^ (z >> 31))
    return out


def test_splitmix64_gives_the_published_outputs():
    assert [int(z) for z in _splitmix64(1234567, 5)] == ROSETTA_1234567
    assert [int(z) for z in _splitmix64(12345, 300)] == splitmix64_python(12345, 300)


def test_uniforms_fill_the_box_evenly():
    lo, hi = np.array([-2.9, -1.8, 0.1, -np.pi]), np.array([2.9, 1.7, 0.2, np.pi])
    Q = _uniform(12345, lo, hi, 20000)
    assert Q.shape == (20000, 4)
    assert np.all(Q >= lo) and np.all(Q < hi)
    u = (Q - lo) / (hi - lo)
    # mean 1/2 and variance 1/12 of U(0, 1), each to 5 standard errors
    n = len(u)
    assert np.all(np.abs(u.mean(axis=0) - 0.5) < 5 * np.sqrt(1 / 12 / n))
    assert np.all(np.abs(u.var(axis=0) - 1 / 12) < 5 * np.sqrt(1 / 180 / n))
    # row by row: column j of row i is output n*i + j + 1
    z = splitmix64_python(12345, 8)
    u0 = np.array([(x >> 11) * 2.0**-53 for x in z]).reshape(2, 4)
    np.testing.assert_array_equal(Q[:2], lo + (hi - lo) * u0)


def test_the_bank_is_its_generator_within_the_limits():
    km = Robot.load("ur5_dh").model
    bank = seed_bank(km, km.tool_frame_id)
    lo = np.where(km.continuous, -np.pi, km.lower)
    hi = np.where(km.continuous, np.pi, km.upper)
    np.testing.assert_array_equal(bank.Q, _uniform(12345, lo, hi, SEED_BANK_SIZE))


def test_a_first_ik_does_not_import_numpy_random():
    # NumPy 2 loads numpy.random on first use (20 ms): a user's first robot.ik would wait for it
    script = textwrap.dedent(
        """
        import sys
        from armkit import Robot
        r = Robot.load("panda_mdh")
        res = r.ik(r.fk([0.3, -0.4, 0.2, -1.9, 0.1, 1.6, 0.5]), r.neutral())
        print(res.success, "numpy.random" in sys.modules)
        """
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["True", "False"]


def test_restarts_past_the_bank_are_one_splitmix64_stream_per_seed():
    """Block after block, the draws are the stream's successive configurations."""
    km = Robot.load("ur5_dh").model
    lo = np.where(km.continuous, -np.pi, km.lower)
    hi = np.where(km.continuous, np.pi, km.upper)
    starts = RandomStarts(km, 7)
    drawn = np.array([starts() for _ in range(3 * RandomStarts._BLOCK + 5)])
    np.testing.assert_array_equal(drawn, _uniform(7, lo, hi, len(drawn)))
    np.testing.assert_array_equal(RandomStarts(km, None)(), _uniform(0, lo, hi, 1)[0])
    gen = np.random.default_rng(3)  # a Generator is drawn from as given
    np.testing.assert_array_equal(RandomStarts(km, gen)(), np.random.default_rng(3).uniform(lo, hi))


def test_restarts_past_the_bank_do_not_import_numpy_random():
    # the first import inside a request would take its time budget (about 15 ms)
    script = textwrap.dedent(
        """
        import sys
        from armkit import SE3, Robot
        r = Robot.load("panda_mdh")
        res = r.ik(SE3.Trans(3.0, 0, 0), r.neutral(), max_restarts=60, timeout=None)
        print(res.restarts, "numpy.random" in sys.modules)
        """
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["60", "False"]
