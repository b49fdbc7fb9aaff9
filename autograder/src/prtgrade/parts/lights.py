"""Part 7 (bonus): light extraction for the hybrid (`prtlab extract-lights`, docs/handout.md#part-7).

Every case is a map whose answer is known by construction (envmaps.py kind "suns": sun discs,
brightest at the centre, on a constant sky, written at the lat-long texel centres). What a correct extraction
gives follows from the texels alone, computed here in NumPy, independently of any C++:
  count      one light per sun (every sun of a case carries ≥ SUN_FRACTION_MIN of the map's
             luminous energy, far above the 5 % threshold: checked when the case is prepared);
             an overcast map (no sun) gives none
  direction  the disc's excess-weighted centroid normalize(Σ_disc Y(L − C) ΔΩ ω) (the sky's
             texels in the cone have no excess)
  power      Σ_disc (S − C) ΔΩ per channel, S and C as the float32 texels hold them (the ring
             about a plateaued cone is pure sky: the fill is C)
  energy     Σ residual ΔΩ + Σ_lights power = Σ original ΔΩ per channel
The reference's output must meet the same checks to REF_AGREEMENT (the grader checks itself:
a GraderError otherwise). The student's must meet them to the rubric's power_rtol (the issue's
1 %), energy_rtol (1e-6) and direction_tol_deg; the issue's weaker bound, the direction within
the disc's radius, is reported in the message.
Hints, each from what the mistake would give on these texels: ΔΩ missing from the power
(Σ (S − C) unweighted), the cone's texels set to 0 instead of the fill (energy short by
C·Ω_cone), the peak texel's direction instead of the centroid, a cone that never grew past
θ_0 = 2√ΔΩ_peak; a stub (no peak returned) is named before the numbers.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .. import envmaps, shbasis
from ..compare import load_npy, read_output
from ..hints import Hint
from ..runner import GraderError
from .common import run_checked, write_env

LUMA = np.array([0.2126, 0.7152, 0.0722])  # Rec. 709, as lights/cone_texels.h
MAX_JSON_BYTES = 4 << 20  # lights.json: a few fields per light
SUN_FRACTION_MIN = 0.08  # every sun of a case: ≥ this fraction of the map's energy (threshold 5 %)
# The reference and the NumPy derivation differ by float64 summation order only (≲ n·ε ≈ 1e-12
# for n ≤ 10⁵ texels): 1e-9 keeps a 1000× margin and still tells any real mistake (≥ 1e-3).
REF_AGREEMENT = 1e-9
MATCH = 0.02  # a hint's alternative matches the student's number to 2 % (real mistakes: O(1))


def _setting(case):
    return case.params.get("lights", "auto")


def _args(case, out: str) -> list:
    return ["env.exr", "--lights", _setting(case), "--out", out]


def _rotation(spec: dict) -> np.ndarray:
    return shbasis.rotation_xyz_deg(spec["rotate_deg"]) if spec.get("rotate_deg") else np.eye(3)


def truth(spec: dict) -> dict:
    """The case's answer from its texels (module docstring): per sun its centroid, power, the
    unweighted excess Σ (S − C) (the no-ΔΩ alternative), disc radius; the map's energy."""
    w, h = int(spec.get("width", envmaps.DEFAULT_W)), int(spec.get("height", envmaps.DEFAULT_H))
    dirs, sa = shbasis.latlong_texels(w, h)
    img = envmaps.image(spec).reshape(-1, 3).astype(np.float64)
    local = dirs @ _rotation(spec)  # as envmaps.radiance: the suns are placed at R⁻¹ω
    sky = np.float32(spec["rgb"]).astype(np.float64)
    suns = []
    taken = np.zeros(len(sa), dtype=bool)
    for sun in reversed(spec.get("suns", [])):  # a later sun overwrites an earlier one
        m = envmaps.sun_mask(sun, local) & ~taken
        taken |= m
        excess = img[m] - sky
        c = ((excess @ LUMA) * sa[m])[:, None].T @ dirs[m]
        c = c.ravel()
        suns.append({"direction": (c / np.linalg.norm(c)).tolist(),
                     "power": (excess * sa[m, None]).sum(axis=0).tolist(),
                     "power_unweighted": excess.sum(axis=0).tolist(),
                     "radius_deg": float(sun["radius"]), "texels": int(m.sum())})
    suns.reverse()
    energy = (img * sa[:, None]).sum(axis=0)
    return {"suns": suns, "energy": energy.tolist(), "luminous_energy": float(energy @ LUMA),
            "sky": sky.tolist(), "width": w, "height": h}


def expected_count(case, t: dict) -> int:
    s = _setting(case)
    return len(t["suns"]) if s == "auto" else min(int(s), len(t["suns"]))


def prepare(case, d: Path) -> None:
    write_env(case.params, d)


def expected(case, ref, d: Path) -> None:
    d = Path(d)
    t = truth(case.params["envmap"])
    for i, s in enumerate(t["suns"]):
        frac = float(np.asarray(s["power"]) @ LUMA) / t["luminous_energy"]
        if s["texels"] < 4 or frac < SUN_FRACTION_MIN:
            raise GraderError(f"case {case.name!r}: sun {i} covers {s['texels']} texels and "
                              f"{frac:.1%} of the map's energy: not a clear light for the case "
                              f"(≥ 4 texels, ≥ {SUN_FRACTION_MIN:.0%})")
    (d / "truth.json").write_text(json.dumps(t, indent=1))
    ref.run("extract-lights", _args(case, "reference"), cwd=d)
    got = _load(d / "reference")
    if isinstance(got, str):
        raise GraderError(f"prtlab-ref extract-lights: {got}")
    checks = _check(case, t, got, power_rtol=REF_AGREEMENT, energy_rtol=REF_AGREEMENT,
                    direction_tol_deg=math.degrees(REF_AGREEMENT))
    bad = [c["message"] for c in checks if not c["ok"]]
    if bad:
        raise GraderError("prtlab-ref extract-lights disagrees with the NumPy derivation: " +
                          "; ".join(bad))


def _load(out: Path):
    """(lights [k, 7], residual [N, 3], lights.json) or a message saying what is wrong."""
    lights, why = load_npy(out / "lights.npy")
    if lights is None:
        return f"lights.npy: {why}"
    res, why = load_npy(out / "residual.npy")
    if res is None:
        return f"residual.npy: {why}"
    data, why = read_output(out / "lights.json", MAX_JSON_BYTES)  # no link, FIFO, or flood
    if data is None:
        return f"lights.json: {why}"
    try:
        meta = json.loads(data)
    except (ValueError, RecursionError) as e:  # RecursionError: brackets nested too deep
        return f"lights.json is not valid JSON ({type(e).__name__}: {e})"
    if lights.ndim != 2 or lights.shape[1] != 7:
        return f"lights.npy has shape {lights.shape}, expected [k, 7]"
    if res.ndim != 2 or res.shape[1] != 3:
        return f"residual.npy has shape {res.shape}, expected [texels, 3]"
    if not (np.all(np.isfinite(lights)) and np.all(np.isfinite(res))):
        return "a NaN or Inf in lights.npy or residual.npy"
    return lights.astype(np.float64), res.astype(np.float64), meta


def _angle_deg(a, b) -> float:
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return math.degrees(math.atan2(float(np.linalg.norm(np.cross(a, b))), float(a @ b)))


def _check(case, t: dict, got, *, power_rtol: float, energy_rtol: float,
           direction_tol_deg: float) -> list[dict]:
    """[{name, ok, message, value, sun}] for count, each sun's direction and power, energy."""
    lights, res, _ = got
    out = []
    want = expected_count(case, t)
    ok = lights.shape[0] == want
    out.append({"name": "count", "ok": ok, "value": int(lights.shape[0]),
                "message": f"{lights.shape[0]} light(s) extracted, expected {want}"})
    _, sa = shbasis.latlong_texels(t["width"], t["height"])
    if res.shape[0] != sa.size:
        out.append({"name": "residual", "ok": False, "value": res.shape[0],
                    "message": f"residual.npy has {res.shape[0]} texels, the map {sa.size}"})
        return out
    if ok:
        # Brightest first, as the framework sorts them; each sun to its nearest light.
        suns = sorted(t["suns"], key=lambda s: -float(np.asarray(s["power"]) @ LUMA))[:want]
        for j, s in enumerate(suns):
            k = int(np.argmin([_angle_deg(s["direction"], lights[i, :3])
                               for i in range(lights.shape[0])]))
            ang = _angle_deg(s["direction"], lights[k, :3])
            out.append({"name": "direction", "ok": ang <= direction_tol_deg, "value": ang,
                        "sun": j, "light": k,
                        "message": f"light {k}: {ang:.3g}° from sun {j}'s centre (allowed "
                                   f"{direction_tol_deg:g}°; the disc's radius is "
                                   f"{s['radius_deg']:g}°)"})
            p, e = lights[k, 4:7], np.asarray(s["power"])
            err = float(np.abs(p - e).max() / np.abs(e).max())
            out.append({"name": "power", "ok": err <= power_rtol, "value": err, "sun": j,
                        "light": k,
                        "message": f"light {k}: power ({', '.join(f'{v:.6g}' for v in p)}), "
                                   f"expected ({', '.join(f'{v:.6g}' for v in e)}): off by "
                                   f"{err:.3g} relative (allowed {power_rtol:g})"})
    total = (res * sa[:, None]).sum(axis=0) + lights[:, 4:7].sum(axis=0)
    orig = np.asarray(t["energy"])
    err = float(np.abs(total - orig).max() / np.abs(orig).max())
    out.append({"name": "energy", "ok": err <= energy_rtol, "value": err,
                "message": f"energy: Σ residual ΔΩ + Σ power differs from the map's Σ L ΔΩ by "
                           f"{err:.3g} relative (allowed {energy_rtol:g})"})
    return out


def _hints(t: dict, got, checks: list[dict]) -> list[Hint]:
    lights, res, meta = got
    dirs, sa = shbasis.latlong_texels(t["width"], t["height"])
    suns = sorted(t["suns"], key=lambda s: -float(np.asarray(s["power"]) @ LUMA))
    hs: list[Hint] = []
    failed = {c["name"] for c in checks if not c["ok"]}
    for c in checks:
        if c["ok"] or c["name"] not in ("power", "direction"):
            continue
        s, p = suns[c["sun"]], lights[c["light"]]
        if c["name"] == "power":
            alt = np.asarray(s["power_unweighted"])
            if np.abs(p[4:7] - alt).max() <= MATCH * np.abs(alt).max():
                hs.append(Hint("no-solid-angle", "your power equals Σ (L − F) over the cone "
                               "without the texel solid angle ΔΩ (EnvTexel::solid_angle): "
                               "E = Σ (L − F) ΔΩ"))
        elif c["name"] == "direction":
            info = meta.get("lights", [])
            peak = info[c["light"]].get("peak_texel") if c["light"] < len(info) else None
            if peak is not None and 0 <= int(peak) < len(dirs) and \
                    _angle_deg(p[:3], dirs[int(peak)]) < 1e-6:
                hs.append(Hint("peak-direction", "your light points at its peak texel: the "
                               "direction is the excess-weighted centroid normalize(Σ e_t ω_t) "
                               "of the cone, not the brightest texel's direction"))
    if "energy" in failed and "count" not in failed:
        lost = np.asarray(t["energy"]) - ((res * sa[:, None]).sum(axis=0) +
                                          lights[:, 4:7].sum(axis=0))
        cones = sum(float(x.get("cone_solid_angle", 0)) for x in meta.get("lights", []))
        fill = np.asarray(t["sky"]) * cones
        if cones > 0 and np.abs(lost - fill).max() <= MATCH * np.abs(fill).max():
            hs.append(Hint("zero-cone", "energy is lost: exactly the fill times the cones' "
                           "solid angle. The cone's texels must keep the fill F (the sky "
                           "behind the light) — the light is only the excess L − F over it, "
                           "so subtract the excess, not the whole radiance"))
        else:
            hs.append(Hint("energy", "energy is not conserved: the power must be measured "
                           "against the same float fill F the residual's cone stores, "
                           "E = Σ (L − F) ΔΩ, and no texel outside the cone may change"))
    if failed & {"count", "power"}:
        theta0 = []
        for x in meta.get("lights", []) + meta.get("examined", []):
            peak, cone = x.get("peak_texel"), float(x.get("cone_radius", 0))
            if peak is None or not 0 <= int(peak) < len(sa) or cone <= 0:
                continue
            if abs(cone - 2 * math.sqrt(sa[int(peak)])) <= 1e-6 * cone:
                theta0.append(cone)
        if theta0 and suns and min(theta0) < math.radians(min(s["radius_deg"] for s in suns)):
            hs.append(Hint("no-growth", "your cone never grew: its radius is θ_0 = 2√ΔΩ of the "
                           "peak texel, inside the light. Grow θ by kConeGrowth until the "
                           "excess X(θ) plateaus (changes by ≤ kPlateau)"))
    return hs


def grade(case, part, student, exp_dir: Path, work: Path):
    # truth.json (the answer) stays in exp_dir: a copy in work is readable by the student's step
    failed = run_checked(student, "extract-lights", _args(case, "out"), work)
    if failed:
        return False, failed, {}
    t = json.loads((exp_dir / "truth.json").read_text())
    got = _load(work / "out")
    if isinstance(got, str):
        return False, got, {}
    note = str(got[2].get("note", ""))
    if "found no peak" in note:
        msg = ("extract_light returned no peak — not implemented yet? (the framework extracted "
               f"nothing: {note})")
        return False, msg, {"metrics": {"lights": 0}}
    st = part.settings
    checks = _check(case, t, got, power_rtol=float(st["power_rtol"]),
                    energy_rtol=float(st["energy_rtol"]),
                    direction_tol_deg=float(st["direction_tol_deg"]))
    ok = all(c["ok"] for c in checks)
    metrics: dict[str, float] = {"lights": int(got[0].shape[0]),
                                 "expected lights": expected_count(case, t)}
    for name in ("direction", "power", "energy"):
        vals = [c["value"] for c in checks if c["name"] == name]
        if vals:
            metrics[{"direction": "direction error (deg)", "power": "power error (rel)",
                     "energy": "energy error (rel)"}[name]] = float(max(vals))
    lines = [("all checks passed: " if ok else "failed: ") + "; ".join(
        c["message"] for c in checks if ok or not c["ok"])]
    hs = [] if ok else _hints(t, got, checks)
    lines += [f"Hint: {h.text}" for h in hs]
    lines.append(f"(the framework's note: {note})")
    d: dict[str, object] = {"metrics": metrics}
    if hs:
        d["hints"] = [h.text for h in hs]
    return ok, "\n".join(lines), d
