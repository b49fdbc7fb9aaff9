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
    if key.startswith("axes:"):
        axes = key[len("axes:"):]
        return (f"your result equals the projection with the direction's components taken as "
                f"({axes}): the direction passed to the SH basis is permuted or mirrored (θ/φ or "
                f"axis mix-up, or a face mirrored)")
    return TEXTS[key]


# Part 1 has no samples: a 1/(4π) result is the average of L·Y_k over the sphere.
SCALES = {1 / (4 * math.pi): "1/(4π)× too small: that is the average of L·Y_k over the sphere "
                             "(the sum divided by the total solid angle 4π), not the integral "
                             "∫ L Y_k dω = Σ L·Y_k·ΔΩ — do not divide by 4π"}
LAYOUT_TEXT = ("your coefficients are laid out channel-major, out[c*K + k]: the layout is "
               "out[k*3 + c] (row k = coefficient, column c = R, G, B)")


M_REVERSED_TEXT = ("within each band your coefficients are in reverse m order (coefficient "
                   "l(l+1) + m holds the one of −m): the index is k = l(l+1) + m with m from −l "
                   "to l, the order in which eval_sh fills y — use y[k] for out[k*3 + c]")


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
        alts = [(k, a, _text(k)) for k, a in hints.load_alternatives(exp_dir).items()]
        alts.append(("layout", channel_major(exp), LAYOUT_TEXT))  # from exp alone: no shmath
        alts.append(("m-reversed", m_reversed(exp), M_REVERSED_TEXT))
        hs = hints.diagnose(got, exp, scales=SCALES, alternatives=alts)
        if not hs and v.metrics.get("rel_err", 1) < 1e-4:
            hs = [hints.Hint("float32", "close but not within 1e-9: accumulate the sum in double "
                                        "(float32 sums drift by ~1e-7)")]
    return v.ok, message(v, hs), details(v, hs)
