"""Part 2 without the cosine factor, as a student of a release wrote it (the student5 walk-
through): the samples below the horizon skipped, Y_k(ω_i) added unweighted. make grade said
only 'max error 9.3e-01' and the worst entry: no hint."""
import math
from types import SimpleNamespace

import numpy as np

from prtgrade import cosine_hints, hints, shbasis
from prtgrade.parts import transfer

RNG = np.random.default_rng(52)
RHO = 0.8


def _normals(n):
    v = RNG.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _mc(normals, order, samples, cosine):
    """The student's loop, in NumPy: (ρ/π)(4π/N) Σ_{n·ω>0} (n·ω or 1) Y_k(ω), on stratified
    sphere samples (z strata × φ strata, jittered)."""
    side = int(math.isqrt(samples))
    u = (np.arange(side)[:, None] + RNG.random((side, side))) / side
    v = (np.arange(side)[None, :] + RNG.random((side, side))) / side
    z, phi = 1 - 2 * u.ravel(), 2 * math.pi * v.ravel()
    r = np.sqrt(np.maximum(0, 1 - z * z))
    dirs = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    Y = shbasis.sh_eval(order, dirs)
    c = normals @ dirs.T
    w = np.where(c > 0, c if cosine else 1.0, 0.0)
    return RHO / math.pi * 4 * math.pi / len(dirs) * (w @ Y)


def test_band_factors_are_the_closed_forms():
    A = cosine_hints.band_factors(4, cosine=True)
    H = cosine_hints.band_factors(4, cosine=False)
    np.testing.assert_allclose(A, [math.pi, 2 * math.pi / 3, math.pi / 4, 0, -math.pi / 24],
                               atol=1e-14)
    np.testing.assert_allclose(H, [2 * math.pi, math.pi, 0, -math.pi / 4, 0], atol=1e-14)


def test_a_transfer_without_the_cosine_is_named():
    n = _normals(60)
    for order, samples in ((2, 256), (3, 144)):  # the public cases' sizes
        exp = _mc(n, order, samples, cosine=True)
        got = _mc(n, order, samples, cosine=False)
        hs = transfer._unshadowed_hints(got, exp, transfer._scales(
            SimpleNamespace(params={"samples": samples})))
        assert [h.key for h in hs] == ["no-cosine"], (order, hs)
        assert "max(0, n·ω) is missing" in hs[0].text


def test_a_right_or_unclamped_transfer_is_not_taken_for_it():
    n = _normals(60)
    exp = _mc(n, 2, 256, cosine=True)
    alt = cosine_hints.no_cosine_pattern(exp)
    tol = cosine_hints.NO_COSINE_MATCH
    for other in (_mc(n, 2, 256, cosine=True), hints.no_clamp_pattern(exp), 2 * exp,
                  hints.abs_cosine_pattern(exp)):
        assert not hints.matches(other, alt, tol)
