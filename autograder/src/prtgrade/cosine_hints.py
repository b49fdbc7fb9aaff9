"""What a diffuse transfer without its cosine factor gives (Part 2), from the expected one.

A transfer that sums (ρ/π)(4π/N) Σ_{n·ω_i > 0} Y_k(ω_i) — the horizon kept, the cosine
max(0, n·ω) dropped — integrates the hemisphere's indicator h(ω) = [n·ω > 0] instead of the
clamped cosine. Both are zonal about n, so by the Funk–Hecke theorem each is a band factor
times Y_lm(n):
    ∫ max(0, n·ω) Y_lm(ω) dω = A_l Y_lm(n),   A_l = 2π ∫_0^1 t P_l(t) dt   (π, 2π/3, π/4, 0, …)
    ∫ h(ω) Y_lm(ω) dω        = H_l Y_lm(n),   H_l = 2π ∫_0^1 P_l(t) dt     (2π, π, 0, −π/4, …)
Band 0 doubles, band 1 grows 1.5×, band 2 vanishes, band 3 appears where the cosine has none.
Band 3 cannot be read off the expected transfer (A_3 = 0), so the pattern is built from the
vertex's normal and ρ/π, both read from the expected transfer itself:
    T_0 = (ρ/π) A_0 Y_00  ⇒  ρ/π;   T_1m = (ρ/π) A_1 c_1 (−n_y, n_z, −n_x)_m  ⇒  n
(c_1 = √(3/4π), the CS-phase band 1 of shbasis.sh_eval).
"""
from __future__ import annotations

import math

import numpy as np
from numpy.polynomial import legendre

from . import shbasis

# The mistake's own Monte Carlo error is large: its integrand, the indicator, is discontinuous
# at the horizon. Measured on the public cases with the framework's samples (max |got − pattern|
# over max |pattern|): 0.074 at order 2 / 256 samples, 0.145 at order 3 / 144 (NumPy jittered
# grids: 0.11, 0.18). 0.3 leaves 1.7× over that, while the nearest other results are far:
# samples mirrored up (2×) at 0.53, no clamp at 1.0, a right transfer at 0.93.
NO_COSINE_MATCH = 0.3
NO_COSINE_TEXT = ("bands 0 and 1 are too large (band 0 about 2×, band 1 about 1.5×) and band 2 "
                  "vanishes: the cosine factor max(0, n·ω) is missing — you skip the samples "
                  "below the horizon but add Y_k(ω_i) unweighted. Multiply each sample by n·ω_i")


def band_factors(order: int, cosine: bool) -> np.ndarray:
    """[A_0 … A_order] (cosine) or [H_0 … H_order] (the hemisphere's indicator): 2π ∫_0^1 (t)
    P_l(t) dt, integrated exactly on the Legendre polynomials."""
    out = []
    for l in range(order + 1):
        p = legendre.Legendre.basis(l)
        if cosine:
            p = p * legendre.Legendre([0, 1])
        out.append(2 * math.pi * float(p.integ(lbnd=0)(1.0)))
    return np.array(out)


def no_cosine_pattern(exp_unshadowed: np.ndarray) -> np.ndarray | None:
    """What the transfer without the cosine gives at every vertex of exp_unshadowed
    [vertices, (order+1)²]; None when exp has no band 1 or a vertex's band 0 or band 1 is 0
    (no normal to read)."""
    e = np.asarray(exp_unshadowed, dtype=np.float64)
    if e.ndim != 2 or e.shape[1] < 4:
        return None
    order = math.isqrt(e.shape[1]) - 1
    if (order + 1) ** 2 != e.shape[1]:
        return None
    A = band_factors(order, cosine=True)
    H = band_factors(order, cosine=False)
    y00 = 0.5 / math.sqrt(math.pi)
    c1 = math.sqrt(3 / (4 * math.pi))
    rho_pi = e[:, 0] / (A[0] * y00)
    with np.errstate(divide="ignore", invalid="ignore"):
        y1 = e[:, 1:4] / (rho_pi[:, None] * A[1])  # Y_1m(n) = c_1 (−n_y, n_z, −n_x)
    n = np.stack([-y1[:, 2], -y1[:, 0], y1[:, 1]], axis=1) / c1
    length = np.linalg.norm(n, axis=1)
    if not np.all(np.isfinite(length)) or np.any(length == 0) or np.any(rho_pi == 0):
        return None
    Y = shbasis.sh_eval(order, n / length[:, None])
    band = np.floor(np.sqrt(np.arange(e.shape[1]) + 0.5)).astype(int)
    return rho_pi[:, None] * H[band][None, :] * Y


# Part 3 (shadowed) without the cosine: (ρ/π)(4π/N) Σ_{n·ω_i > 0, V_i = 1} Y_k(ω_i). Where a
# shadow ray is blocked the sum depends on which samples were, which no expected array holds
# (every one carries the cosine, and 1/(n·ω) is no polynomial to expand it in). At a vertex
# where no ray is blocked, though, the shadowed transfer is the unshadowed one (the same samples,
# every V_i = 1: equal to float32 round-off), and so is the mistake: no_cosine_pattern there.
# So the evidence is the vertices that see their whole hemisphere: on them the student's result
# must be the pattern (NO_COSINE_MATCH) and far closer to it than to the expected.
UNBLOCKED_AGREE = 1e-5  # |S − U| per vertex over max |U|: float32 round-off of one sum
# Vertices needed: 8 and a twentieth keep a hint from resting on a handful of them. The public
# cases have 18 of 195 (sphere on a plane: the sphere's top, 9 %) and 80 of 128 (torus).
UNBLOCKED_MIN, UNBLOCKED_FRACTION = 8, 0.05
SHADOWED_NO_COSINE_TEXT = (
    "on the {m} vertices that no shadow ray is blocked from (there shadowed = unshadowed), "
    "bands 0 and 1 are too large (band 0 about 2×, band 1 about 1.5×) and band 2 vanishes: "
    "the cosine factor max(0, n·ω) is missing — you skip the blocked samples and those below "
    "the horizon but add Y_k(ω_i) unweighted. Multiply each sample by n·ω_i, as in Part 2")


def unblocked_vertices(exp_shadowed: np.ndarray, exp_unshadowed: np.ndarray) -> np.ndarray:
    """The vertices whose shadowed transfer is their unshadowed one (no ray blocked)."""
    s = np.asarray(exp_shadowed, dtype=np.float64)
    u = np.asarray(exp_unshadowed, dtype=np.float64)
    scale = float(np.abs(u).max(initial=0.0)) or 1.0
    return np.abs(s - u).max(axis=1) <= UNBLOCKED_AGREE * scale


def shadowed_no_cosine(got: np.ndarray, exp_shadowed: np.ndarray,
                       exp_unshadowed: np.ndarray) -> str | None:
    """The hint's text when got is the shadowed transfer without its cosine on the unblocked
    vertices (see above); None otherwise or with too few of them."""
    g = np.asarray(got, dtype=np.float64)
    e = np.asarray(exp_shadowed, dtype=np.float64)
    if g.shape != e.shape or g.ndim != 2 or np.shape(exp_unshadowed) != e.shape:
        return None
    free = unblocked_vertices(e, exp_unshadowed)
    m = int(free.sum())
    if m < max(UNBLOCKED_MIN, UNBLOCKED_FRACTION * len(e)):
        return None
    pattern = no_cosine_pattern(np.asarray(exp_unshadowed, dtype=np.float64)[free])
    if pattern is None or not np.all(np.isfinite(g[free])):
        return None
    scale = float(np.abs(pattern).max(initial=0.0))
    err_alt = float(np.abs(g[free] - pattern).max()) / scale if scale > 0 else math.inf
    err_exp = float(np.abs(g[free] - e[free]).max()) / scale if scale > 0 else math.inf
    if err_alt <= NO_COSINE_MATCH and err_alt < 0.5 * err_exp:
        return SHADOWED_NO_COSINE_TEXT.format(m=m)
    return None
