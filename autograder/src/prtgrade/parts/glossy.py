"""Glossy bonus: the matrix-vector product of glossy PRT (docs/glossy.md#student-bonus).

Two kinds of case (case.params["kind"]):
  product  `prtlab glossy-apply MATRICES LIGHT --out OUT [--order N]` on random matrices and a
           random light drawn from the case's seed (non-symmetric, so a transposed M shows),
           compared with NumPy's M·l in float64 of the float32 M — the definition, independent
           of the C++. The reference's `glossy-apply` (the reference lesson's product) is run
           on the same files and must agree with NumPy (a check of the grader, not of the
           student; the framework has no product of its own to compare with).
  render   the GLSL prt_glossy_apply: the student's binary renders a small all-glossy scene
           from the REFERENCE precompute data; graded like Part 5 (parts/shader.py, FLIP/PSNR).
           Only glossy materials, so the student's diffuse shader is never run in this case.
Hints: Mᵀ·l (transposed), every channel = one channel, row 0 for every row (missing row offset),
float32 accumulation; zeros and the stub's TODO exit are caught before the numbers.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .. import hints, shbasis
from ..compare import compare_arrays, load_npy
from ..runner import GraderError
from . import shader
from .common import copy_files, details, load_expected, message, run_checked

LABELS = ("matrix", "coefficient", "channel")
GLOSSY = {"type": "glossy", "albedo": 0.6, "exponent": 8}
# The reference's product and NumPy's differ only by the summation order of ≤ 81
# float64 products of float32-exact numbers: ≲ K·ε₆₄·Σ|M||l| ≈ 81 · 1.1e-16 · √81 ≈ 1e-13 of
# the largest value (random signs: Σ|M||l| ≈ √K · max|out|). 1e-11 keeps a 100× margin.
REF_AGREEMENT = 1e-11


def random_inputs(seed: int, order: int, count: int) -> tuple[np.ndarray, np.ndarray]:
    """count non-symmetric float32 matrices [count, K, K] and a light [K, 3] from seed.

    M = I + 0.5·G/√K with G standard normal: singular values within ≈ 1 ± 0.5·2 (well
    conditioned, no cancellation that would hide a mistake), and ‖M − Mᵀ‖ ≈ ‖M‖ so Mᵀ·l is
    O(1) away from M·l. The light's three channels are independent, so a channel mix-up is
    O(1) too; its rows decay like real SH lights (1/(l+1)) but none is zero."""
    K = shbasis.sh_count(order)
    rng = np.random.default_rng([seed, order, count])
    G = rng.standard_normal((count, K, K))
    M = (np.eye(K)[None] + 0.5 * G / np.sqrt(K)).astype(np.float32)
    band = np.floor(np.sqrt(np.arange(K)))
    light = rng.uniform(0.2, 1.0, (K, 3)) * rng.choice([-1.0, 1.0], (K, 3)) / (band[:, None] + 1)
    return M, light


def numpy_product(M: np.ndarray, light: np.ndarray, kc: int) -> np.ndarray:
    """The definition: out[g, j, c] = Σ_{k<kc} M[g, j, k] · L[k, c], float64."""
    return np.einsum("gjk,kc->gjc", M[:, :kc, :kc].astype(np.float64), light[:kc])


def _apply_order(case) -> int:
    p = case.params
    return int(p.get("apply_order", p["order"]))


def _args(case, out: str) -> list:
    return ["matrices.npy", "light.npy", "--out", out, "--order", _apply_order(case)]


def prepare(case, d: Path) -> None:
    p = case.params
    if p["kind"] == "render":
        shader.prepare(case, d)
        scene = Path(d) / "scene.json"
        doc = json.loads(scene.read_text())
        doc["materials"] = {name: dict(GLOSSY) for name in doc["materials"]}
        scene.write_text(json.dumps(doc, indent=2) + "\n")
        return
    M, light = random_inputs(int(p["seed"]), int(p["order"]), int(p["count"]))
    np.save(Path(d) / "matrices.npy", M)
    np.save(Path(d) / "light.npy", light)


def expected(case, ref, d: Path) -> None:
    if case.params["kind"] == "render":
        shader.expected(case, ref, d)
        return
    d = Path(d)
    M, light = np.load(d / "matrices.npy"), np.load(d / "light.npy")
    exp = numpy_product(M, light, shbasis.sh_count(_apply_order(case)))
    np.save(d / "expected.npy", exp)
    ref.run("glossy-apply", _args(case, "reference.npy"), cwd=d)
    rf = np.load(d / "reference.npy")
    if rf.shape != exp.shape or hints.rel_err(rf, exp) > REF_AGREEMENT:
        raise GraderError(f"prtlab-ref glossy-apply disagrees with NumPy's M·l "
                          f"(shape {rf.shape} vs {exp.shape}, error {hints.rel_err(rf, exp):.2e})")


def _alternatives(M: np.ndarray, light: np.ndarray, exp: np.ndarray):
    kc = exp.shape[1]
    Mt = np.ascontiguousarray(np.swapaxes(M[:, :kc, :kc], 1, 2))
    alts = [("transposed", numpy_product(Mt, light, kc),
             "your result equals Mᵀ·l: M is read column-major (M[k*coeffs + j]); it is "
             "row-major, row j then column k: M[j*coeffs + k] — transpose your indices"),
            ("row0", np.repeat(exp[:, :1], kc, axis=1),
             "every row of your result equals row 0: the row offset j*coeffs is missing from "
             "the index into M (M[k] instead of M[j*coeffs + k])")]
    # light_rgb read channel-major (light_rgb[c*coeffs + k]): the flat [kc, 3] buffer taken
    # for [3, kc], so "L[k, c]" is the flat buffer's entry c*kc + k.
    flat = np.asarray(light[:kc], dtype=np.float64).ravel()
    alts.append(("channel-major", numpy_product(M, flat.reshape(3, kc).T, kc),
                 "your result equals M·l with the light read channel-major "
                 "(light_rgb[c*coeffs + k]): light_rgb is [coeffs, 3], coefficient-major — "
                 "the three channels of coefficient k are light_rgb[k*3 + c], c = 0, 1, 2"))
    for c in range(3):
        alts.append((f"channel:{'RGB'[c]}", np.repeat(exp[..., c:c + 1], 3, axis=-1),
                     f"every channel equals the {'RGB'[c]} channel: only one colour channel "
                     f"of the light is used (light_rgb[k*3 + c] for c = 0, 1, 2)"))
    return alts


def grade(case, part, student, exp_dir: Path, work: Path):
    if case.params["kind"] == "render":
        return shader.grade(case, part, student, exp_dir, work, function="prt_glossy_apply")
    copy_files(exp_dir, work, ["matrices.npy", "light.npy"])
    failed = run_checked(student, "glossy-apply", _args(case, "out.npy"), work)
    if failed:
        return False, failed, {}
    exp = load_expected(exp_dir / "expected.npy")
    got, err = load_npy(work / "out.npy")
    v = compare_arrays(got, exp, rtol=part.settings["rtol"], what="glossy-apply's output",
                       dtype="float64", labels=LABELS, load_error=err)
    hs = []
    if not v.ok and not v.structural:
        M, light = np.load(exp_dir / "matrices.npy"), np.load(exp_dir / "light.npy")
        hs = hints.diagnose(got, exp, alternatives=_alternatives(M, light, exp), alt_tol=1e-6)
        if not hs and v.metrics.get("rel_err", 1) < 1e-4:
            hs = [hints.Hint("float32", "close but not within the tolerance: accumulate the "
                                        "sums in double (a float accumulator drifts by ~1e-7)")]
    return v.ok, message(v, hs), details(v, hs)
