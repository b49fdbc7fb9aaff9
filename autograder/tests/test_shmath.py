"""The Python SH and quadrature the hints rely on, checked against independent values."""
import math

import numpy as np

from prtgrade import envmaps, hints, shmath


def test_sh_check_values():
    # docs/conventions.md / scipy: d = (1,2,3)/√14, z-up, CS phase
    d = np.array([[1, 2, 3]]) / math.sqrt(14)
    y = shmath.sh_eval(2, d)[0]
    expect = [0.282094791773878, -0.261169028265409, 0.391753542398113, -0.130584514132704,
              0.156078347227440, -0.468235041682320, 0.292863596305911, -0.234117520841160,
              -0.117058760420580]
    assert np.allclose(y, expect, atol=1e-14)


def test_orthonormal_on_fine_latlong():
    dirs, sa = shmath.latlong_texels(512, 256)
    Y = shmath.sh_eval(6, dirs)
    gram = Y.T @ (Y * sa[:, None])
    assert abs(sa.sum() - 4 * math.pi) < 1e-12
    assert np.abs(gram - np.eye(49)).max() < 2e-4  # midpoint rule in θ: O(1/H²)


def test_latlong_convention():
    dirs, _ = shmath.latlong_texels(4, 2)
    # row 0 is the upper hemisphere; u = 0.5 looks down −Z, u = 0.75 towards +X
    assert dirs[0, 1] > 0 and dirs[4, 1] < 0
    w, h = 400, 200
    r, c = shmath.latlong_dir_to_pixel(np.array([[0, 0, -1], [1, 0, 0]]), w, h)
    assert c[0] == w // 2 and c[1] == 3 * w // 4 and r[0] == h // 2


def test_constant_projection():
    img = envmaps.image({"kind": "constant", "rgb": [1, 2, 3]})
    L = shmath.project_latlong(img, 2)
    # ∫ c Y00 dω = c √(4π); every other coefficient integrates to 0 (orthogonality)
    assert np.allclose(L[0], np.array([1, 2, 3]) * math.sqrt(4 * math.pi), rtol=1e-6)
    assert np.abs(L[1:]).max() < 1e-2  # Y_20 at the 32 row centres: midpoint error O(1/H²) ≈ 3e-3


def test_rotation_fit_band1_is_a_rotation():
    rng = np.random.default_rng(1)
    L = rng.normal(size=(9, 3))
    R = shmath.rotation_xyz_deg([10, 20, 30])
    Lr = shmath.rotate_sh_fit(L, R, 2)
    assert np.allclose(Lr[0], L[0])
    # energy per band is preserved by a rotation
    for a, b in ((1, 4), (4, 9)):
        assert np.allclose((Lr[a:b] ** 2).sum(0), (L[a:b] ** 2).sum(0))
    # rotating a light that is Y_1,0 (∝ z) by R gives one ∝ (R e_z)·ω
    L1 = np.zeros((4, 1)); L1[2, 0] = 1.0
    d = R @ np.array([0, 0, 1.0])
    got = shmath.rotate_sh_fit(L1, R, 1)[:, 0]
    c = math.sqrt(3 / (4 * math.pi))
    expect = np.array([0, -d[1], d[2], -d[0]]) * c / c  # Y_1 = c·(−y, z, −x)
    assert np.allclose(got, expect, atol=1e-12)


def test_no_clamp_pattern_from_analytic_unshadowed():
    # Unshadowed T for normal n: (ρ/π) A_l Y_lm(n); without clamp: only band 1 with 4π/3.
    n = np.array([[0.3, 0.5, 0.81]]); n /= np.linalg.norm(n)
    Y = shmath.sh_eval(2, n)[0]
    A = np.repeat(shmath.CLAMPED_COSINE_A[:3], [1, 3, 5])
    clamped = 0.8 / math.pi * A * Y
    unclamped = np.zeros(9); unclamped[1:4] = 0.8 / math.pi * (4 * math.pi / 3) * Y[1:4]
    assert np.allclose(hints.no_clamp_pattern(clamped[None])[0], unclamped)
