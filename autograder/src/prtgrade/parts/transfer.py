"""Parts 2–4: transfer vectors (`prtlab precompute --modes X`).

Each mode is graded on its own. The student's precompute gets the reference's light and, for
interreflection, the reference's bounce-0 (shadowed) transfer through --inputs-from, so only
the student's function for this mode is exercised.
Hints use reference data of the other modes on the same scene and samples (hints.py derives
each signature):
  unshadowed ≈ band 1 doubled, rest 0     ⇒ no max(0, n·ω) clamp (hints.no_clamp_pattern)
  unshadowed ≈ even bands doubled, odd 0  ⇒ |n·ω| (hints.abs_cosine_pattern)
  unshadowed ≈ 2× but not exactly         ⇒ samples below the horizon mirrored up, weight 4π/N
  unshadowed ≈ bands ×(2, 1.5, 0, …)      ⇒ the cosine dropped, the horizon kept
                                            (cosine_hints.no_cosine_pattern)
  shadowed ≈ unshadowed − shadowed        ⇒ visibility test inverted (exact: same samples)
  shadowed ≈ unshadowed                   ⇒ visibility ignored
  shadowed ≈ bands ×(2, 1.5, 0, …) where  ⇒ the cosine dropped (cosine_hints.shadowed_no_cosine:
    no ray is blocked                       the other vertices depend on which rays were)
  interreflected = Σ_b c_b B_b            ⇒ the bounce's weight (c_b = s^b), the direct light
                                            counted again, Y_k instead of T^{b−1}(hit), … for
                                            any number of bounces (hints.bounce_alternatives)
A failed case whose numbers could be compared also gets pictures: both transfers shaded under
the case's light on its mesh, and their difference (common.shaded_pictures).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .. import cosine_hints, hints, scenes
from ..compare import compare_arrays, load_npy
from .common import (copy_files, details, load_expected, message, run_checked, shaded_pictures,
                     write_env)

LABELS = ("vertex", "coefficient")
# Mirrored samples (two estimates of one hemisphere integral) are 2× within the stratified
# Monte Carlo error; 10 % of the scale is generous for it and far from any other factor.
MIRRORED_SCALE_TOL = 0.1

TEXTS = {
    "no-clamp": "band 0 and band 2 vanish and band 1 is doubled: the cosine is not clamped (use "
                "max(0, n·ω); n·ω alone integrates to band 1 only)",
    "abs-cosine": "bands 0 and 2 are doubled and band 1 vanishes: you use |n·ω| instead of "
                  "max(0, n·ω) (|n·ω| counts the light from behind the surface as if it came "
                  "from the front; skip the samples with n·ω ≤ 0)",
    "mirrored": "your result is about {s:.3g}× the expected one, but not exactly: samples below "
                "the horizon seem to be mirrored into the upper hemisphere while the weight stays "
                "the whole sphere's 4π/N, so the hemisphere is counted twice. Skip the samples "
                "with n·ω ≤ 0 (they are half of the uniform sphere samples) and keep 4π/N",
    "visibility-inverted": "your result equals unshadowed − shadowed: the visibility test is "
                           "inverted (occluded[i] != 0 means the ray is BLOCKED)",
    "visibility-ignored": "your result equals the unshadowed transfer: visibility is ignored",
    "shadowed-no-clamp": "the cosine is not clamped: samples below the horizon contribute (use "
                         "max(0, n·ω))",
    "shadowed-abs-cosine": "you use |n·ω| instead of max(0, n·ω): samples below the horizon "
                           "(never traced, so never blocked) contribute as if they were above",
    "bounce-zero": "your result equals the shadowed transfer: the bounce adds nothing "
                   "(transfer_bounce not implemented yet?)",
    "double-counted": "the shadowed (direct) transfer is counted again in every bounce: a "
                      "bounce must return only the light of that bounce (the framework sums "
                      "shadowed + T¹ + … itself)",
    "double-counted-previous": "the previous bounce T^{b−1} is added into each bounce: a bounce "
                               "must return only its own light (the framework sums the bounces)",
    "uses-basis": "each bounce of yours equals unshadowed − shadowed: you multiply by Y_k(ω_i) "
                  "instead of the previous bounce's transfer T^{b−1}_k(hit_i) at the hit point "
                  "(prev.interpolate(vis.hits[i], t))",
}


def _mode(case) -> str:
    return case.part


def _bounces(case) -> int:
    return int(case.params.get("bounces", 1))


def _ref_modes(case) -> list[str]:
    return {"unshadowed": ["unshadowed"], "shadowed": ["unshadowed", "shadowed"],
            "interreflected": ["unshadowed", "shadowed", "interreflected"]}[_mode(case)]


def _common_args(case, bounces: int | None = None) -> list:
    p = case.params
    args = ["--order", p["order"], "--samples", p["samples"], "--seed", p.get("seed", 1),
            "--no-cache"]
    if _mode(case) == "interreflected":
        args += ["--bounces", bounces or _bounces(case)]
    return args


def prepare(case, d: Path) -> None:
    env = write_env({"envmap": case.params.get("envmap", {"kind": "constant", "rgb": [1, 1, 1],
                                                           "width": 16, "height": 8})}, d)
    p = case.params
    scenes.write_scene(p["scene"], env, Path(d) / "scene.json", order=p["order"],
                       samples=p["samples"], modes=[_mode(case)], bounces=p.get("bounces", 1),
                       seed=p.get("seed", 1))


def expected(case, ref, d: Path) -> None:
    ref.run("precompute", ["scene.json", "--out", "ref", "--force", "--modes",
                           ",".join(_ref_modes(case))] + _common_args(case), cwd=d)
    # The per-bounce terms of hints.bounce_terms need I_1 … I_{n−1} as well.
    for b in range(1, _bounces(case)) if _mode(case) == "interreflected" else ():
        ref.run("precompute", ["scene.json", "--out", f"ref-b{b}", "--force", "--modes",
                               "interreflected"] + _common_args(case, bounces=b), cwd=d)


def _scales(case) -> dict[float, str]:
    n = float(case.params["samples"])
    rho = scenes.ALBEDO
    return {
        rho: f"ρ× too large: the albedo ρ = {rho} is applied twice",
        1 / rho: "1/ρ× too large: the albedo ρ is missing (T contains ρ/π)",
        rho / math.pi: "the albedo is applied twice and 1/π is missing",
        n: "N× too large: the sum is not divided by the sample count (weight 4π instead of 4π/N)",
        1 / n: "1/N× too small: the sample count is divided out twice",
        4 * math.pi / n: "the weight 4π/N is applied twice",
        (n / (4 * math.pi)) ** 2: "(N/4π)²× too large: the weight divides instead of "
                                  "multiplying, ρ/(π·w) for (ρ/π)·w — write "
                                  "v.albedo / kPi * samples.weight",
    }


def _load(d: Path, name: str) -> np.ndarray | None:
    a, _ = load_npy(d / name)
    return None if a is None else a.astype(np.float64)


def _unshadowed_hints(got, exp, scales) -> list[hints.Hint]:
    alts = [("no-clamp", hints.no_clamp_pattern(exp), TEXTS["no-clamp"], hints.PATTERN_MATCH),
            ("abs-cosine", hints.abs_cosine_pattern(exp), TEXTS["abs-cosine"],
             hints.PATTERN_MATCH),
            ("no-cosine", cosine_hints.no_cosine_pattern(exp), cosine_hints.NO_COSINE_TEXT,
             cosine_hints.NO_COSINE_MATCH)]
    hs = hints.diagnose(got, exp, scales=scales, alternatives=alts)
    if not hs:
        s = hints.near_scale(got, exp, 2.0, MIRRORED_SCALE_TOL)
        if s is not None:
            hs = [hints.Hint("mirrored", TEXTS["mirrored"].format(s=s))]
    return hs


def _shadowed_hints(got, exp, refdir: Path, scales) -> list[hints.Hint]:
    alts = []
    unsh = _load(refdir, "transfer_unshadowed.npy")
    if unsh is not None:
        # Below the horizon nothing is traced (V = 1 there), so a mistake in the cosine adds
        # that mistake's unshadowed integral over the lower hemisphere: pattern − unshadowed.
        alts = [("visibility-inverted", unsh - exp, TEXTS["visibility-inverted"]),
                ("visibility-ignored", unsh, TEXTS["visibility-ignored"]),
                ("no-clamp", exp + hints.no_clamp_pattern(unsh) - unsh,
                 TEXTS["shadowed-no-clamp"], hints.PATTERN_MATCH),
                ("abs-cosine", exp + hints.abs_cosine_pattern(unsh) - unsh,
                 TEXTS["shadowed-abs-cosine"], hints.PATTERN_MATCH)]
    hs = hints.diagnose(got, exp, scales=scales, alternatives=alts)
    if not hs and unsh is not None:
        text = cosine_hints.shadowed_no_cosine(got, exp, unsh)
        if text:
            hs = [hints.Hint("no-cosine", text)]
    return hs


def _interreflected_hints(case, got, exp, refdir: Path, exp_dir: Path, scales) -> list[hints.Hint]:
    shad = _load(refdir, "transfer_shadowed.npy")
    if shad is None:
        return hints.diagnose(got, exp)
    n = _bounces(case)
    loaded = [_load(exp_dir / f"ref-b{b}", "transfer_interreflected.npy") for b in range(1, n)]
    steps = [s for s in loaded if s is not None]
    if len(steps) < len(loaded):  # expected data from before the per-bounce terms
        return hints.diagnose(got, exp, alternatives=[("bounce-zero", shad, TEXTS["bounce-zero"])])
    terms = hints.bounce_terms(shad, steps + [exp.astype(np.float64)])
    # A scale of the bounce's weight (each bounce once: T^b × s^b) is the most specific
    # evidence: a small factor such as 1/(4π) also makes the result look like "bounce adds
    # nothing", so it is tried first.
    s, res = hints.series_scale_fit(got.astype(np.float64) - shad, terms[1:])
    subject = ("your bounce (interreflected − shadowed)" if n == 1 else
               f"each of your bounces (fitted over {n}: interreflected − shadowed = Σ_b s^b T^b)")
    h = hints.named_scale(s, res, {**scales,
                                   1 / (4 * math.pi): "the bounce uses weight 1/N instead of 4π/N",
                                   4 * math.pi: "the bounce weight has 4π too many"},
                          subject=subject)
    if h is not None and h.key != "scale":
        return [h]
    alts = [(k, a, TEXTS[k]) for k, a in
            hints.bounce_alternatives(terms, _load(refdir, "transfer_unshadowed.npy")).items()]
    return hints.diagnose(got, exp, alternatives=alts)


def grade(case, part, student, exp_dir: Path, work: Path):
    mode = _mode(case)
    refdir = exp_dir / "ref"
    inputs = work / "ref-inputs"
    copy_files(refdir, inputs, ["light.npy", "meta.json"] +
               (["transfer_shadowed.npy"] if mode == "interreflected" else []))
    failed = run_checked(student, "precompute",
                         ["scene.json", "--out", "out", "--force", "--modes", mode,
                          "--inputs-from", inputs] + _common_args(case), work)
    if failed:
        return False, failed, {}
    name = f"transfer_{mode}.npy"
    exp = load_expected(refdir / name)
    got, err = load_npy(work / "out" / name)
    v = compare_arrays(got, exp, rtol=part.settings["rtol"], what=name, dtype="float32",
                       labels=LABELS, load_error=err)
    hs: list[hints.Hint] = []
    det_images = []
    if not v.ok and not v.structural:
        assert got is not None  # compare_arrays calls a file that did not load structural
        scales = _scales(case)
        g = got.astype(np.float64)
        if mode == "unshadowed":
            hs = _unshadowed_hints(g, exp, scales)
        elif mode == "shadowed":
            hs = _shadowed_hints(g, exp, refdir, scales)
        else:
            hs = _interreflected_hints(case, g, exp, refdir, exp_dir, scales)
        light, _ = load_npy(refdir / "light.npy")
        if light is not None:
            det_images = shaded_pictures(student, mode, light, exp, got, work,
                                         keys_from=refdir / "meta.json")
    det = details(v, hs)
    if det_images:
        det["images"] = det_images
    return v.ok, message(v, hs), det
