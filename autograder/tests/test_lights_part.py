"""The light-extraction bonus part (parts/lights.py) without binaries: the cases' answers (the
NumPy derivation from the texels) agree with the continuous disc they sample, a correct output
built here passes every check, and each known mistake — built here from the case's texels, not
from the part's alternatives — fails with its hint while a correct one gets none. With the
binaries: the reference passes and the stub fails cleanly on every case (test_mutants.py grades
the mutants)."""
from __future__ import annotations

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from prtgrade import cases, envmaps, shbasis
from prtgrade.parts import lights

from grade_testutil import built_binary, has_command

SPEC = {"kind": "suns", "rgb": [0.5, 0.6, 0.8], "width": 256, "height": 128,
        "suns": [{"elevation": 40.5, "azimuth": 31.0, "radius": 4.0, "rgb": [600.0, 540.0, 480.0]}]}
SETTINGS = {"power_rtol": 0.01, "energy_rtol": 1e-6, "direction_tol_deg": 0.05}


def case(spec=SPEC, setting="auto"):
    return cases.Case("lights", "test", {"envmap": spec, "lights": setting})


def texels(spec=SPEC):
    dirs, sa = shbasis.latlong_texels(spec["width"], spec["height"])
    img = envmaps.image(spec).reshape(-1, 3).astype(np.float64)
    return dirs, sa, img


def correct_output(spec=SPEC):
    """What a correct extraction writes: the disc's texels → the sky, the light the excess;
    the cone: the disc plus a margin of sky (sky texels in a cone change nothing)."""
    dirs, sa, img = texels(spec)
    sky = np.float32(spec["rgb"]).astype(np.float64)
    res = img.copy()
    rows, meta = [], {"note": "test", "lights": [], "examined": []}
    for sun in spec["suns"]:
        c = envmaps.sun_direction(sun)
        cone = np.degrees(np.arccos(np.clip(dirs @ c, -1, 1))) < 1.3 * sun["radius"]
        excess = (img[cone] - sky) * sa[cone, None]
        d = (np.maximum(0, (img[cone] - sky) @ lights.LUMA)[:, None] * sa[cone, None] *
             dirs[cone]).sum(axis=0)
        rows.append([*(d / np.linalg.norm(d)), 0.01, *excess.sum(axis=0)])
        res[cone] = sky
        peak = int(np.flatnonzero(cone & (img @ lights.LUMA == (img @ lights.LUMA)[cone].max()))[0])
        meta["lights"].append({"peak_texel": peak, "cone_radius": math.radians(1.3 * sun["radius"]),
                               "cone_solid_angle": float(sa[cone].sum())})
    return np.array(rows).reshape(-1, 7), res, meta


def grade_output(c, got):
    t = lights.truth(c.params["envmap"])
    checks = lights._check(c, t, got, **SETTINGS)
    return checks, ([] if all(x["ok"] for x in checks) else lights._hints(t, got, checks))


def test_truth_agrees_with_the_continuous_disc():
    t = lights.truth(SPEC)
    (s,) = t["suns"]
    cap = 2 * math.pi * (1 - math.cos(math.radians(4.0)))  # the disc's solid angle
    # limb darkening 1 − 0.5(α/r)²: its mean over the disc's area is 1 − 0.5/2
    want = (np.float32([600, 540, 480]) - np.float32([0.5, 0.6, 0.8])) * cap * 0.75
    # 31 texels of ~5e-4 sr sample a 0.0153 sr disc: within ~10 % (its rim is cut by texels)
    assert np.allclose(s["power"], want, rtol=0.15), (s["power"], want)
    assert lights._angle_deg(s["direction"], envmaps.sun_direction(SPEC["suns"][0])) < 0.5
    dirs, sa, img = texels()
    assert math.isclose(sum(t["energy"]), float((img * sa[:, None]).sum()), rel_tol=1e-12)


def test_a_correct_output_passes_and_gets_no_hint():
    checks, hs = grade_output(case(), correct_output())
    assert all(x["ok"] for x in checks), [x["message"] for x in checks if not x["ok"]]
    assert hs == []


@pytest.mark.parametrize("mistake,word", [
    ("no-solid-angle", "solid angle"), ("zero-cone", "energy is lost"),
    ("peak-direction", "peak texel"), ("no-growth", "never grew")])
def test_each_mistake_fails_with_its_hint(mistake, word):
    rows, res, meta = correct_output()
    dirs, sa, img = texels()
    sky = np.float32(SPEC["rgb"]).astype(np.float64)
    c = envmaps.sun_direction(SPEC["suns"][0])
    cone = np.degrees(np.arccos(np.clip(dirs @ c, -1, 1))) < 1.3 * 4.0
    if mistake == "no-solid-angle":
        rows[0, 4:7] = (img[cone] - sky).sum(axis=0)
    elif mistake == "zero-cone":
        res[cone] = 0.0
    elif mistake == "peak-direction":
        rows[0, :3] = dirs[meta["lights"][0]["peak_texel"]]
    else:  # the cone stayed at θ_0: no light kept, the candidate examined
        peak = meta["lights"][0]["peak_texel"]
        meta = {"note": "test", "lights": [],
                "examined": [{"peak_texel": peak, "cone_radius": 2 * math.sqrt(sa[peak])}]}
        rows, res = np.zeros((0, 7)), img.copy()
    checks, hs = grade_output(case(), (rows, res, meta))
    assert not all(x["ok"] for x in checks)
    assert any(word in h.text for h in hs), [h.text for h in hs]


def test_overcast_and_count_settings():
    overcast = {"kind": "suns", "rgb": [0.8, 0.85, 0.9], "width": 64, "height": 32}
    _, sa, img = texels(overcast)
    checks, _ = grade_output(case(overcast), (np.zeros((0, 7)), img, {"lights": []}))
    assert all(x["ok"] for x in checks)
    rows, res, meta = correct_output()
    checks, _ = grade_output(case(setting=0), (rows, res, meta))  # asked for none, got one
    assert not next(x for x in checks if x["name"] == "count")["ok"]


def test_hidden_cases_are_seeded_clear_lights():
    for seed in (1, 2, 20250):
        a = cases.hidden_cases("lights", 3, seed)
        assert [x.params for x in a] == [x.params for x in cases.hidden_cases("lights", 3, seed)]
        for c in a:
            t = lights.truth(c.params["envmap"])
            assert 1 <= len(t["suns"]) <= 2
            for s in t["suns"]:
                frac = float(np.asarray(s["power"]) @ lights.LUMA) / t["luminous_energy"]
                assert frac >= lights.SUN_FRACTION_MIN and s["texels"] >= 4, (seed, frac)


def test_rubric_checks_the_part(tmp_path):
    from prtgrade.rubric_check import RubricError
    text = (cases.rubric_source()[0]).replace('lights = 1\n', 'lights = 7\n', 1)
    p = tmp_path / "rubric.toml"
    p.write_text(text)
    with pytest.raises(RubricError, match='lights.*expected "auto" or an integer 0..4'):
        cases.build_rubric(path=p)
    text = cases.rubric_source()[0].replace("radius = 4.0,", "radius = 40.0,", 1)
    p.write_text(text)
    with pytest.raises(RubricError, match=r"suns\[0\]\.radius"):
        cases.build_rubric(path=p)


REF = built_binary("prtlab-ref")
STUDENT = built_binary("prtlab")


@pytest.mark.binaries
@pytest.mark.skipif(not (has_command(REF, "extract-lights") and has_command(STUDENT, "extract-lights")),
                    reason="prtlab-ref / prtlab with extract-lights not built yet")
def test_reference_passes_and_the_stub_fails_cleanly(tmp_path):
    from prtgrade.runner import Binary

    part = SimpleNamespace(settings=SETTINGS)
    ref, stub = Binary(REF, trusted=True, lesson="reference"), Binary(STUDENT, trusted=True,
                                                                        lesson="student")
    for c in cases.build_rubric(hidden=True, parts=["lights"]).cases:
        exp = tmp_path / f"exp-{c.key()}"
        exp.mkdir()
        lights.prepare(c, exp)
        lights.expected(c, ref, exp)  # GraderError if the reference disagrees with NumPy
        for binary, want in ((ref, True), (stub, False)):
            work = tmp_path / f"{binary.lesson}-{c.key()}"
            work.mkdir()
            lights.prepare(c, work)
            ok, msg, _ = lights.grade(c, part, binary, exp, work)
            assert ok is want, (c.name, binary.lesson, msg)
            if not want:
                assert "not implemented yet" in msg, msg
        assert json.loads((exp / "truth.json").read_text())["width"] == c.params["envmap"]["width"]
