import importlib
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from prtgrade import hints
from prtgrade.compare import compare_arrays, load_npy
from prtgrade.runner import GraderError

RNG = np.random.default_rng(0)
EXP = RNG.normal(size=(9, 3))


def cmp(got, **kw):
    return compare_arrays(got, EXP, rtol=1e-9, what="light.npy", dtype="float64",
                          labels=("coefficient", "channel"), **kw)


def test_match_and_tolerance():
    assert cmp(EXP.copy()).ok
    assert cmp(EXP * (1 + 1e-12)).ok
    v = cmp(EXP + 1e-6)
    assert not v.ok and not v.structural and v.worst


def test_structure_messages():
    assert "wrong shape (4, 3)" in cmp(EXP[:4]).message
    assert "wrong dtype float32" in cmp(EXP.astype(np.float32)).message
    bad = EXP.copy()
    bad[5, 1] = np.nan
    assert "NaN at coefficient 5, channel 1" in cmp(bad).message
    assert "not implemented yet" in cmp(np.zeros_like(EXP)).message
    assert "was not written" in cmp(None, load_error="light.npy was not written").message


def test_load_npy_does_not_follow_links_or_block_on_fifos(tmp_path):
    """A step's output that is a link to another file (the reference's answer, say) is not
    read through: before, load_npy followed it and graded the linked file."""
    import os
    answer = tmp_path / "answer.npy"
    np.save(answer, np.arange(3.0))
    (tmp_path / "light.npy").symlink_to(answer)
    arr, err = load_npy(tmp_path / "light.npy")
    assert arr is None and "symbolic link" in err, err
    os.mkfifo(tmp_path / "fifo.npy")
    arr, err = load_npy(tmp_path / "fifo.npy")
    assert arr is None and "not a regular file" in err, err
    arr, err = load_npy(answer)
    assert err == "" and arr is not None and arr.tolist() == [0.0, 1.0, 2.0]



def test_load_npy_does_not_follow_a_students_link_to_a_folder_on_the_way(tmp_path):
    """A step (or a survivor of one, after the checks) that swaps the folder its output is in
    for a link to another folder does not make the grader read there; root's own links on the
    way are followed (a system's /home → /usr/home, the test's tmp_path)."""
    import os
    if os.geteuid() != 0:
        pytest.skip("only a root grader tells a student's link from its own (by owner)")
    secret = tmp_path / "expected"
    secret.mkdir()
    np.save(secret / "light.npy", np.arange(3.0))
    work = tmp_path / "work"
    work.mkdir()
    (work / "out").symlink_to(secret)
    os.lchown(work / "out", 65534, 65534)  # made by the step: nobody's
    arr, err = load_npy(work / "out" / "light.npy")
    assert arr is None and err == "out is a symbolic link, not the folder your code writes light.npy in", err
    os.unlink(work / "out")
    (work / "out").symlink_to(secret)  # root's own: followed
    arr, err = load_npy(work / "out" / "light.npy")
    assert err == "" and arr is not None and arr.tolist() == [0.0, 1.0, 2.0]
    arr, err = load_npy(work / "missing" / "light.npy")
    assert arr is None and err == "light.npy was not written", err

def test_a_students_image_is_not_read_through_a_link(tmp_path):
    from prtgrade import envmaps
    ref = envmaps.write_exr(tmp_path / "ref.exr", np.ones((2, 4, 3), dtype=np.float32))
    assert envmaps.read_output_exr(ref).shape == (2, 4, 3)
    (tmp_path / "image.exr").symlink_to(ref)
    with pytest.raises(ValueError, match="symbolic link"):
        envmaps.read_output_exr(tmp_path / "image.exr")


def test_load_npy_refuses_pickles(tmp_path):
    p = tmp_path / "x.npy"
    np.save(p, np.array([{"a": 1}], dtype=object), allow_pickle=True)
    arr, err = load_npy(p)
    assert arr is None and "not a valid .npy" in err
    (tmp_path / "y.npy").write_bytes(b"garbage")
    assert load_npy(tmp_path / "y.npy")[0] is None


def test_scale_hints():
    for s, word in ((math.pi, "1/π"), (1 / math.pi, "twice"), (4 * math.pi, "4π"),
                    (1 / (4 * math.pi), "1/N"), (4.0, "4×")):
        h = hints.scale_hint(EXP * s, EXP)
        assert h is not None and word in h.text, (s, h)
    assert hints.scale_hint(EXP * 1.37, EXP).key == "scale"
    assert hints.scale_hint(EXP + RNG.normal(size=EXP.shape), EXP) is None
    assert hints.scale_hint(EXP, EXP) is None


def test_alternatives_need_a_clear_match():
    alt = EXP + RNG.normal(size=EXP.shape) * 0.1
    hs = hints.diagnose(alt, EXP, alternatives=[("a", alt, "mistake A")])
    assert [h.key for h in hs] == ["a"]
    # not close enough to the alternative: no hint
    hs = hints.diagnose(alt + 0.5, EXP, alternatives=[("a", alt, "mistake A")])
    assert not [h for h in hs if h.key == "a"]


def test_channel_alternatives():
    img = RNG.random((8, 8, 3))
    red = np.repeat(img[..., :1], 3, axis=-1)
    hs = hints.diagnose(red, img, alternatives=hints.image_channel_alternatives(img), alt_tol=1e-3)
    assert hs and hs[0].key == "channel:R"


def test_fmt_pair_shows_the_difference():
    from prtgrade.compare import fmt_pair

    e, g = -1.39904411, -1.39904411 - 1.2e-9  # the 1e-9 failure printed as equal
    assert f"{e:.9g}" == f"{g:.9g}"
    a, b = fmt_pair(e, g)
    assert a != b and float(a) == pytest.approx(e, abs=1e-11) and float(b) == pytest.approx(g, abs=1e-11)
    assert (a, b) == ("-1.3990441100", "-1.3990441112")
    assert fmt_pair(2.0, 3.0) == ("2", "3")
    assert fmt_pair(0.5, 0.5) == ("0.5", "0.5")


def test_message_prints_the_digits_that_failed():
    from prtgrade.parts.common import message

    exp = EXP.copy()
    got = exp.copy()
    got[3, 1] += 1e-9 * np.abs(exp).max() * 3
    v = cmp(got)
    assert not v.ok
    line = [ln for ln in message(v, []).splitlines() if ln.startswith("Worst entry")][0]
    e, g = line.split("expected ")[1].split(" (difference")[0].split(", got ")
    assert e != g, line


def srgb_by_hand(x):
    """IEC 61966-2-1 encoding, written out per entry."""
    out = np.empty_like(x, dtype=np.float64)
    for i, v in np.ndenumerate(x):
        v = max(float(v), 0.0)
        out[i] = 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055
    return out


def test_display_encodings_are_the_standard_curves():
    b = RNG.random((64, 3)) * 1.5 - 0.05  # per-vertex radiance: ringing below 0, above 1
    enc = hints.display_encodings(b)
    assert hints.rel_err(enc["srgb-in-shader"], srgb_by_hand(b)) < 1e-15
    assert hints.rel_err(enc["srgb-clamped-in-shader"], srgb_by_hand(np.clip(b, 0, 1))) < 1e-15
    assert hints.rel_err(enc["gamma-in-shader"], np.maximum(b, 0) ** (1 / 2.2)) < 1e-15
    for key in enc:
        assert "encoded twice" in hints.display_encoding_text(key)
    # given those renders as alternatives, each encoding is named and a scale is not confused
    alts = [(k, a, hints.display_encoding_text(k)) for k, a in enc.items()]
    hs = hints.diagnose(enc["gamma-in-shader"], b, alternatives=alts, alt_tol=1e-3)
    assert [h.key for h in hs] == ["gamma-in-shader"]
    assert hints.diagnose(b * 1.1, b, alternatives=alts, alt_tol=1e-3)[0].key == "scale"


def test_power_fit():
    img = RNG.random((16, 16, 3))
    p, res = hints.power_fit(img ** (1 / 2.4), img)
    assert p == pytest.approx(1 / 2.4, rel=1e-9) and res < 1e-9
    p, res = hints.power_fit(img * 1.3, img)  # a scale is not a power curve
    assert res > 0.2 or not 0.3 <= p <= 0.75
    p, res = hints.power_fit(img * np.pi, img)
    assert res > 0.2 or not 0.3 <= p <= 0.75


def test_part1_channel_major_layout_and_average_are_named():
    from prtgrade.parts import light

    exp = RNG.normal(size=(16, 3))
    K = exp.shape[0]
    flat = np.zeros(K * 3)  # what out[c*K + k] = L_{k,c} writes, read back as [K, 3]
    for k in range(K):
        for c in range(3):
            flat[c * K + k] = exp[k, c]
    got = flat.reshape(K, 3)
    hs = hints.diagnose(got, exp, scales=light.SCALES,
                        alternatives=[("layout", light.channel_major(exp), light.LAYOUT_TEXT)])
    assert [h.key for h in hs] == ["layout"] and "out[c*K + k]" in hs[0].text
    hs = hints.diagnose(exp / (4 * math.pi), exp, scales=light.SCALES)
    assert "average" in hs[0].text and "1/(4π)" in hs[0].text
    assert "sample" not in hs[0].text and "N" not in hs[0].text.replace("ΔΩ", "")


def test_a_failure_by_a_hair_is_printed_unequal_to_the_tolerance():
    exp = np.ones((9, 3))
    got = exp.copy()
    got[0, 0] += 1.0000004e-9  # 1.0000003e-9 after float64 rounding near 1
    v = compare_arrays(got, exp, rtol=1e-9, what="light.npy", dtype="float64",
                       labels=("coefficient", "channel"))
    assert not v.ok and "exceeds the tolerance 1e-09" in v.message
    shown = v.message.split("max error ")[1].split(" ")[0]
    assert shown.startswith("1.000000") and float(shown) > 1e-9, v.message  # not "1.000e-09"


class _WritesItsOutput:
    """A student binary that succeeds and writes the file its part reads back."""

    def __init__(self, name: str):
        self.name = name

    def run(self, command, args, cwd):
        np.save(Path(cwd) / self.name, EXP)
        return SimpleNamespace(ok=True)


@pytest.mark.parametrize("module, output", [("light", "light.npy"), ("rotation", "rotated.npy"),
                                            ("glossy", "out.npy")])
def test_missing_expected_array_is_a_grader_error_naming_the_file(module, output, tmp_path):
    """An expected directory without the reference's array used to reach compare_arrays as
    None and fail with "AttributeError: 'NoneType' object has no attribute ...", naming no
    file; it is the grader's fault, and the message says which file is missing."""
    part = importlib.import_module(f"prtgrade.parts.{module}")
    exp_dir, work = tmp_path / "expected", tmp_path / "work"
    exp_dir.mkdir()
    work.mkdir()
    case = SimpleNamespace(params={"order": "2", "rotate_deg": [0, 0, 30], "kind": "apply",
                                   "count": 1, "seed": 1})
    settings = SimpleNamespace(settings={"rtol": 1e-9})
    with pytest.raises(GraderError, match=r"expected.*\.npy was not written"):
        part.grade(case, settings, _WritesItsOutput(output), exp_dir, work)


def test_part1_reversed_m_order_is_named():
    """Writing (l, m) to k = l(l+1) − m reverses each band: found by a student of the release
    (no hint before: the message gave only the worst coefficient)."""
    from prtgrade.parts import light

    exp = RNG.normal(size=(16, 3))  # order 3
    got = np.zeros_like(exp)
    for l in range(4):
        for m in range(-l, l + 1):
            got[l * (l + 1) - m] = exp[l * (l + 1) + m]
    assert got[0].tolist() == exp[0].tolist() and got[1].tolist() == exp[3].tolist()
    alts = [("layout", light.channel_major(exp), light.LAYOUT_TEXT),
            ("m-reversed", light.m_reversed(exp), light.M_REVERSED_TEXT)]
    hs = hints.diagnose(got, exp, scales=light.SCALES, alternatives=alts)
    assert [h.key for h in hs] == ["m-reversed"] and "k = l(l+1) + m" in hs[0].text
    assert hints.diagnose(exp[::-1].copy(), exp, alternatives=alts) == []  # not any reversal


def test_transfer_weight_in_the_denominator_is_named():
    """scale = ρ / (π · w) instead of ρ / π · w (the 1/π placed with the weight under the
    fraction bar): (N/4π)² too large. Found by a student of the release: the hint only said
    'a constant factor is wrong'."""
    from prtgrade.parts import transfer

    n = 256
    case = SimpleNamespace(params={"samples": n})
    exp = RNG.normal(size=(40, 9))
    w = 4 * math.pi / n
    got = exp / w ** 2  # (ρ/(π w)) / (ρ w / π)
    hs = hints.diagnose(got, exp, scales=transfer._scales(case))
    assert len(hs) == 1 and "ρ/(π·w)" in hs[0].text, hs


def test_a_bounce_over_unoccluded_samples_is_named_not_an_internal_error():
    """transfer_bounce summing over every sample calls interpolate() on escaped rays: the
    framework stops with exit 3 ("internal error"). Found by a student of the release: the
    message read as a framework bug; it now names the mistake."""
    from prtgrade.parts import common
    from prtgrade.sandbox import StepResult

    err = ("prtlab: internal error at framework/transfer/transfer_field.cpp:16: interpolate() "
           "needs a hit: this sample's ray escaped (triangle == UINT32_MAX; check "
           "vis.occluded[i] first) (hit.triangle < triangles)")
    msg = common.step_message("precompute", StepResult(["prtlab"], 3, "", err, 0.1))
    assert "Hint: your transfer_bounce" in msg and "vis.occluded[i] != 0" in msg
    other = common.step_message("precompute", StepResult(["prtlab"], 3, "", "boom", 0.1))
    assert "Hint" not in other


def test_a_timed_out_step_hints_at_an_endless_loop():
    """A Part 1 loop whose counter never advances: every case waited 60 s and said only
    'timed out after 60 s (killed)' (a student of the release); now it says what to look for."""
    from prtgrade.parts import common
    from prtgrade.sandbox import StepResult

    r = StepResult(["prtlab"], None, "", "", 60.0, timed_out=True)
    msg = common.step_message("project", r)
    assert "timed out after 60 s" in msg and "Hint:" in msg and "never ends" in msg
    ok = common.step_message("project", StepResult(["prtlab"], 2, "", "bad", 0.1))
    assert "never ends" not in ok


def test_a_students_image_is_parsed_outside_the_grader(tmp_path, monkeypatch):
    """OpenEXR never parses a student's bytes in the grader's process (exr_child): with the
    module poisoned here, the pixels still come back, bit for bit, from the sandboxed child."""
    import sys

    from prtgrade import envmaps, exr_child
    if exr_child.child_works() is not None:
        pytest.skip(f"the sandboxed parser does not run here: {exr_child.child_works()}")
    want = np.arange(2 * 5 * 3, dtype=np.float32).reshape(2, 5, 3) / 7
    path = envmaps.write_exr(tmp_path / "image.exr", want)

    class Poison:
        def __getattr__(self, name):
            if name.startswith("__"):  # importlib's own look-ups (__spec__, …)
                raise AttributeError(name)
            raise AssertionError(f"the grader itself used OpenEXR.{name} on a student's file")

    monkeypatch.setitem(sys.modules, "OpenEXR", Poison())
    got = envmaps.read_output_exr(path)
    assert got.dtype == np.float32 and np.array_equal(got, want)


def test_a_file_openexr_refuses_is_named_with_the_reason(tmp_path):
    from prtgrade import envmaps
    (tmp_path / "image.exr").write_bytes(b"v/1\x01" + b"\x00" * 200)  # the magic, then junk
    with pytest.raises(ValueError, match=r"image\.exr is not a readable EXR \(.+\)"):
        envmaps.read_output_exr(tmp_path / "image.exr")


def test_an_image_without_rgb_channels_is_named(tmp_path):
    import OpenEXR

    from prtgrade import envmaps
    y = np.ones((2, 3), dtype=np.float32)
    with OpenEXR.File({"compression": OpenEXR.NO_COMPRESSION, "type": OpenEXR.scanlineimage},
                      {"Y": y}) as f:
        f.write(str(tmp_path / "image.exr"))
    with pytest.raises(ValueError, match=r"no channel R, G, B \(it has Y\)"):
        envmaps.read_output_exr(tmp_path / "image.exr")
