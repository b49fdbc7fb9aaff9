"""Independent NumPy spherical harmonics and envmap quadrature, for hints and test inputs.

Written from docs/conventions.md, not from the C++ code: real orthonormal SH with the
Condon–Shortley phase, polar axis +Z, k = l(l+1)+m; lat-long texels per the document
(θ from +Y, φ = atan2(x, −z) + π, band weights (2π/W)(cos θ_j − cos θ_{j+1})).
The grader uses these to build the "what a known mistake would give" alternatives
(hints.py) and the SH-basis envmaps; grading itself compares against the reference binary.

References
  [Sloan08] P.-P. Sloan, "Stupid Spherical Harmonics (SH) Tricks", GDC 2008 (basis, phase).
  [RH01]    R. Ramamoorthi, P. Hanrahan, "An Efficient Representation for Irradiance
            Environment Maps", SIGGRAPH 2001 (clamped-cosine band factors A_l).
"""
from __future__ import annotations

import math

import numpy as np

# [RH01, eq. 8]: ∫ max(0, n·ω) Y_lm(ω) dω = A_l Y_lm(n).
CLAMPED_COSINE_A = (math.pi, 2 * math.pi / 3, math.pi / 4, 0.0, -math.pi / 24)


def sh_count(order: int) -> int:
    return (order + 1) ** 2


def sh_eval(order: int, dirs: np.ndarray) -> np.ndarray:
    """Y [N, (order+1)²] at unit dirs [N, 3] by the normalised associated-Legendre
    recurrences (no factorials). CS phase included in P_l^m."""
    d = np.asarray(dirs, dtype=np.float64).reshape(-1, 3)
    x, y, z = d[:, 0], d[:, 1], d[:, 2]
    n = d.shape[0]
    out = np.zeros((n, sh_count(order)))
    phi = np.arctan2(y, x)
    st = np.sqrt(np.maximum(0.0, (1 - z) * (1 + z)))
    # Pbar[l][m]: P_l^m normalised by sqrt((2l+1)/(4π) (l−m)!/(l+m)!), CS phase included.
    pmm = np.full(n, math.sqrt(1 / (4 * math.pi)))
    pbar = {}
    for m in range(order + 1):
        if m > 0:
            pmm = -math.sqrt((2 * m + 1) / (2 * m)) * st * pmm
        pbar[(m, m)] = pmm
        if m + 1 <= order:
            pbar[(m + 1, m)] = math.sqrt(2 * m + 3) * z * pmm
        for l in range(m + 2, order + 1):
            a = math.sqrt((4 * l * l - 1) / (l * l - m * m))
            b = math.sqrt(((l - 1) ** 2 - m * m) / (4 * (l - 1) ** 2 - 1))
            pbar[(l, m)] = a * (z * pbar[(l - 1, m)] - b * pbar[(l - 2, m)])
    for l in range(order + 1):
        for m in range(-l, l + 1):
            k = l * (l + 1) + m
            if m == 0:
                out[:, k] = pbar[(l, 0)]
            elif m > 0:
                out[:, k] = math.sqrt(2) * np.cos(m * phi) * pbar[(l, m)]
            else:
                out[:, k] = math.sqrt(2) * np.sin(-m * phi) * pbar[(l, -m)]
    return out


def band_of(k: int) -> int:
    return int(math.isqrt(k))


def latlong_texels(width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """Centre directions [H*W, 3] (row-major, row 0 at the top) and exact band solid angles
    [H*W] of a lat-long map (docs/conventions.md § Lat-long)."""
    th_edges = np.pi * np.arange(height + 1) / height
    th = (th_edges[:-1] + th_edges[1:]) / 2
    ph = 2 * np.pi * (np.arange(width) + 0.5) / width
    T, P = np.meshgrid(th, ph, indexing="ij")
    # φ = atan2(x, −z) + π  ⇒  x = −sin θ sin φ... solve: let ψ = φ − π, x = sinθ sinψ, −z = sinθ cosψ.
    psi = P - np.pi
    dirs = np.stack([np.sin(T) * np.sin(psi), np.cos(T), -np.sin(T) * np.cos(psi)], axis=-1)
    band = (2 * np.pi / width) * (np.cos(th_edges[:-1]) - np.cos(th_edges[1:]))
    sa = np.repeat(band[:, None], width, axis=1)
    return dirs.reshape(-1, 3), sa.reshape(-1)


def latlong_dir_to_pixel(d: np.ndarray, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    d = np.asarray(d, dtype=np.float64).reshape(-1, 3)
    theta = np.arccos(np.clip(d[:, 1], -1, 1))
    phi = np.mod(np.arctan2(d[:, 0], -d[:, 2]) + np.pi, 2 * np.pi)
    col = np.minimum((phi / (2 * np.pi) * width).astype(int), width - 1)
    row = np.minimum((theta / np.pi * height).astype(int), height - 1)
    return row, col


def project(rgb: np.ndarray, dirs: np.ndarray, weights: np.ndarray, order: int) -> np.ndarray:
    """L [(order+1)², 3] = Σ_texels L_c(ω) Y_k(ω) w."""
    Y = sh_eval(order, dirs)
    return Y.T @ (np.asarray(rgb, dtype=np.float64).reshape(-1, 3) * weights[:, None])


def project_latlong(img: np.ndarray, order: int, weights: str = "exact") -> np.ndarray:
    """Project an [H, W, 3] lat-long image. weights: "exact" (band solid angles), "uniform"
    (4π / texel count: the classic mistake), "none" (ΔΩ forgotten: weight 1)."""
    h, w = img.shape[:2]
    dirs, sa = latlong_texels(w, h)
    if weights == "uniform":
        sa = np.full_like(sa, 4 * np.pi / sa.size)
    elif weights == "none":
        sa = np.ones_like(sa)
    return project(img.reshape(-1, 3), dirs, sa, order)


def rotation_xyz_deg(angles) -> np.ndarray:
    """R = Rz · Ry · Rx for XYZ Euler angles in degrees (docs/conventions.md § Axes)."""
    ax, ay, az = (math.radians(a) for a in angles)
    cx, sx, cy, sy, cz, sz = math.cos(ax), math.sin(ax), math.cos(ay), math.sin(ay), math.cos(az), math.sin(az)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


def rotate_sh_fit(light: np.ndarray, R: np.ndarray, order: int, n: int = 4000,
                  seed: int = 0) -> np.ndarray:
    """Rotated coefficients of L'(ω) = L(R⁻¹ω) by least squares on random directions:
    an obviously-correct slow path (exact up to round-off because each band is closed under
    rotation)."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    Y = sh_eval(order, d)
    values = sh_eval(order, d @ R) @ light  # R⁻¹ω = Rᵀω; rows dᵀR = (Rᵀd)ᵀ
    coef, *_ = np.linalg.lstsq(Y, values, rcond=None)
    return coef
