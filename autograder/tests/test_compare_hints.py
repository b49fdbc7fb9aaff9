import math

import numpy as np

from prtgrade import hints
from prtgrade.compare import compare_arrays, load_npy

RNG = np.random.default_rng(0)
EXP = RNG.normal(size=(9, 3))


def cmp(got, **kw):
    return compare_arrays(got, EXP, rtol=1e-9, what="light.npy", dtype="float64",
                          labels=("coefficient", "channel"), **kw)


def test_match_and_tolerance():
    assert cmp(EXP.copy()).ok
    assert cmp(EXP * (1 + 1e-12)).ok
    v = cmp(EXP + 1e-6)
    assert not v.ok and not v.structural and v.worst


def test_structure_messages():
    assert "wrong shape (4, 3)" in cmp(EXP[:4]).message
    assert "wrong dtype float32" in cmp(EXP.astype(np.float32)).message
    bad = EXP.copy(); bad[5, 1] = np.nan
    assert "NaN at coefficient 5, channel 1" in cmp(bad).message
    assert "not implemented yet" in cmp(np.zeros_like(EXP)).message
    assert "was not written" in cmp(None, load_error="light.npy was not written").message


def test_load_npy_refuses_pickles(tmp_path):
    p = tmp_path / "x.npy"
    np.save(p, np.array([{"a": 1}], dtype=object), allow_pickle=True)
    arr, err = load_npy(p)
    assert arr is None and "not a valid .npy" in err
    (tmp_path / "y.npy").write_bytes(b"garbage")
    assert load_npy(tmp_path / "y.npy")[0] is None


def test_scale_hints():
    for s, word in ((math.pi, "1/π"), (1 / math.pi, "twice"), (4 * math.pi, "4π"),
                    (1 / (4 * math.pi), "1/N"), (4.0, "4×")):
        h = hints.scale_hint(EXP * s, EXP)
        assert h is not None and word in h.text, (s, h)
    assert hints.scale_hint(EXP * 1.37, EXP).key == "scale"
    assert hints.scale_hint(EXP + RNG.normal(size=EXP.shape), EXP) is None
    assert hints.scale_hint(EXP, EXP) is None


def test_alternatives_need_a_clear_match():
    alt = EXP + RNG.normal(size=EXP.shape) * 0.1
    hs = hints.diagnose(alt, EXP, alternatives=[("a", alt, "mistake A")])
    assert [h.key for h in hs] == ["a"]
    # not close enough to the alternative: no hint
    hs = hints.diagnose(alt + 0.5, EXP, alternatives=[("a", alt, "mistake A")])
    assert not [h for h in hs if h.key == "a"]


def test_channel_alternatives():
    img = RNG.random((8, 8, 3))
    red = np.repeat(img[..., :1], 3, axis=-1)
    hs = hints.diagnose(red, img, alternatives=hints.image_channel_alternatives(img), alt_tol=1e-3)
    assert hs and hs[0].key == "channel:R"
