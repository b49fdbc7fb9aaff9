"""Part 3 without the cosine factor (cosine_hints.shadowed_no_cosine): the blocked samples and
those below the horizon skipped, Y_k(ω_i) added unweighted. Before, make grade said only the
max error and the worst entry: Part 2's no-cosine hint had no Part 3 twin. The mistake is
computed here by its own loop over a sample set with a visibility of its own; the grader must
name it from the reference arrays alone, and not name it for a right result or other mistakes."""
import math

import numpy as np

from prtgrade import cosine_hints, hints, shbasis
from prtgrade.parts import transfer

RHO = 0.8


def _setup(order=2, side=16, vertices=80, unblocked=0.4, seed=7):
    """normals, Y at stratified sphere samples, and blocked[v, i]: a random half of the rays
    above the horizon blocked, except at the first `unblocked` fraction of the vertices."""
    rng = np.random.default_rng(seed)
    n = rng.normal(size=(vertices, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    u = (np.arange(side)[:, None] + rng.random((side, side))) / side
    v = (np.arange(side)[None, :] + rng.random((side, side))) / side
    z, phi = 1 - 2 * u.ravel(), 2 * math.pi * v.ravel()
    r = np.sqrt(np.maximum(0, 1 - z * z))
    dirs = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    cos = n @ dirs.T
    blocked = (rng.random(cos.shape) < 0.5) & (cos > 0)
    blocked[: int(unblocked * vertices)] = False
    return cos, shbasis.sh_eval(order, dirs), blocked


def _loop(cos, Y, blocked, factor):
    """(ρ/π)(4π/N) Σ_i factor(n·ω_i) Y_k(ω_i) over the samples with n·ω_i > 0, not blocked."""
    w = np.where((cos > 0) & ~blocked, factor(cos), 0.0)
    return RHO / math.pi * 4 * math.pi / cos.shape[1] * (w @ Y)


def _hints(got, shad, unsh, tmp_path):
    np.save(tmp_path / "transfer_unshadowed.npy", unsh.astype(np.float32))
    return transfer._shadowed_hints(got, shad, tmp_path, {})


def test_shadowed_without_the_cosine_is_named(tmp_path):
    # 256 and 144 samples, as the public cases; 32 of 80 and 9 of 120 vertices unblocked (the
    # sphere-on-plane case has 18 of 195)
    for order, side, free, vertices in ((2, 16, 32, 80), (3, 12, 32, 80), (2, 16, 9, 120)):
        cos, Y, blocked = _setup(order, side, vertices=vertices, unblocked=free / vertices)
        none = np.zeros_like(blocked)
        unsh = _loop(cos, Y, none, lambda c: c)
        shad = _loop(cos, Y, blocked, lambda c: c)
        got = _loop(cos, Y, blocked, np.ones_like)
        hs = _hints(got, shad.astype(np.float32).astype(np.float64), unsh, tmp_path)
        assert [h.key for h in hs] == ["no-cosine"], (order, hs)
        assert f"on the {free} vertices that no shadow ray is blocked from" in hs[0].text
        assert "max(0, n·ω) is missing" in hs[0].text


def test_not_named_for_other_results_or_too_few_unblocked_vertices(tmp_path):
    cos, Y, blocked = _setup()
    none = np.zeros_like(blocked)
    unsh = _loop(cos, Y, none, lambda c: c)
    shad = _loop(cos, Y, blocked, lambda c: c)
    for other in (shad, shad * 1.01, unsh, unsh - shad, 2 * shad):
        assert cosine_hints.shadowed_no_cosine(other, shad, unsh) is None
    # the cosine kept but not clamped: its own hint, not this one
    no_clamp = RHO / math.pi * 4 * math.pi / cos.shape[1] * (np.where(blocked, 0.0, cos) @ Y)
    assert [h.key for h in _hints(no_clamp, shad, unsh, tmp_path)] == ["no-clamp"]
    # 3 of 80 vertices unblocked: too little evidence, no hint
    cos, Y, blocked = _setup(unblocked=3 / 80)
    unsh = _loop(cos, Y, np.zeros_like(blocked), lambda c: c)
    shad = _loop(cos, Y, blocked, lambda c: c)
    got = _loop(cos, Y, blocked, np.ones_like)
    assert cosine_hints.shadowed_no_cosine(got, shad, unsh) is None
    assert hints.rel_err(got, shad) > 0.3  # it is wrong, only not recognised
