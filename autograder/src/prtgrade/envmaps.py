"""Test environment maps written by the grader (OpenEXR, float32 RGB, lat-long).

Every map is an analytic function of direction sampled at the lat-long texel centres of
docs/conventions.md, so a rotated map is the same function at R⁻¹ω, and every map is
positive (the envmap loader rejects genuinely negative radiance).
Specs are plain dicts (they appear in rubric.toml and in cache keys):
  {"kind": "constant", "rgb": [r, g, b]}
  {"kind": "sh_basis", "k": K, "rgb": [r, g, b]}     1 + 0.9 Y_k(ω)/max|Y_k|, per channel × rgb
  {"kind": "lobes", "seed": S, "count": n}            a sky gradient + n random coloured lobes
  {"kind": "suns", "rgb": sky, "suns": [{"elevation": e, "azimuth": a, "radius": r,
   "rgb": [r, g, b], "limb": k}, ...]}                 a constant sky with sun discs (degrees): a
                                                      texel centre at angle α < r from a sun's
                                                      centre has sky + (rgb − sky)(1 − k(α/r)²)
                                                      (limb darkening, k default 0.5: the centre
                                                      texel is the brightest, as in a real sun)
  optional "rotate_deg": [x, y, z] (L'(ω) = L(R⁻¹ω)), "width", "height"
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import shbasis

DEFAULT_W, DEFAULT_H = 64, 32


def _lobes(seed: int, count: int):
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(count, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    sharp = rng.uniform(2.0, 12.0, size=count)
    colour = rng.uniform(0.2, 3.0, size=(count, 3))
    sky = rng.uniform(0.05, 0.6, size=(2, 3))
    return axes, sharp, colour, sky


def radiance(spec: dict, dirs: np.ndarray) -> np.ndarray:
    """[N, 3] linear RGB radiance of spec in the (unit) directions dirs [N, 3]."""
    d = np.asarray(dirs, dtype=np.float64).reshape(-1, 3)
    if spec.get("rotate_deg"):
        d = d @ shbasis.rotation_xyz_deg(spec["rotate_deg"])  # rows (Rᵀ d)ᵀ = R⁻¹ω
    kind = spec["kind"]
    rgb = np.asarray(spec.get("rgb", [1.0, 1.0, 1.0]), dtype=np.float64)
    if kind == "constant":
        return np.tile(rgb, (d.shape[0], 1))
    if kind == "sh_basis":
        k = int(spec["k"])
        order = shbasis.band_of(k)
        y = shbasis.sh_eval(order, d)[:, k]
        # max |Y_k| over the sphere, numerically on a fine grid (only used to stay positive)
        g_dirs, _ = shbasis.latlong_texels(256, 128)
        peak = np.abs(shbasis.sh_eval(order, g_dirs)[:, k]).max()
        return (1.0 + 0.9 * y / peak)[:, None] * rgb[None, :]
    if kind == "lobes":
        axes, sharp, colour, sky = _lobes(int(spec["seed"]), int(spec.get("count", 3)))
        up = (d[:, 1:2] + 1) / 2
        out = sky[0][None, :] * (1 - up) + sky[1][None, :] * up
        for a, s, c in zip(axes, sharp, colour):
            out = out + c[None, :] * np.exp(s * (d @ a - 1.0))[:, None]
        return out
    if kind == "suns":
        out = np.tile(rgb, (d.shape[0], 1))
        for sun in spec.get("suns", []):
            inside, alpha = sun_mask(sun, d), sun_angle(sun, d)
            falloff = 1 - float(sun.get("limb", 0.5)) * (alpha[inside] / np.radians(sun["radius"])) ** 2
            out[inside] = rgb + (np.asarray(sun["rgb"], dtype=np.float64) - rgb) * falloff[:, None]
        return out
    raise ValueError(f"unknown envmap kind {kind!r}")


def sun_direction(sun: dict) -> np.ndarray:
    """The unit direction of a sun spec: elevation up from the horizon, azimuth from −Z towards
    +X (docs/scenes.md), in degrees."""
    e, a = np.radians(float(sun["elevation"])), np.radians(float(sun["azimuth"]))
    return np.array([np.cos(e) * np.sin(a), np.sin(e), -np.cos(e) * np.cos(a)])


def sun_angle(sun: dict, dirs: np.ndarray) -> np.ndarray:
    """[N] the angle (rad) of each direction (unrotated frame) from the sun's centre."""
    c = sun_direction(sun)
    return np.arctan2(np.linalg.norm(np.cross(dirs, c), axis=1), dirs @ c)


def sun_mask(sun: dict, dirs: np.ndarray) -> np.ndarray:
    """[N] bool: the directions (unrotated frame) strictly inside the sun's disc."""
    return sun_angle(sun, dirs) < np.radians(float(sun["radius"]))


def image(spec: dict) -> np.ndarray:
    """The [H, W, 3] float32 lat-long image of spec."""
    w = int(spec.get("width", DEFAULT_W))
    h = int(spec.get("height", DEFAULT_H))
    dirs, _ = shbasis.latlong_texels(w, h)
    return radiance(spec, dirs).reshape(h, w, 3).astype(np.float32)


def write_exr(path: Path, img: np.ndarray) -> Path:
    import OpenEXR  # local: only the writers need it

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    with OpenEXR.File(header, {"RGB": np.ascontiguousarray(img, dtype=np.float32)}) as f:
        f.write(str(path))
    return path


def read_exr(path: Path) -> np.ndarray:
    """[H, W, 3] float32 (R, G, B; a missing channel is a ValueError naming it). For the
    grader's own files; a student's image goes through read_output_exr."""
    from .exr_child import exr_rgb

    return exr_rgb(str(path))


MAX_EXR_BYTES = 1 << 30  # a 16k × 16k float RGB image is 3 GiB raw; our renders are < 64 MiB


def read_output_exr(path: Path) -> np.ndarray:
    """The pixels of an image a student's step wrote: its bytes taken through
    compare.read_output (no link followed, at most MAX_EXR_BYTES) and parsed by OpenEXR in a
    sandboxed child (exr_child: never in the grader's own process). ValueError with the reason
    when there is no such file or it is not a readable RGB EXR."""
    from .compare import read_output
    from .exr_child import parse_untrusted_exr

    data, err = read_output(path, MAX_EXR_BYTES)
    if data is None:
        raise ValueError(err)
    return parse_untrusted_exr(data, Path(path).name)


def write_envmap(spec: dict, path: Path) -> Path:
    return write_exr(path, image(spec))


def random_rotation_deg(rng: np.random.Generator) -> list[float]:
    return [float(round(v, 3)) for v in rng.uniform([-180, -90, -180], [180, 90, 180])]


def random_suns(rng: np.random.Generator, width: int = 256, height: int = 128) -> dict:
    """A "suns" spec: one or two small discs (≥ 60° apart, 15–75° up) on a constant sky, each
    carrying 0.3–1.5× the sky's energy (well above the 5 % threshold). Each disc lies within
    0.9·θ_0 of its brightest texel (θ_0 = 2√ΔΩ of that texel, the first cone of Part 7), drawn
    again until it does: the first cone then holds the whole disc and its ring only sky, so a
    correct extraction is exact on it whatever the plateau rule does with a disc's rim (the
    public cases and the fixed hidden one exercise the growth; parts/lights.py checks the
    reference against the exact answer on every case)."""
    sky = rng.uniform(0.2, 1.2, 3)
    luma = np.array([0.2126, 0.7152, 0.0722])
    sky_energy = 4 * np.pi * float(sky @ luma)
    dirs, sa = shbasis.latlong_texels(width, height)
    suns: list[dict] = []
    for _ in range(int(rng.integers(1, 3))):
        for _try in range(200):
            sun = {"elevation": float(round(rng.uniform(15, 75), 2)),
                   "azimuth": float(round(rng.uniform(-180, 180), 2)),
                   "radius": float(round(rng.uniform(1.0, 3.0), 2)), "rgb": [2.0, 2.0, 2.0]}
            c = sun_direction(sun)
            if any(np.degrees(np.arccos(np.clip(c @ sun_direction(o), -1, 1))) < 60 for o in suns):
                continue
            inside = sun_mask(sun, dirs)
            if inside.sum() < 4:
                continue
            ang = sun_angle(sun, dirs)
            peak = np.flatnonzero(inside)[np.argmin(ang[inside])]  # limb darkening: the centre
            spread = np.arccos(np.clip(dirs[inside] @ dirs[peak], -1, 1)).max()
            if spread <= 0.9 * 2 * np.sqrt(sa[peak]):
                break
        else:
            break
        omega = float(sa[inside].sum())
        hue = rng.uniform(0.6, 1.0, 3)
        hue /= float(hue @ luma)
        excess = float(rng.uniform(0.3, 1.5)) * sky_energy / (0.8 * omega)  # 0.8: the limb's mean
        sun["rgb"] = [float(round(v, 4)) for v in sky + hue * excess]
        suns.append(sun)
    return {"kind": "suns", "rgb": [float(round(v, 4)) for v in sky], "suns": suns,
            "width": width, "height": height}


def spec_label(spec: dict) -> str:
    kind = spec["kind"]
    if kind == "constant":
        s = "constant " + ",".join(f"{v:g}" for v in spec.get("rgb", [1, 1, 1]))
    elif kind == "sh_basis":
        k = int(spec["k"])
        l = shbasis.band_of(k)
        s = f"1 + SH basis Y_{l},{k - l * (l + 1)}"
    elif kind == "suns":
        n = len(spec.get("suns", []))
        s = f"{n} sun disc{'s' if n != 1 else ''} on a constant sky" if n else "overcast sky"
    else:
        s = f"{spec.get('count', 3)} random lobes (seed {spec['seed']})"
    if spec.get("rotate_deg"):
        s += " rotated " + ",".join(f"{v:g}" for v in spec["rotate_deg"]) + "°"
    return s


