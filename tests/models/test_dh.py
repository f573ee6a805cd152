import numpy as np
import pytest

from armkit import SE3, DHLink, DHRobot, InvalidInput
from armkit.models.library import BUNDLED
from tests.helpers import dh_fk_ref, random_q_ref


def random_dh(rng, n=None, mdh=None):
    n = int(rng.integers(1, 8)) if n is None else n
    links = []
    for _ in range(n):
        kind = "P" if rng.random() < 0.25 else "R"
        kw = dict(
            a=rng.uniform(-1, 1),
            alpha=rng.uniform(-np.pi, np.pi),
            offset=rng.uniform(-1, 1),
            flip=bool(rng.random() < 0.3),
        )
        if kind == "R":
            lim = None if rng.random() < 0.2 else (-rng.uniform(0.5, 3), rng.uniform(0.5, 3))
            links.append(DHLink(d=rng.uniform(-1, 1), joint="R", qlim=lim, **kw))
        else:
            links.append(
                DHLink(theta=rng.uniform(-np.pi, np.pi), joint="P", qlim=(-0.5, 0.7), **kw)
            )
    return DHRobot(
        links,
        name="rand",
        mdh=bool(rng.random() < 0.5) if mdh is None else mdh,
        base=SE3.sample_uniform(rng),
        tool=SE3.sample_uniform(rng, 0.3),
    )


def test_standard_dh_link_matrix_by_hand():
    # A = Rz(θ) Tz(d) Tx(a) Rx(α) written out (Corke RVC eq. 7.2)
    L = DHLink(d=0.3, a=0.5, alpha=0.7, offset=0.2)
    q = 0.4
    th, d, a, al = q + 0.2, 0.3, 0.5, 0.7
    ref = np.array(
        [
            [np.cos(th), -np.sin(th) * np.cos(al), np.sin(th) * np.sin(al), a * np.cos(th)],
            [np.sin(th), np.cos(th) * np.cos(al), -np.cos(th) * np.sin(al), a * np.sin(th)],
            [0, np.sin(al), np.cos(al), d],
            [0, 0, 0, 1],
        ]
    )
    np.testing.assert_allclose(L.A(q), ref, atol=1e-15)


def test_modified_dh_link_matrix_by_hand():
    # Craig eq. 3.6: A = Rx(α) Tx(a) Rz(θ) Tz(d)
    L = DHLink(d=0.3, a=0.5, alpha=0.7)
    th, d, a, al = 0.4, 0.3, 0.5, 0.7
    ct, st, ca, sa = np.cos(th), np.sin(th), np.cos(al), np.sin(al)
    ref = np.array(
        [
            [ct, -st, 0, a],
            [st * ca, ct * ca, -sa, -sa * d],
            [st * sa, ct * sa, ca, ca * d],
            [0, 0, 0, 1],
        ]
    )
    np.testing.assert_allclose(L.A(0.4, mdh=True), ref, atol=1e-15)


@pytest.mark.parametrize("seed", range(40))
def test_fk_equals_independent_product(seed):
    rng = np.random.default_rng(seed)
    dh = random_dh(rng)
    q = random_q_ref(dh, rng)
    frames, T = dh_fk_ref(dh, q)
    np.testing.assert_allclose(dh.fk(q).as_matrix(), T, atol=1e-12)
    for Ta, Tb in zip(dh.fk_all(q), frames, strict=True):
        np.testing.assert_allclose(Ta.as_matrix(), Tb, atol=1e-12)


def test_flip_and_offset_semantics():
    L = DHLink(a=1.0, offset=0.5, flip=True, qlim=(-1, 1))
    np.testing.assert_allclose(L.A(0.2), DHLink(a=1.0).A(-0.2 + 0.5), atol=1e-15)
    P = DHLink(joint="P", theta=0.3, offset=0.1, flip=True, qlim=(0, 1))
    assert P.variable(0.4) == pytest.approx(-0.3)


def test_planar2_matches_the_notes():
    dh = BUNDLED["planar2"]()
    rng = np.random.default_rng(0)
    for _ in range(50):
        q1, q2 = rng.uniform(-np.pi, np.pi, 2)
        p = dh.fk([q1, q2]).translation
        np.testing.assert_allclose(
            p, [np.cos(q1) + np.cos(q1 + q2), np.sin(q1) + np.sin(q1 + q2), 0], atol=1e-14
        )


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(joint="X"), "joint must be 'R'"),
        (dict(a=np.nan), "a must be finite"),
        (dict(d="x"), "d must be a number"),
        (dict(qlim=(1, -1)), "lower < upper"),
        (dict(qlim=(0, 0)), "lower < upper"),
        (dict(qlim=(0, np.inf)), "must be finite"),
        (dict(qlim=3), r"qlim must be \(lower, upper\)"),
        (dict(theta=0.3), "put a constant angle in offset"),
        (dict(joint="P", d=0.2, qlim=(0, 1)), "put a constant length in offset"),
        (dict(joint="P"), "prismatic joint needs qlim"),
        (dict(flip=1), "flip must be True or False"),
        (dict(qd_max=-1.0), "qd_max must be > 0"),
        (dict(m=-1.0), "mass m must be >= 0"),
        (dict(I=(1, 2)), "I must be"),
    ],
)
def test_bad_links_raise(kwargs, match):
    with pytest.raises(InvalidInput, match=match):
        DHLink(**kwargs)


def test_links_are_keyword_only():
    with pytest.raises(TypeError):
        DHLink(0.0, 0.1)  # type: ignore[misc]


def test_bad_robots_raise():
    with pytest.raises(InvalidInput, match="at least one"):
        DHRobot([])
    with pytest.raises(InvalidInput, match="row 1 must be a DHLink"):
        DHRobot([DHLink(), (0, 0, 1, 0)])
    with pytest.raises(InvalidInput, match="name"):
        DHRobot([DHLink()], name="has space")
    with pytest.raises(InvalidInput, match="base must be an SE3"):
        DHRobot([DHLink()], base=np.eye(3))
    dh = DHRobot([DHLink(qlim=(-1, 1)), DHLink(qlim=(-1, 1))])
    with pytest.raises(InvalidInput, match=r"shape \(2,\)"):
        dh.fk([0.0])
    with pytest.raises(InvalidInput, match="finite"):
        dh.fk([0.0, np.nan])


def test_table_print():
    text = str(BUNDLED["puma560"]())
    assert "puma560" in text and "standard DH" in text
    assert "theta_j" in text and "alpha_j" in text
    assert "pi/2" in text and "[-160°, 160°]" in text
    assert "| 2 |      q2 |" in text
    text = str(BUNDLED["panda_mdh"]())
    assert "modified DH" in text and "a(j-1)" in text and "tool = SE3(xyz=[0, 0, 0.107]" in text
    text = str(BUNDLED["stanford"]())
    assert "[0.3048, 1.2192] m" in text and "RRPRRR" in text
    assert "continuous" in str(BUNDLED["cobra600"]())
    flipped = DHRobot([DHLink(flip=True, offset=np.pi / 2, qlim=(-1, 1))])
    assert "-q1 + pi/2" in str(flipped)


@pytest.mark.parametrize("name", sorted(BUNDLED))
def test_bundled_tables_are_valid(name):
    dh = BUNDLED[name]()
    assert dh.n >= 2
    lo, hi = dh.qlim
    assert np.all(lo < hi)
