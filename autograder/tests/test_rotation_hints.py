"""Part 6's hints, from the numbers: each known mistake of rotate_sh_bands12 is replayed here in
NumPy (the lesson's per-channel call with a zeroed out[0..8], then the framework keeping in[0]
and out[1..8], transfer/light_rotation.cpp), its bands rotated by shmath's least-squares fit —
not by hints.band1_rotation — and parts.rotation.diagnose must name that mistake and no other.
"""
from __future__ import annotations

import functools
from types import SimpleNamespace

import numpy as np
import pytest

from prtgrade import envmaps, hints, shbasis, shmath
from prtgrade.parts import rotation

ANGLES = ([0.0, 90.0, 0.0], [30.0, 45.0, 60.0], [-70.0, 20.0, 135.0], [10.0, -5.0, 3.0])


def rot_band(x: np.ndarray, R: np.ndarray, band: int) -> np.ndarray:
    """Band `band` of L'(ω) = L(R⁻¹ω) for the function whose only coefficients are x in that
    band (least squares on random directions: shmath's slow path)."""
    v = np.zeros(9)
    lo = band * band
    v[lo:lo + 2 * band + 1] = x
    return shmath.rotate_sh_fit(v, R, 2)[lo:lo + 2 * band + 1]


def lesson(kind: str, R: np.ndarray, i: np.ndarray) -> np.ndarray:
    """out[0..8] of a rotate_sh_bands12 with the mistake `kind`, for one channel's in[0..8]."""
    o = np.zeros(9)
    o[0] = i[0]
    b1 = rot_band(i[1:4], R, 1)
    if kind == "band1-reads-0":
        o[1:4] = rot_band(i[0:3], R, 1)
    elif kind == "band1-reads-2":
        o[1:4] = rot_band(i[2:5], R, 1)
    elif kind == "band1-writes-0":
        o[0:3] = b1
    elif kind == "band1-writes-2":
        o[2:5] = b1
    elif kind == "band1-xyz":
        o[1:4] = R @ i[1:4]
    elif kind == "inverse":
        o[1:4] = rot_band(i[1:4], R.T, 1)
    elif kind in ("unrotated", "band2-unrotated"):
        o[1:4] = i[1:4] if kind == "unrotated" else b1
    elif kind != "zero":
        o[1:4] = b1
    if kind == "inverse":
        o[4:9] = rot_band(i[4:9], R.T, 2)
    elif kind in ("unrotated", "band2-unrotated"):
        o[4:9] = i[4:9]
    elif kind != "zero":
        o[4:9] = rot_band(i[4:9], R, 2)  # after band 1: it overwrites a shifted out[4]
    return o


def framework(kind: str, R: np.ndarray, light: np.ndarray, exp: np.ndarray) -> np.ndarray:
    got = exp.copy()  # bands 3+ are the framework's own
    for c in range(3):
        got[1:9, c] = lesson(kind, R, light[:9, c])[1:9]
    return got


@functools.cache
def expected_data(angles: tuple, order: int):
    """(case, R, light, exp, alternatives) as expected.py would make them (exp by shmath)."""
    c = SimpleNamespace(params={"envmap": {"kind": "lobes", "seed": 5, "count": 3},
                                "order": order, "rotate_deg": list(angles)})
    R = shbasis.rotation_xyz_deg(angles)
    light = shmath.project_latlong(envmaps.image(c.params["envmap"]), order)
    exp = shmath.rotate_sh_fit(light, R, order)
    return c, R, light, exp, rotation.alternative_arrays(c, light, exp)


@pytest.fixture(params=[(tuple(a), 2) for a in ANGLES] + [(tuple(ANGLES[1]), 4)],
                ids=lambda p: f"{'_'.join(f'{x:g}' for x in p[0])}-order{p[1]}")
def case(request, tmp_path):
    c, R, light, exp, alts = expected_data(*request.param)
    np.save(tmp_path / "light.npy", light)
    hints.save_alternatives(tmp_path, alts)
    return c, R, light, exp.copy(), tmp_path


def test_band1_rotation_is_the_rotation_of_band_1():
    """P R Pᵀ (hints) against the least-squares rotation of each band-1 basis vector."""
    for angles in ANGLES:
        R = shbasis.rotation_xyz_deg(angles)
        fit = np.stack([rot_band(e, R, 1) for e in np.eye(3)], axis=1)
        assert np.abs(hints.band1_rotation(R) - fit).max() < 1e-12


@pytest.mark.parametrize("kind", list(hints.BAND1_TEXTS) +
                         ["inverse", "unrotated", "band2-unrotated", "zero"])
def test_each_mistake_gets_its_own_hint_only(case, kind):
    c, R, light, exp, d = case
    got = framework(kind, R, light, exp)
    assert hints.rel_err(got, exp) > 1e-3, "the mistake must change the result"
    hs = rotation.diagnose(c, d, got, exp)
    assert [h.key for h in hs] == [kind], [h.text for h in hs]
    if kind.startswith("band1-") and kind != "band1-xyz":
        assert "band 1 is off by one" in hs[0].text
        assert "k = 1, 2, 3" in hs[0].text


def test_a_correct_band_1_with_noise_gets_no_band1_hint(case):
    """A result wrong elsewhere (band 2 off by 1e-3) is not a band-1 index mistake."""
    c, R, light, exp, d = case
    got = exp.copy()
    got[4:9] += 1e-3 * np.abs(exp).max()
    assert not any(h.key.startswith("band1-") for h in rotation.diagnose(c, d, got, exp))


def test_no_band1_alternatives_without_band_2():
    light = np.ones((4, 3))
    assert hints.band1_index_alternatives(light, light, np.eye(3)) == {}
