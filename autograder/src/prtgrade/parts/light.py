"""Part 1: project an environment map into SH (`prtlab project`).

Hints compare against what known mistakes compute on the same image: ΔΩ forgotten (weight 1),
a uniform weight 4π/(texel count), a mirrored or axis-permuted direction. Those arrays are
expected data: `expected()` computes them where the reference is (shmath.py, instructor-only,
absent from a student release) and saves them beside light.npy as alternatives.npz, so
grading from shipped data needs the arrays, not the code. They are saved only when NumPy's
projection with the exact weights reproduces the reference's light.npy (which validates the
Python conventions on this case); otherwise the case has no pattern hints.
"""
from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np

from .. import envmaps, hints
from ..compare import compare_arrays, load_npy
from .common import details, load_expected, message, run_checked, write_env

LABELS = ("coefficient", "channel")
# NumPy's exact projection and the reference's differ by float64 summation order only
# (2e-15 measured, docs/instructor-guide.md § Thresholds); 1e-6 still tells a convention
# mismatch (O(1)) apart.
CONVENTIONS_AGREE = 1e-6
TEXTS = {
    "no-solid-angle": "your result equals the projection with every texel weighted 1: the texel "
                      "solid angle ΔΩ (EnvTexel::solid_angle) is missing",
    "uniform-weight": "your result equals the projection with a uniform weight 4π/(texel count): "
                      "use each texel's own solid angle (texels near the poles/cube corners are "
                      "smaller)",
}


def _text(key: str) -> str:
    if key == NEGATED:
        return ("your result equals the projection with the direction negated, (-x-y-z): "
                "EnvTexel::dir already points towards the light (where the radiance comes from) — pass "
                "it to eval_sh as it is")
    if key.startswith("axes:"):
        axes = key[len("axes:"):]
        return (f"your result equals the projection with the direction's components taken as "
                f"({axes}): the direction passed to the SH basis is permuted or mirrored (θ/φ or "
                f"axis mix-up, or a face mirrored)")
    return TEXTS[key]


# Part 1 has no samples and no BRDF: every factor of GENERIC_SCALES that speaks of ρ/π, 4π/N
# or a hemisphere weight is told here in the projection's own terms (a light off by 1/π used
# to read "1/π applied twice (ρ/π is already in the transfer)"). A 1/(4π) result is the
# average of L·Y_k over the sphere.
SCALES = {
    1 / (4 * math.pi): "1/(4π)× too small: that is the average of L·Y_k over the sphere (the sum "
                       "divided by the total solid angle 4π), not the integral ∫ L Y_k dω = "
                       "Σ L·Y_k·ΔΩ — do not divide by 4π",
    1 / math.pi: "1/π× too small: the light L has no 1/π — Part 1 is the plain integral "
                 "Σ L·Y_k·ΔΩ; the BRDF's ρ/π belongs to the transfer (Parts 2–4)",
    math.pi: "π× too large: the light L has no factor π (no cosine integral, no BRDF in Part 1): "
             "L_k = Σ L·Y_k·ΔΩ",
    4 * math.pi: "4π× too large: a factor 4π too many — the solid angles ΔΩ already sum to 4π, "
                 "multiply by each texel's ΔΩ and by nothing else",
    0.5: "2× too small: half of the integral is missing (a factor 1/2, or every texel's ΔΩ "
         "halved, or only half of the texels summed)",
    2.0: "2× too large: a factor 2 too many (every texel counted twice, or ΔΩ doubled)",
    -1.0: "the sign is flipped: L_k = +Σ L·Y_k·ΔΩ (radiance and solid angles are ≥ 0)",
}
LAYOUT_TEXT = ("your coefficients are laid out channel-major, out[c*K + k]: the layout is "
               "out[k*3 + c] (row k = coefficient, column c = R, G, B)")


M_REVERSED_TEXT = ("within each band your coefficients are in reverse m order (coefficient "
                   "l(l+1) + m holds the one of −m): the index is k = l(l+1) + m with m from −l "
                   "to l, the order in which eval_sh fills y — use y[k] for out[k*3 + c]")


PHASE_TEXT = ("every coefficient with odd m has the wrong sign: the Condon–Shortley phase (−1)^m "
              "is removed (or applied twice). The basis is eval_sh's, CS phase included — use "
              "y[k] as it comes, with no sign of your own (negating x and y of the direction "
              "does the same)")


def odd_m_negated(exp: np.ndarray) -> np.ndarray:
    """What a basis without the Condon–Shortley phase gives: Y_lm·(−1)^m, so exp's rows with odd
    m negated (k = l(l+1) + m). It is also a 180° turn about +Z, the saved alternative
    "axes:-x-yz": the phase is the likelier mistake and is tried first."""
    K = exp.shape[0]
    ls = np.floor(np.sqrt(np.arange(K) + 0.5)).astype(int)
    m = np.arange(K) - ls * (ls + 1)
    return exp * np.where(m % 2 == 0, 1.0, -1.0).reshape((K,) + (1,) * (exp.ndim - 1))


def m_reversed(exp: np.ndarray) -> np.ndarray:
    """What writing coefficient (l, m) to k = l(l+1) − m gives: each band's rows of exp in
    reverse order (band l is rows l² … l² + 2l)."""
    order = math.isqrt(exp.shape[0]) - 1
    rows = [l * (l + 1) - m for l in range(order + 1) for m in range(-l, l + 1)]
    return np.ascontiguousarray(exp[rows])


def channel_major(exp: np.ndarray) -> np.ndarray:
    """What out[c*K + k] = L_{k,c} reads as when taken as [K, 3] row-major: exp.T's entries in
    exp's shape."""
    return np.ascontiguousarray(exp.T).reshape(exp.shape)


def exp_alternatives(exp: np.ndarray) -> list[tuple[str, np.ndarray, str]]:
    """The alternatives built from the expected light alone (no shmath: they work in a release),
    tried before the saved ones."""
    return [("layout", channel_major(exp), LAYOUT_TEXT),
            ("m-reversed", m_reversed(exp), M_REVERSED_TEXT),
            ("odd-m-negated", odd_m_negated(exp), PHASE_TEXT)]


# A float32 accumulator leaves ~1e-7–1e-6 relative: nearly a pure scale (0.999999×), which
# the scale hint would call "a constant factor is wrong". Below this, the result is the right
# sum computed imprecisely.
PRECISION_LIMIT = 1e-4
FLOAT32_TEXT = ("close but not within 1e-9: accumulate the sum in double (float32 sums drift by "
                "~1e-7 and more), and write constants in full")


def bands_missing_hint(got: np.ndarray, exp: np.ndarray) -> hints.Hint | None:
    """The hint for a loop over k that stops at a band boundary l0² < (order+1)²: got's rows
    from l0² on all zero while exp's are not, the rows before it right (within ALT_MATCH)."""
    K = exp.shape[0]
    nonzero = np.flatnonzero(np.any(got != 0, axis=tuple(range(1, got.ndim))))
    k0 = int(nonzero[-1]) + 1 if nonzero.size else 0
    l0 = math.isqrt(k0)
    if k0 == 0 or k0 >= K or l0 * l0 != k0 or not np.any(exp[k0:] != 0):
        return None
    if not hints.matches(got[:k0], exp[:k0]):
        return None
    return hints.Hint("bands-missing",
                      f"your coefficients from k = {k0} on are all 0 and the ones before are "
                      f"right: the loop over k stops early (k < {k0}, band {l0} and up missing); "
                      f"it must cover k < sh_count(order) = (order+1)² = {K}")


def light_hints(got: np.ndarray, exp: np.ndarray, saved: dict[str, np.ndarray]) -> list[hints.Hint]:
    """The hints for a wrong light got (compared and not structural) against exp, with the
    case's saved alternatives saved (hints.load_alternatives)."""
    truncated = bands_missing_hint(got, exp)
    if truncated:
        return [truncated]
    if hints.rel_err(got, exp) < PRECISION_LIMIT:
        return [hints.Hint("float32", FLOAT32_TEXT)]
    # axes:-x-yz is odd_m_negated's array: one hint, the phase's
    alts = [(k, a, _text(k)) for k, a in saved.items() if k != "axes:-x-yz"]
    return merge_axes(hints.diagnose(got, exp, scales=SCALES,
                                     alternatives=exp_alternatives(exp) + alts))


NEGATED = "axes:-x-y-z"


def merge_axes(hs: list[hints.Hint]) -> list[hints.Hint]:
    """One hint for every direction mapping that matched: on a light symmetric about an axis
    several give the same array (a negated direction read as five hints on '1 + Y_1,0' in the
    student5 walk-through). The negated direction, the likeliest, is named first."""
    axes = sorted((h for h in hs if h.key.startswith("axes:")), key=lambda h: h.key != NEGATED)
    if len(axes) <= 1:
        return hs
    names = [f"({h.key[len('axes:'):]})" for h in axes]
    first = axes[0]
    text = (first.text.replace(names[0], f"{names[0]} — or, the same on this light, "
                                         f"{', '.join(names[1:])}", 1))
    return [h for h in hs if not h.key.startswith("axes:")] + [hints.Hint(first.key, text)]


def prepare(case, d: Path) -> None:
    write_env(case.params, d)


def expected(case, ref, d: Path) -> None:
    ref.run("project", ["env.exr", "--order", case.params["order"], "--out", "light.npy"], cwd=d)
    exp = load_expected(d / "light.npy")
    hints.save_alternatives(d, alternative_arrays(case, exp))


def alternative_arrays(case, exp: np.ndarray) -> dict[str, np.ndarray]:
    """{key: what the mistake computes} on the case's image; {} when NumPy's conventions do not
    reproduce the reference's exp. Needs shmath (the reference side only)."""
    from .. import shmath  # instructor-only: not in a student release

    img = envmaps.image(case.params["envmap"])
    order = int(case.params["order"])
    h, w = img.shape[:2]
    dirs, sa = shmath.latlong_texels(w, h)
    rgb = img.reshape(-1, 3).astype(np.float64)
    if hints.rel_err(shmath.project(rgb, dirs, sa, order), exp) > CONVENTIONS_AGREE:
        return {}
    alts = {"no-solid-angle": shmath.project(rgb, dirs, np.ones_like(sa), order),
            "uniform-weight": shmath.project(rgb, dirs, np.full_like(sa, 4 * math.pi / sa.size),
                                             order)}
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1, -1), repeat=3):
            if perm == (0, 1, 2) and signs == (1, 1, 1):
                continue
            if sum(s < 0 for s in signs) > 1 and perm != (0, 1, 2):
                continue
            d2 = dirs[:, perm] * np.array(signs)
            axes = "".join(("-" if s < 0 else "") + "xyz"[p] for p, s in zip(perm, signs))
            alts[f"axes:{axes}"] = shmath.project(rgb, d2, sa, order)
    return alts


def grade(case, part, student, exp_dir: Path, work: Path):
    failed = run_checked(student, "project",
                         ["env.exr", "--order", case.params["order"], "--out", "light.npy"], work)
    if failed:
        return False, failed, {}
    exp = load_expected(exp_dir / "light.npy")
    got, err = load_npy(work / "light.npy")
    v = compare_arrays(got, exp, rtol=part.settings["rtol"], what="light.npy", dtype="float64",
                       labels=LABELS, load_error=err)
    hs = []
    if not v.ok and not v.structural:
        assert got is not None  # compare_arrays calls a file that did not load structural
        hs = light_hints(got, exp, hints.load_alternatives(exp_dir))
    return v.ok, message(v, hs), details(v, hs)
