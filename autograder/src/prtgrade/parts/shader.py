"""Part 5: the diffuse PRT shader. The student's binary renders the REFERENCE precompute data
(so only the shader differs) and is compared with the reference's render of the same data:
FLIP mean and 99th percentile and PSNR of the tone-mapped images (images.py).

Images are SIZE² (the report shows them at that size); the student renders at the size of the
expected image, so expected data made at another size still grades. Hints (hints.py):
  every channel = one channel, channels permuted           (image_channel_alternatives)
  only the first 9 coefficients used at a higher order: the reference's render of the same
  data with --order 2 (ref_order2.exr, written by expected() for orders above 2)
  the result encoded for display (sRGB / gamma) in the shader: f(B_v) of the reference's
  per-vertex radiance, rendered (common.render_vertex_colours) — the rasterizer interpolates
  what the vertex shader returns, so f of the reference image is not what such a shader
  draws (measured: 0.2 of the peak apart on the sphere-on-plane case's large floor
  triangles). Rendered only when the image looks like a power curve of the reference, one
  encoding at a time until one matches.
  k never advanced (the ++k forgotten): a large multiple of the band-0-only render (TEXT_STUCK)
  the loop over the wrong k: band 0 skipped, k < order, order + 1, order², 2·order + 1
  (coefficient_ranges), each Σ_{lo ≤ k < hi} T_k·L_k rendered — tried when nothing else matched.
"""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from .. import envmaps, hints, images, scenes, shbasis
from .common import render_vertex_colours, run_checked, write_env

SIZE = 256
FIRST9 = "ref_order2.exr"  # the reference's render with (2+1)² = 9 coefficients
TEXT_FIRST9 = ("your image equals the reference rendered with only the first 9 coefficients "
               "(order 2): the loop stops at 9 instead of coeffs — at order {order} the light "
               "and transfer have {k} coefficients, and bands 3 and up carry the sharper light "
               "and shadows")
# A loop over the wrong range of k: the coefficient count taken for the order (k < order, k <
# order + 1), the order squared for (order+1)², band 0 skipped. Each candidate is Σ_{lo ≤ k < hi}
# T_k·L_k per vertex, rendered (render_vertex_colours: the rasterizer interpolates the sum,
# which is linear, so this is the image such a shader draws).
TEXT_RANGE = ("your image equals the reference's sum over k = {lo} … {last} only ({n} of the {k} "
              "coefficients){why}: the loop must run over k = 0 … coeffs − 1{tail}")
TEXT_COUNT = (" — coeffs is already the coefficient count (order+1)² = {k} at order {order}, not "
              "the order")


# k never advances (`for (uint k = 0u; k < coeffs;)`): T_0·L_0 is added until something stops the
# loop. lavapipe's compiler ends every loop after 65 535 iterations (measured: the sphere's
# centre at 65 114× its band-0 term, the interpolation of vertices at 65 535×), so the image is a
# large multiple s of the band-0-only render; a GPU hangs instead (render/gpu_wait.h stops it).
# The residual: 65 535 float32 additions of one value drift by up to ~n·ε/2 ≈ 4e-3 relative,
# differently per vertex; 2e-2 leaves room. s ≥ 100: far more repeats than any coefficient count.
STUCK_MIN_SCALE, STUCK_RESIDUAL = 100.0, 2e-2
TEXT_STUCK = ("your image is {s:.0f}× the reference's band-0 term T_0·L_0 alone: k never "
              "advances, so the loop adds T_0·L_0 over and over until the driver stops it "
              "(lavapipe ends any loop after 65 535 iterations; a GPU hangs or resets) — the ++k "
              "of for (uint k = 0u; k < coeffs; ++k) is missing")


def coefficient_ranges(order: int, k: int, has_first9: bool) -> dict[str, tuple[int, int, str]]:
    """{key: (lo, hi, why)} of the loop-range mistakes worth a render, for k = (order+1)²
    coefficients; the first 9 (TEXT_FIRST9's own image) left out where it is rendered."""
    out = {"skips-band0": (1, k, ": band 0, the constant term, is left out (k starts at 1)")}
    for hi, why in ((order, ", k < order"), (order + 1, ", k < order + 1"),
                    (order * order, ", k < order²: band {order} left out"),
                    (2 * order + 1, ", k < 2·order + 1")):
        if 1 <= hi < k and not (hi == 9 and has_first9) and f"first-{hi}" not in out:
            out[f"first-{hi}"] = (0, hi, why.format(order=order))
    return out


# The reference's own SH ringing: an order-N light and transfer sum to slightly negative
# radiance where the true value is near 0 (the sun case of rubric.toml: -3.7 % of the peak on
# the dark side). Tone mapping clamps it in both images, so a shader returning max(B, 0) passes
# FLIP; the linear image does not. Checked where the reference is below -1e-3 of its peak
# (float32 sums of the same terms in another order differ by ~1e-6 of the peak: no sign
# flips) on at least 100 pixels (a case with a few near-zero pixels is left alone); the
# student's values there may differ by 5 % of the most negative value (float32 round-off: ~1e-4).
NEGATIVE_OF_PEAK, NEGATIVE_MIN_PIXELS, NEGATIVE_RTOL = 1e-3, 100, 0.05
TEXT_CLAMPED = ("on the {n} pixels where the reference is negative (SH ringing on the dark "
                "side, down to {low:.3g}) your image is 0 or above: the result is clamped "
                "(max(·, 0.0)). Return the sum as it is — the EXR keeps the slightly negative "
                "ringing on purpose, and the display clamps it once on output")


# Worth rendering the display encodings when the pixels fit got ≈ ref^p with p near 1/2.2:
# the gamma mutant's pixels fit p = 0.47 with an rms log residual of 0.039 (interpolation
# across triangles); 0.2 and p in [0.3, 0.75] leave room for sRGB's curve and other meshes.
POWER_PLAUSIBLE = (0.3, 0.75, 0.2)


def prepare(case, d: Path) -> None:
    env = write_env(case.params, d)
    p = case.params
    scenes.write_scene(p["scene"], env, Path(d) / "scene.json", order=p["order"],
                       samples=p["samples"], modes=[p["mode"]], seed=p.get("seed", 1))


def _render_args(case, prt: str, out: str, size: tuple[int, int] = (SIZE, SIZE),
                 order: int | None = None) -> list:
    return ["scene.json", "--prt", prt, "--out", out, "--width", size[0], "--height", size[1],
            "--mode", case.params["mode"], "--order",
            case.params["order"] if order is None else order]


def expected(case, ref, d: Path) -> None:
    p = case.params
    ref.run("precompute", ["scene.json", "--out", "ref", "--force", "--modes", p["mode"],
                           "--order", p["order"], "--samples", p["samples"], "--no-cache"], cwd=d)
    ref.run("render", _render_args(case, "ref", "ref.exr"), cwd=d)
    if case.part == "shader" and int(p["order"]) > 2:
        ref.run("render", _render_args(case, "ref", FIRST9, order=2), cwd=d)


def _load(path: Path) -> tuple[np.ndarray | None, str]:
    if not path.is_file() and not path.is_symlink():
        return None, f"{path.name} was not written"
    try:
        return envmaps.read_output_exr(path), ""
    except ValueError as e:  # read_output's reason: a link, not a regular file, too large
        return None, str(e)
    except Exception as e:  # noqa: BLE001
        return None, f"{path.name} is not a readable EXR ({e})"


def _encoding_hint(case, got, ref, diff, exp_dir: Path, student, work: Path):
    """The display encoding (hints.DISPLAY_ENCODINGS, in order) whose render of the reference's
    f(B_v) matches the student's image, or None. Each candidate costs a render: tried only when
    the pixels look like a power curve of the reference, and the first match ends the search."""
    lo, hi, res_max = POWER_PLAUSIBLE
    p, res = hints.power_fit(got[diff], ref[diff])
    if not (lo <= p <= hi and res <= res_max):
        return None
    T = np.load(exp_dir / "ref" / f"transfer_{case.params['mode']}.npy").astype(np.float64)
    L = np.load(exp_dir / "ref" / "light.npy").astype(np.float64)
    kc = min(shbasis.sh_count(int(case.params["order"])), T.shape[1], L.shape[0])
    radiance = T[:, :kc] @ L[:kc]
    size = (ref.shape[1], ref.shape[0])
    for key, colours in hints.display_encodings(radiance).items():
        img = render_vertex_colours(student, colours, case.params["mode"], work,
                                    f"hint-{key}", size, keys_from=exp_dir / "ref" / "meta.json")
        if img is None or img.shape != ref.shape:
            continue
        hs = hints.diagnose(got[diff], ref[diff], alt_tol=1e-3, alternatives=[
            (key, img[diff], hints.display_encoding_text(key))])
        if hs and hs[0].key == key:
            return hs[0]
    return None


def _range_hint(case, got, ref, diff, exp_dir: Path, student, work: Path, has_first9: bool):
    """A loop that never advances (TEXT_STUCK) or the loop-range mistake (coefficient_ranges)
    whose render matches the student's image, or None; one render per candidate, the first
    match ends the search."""
    T = np.load(exp_dir / "ref" / f"transfer_{case.params['mode']}.npy").astype(np.float64)
    L = np.load(exp_dir / "ref" / "light.npy").astype(np.float64)
    order = int(case.params["order"])
    k = min(shbasis.sh_count(order), T.shape[1], L.shape[0])
    size = (ref.shape[1], ref.shape[0])
    band0 = render_vertex_colours(student, T[:, :1] @ L[:1], case.params["mode"], work,
                                  "hint-band0", size, keys_from=exp_dir / "ref" / "meta.json")
    if band0 is not None and band0.shape == ref.shape:
        s, res = hints.scale_fit(got[diff], band0[diff])
        if s >= STUCK_MIN_SCALE and res <= STUCK_RESIDUAL:
            return hints.Hint("k-stuck", TEXT_STUCK.format(s=s))
    for key, (lo, hi, why) in coefficient_ranges(order, k, has_first9).items():
        img = render_vertex_colours(student, T[:, lo:hi] @ L[lo:hi], case.params["mode"], work,
                                    f"hint-{key}", size, keys_from=exp_dir / "ref" / "meta.json")
        if img is None or img.shape != ref.shape:
            continue
        tail = TEXT_COUNT.format(k=k, order=order) if lo == 0 else ""
        text = TEXT_RANGE.format(lo=lo, last=hi - 1, n=hi - lo, k=k, why=why, tail=tail)
        hs = hints.diagnose(got[diff], ref[diff], alt_tol=1e-3,
                            alternatives=[(key, img[diff], text)])
        if hs and hs[0].key == key:
            return hs[0]
    return None


def _hints(case, got, ref, exp_dir: Path, function: str, student, work: Path) -> list[str]:
    diff = np.abs(got - ref).max(axis=-1) > 1e-6 * max(1.0, float(np.abs(ref).max()))
    if not diff.any():
        diff = np.ones(got.shape[:2], bool)
    if not np.any(got[diff]):
        return [f"the object is black: {function} returns 0 — not implemented yet?"]
    alts = list(hints.image_channel_alternatives(ref))
    if function == "prt_shade_diffuse":
        first9, _ = _load(exp_dir / FIRST9)
        if first9 is not None and first9.shape == ref.shape:
            order = int(case.params["order"])
            text = TEXT_FIRST9.format(order=order, k=shbasis.sh_count(order))
            alts.append(("first-9", first9, text))
    hs = hints.diagnose(got[diff], ref[diff], alt_tol=1e-3,
                        alternatives=[(k, a[diff], t) for k, a, t in alts])
    if function == "prt_shade_diffuse" and (not hs or hs[0].key == "scale"):
        enc = _encoding_hint(case, got, ref, diff, exp_dir, student, work)
        if enc is None and not hs:
            enc = _range_hint(case, got, ref, diff, exp_dir, student, work,
                              any(a[0] == "first-9" for a in alts))
        hs = [enc] if enc is not None else hs
    return [h.text for h in hs]


def grade(case, part, student, exp_dir: Path, work: Path, function: str = "prt_shade_diffuse"):
    """function: the student's GLSL function the render exercises (named in the hints)."""
    prt = work / "ref-prt"
    if prt.exists():
        shutil.rmtree(prt)
    shutil.copytree(exp_dir / "ref", prt)
    ref, _ = _load(exp_dir / "ref.exr")
    if ref is None:
        return False, "grader error (not your fault; tell the staff): no reference image", {}
    size = (ref.shape[1], ref.shape[0])
    failed = run_checked(student, "render", _render_args(case, "ref-prt", "image.exr", size), work)
    if failed:
        return False, failed, {}
    got, err = _load(work / "image.exr")
    if got is None:
        return False, err, {}
    if got.shape != ref.shape:
        return False, f"image.exr is {got.shape[1]}×{got.shape[0]}, expected {ref.shape[1]}×{ref.shape[0]}", {}
    bad = ~np.isfinite(got)
    if bad.any():
        y, x, c = (int(i) for i in np.argwhere(bad)[0])
        return False, f"your image contains NaN/Inf at pixel ({x}, {y}), channel {'RGB'[c]}", {}
    s = part.settings
    ref_ldr, got_ldr = images.tonemap(ref), images.tonemap(got)
    mean, p99, heat = images.flip(ref_ldr, got_ldr)
    psnr = images.psnr(ref_ldr, got_ldr)
    ok = mean <= s["flip_mean_max"] and p99 <= s["flip_p99_max"] and psnr >= s["psnr_min"]
    metrics = {"FLIP mean": mean, "FLIP mean max": s["flip_mean_max"],
               "FLIP p99": p99, "FLIP p99 max": s["flip_p99_max"],
               "PSNR dB": psnr, "PSNR min dB": s["psnr_min"]}
    msg = [f"image vs reference: FLIP mean {mean:.4f} (≤ {s['flip_mean_max']}), "
           f"99th percentile {p99:.4f} (≤ {s['flip_p99_max']}), PSNR {psnr:.1f} dB "
           f"(≥ {s['psnr_min']})" + (": matches" if ok else ": differs")]
    negative = _negative_check(got, ref)
    if negative is not None:
        neg_err, line, hint = negative
        metrics["negative error"], metrics["negative error max"] = neg_err, NEGATIVE_RTOL
        msg.append(line)
        if neg_err > NEGATIVE_RTOL:
            ok = False
            if hint:
                msg.append(f"Hint: {hint}")
                return ok, "\n".join(msg), _details(metrics, ref_ldr, got_ldr, heat)
    if not ok:
        msg += [f"Hint: {h}" for h in _hints(case, got, ref, exp_dir, function, student, work)]
    return ok, "\n".join(msg), _details(metrics, ref_ldr, got_ldr, heat)


def _details(metrics, ref_ldr, got_ldr, heat) -> dict:
    return {"metrics": metrics,
            "images": [("reference", images.png_data_uri(ref_ldr)),
                       ("yours", images.png_data_uri(got_ldr)),
                       ("FLIP error", images.png_data_uri(heat))]}


def _negative_check(got, ref) -> tuple[float, str, str] | None:
    """The linear image where the reference is negative (NEGATIVE_*), or None where it
    hardly is: (error relative to the most negative value, the feedback line, a hint when
    the student's image is clamped there)."""
    neg = ref < -NEGATIVE_OF_PEAK * float(ref.max())
    n = int(neg.any(axis=2).sum())
    if n < NEGATIVE_MIN_PIXELS:
        return None
    err = float(np.abs(got[neg] - ref[neg]).max() / np.abs(ref[neg]).max())
    line = (f"linear radiance where the reference is negative ({n} pixels, down to "
            f"{float(ref.min()):.4g}): error {err:.3g} of its magnitude (≤ {NEGATIVE_RTOL})" +
            (": matches" if err <= NEGATIVE_RTOL else ": differs"))
    clamped = float((got[neg] >= 0).mean()) >= 0.9
    return err, line, TEXT_CLAMPED.format(n=n, low=float(ref.min())) if clamped else ""
