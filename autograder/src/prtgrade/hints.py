"""Recognise the signatures of known mistakes in a wrong result.

A hint is offered only when the student's array matches what the mistake would produce far
better than it matches the expected result, so a hint is evidence, not a guess:
  * global scale: s = ⟨g, e⟩/⟨e, e⟩ (least squares) with a residual |g − s·e|/|g| below
    SCALE_RESIDUAL; s is then named if it is within SCALE_MATCH of a known constant;
  * an alternative array A (what the mistake computes, built by the rubric from reference
    data or in Python): |g − A| ≤ ALT_MATCH · max|A|;
  * a mistake that changes which samples count gives a near-scale: s close to a constant
    with a residual of the Monte Carlo error (NEAR_SCALE_RESIDUAL), not of round-off;
  * interreflection with b bounces: the result is a series Σ_j c_j B_j of the reference's
    per-bounce terms B_j (bounce_terms); a mistake fixes the coefficients c_j
    (bounce_alternatives, series_scale_fit), derived in the docstrings below.
Each signature is derived from the math of the mistake, not from a run of it.
Alternatives that need the instructor-only NumPy solution (shmath.py) are computed with the
expected data and saved beside it (save_alternatives / load_alternatives, ALTERNATIVES_FILE),
so a student release grades with its shipped data alone.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import shbasis

# A result off by a pure scale has residual at round-off level (1e-7 for float32 transfer);
# any other error leaves an O(1) residual. 1e-3 separates the two with room for the Monte
# Carlo difference of a mutant that also changes which samples count.
SCALE_RESIDUAL = 1e-3
SCALE_MATCH = 2e-3
# Alternatives built from the same samples agree to round-off (2e-2 leaves room for float32).
ALT_MATCH = 2e-2
# Alternatives built from an analytic pattern (no clamp: band 1 doubled, the rest 0) carry the
# Monte Carlo error of 144–256 stratified samples: measured 3.8 % of the largest value (band 2
# of the unclamped estimate); 0.1 keeps a 2.6× margin, while a correct result is at 1.0.
PATTERN_MATCH = 0.1
# A case's saved alternatives, in its expected-data directory.
ALTERNATIVES_FILE = "alternatives.npz"
# A near-scale's residual is that Monte Carlo error again (two estimates of one integral from
# different sample sets): above SCALE_RESIDUAL, at most PATTERN_MATCH.
NEAR_SCALE_RESIDUAL = PATTERN_MATCH

GENERIC_SCALES = {
    math.pi: "π× too large: the 1/π of the Lambertian BRDF ρ/π is missing",
    1 / math.pi: "1/π× too small: 1/π applied twice (ρ/π is already in the transfer)",
    4.0: "4× too large",
    0.25: "4× too small",
    4 * math.pi: "4π× too large: a Monte Carlo weight of 1 instead of 4π/N… or 4π applied twice",
    1 / (4 * math.pi): "1/(4π)× too small: the sample weight 4π/N was replaced by 1/N",
    2.0: "2× too large",
    0.5: "2× too small: a hemisphere weight (2π/N) instead of the sphere's 4π/N?",
    -1.0: "the sign is flipped",
}


@dataclass
class Hint:
    key: str
    text: str


def scale_fit(got: np.ndarray, exp: np.ndarray) -> tuple[float, float]:
    """(s, residual) for got ≈ s·exp."""
    g = np.asarray(got, dtype=np.float64).ravel()
    e = np.asarray(exp, dtype=np.float64).ravel()
    ee = float(e @ e)
    if ee == 0 or not np.all(np.isfinite(g)):
        return math.nan, math.inf
    s = float(g @ e) / ee
    gn = float(np.linalg.norm(g))
    res = float(np.linalg.norm(g - s * e)) / gn if gn > 0 else math.inf
    return s, res


def scale_hint(got, exp, scales: dict[float, str] | None = None) -> Hint | None:
    s, res = scale_fit(got, exp)
    return named_scale(s, res, scales)


def named_scale(s: float, res: float, scales: dict[float, str] | None = None,
                subject: str = "your result") -> Hint | None:
    """The hint for a fitted scale s with relative residual res: None unless res is at
    round-off level (SCALE_RESIDUAL) and s ≠ 1; s named from GENERIC_SCALES + scales.
    subject: what is s× the expected one (the text starts with it)."""
    if not math.isfinite(s) or res > SCALE_RESIDUAL or abs(s - 1) < 1e-6:
        return None
    table = dict(GENERIC_SCALES)
    table.update(scales or {})
    for value, text in table.items():
        if abs(s - value) <= SCALE_MATCH * abs(value):
            return Hint(f"scale:{value:.6g}", f"{subject} is exactly {s:.6g} × the expected "
                                              f"one — {text}")
    return Hint("scale", f"{subject} is exactly {s:.6g} × the expected one everywhere: a "
                         "constant factor is wrong (look at every weight and normalisation)")


def near_scale(got, exp, value: float, rel: float = 0.1) -> float | None:
    """s when got ≈ s·exp with s within rel of value and a residual of Monte Carlo size
    (SCALE_RESIDUAL < res ≤ NEAR_SCALE_RESIDUAL); else None. A pure scale is scale_hint's."""
    s, res = scale_fit(got, exp)
    if not math.isfinite(s) or abs(s - value) > rel * abs(value):
        return None
    return s if SCALE_RESIDUAL < res <= NEAR_SCALE_RESIDUAL else None


def matches(got, alt, tol: float = ALT_MATCH) -> bool:
    g = np.asarray(got, dtype=np.float64)
    a = np.asarray(alt, dtype=np.float64)
    if g.shape != a.shape or not np.all(np.isfinite(g)):
        return False
    scale = float(np.abs(a).max(initial=0.0))
    return scale > 0 and float(np.abs(g - a).max()) <= tol * scale


def rel_err(got, ref) -> float:
    g = np.asarray(got, dtype=np.float64)
    r = np.asarray(ref, dtype=np.float64)
    scale = float(np.abs(r).max(initial=0.0)) or 1.0
    return float(np.abs(g - r).max()) / scale


def diagnose(got, exp, *, scales: dict[float, str] | None = None,
             alternatives: list[tuple] | None = None,
             alt_tol: float = ALT_MATCH) -> list[Hint]:
    """Hints for a wrong result: alternatives first (they are specific), then the scale.
    An alternative is (key, array, text) or (key, array, text, its own tolerance)."""
    hints: list[Hint] = []
    err_exp = rel_err(got, exp)
    for entry in alternatives or []:
        key, alt, text = entry[:3]
        tol = entry[3] if len(entry) > 3 else alt_tol
        if alt is None:
            continue
        if matches(got, alt, tol) and rel_err(got, alt) < 0.5 * err_exp and \
                all(h.text != text for h in hints):
            hints.append(Hint(key, text))
    if not hints:
        h = scale_hint(got, exp, scales)
        if h:
            hints.append(h)
    return hints


def no_clamp_pattern(exp_unshadowed: np.ndarray) -> np.ndarray:
    """What an unshadowed transfer without max(0, n·ω) gives, from the expected one.

    n·ω is linear in ω, so it lies in band 1: ∫ (n·ω) Y_lm dω = (4π/3) Y_1m(n) δ_l1
    (orthogonality). The clamped integral has band factor A_1 = 2π/3 [RH01], so band 1 is
    doubled and every other band vanishes (up to the sampling error)."""
    alt = np.zeros_like(np.asarray(exp_unshadowed, dtype=np.float64))
    alt[..., 1:4] = 2.0 * np.asarray(exp_unshadowed, dtype=np.float64)[..., 1:4]
    return alt


def abs_cosine_pattern(exp_unshadowed: np.ndarray) -> np.ndarray:
    """What an unshadowed transfer with |n·ω| in place of max(0, n·ω) gives, from the expected
    one.

    |t| = max(0, t) + max(0, −t), and max(0, −n·ω) is the clamped cosine about −n, whose band
    factors are (−1)^l A_l (Y_lm(−n) = (−1)^l Y_lm(n)). So ∫ |n·ω| Y_lm dω = (1 + (−1)^l) A_l
    Y_lm(n): even bands doubled, odd bands 0 (band 1 vanishes; A_3 = A_5 = 0 anyway). Same
    Monte Carlo error as no_clamp_pattern (the sampled Σ (n·ω) Y_k is what differs)."""
    e = np.asarray(exp_unshadowed, dtype=np.float64)
    band = np.floor(np.sqrt(np.arange(e.shape[-1]) + 0.5)).astype(int)
    return e * np.where(band % 2 == 0, 2.0, 0.0)


def bounce_terms(shadowed: np.ndarray, interreflected: list[np.ndarray]) -> list[np.ndarray]:
    """[B_0 … B_n] from the reference's shadowed transfer and its interreflected transfer with
    1 … n bounces (interreflected[b − 1]): B_0 = shadowed, B_b = I_b − I_{b−1}.

    The framework sums T^b = 𝔅(T^{b−1}) over b = 0 … n with T⁰ = shadowed and 𝔅 the (linear)
    one-bounce operator, so B_b = 𝔅^b(shadowed) and the expected result is Σ_b B_b."""
    prev = np.asarray(shadowed, dtype=np.float64)
    terms = [prev]
    for ir in interreflected:
        cur = np.asarray(ir, dtype=np.float64)
        terms.append(cur - prev)
        prev = cur
    return terms


def bounce_alternatives(terms: list[np.ndarray], unshadowed: np.ndarray | None) -> dict[str, np.ndarray]:
    """What known mistakes in one bounce give after the framework's sum over n = len(terms) − 1
    bounces (T⁰ = shadowed = B_0; a mistaken bounce P replaces 𝔅; results Σ_b P^b(B_0)):
      bounce-zero     P(T) = 0:              B_0
      adds-shadowed   P(T) = T⁰(x) + 𝔅(T):   T^b = Σ_{j≤b} B_j, sum Σ_j (n − j + 1) B_j
      adds-previous   P(T) = T(x) + 𝔅(T):    T^b = (I + 𝔅)^b B_0 = Σ_j C(b, j) B_j,
                                               sum Σ_j C(n + 1, j + 1) B_j (hockey stick)
      uses-basis      Y_k(ω_i) for T^{b−1}_k(hit): each bounce is (ρ/π)(4π/N) Σ_{occluded}
                      max(0, n·ω_i) Y_k(ω_i) = unshadowed − shadowed (the same samples split
                      into blocked and not), so B_0 + n·(U − B_0)
    For n = 1 adds-shadowed and adds-previous are both B_0 + (B_0 + B_1): one key, double-counted."""
    n = len(terms) - 1
    alts = {"bounce-zero": terms[0]}
    zero = np.zeros_like(terms[0])  # sum()'s start: an array, as 0 + terms[0] is
    shad_twice = sum(((n - j + 1) * t for j, t in enumerate(terms)), zero)
    prev_twice = sum((math.comb(n + 1, j + 1) * t for j, t in enumerate(terms)), zero)
    alts["double-counted"] = shad_twice
    if n > 1:
        alts["double-counted-previous"] = prev_twice
    if unshadowed is not None:
        u = np.asarray(unshadowed, dtype=np.float64)
        alts["uses-basis"] = terms[0] + n * (u - terms[0])
    return alts


def series_scale_fit(indirect: np.ndarray, terms: list[np.ndarray]) -> tuple[float, float]:
    """(s, residual) for indirect ≈ Σ_{b≥1} s^b B_b (terms = [B_1 … B_n]): a bounce whose
    weight is s× too large scales T^b by s^b, since each bounce multiplies by it once.
    s minimises |g − Σ s^b B_b|², a polynomial of degree 2n in s (its derivative's real
    roots); the residual is relative to |g|. n = 1 is scale_fit."""
    g = np.asarray(indirect, dtype=np.float64).ravel()
    B = [np.asarray(t, dtype=np.float64).ravel() for t in terms]
    if not B or not np.all(np.isfinite(g)):
        return math.nan, math.inf
    if len(B) == 1:
        return scale_fit(g, B[0])
    n = len(B)
    # f(s) = |g|² − 2 Σ_b s^b ⟨g, B_b⟩ + Σ_{a,b} s^{a+b} ⟨B_a, B_b⟩, coefficients by power.
    f = np.zeros(2 * n + 1)
    f[0] = g @ g
    for b in range(1, n + 1):
        f[b] -= 2 * (g @ B[b - 1])
        for a in range(1, n + 1):
            f[a + b] += B[a - 1] @ B[b - 1]
    poly = np.polynomial.Polynomial(f)
    roots = [float(r.real) for r in poly.deriv().roots()
             if abs(r.imag) <= 1e-9 * max(1.0, float(abs(r)))]
    if not roots:
        return math.nan, math.inf
    s = min(roots, key=lambda r: poly(r))
    gn = float(np.linalg.norm(g))
    model = sum(s ** b * B[b - 1] for b in range(1, n + 1))
    return float(s), (float(np.linalg.norm(g - model)) / gn if gn > 0 else math.inf)


def srgb_encode(x: np.ndarray) -> np.ndarray:
    """The sRGB transfer function (IEC 61966-2-1) on max(0, x), not clamped at 1 (a shader's
    formula runs on any value)."""
    x = np.maximum(np.asarray(x, dtype=np.float64), 0.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


DISPLAY_ENCODINGS = {  # key → (what the text names, f applied to max(0, B)); the likeliest first
    "gamma-in-shader": ("a gamma of 1/2.2", lambda x: np.power(x, 1 / 2.2)),
    "srgb-in-shader": ("an sRGB conversion", srgb_encode),
    "gamma-clamped-in-shader": ("a clamp to [0, 1] and a gamma of 1/2.2",
                                lambda x: np.power(np.minimum(x, 1.0), 1 / 2.2)),
    "srgb-clamped-in-shader": ("a clamp to [0, 1] and an sRGB conversion (a tone map)",
                               lambda x: srgb_encode(np.minimum(x, 1.0))),
}
DISPLAY_ENCODING_TEXT = ("your image equals the reference after {what}: the shader returns "
                         "display values, so they are encoded twice (washed out). Return linear "
                         "radiance B = Σ T_k·L_k; the framework tone maps and converts to sRGB "
                         "once, on output")


def display_encodings(radiance: np.ndarray) -> dict[str, np.ndarray]:
    """A shader that returns encoded instead of linear radiance: {key: f(max(0, B))} for the
    encodings of DISPLAY_ENCODINGS. Apply it to what the shader returns — per vertex: the
    rasterizer interpolates the shader's outputs, and f of an interpolation is not the
    interpolation of f (parts/shader.py renders f(B_v) to compare)."""
    pos = np.maximum(np.asarray(radiance, dtype=np.float64), 0.0)
    return {k: f(pos) for k, (_, f) in DISPLAY_ENCODINGS.items()}


def display_encoding_text(key: str) -> str:
    return DISPLAY_ENCODING_TEXT.format(what=DISPLAY_ENCODINGS[key][0])


def power_fit(got: np.ndarray, ref: np.ndarray) -> tuple[float, float]:
    """(p, rms residual of log got − p·log ref) over the entries with 0.01 < ref < 1 and
    got > 0: got = ref^p exactly gives residual 0 (round-off); (nan, inf) without such entries."""
    g = np.asarray(got, dtype=np.float64).ravel()
    r = np.asarray(ref, dtype=np.float64).ravel()
    use = (r > 0.01) & (r < 1.0) & (g > 0) & np.isfinite(g)
    if use.sum() < 16:
        return math.nan, math.inf
    lg, lr = np.log(g[use]), np.log(r[use])
    p = float(lg @ lr) / float(lr @ lr)
    return p, float(np.sqrt(np.mean((lg - p * lr) ** 2)))


def image_channel_alternatives(ref: np.ndarray) -> list[tuple[str, np.ndarray, str]]:
    """Channel mistakes in a shader: one channel for all, swapped channels."""
    alts = []
    names = "RGB"
    for c in range(3):
        alts.append((f"channel:{names[c]}", np.repeat(ref[..., c:c + 1], 3, axis=-1),
                     f"every channel shows the {names[c]} channel: the shader uses only one "
                     f"colour channel's coefficients (check the light/transfer index per channel)"))
    for perm in ((0, 2, 1), (1, 0, 2), (2, 1, 0), (1, 2, 0), (2, 0, 1)):
        alts.append((f"channels:{perm}", ref[..., list(perm)],
                     f"the colour channels are permuted ({''.join(names[p] for p in perm)}): "
                     "wrong channel index in the light coefficients"))
    return alts


def save_alternatives(d: Path, alts: dict[str, np.ndarray]) -> None:
    """Write a case's alternatives {key: array of the expected result's shape} into its
    expected directory d (at expected-data time, where the reference is): the keys and one
    stacked float64 array in the dict's order (the order diagnose tries them), no pickles.
    An empty dict writes an empty file: no pattern hints."""
    keys = list(alts)
    arrays = (np.stack([np.asarray(alts[k], dtype=np.float64) for k in keys]) if keys
              else np.zeros((0,)))
    with open(Path(d) / ALTERNATIVES_FILE, "wb") as f:
        np.savez(f, keys=np.array(keys, dtype=str), arrays=arrays)


def load_alternatives(d: Path) -> dict[str, np.ndarray]:
    """What save_alternatives wrote into d; {} without the file."""
    p = Path(d) / ALTERNATIVES_FILE
    if not p.is_file():
        return {}
    with np.load(p, allow_pickle=False) as z:
        arrays = z["arrays"]
        return {str(k): arrays[i] for i, k in enumerate(z["keys"])}


def band1_rotation(R: np.ndarray) -> np.ndarray:
    """D_1 with c' = D_1·c for band 1 of L'(ω) = L(R⁻¹ω), in the basis of shbasis.sh_eval.

    Band 1 is linear in ω: Y_1m(ω) = c_1 (P ω)_m with c_1 = √(3/(4π)) and P a signed axis
    permutation (read off sh_eval at the axes: (−y, z, −x) for m = −1, 0, 1 with the CS
    phase). Σ c'_m Y_1m(ω) = Σ c_m Y_1m(R⁻¹ω) for all ω gives Pᵀc' = R Pᵀc, so
    D_1 = P R Pᵀ (P is orthogonal)."""
    P = shbasis.sh_eval(1, np.eye(3))[:, 1:4].T / math.sqrt(3 / (4 * math.pi))
    R = np.asarray(R, dtype=np.float64)
    return P @ R @ P.T


# What a band-1 index mistake in rotate_sh_bands12 gives (band1_index_alternatives).
BAND1_TEXTS = {
    "band1-reads-0": "band 1 is off by one: your out[1..3] are band 1's rotation applied to "
                     "in[0..2] (coefficients 0–2, band 0 included) instead of in[1..3]. Band l "
                     "is k = l² … l²+2l (k = l(l+1)+m): band 1 is k = 1, 2, 3",
    "band1-reads-2": "band 1 is off by one: your out[1..3] are band 1's rotation applied to "
                     "in[2..4] instead of in[1..3]. Band l is k = l² … l²+2l (k = l(l+1)+m): "
                     "band 1 is k = 1, 2, 3",
    "band1-writes-0": "band 1 is off by one: its rotated coefficients are written to "
                      "out[0..2] instead of out[1..3] (your out[1..2] hold the rotated m = 0, 1 "
                      "and out[3] is 0). Band l is k = l² … l²+2l (k = l(l+1)+m): band 1 is "
                      "k = 1, 2, 3, and out[0] = in[0]",
    "band1-writes-2": "band 1 is off by one: its rotated coefficients are written to "
                      "out[2..4] instead of out[1..3] (your out[1] is 0, out[2..3] hold the "
                      "rotated m = −1, 0). Band l is k = l² … l²+2l (k = l(l+1)+m): band 1 is "
                      "k = 1, 2, 3",
    "band1-xyz": "band 1 is permuted: your out[1..3] are R·in[1..3], as if (c_{1,−1}, c_{1,0}, "
                 "c_{1,1}) were (x, y, z). Band 1 is Y_1m ∝ (−y, z, −x) for m = −1, 0, 1 (CS "
                 "phase, z up), so its rotation is that signed permutation of R, not R",
}


def band1_index_alternatives(light: np.ndarray, exp: np.ndarray,
                             R: np.ndarray) -> dict[str, np.ndarray]:
    """{key of BAND1_TEXTS: what that mistake gives}, from the light in[K, 3] (coefficient,
    channel), the expected rotation exp of it by R, and R; {} for a light without band 2.

    The framework calls rotate_sh_bands12 once per channel with out[0..8] zeroed, keeps in[0]
    whatever out[0] holds and takes out[1..8] (transfer/light_rotation.cpp). With
    D_1 = band1_rotation(R) and everything outside band 1 as expected:
      reads-0 / reads-2    out[1..3] = D_1·in[0..2] / D_1·in[2..4] (the input window shifted)
      writes-0             out[0..2] = D_1·in[1..3]: out[1..2] = its m = 0, 1, out[3] = 0
      writes-2             out[2..4] = D_1·in[1..3], band 2 written after it: out[1] = 0,
                           out[2..3] = its m = −1, 0
      xyz                  out[1..3] = R·in[1..3] (band 1 taken for (x, y, z), no P)"""
    L = np.asarray(light, dtype=np.float64)
    E = np.asarray(exp, dtype=np.float64)
    if L.shape != E.shape or L.ndim != 2 or L.shape[0] < 9:
        return {}
    D = band1_rotation(R)
    rotated = D @ L[1:4]
    alts = {}
    for key, lo in (("band1-reads-0", 0), ("band1-reads-2", 2)):
        a = E.copy()
        a[1:4] = D @ L[lo:lo + 3]
        alts[key] = a
    a = E.copy()
    a[1:3], a[3] = rotated[1:3], 0.0
    alts["band1-writes-0"] = a
    a = E.copy()
    a[1], a[2:4] = 0.0, rotated[0:2]
    alts["band1-writes-2"] = a
    a = E.copy()
    a[1:4] = np.asarray(R, dtype=np.float64) @ L[1:4]
    alts["band1-xyz"] = a
    return alts
