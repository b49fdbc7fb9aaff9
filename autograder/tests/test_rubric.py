"""rubric.toml means what it says: strict validation (unknown keys, unknown scenes and envmaps,
totals), fixed hidden cases that never ship, parts that can be turned off, points that add
up exactly. Each test started as a reproducer of a finding of issue 17 / 13."""
from __future__ import annotations

import json
import tomllib
from decimal import Decimal
from pathlib import Path

import pytest

from prtgrade import cases
from prtgrade.__main__ import main
from prtgrade.results import RunResult, TestResult
from prtgrade.rubric_check import RubricError

PACKAGED = Path(cases.__file__).with_name("rubric.toml")
# A student release ships the rubric without its hidden cases (release.py: hidden_cases = 0 in
# every part), so the tests that edit or rely on the instructor's hidden_cases lines skip there.
instructor_rubric = pytest.mark.skipif(
    "hidden_cases = 3" not in PACKAGED.read_text(),
    reason="student release: its rubric has no hidden cases (autograder/src/prtgrade/release.py)")


def rubric_file(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "rubric.toml"
    p.write_text(text)
    return p


def edited(old: str, new: str, count: int = 1) -> str:
    text = PACKAGED.read_text()
    assert text.count(old) >= count, old
    return text.replace(old, new, count)


def errors_of(tmp_path: Path, text: str) -> list[tuple[str, str]]:
    with pytest.raises(RubricError) as e:
        cases.build_rubric(path=rubric_file(tmp_path, text))
    return e.value.errors


def test_packaged_rubric_is_valid():
    cases.load_rubric()
    cases.load_rubric(PACKAGED)


def test_misspelled_points_is_an_error_naming_the_key(tmp_path):
    # Before: `pionts = 30` loaded and made Part 1 worth 0.
    errs = errors_of(tmp_path, edited('points = 25\n# float64 sums', 'pionts = 25\n# float64 sums'))
    keys = dict(errs)
    assert 'unknown key "pionts"' in keys["parts.light.pionts"]
    assert 'did you mean "points"' in keys["parts.light.pionts"]
    assert any(k == "parts.light" and 'missing key "points"' in w for k, w in errs)
    msg = str(RubricError("r.toml", errs))
    assert msg.startswith("r.toml: parts.light.pionts: unknown key")


def test_unknown_scene_is_an_error_with_a_suggestion(tmp_path):
    # Before: scene = "open_box" loaded, and every case of it failed at grading time.
    errs = errors_of(tmp_path, edited('scene = "open-box"', 'scene = "open_box"'))
    assert len(errs) == 1
    key, what = errs[0]
    assert key == 'cases.interreflected[0] ("sphere in an open box, 1 bounce").scene'
    assert 'unknown scene "open_box"' in what and 'did you mean "open-box"' in what


@pytest.mark.parametrize("old,new,key,words", [
    ('kind = "lobes", seed = 7', 'kind = "lobe", seed = 7',
     'cases.light[3] ("three coloured lobes, order 4").envmap.kind', 'unknown envmap kind'),
    ('envmap = { kind = "constant", rgb = [1.0, 0.5, 0.25] }',
     'envmap = { kind = "constant", rgb = [1.0, 0.5] }',
     'cases.light[0] ("constant white-ish sky, order 2").envmap.rgb', "array of 3 numbers"),
    ('mode = "shadowed"\norder = 2', 'mode = "shadow"\norder = 2',
     'cases.shader[0] ("sphere on a plane, shadowed, order 2").mode', 'unknown mode "shadow"'),
    ('samples = 144\n', 'samples = 0\n',
     'cases.unshadowed[1] ("torus, order 3, 144 samples").samples', "must be in [1, "),
    ('order = 2\nsamples = 256\nbounces = 1', 'order = 2\nsamples = 256\nbounces = 1\nbounce = 2',
     'cases.interreflected[0] ("sphere in an open box, 1 bounce").bounce', 'unknown key "bounce"'),
    pytest.param('rtol = 1e-9\nhidden_cases = 3', 'rtol = "1e-9"\nhidden_cases = 3',
                 "parts.light.rtol", "expected a number", marks=instructor_rubric),
    pytest.param('hidden_cases = 0\n', 'hidden_cases = 2\n', "parts.shader.hidden_cases",
                 "no random hidden", marks=instructor_rubric),
    ('bonus = true\n# The bounce', 'bonus = "yes"\n# The bounce', "parts.interreflected.bonus",
     "expected true or false"),
    ('[meta]\n', '[meta]\ntotl = 100\n', "meta.totl", 'did you mean "total"'),
    ('kind = "product"\nseed = 1', 'kind = "products"\nseed = 1',
     'cases.glossy[0] ("random matrices, order 2").kind', 'expected "product" or "render"'),
])
def test_bad_values_name_the_key(tmp_path, old, new, key, words):
    errs = dict(errors_of(tmp_path, edited(old, new)))
    assert key in errs, errs
    assert words in errs[key]


def test_totals_are_checked(tmp_path):
    errs = errors_of(tmp_path, edited('points = 25\n# float32 output', 'points = 24\n# float32 output'))
    assert errs == [("parts", "the core (non-bonus, enabled) parts add up to 99 (light 25 + "
                              "unshadowed 24 + shadowed 25 + shader 25), but meta.total is 100 "
                              "(the default): change their points or set meta.total")]
    # meta.total makes another total legal
    r = cases.build_rubric(path=rubric_file(tmp_path, edited(
        '[meta]\n', '[meta]\ntotal = 99\n').replace('points = 25\n# float32 output',
                                                     'points = 24\n# float32 output')))
    assert r.total == 99 and sum(c.points for c in r.cases if not r.parts[c.part].bonus) == 99


@instructor_rubric
def test_a_part_with_points_and_no_case_is_an_error(tmp_path):
    text = PACKAGED.read_text()
    head, _, _ = text.partition("# ---- public cases")
    errs = dict(errors_of(tmp_path, head))
    assert "points but no case" in errs["parts.shader"]  # shader has no random hidden cases
    assert "parts.light" not in errs  # light has hidden_cases: graded with --hidden only


def test_toml_syntax_error_names_the_file(tmp_path):
    errs = errors_of(tmp_path, "[parts.light\npoints = 1\n")
    assert "not valid TOML" in errs[0][1] and "line 1" in errs[0][1]


FIXED_HIDDEN = '''
# The hidden bunny: only graded for marks.
[[cases.shadowed]]
name = "secret torus, order 3"
scene = "torus"
order = 3
samples = 144
hidden = true
'''


def test_fixed_hidden_cases_are_graded_only_with_hidden_and_never_ship(tmp_path):
    text = edited("[[cases.interreflected]]", FIXED_HIDDEN + "\n[[cases.interreflected]]")
    path = rubric_file(tmp_path, text)
    # Before: `hidden = true` was ignored: the case was public, shipped and graded by make grade.
    pub = cases.build_rubric(path=path)
    assert "secret torus, order 3" not in [c.name for c in pub.cases]
    hid = cases.build_rubric(path=path, hidden=True, seed=5)
    secret = [c for c in hid.cases if c.name == "secret torus, order 3"]
    assert len(secret) == 1 and secret[0].hidden and "hidden" not in secret[0].params
    assert sum(c.points for c in hid.cases if c.part == "shadowed") == 25
    # What the release ships: neither the table nor its comment; public cases unchanged.
    public = cases.public_rubric_text(text)
    assert "secret" not in public and "hidden bunny" not in public
    doc, full = tomllib.loads(public), tomllib.loads(text)
    assert doc["cases"]["shadowed"] == full["cases"]["shadowed"][:2]
    assert all(p.get("hidden_cases", 0) == 0 for p in doc["parts"].values())
    assert public.count("\n") < text.count("\n") and "# ---- public cases" in public
    # the public rubric's cases are the public cases of the full one, keys included
    shipped = cases.build_rubric(path=rubric_file(tmp_path, public))
    assert [c.key() for c in shipped.cases] == [c.key() for c in pub.cases]


def test_public_rubric_text_refuses_what_it_cannot_cut(tmp_path):
    text = ('cases.light = [{ name = "a", envmap = { kind = "constant", rgb = [1, 1, 1] }, '
            'order = 2, hidden = true }]\n[parts.light]\ntitle = "P1"\npoints = 100\n'
            'rtol = 1e-9\n')
    cases.rubric_check.check(tomllib.loads(text))  # a valid rubric
    with pytest.raises(RubricError, match="its own"):
        cases.public_rubric_text(text)


def test_a_part_with_only_hidden_cases_cannot_ship(tmp_path):
    text = PACKAGED.read_text().replace(
        'mode = "shadowed"\norder = 2\nsamples = 256\nenvmap = { kind = "lobes", seed = 11',
        'mode = "shadowed"\nhidden = true\norder = 2\nsamples = 256\nenvmap = { kind = "lobes", seed = 11'
    ).replace('mode = "unshadowed"\norder = 3', 'mode = "unshadowed"\nhidden = true\norder = 3'
    ).replace('mode = "shadowed"\norder = 3', 'mode = "shadowed"\nhidden = true\norder = 3'
    ).replace('mode = "unshadowed"\norder = 2', 'mode = "unshadowed"\nhidden = true\norder = 2')
    assert not [c for c in cases.build_rubric(path=rubric_file(tmp_path, text)).cases
                if c.part == "shader"]  # every shader case is hidden now
    cases.build_rubric(path=rubric_file(tmp_path, text), hidden=True)  # fine for grading
    with pytest.raises(RubricError, match="shader.*give the part a public case"):
        cases.public_rubric_text(text)


def test_disabled_part_disappears(tmp_path):
    text = edited('title = "Part 6 (bonus): SH rotation of the light"',
                  'title = "Part 6 (bonus): SH rotation of the light"\nenabled = false')
    r = cases.build_rubric(path=rubric_file(tmp_path, text), hidden=True)
    assert "rotation" not in r.parts and not any(c.part == "rotation" for c in r.cases)
    assert r.bonus_total == 30
    with pytest.raises(RubricError, match='"rotation" is disabled'):
        cases.build_rubric(path=rubric_file(tmp_path, text), parts=["rotation"])
    with pytest.raises(RubricError, match='"shadows" is unknown'):
        cases.build_rubric(parts=["shadows"])
    # a disabled core part must be made up for: the totals check still applies
    errs = errors_of(tmp_path, edited('title = "Part 5: diffuse PRT shader"',
                                      'title = "Part 5: diffuse PRT shader"\nenabled = false'))
    assert "add up to 75" in errs[0][1]


def test_points_add_up_exactly_in_what_gradescope_reads():
    """Before: three glossy cases of 3.3333 summed to 9.9999. Every part, public and hidden
    rubrics and several seeds: the per-test max_score values written to results.json add up,
    in decimal, exactly to the part's points."""
    doc = tomllib.loads(PACKAGED.read_text())
    for hidden, seed in ((False, None), (True, 1), (True, 20250), (True, 7)):
        r = cases.build_rubric(hidden=hidden, seed=seed)
        for pid in r.parts:
            pts = [Decimal(str(round(c.points, 4))) for c in r.cases if c.part == pid]
            assert sum(pts) == Decimal(str(doc["parts"][pid]["points"])), (pid, pts)
            assert max(pts) - min(pts) <= Decimal("0.01")
    assert cases.split_points(10, 3) == [3.34, 3.33, 3.33]
    assert cases.split_points(25, 4) == [6.25] * 4 and cases.split_points(0, 2) == [0, 0]


def _run(rubric: cases.Rubric, passing: set[str]) -> RunResult:
    tests = []
    for c in rubric.cases:
        part = rubric.parts[c.part]
        t = TestResult(c.name, c.points, tags=[c.part] + (["bonus"] if part.bonus else []))
        t.ok = c.part in passing
        t.score = c.points if t.ok else 0.0
        tests.append(t)
    return RunResult(tests=tests)


def test_score_line_reads_core_and_bonus():
    r = cases.build_rubric()
    run = _run(r, {"light", "unshadowed", "shadowed"})
    assert run.score_line() == "core 75/100, bonus 0/40"
    assert _run(r, {"light", "glossy"}).score_line() == "core 25/100, bonus 10/40"
    doc = _run(r, set(cases.PART_ORDER)).to_gradescope()
    # Gradescope's total is the core total; bonus tests are extra credit (max_score 0)
    assert doc["max_score"] == 100 and doc["score"] == 140
    assert sum(Decimal(str(t["max_score"])) for t in doc["tests"]) == 100
    assert sum(Decimal(str(t["score"])) for t in doc["tests"]) == 140


def test_zero_point_part_does_not_pass_untouched_stubs(tmp_path):
    text = edited('points = 10\nbonus = true\n# A 3×3', 'points = 0\nbonus = true\n# A 3×3')
    r = cases.build_rubric(path=rubric_file(tmp_path, text))
    run = _run(r, {"light"})
    rot = [t for t in run.tests if "rotation" in t.tags]
    assert rot and all(t.max_score == 0 and not t.passed for t in rot)
    assert all(t.to_gradescope()["status"] == "failed" for t in rot)
    # without a verdict (not graded) a 0-point test is not a pass either
    assert not TestResult("x", 0.0).passed


def test_cli_check_rubric_and_bad_rubric_exit_2(tmp_path, capsys):
    good = rubric_file(tmp_path, PACKAGED.read_text())
    assert main(["check-rubric", str(good)]) == 0
    out = capsys.readouterr().out
    assert "core 100, bonus 40" in out and "light" in out
    bad = tmp_path / "bad.toml"
    bad.write_text(edited('scene = "open-box"', 'scene = "open_box"'))
    assert main(["check-rubric", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}: cases.interreflected[0]" in err
    # grade --rubric BAD stops before grading anything (nothing written)
    assert main(["grade", str(tmp_path), "--out", str(tmp_path / "g"), "--rubric", str(bad)]) == 2
    assert not (tmp_path / "g").exists()
    assert main(["check-rubric", str(tmp_path / "missing.toml")]) == 2
    assert "cannot read the rubric" in capsys.readouterr().err


def test_results_output_is_html_with_images_for_failed_image_cases():
    from prtgrade import images
    import numpy as np

    uri = images.png_data_uri(np.zeros((8, 8, 3)))
    t = TestResult("shader <x>", 5, 0, "differs & more", ok=False,
                   details={"metrics": {"FLIP mean": 0.25}, "images": [("yours", uri)]})
    g = t.to_gradescope([10**6])
    assert g["output_format"] == "html"
    assert "<pre>differs &amp; more</pre>" in g["output"] and uri in g["output"]
    assert "0.25" in g["output"]
    small = t.to_gradescope([10])  # over the budget: a note instead of the image
    assert uri not in small["output"] and "report.html" in small["output"]
    ok = TestResult("shader", 5, 5, "matches", ok=True, details={"images": [("yours", uri)]})
    assert uri not in ok.to_gradescope([10**6])["output"]
    json.dumps(g)
