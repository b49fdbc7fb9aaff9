"""A student step that never ends costs one timeout per part, not one per case: after the
first case of a part times out, the part's other cases are failed as skipped without running
(grader.PartTimeouts), the other parts are graded as usual, results.json keeps its shape, and
the progress callbacks say so as it happens. A slow step that finishes in time skips nothing.
And the whole grade has a deadline (grade_submission's deadline_s, Gradescope's time limit less
a margin): past it, steps are cut and cases not run, and results.json is still written.

Fake students are shell scripts (grade_testutil) and the expected data is NumPy's: no C++."""
from __future__ import annotations

import json
import os
import time

import numpy as np
import pytest

from prtgrade import cases, envmaps, gradebook, shmath
from prtgrade.grader import grade_submission
from prtgrade.parts import glossy
from prtgrade.parts.common import TIMEOUT_HINT
from prtgrade.results import check_gradescope_schema

from grade_testutil import OUT_ARG

TIMEOUT_S = 2
# Part 1 with three cases and a glossy part with one: a hang in `project` must not touch glossy.
RUBRIC = """
[meta]
default_seed = 1
total = 9
[parts.light]
title = "Part 1"
points = 9
rtol = 1e-9
[parts.glossy]
title = "Glossy"
points = 6
bonus = true
rtol = 1e-9
flip_mean_max = 0.01
flip_p99_max = 0.05
psnr_min = 45.0
[[cases.light]]
name = "constant white"
envmap = { kind = "constant", rgb = [1.0, 1.0, 1.0] }
order = 2
[[cases.light]]
name = "constant orange"
envmap = { kind = "constant", rgb = [1.0, 0.5, 0.25] }
order = 2
[[cases.light]]
name = "constant blue"
envmap = { kind = "constant", rgb = [0.1, 0.2, 0.9] }
order = 2
[[cases.glossy]]
name = "matrices"
kind = "product"
seed = 1
order = 2
count = 2
"""


@pytest.fixture
def course(sandbox_dir, tmp_path, monkeypatch):
    """grade(project_body) → (results.json, run, seconds, stage lines, case names as told):
    a fake student whose `project` runs project_body ($out is its --out) and whose
    glossy-apply is right."""
    rubric = tmp_path / "rubric.toml"
    rubric.write_text(RUBRIC)
    exp = tmp_path / "expected"
    r = cases.build_rubric(path=rubric)
    sub = sandbox_dir / "student"
    sub.mkdir()
    for c in r.cases:
        d = exp / c.key()
        d.mkdir(parents=True)
        if c.part == "light":
            light = shmath.project_latlong(envmaps.image(c.params["envmap"]), 2)
            np.save(d / "light.npy", light)
            np.save(sub / f"{c.slug}.npy", light)  # the right answer, for a slow correct student
        else:
            glossy.prepare(c, d)
            prod = glossy.numpy_product(np.load(d / "matrices.npy"), np.load(d / "light.npy"), 9)
            np.save(d / "expected.npy", prod)
            np.save(sub / "glossy.npy", prod)
        (d / ".done").write_text("x")
    monkeypatch.setenv("PRTGRADE_STEP_TIMEOUT", str(TIMEOUT_S))

    def grade(project_body: str, jobs: int = 1, deadline_s: float | None = None):
        exe = sub / "prtlab"
        # the light case is told apart by its envmap's pixel values: the rubric's slug is not
        # in the argv, so the script answers by the case directory's name instead
        exe.write_text("#!/bin/sh\ncmd=$1\n" + OUT_ARG + 'd=$(dirname "$0")\n'
                       'case $cmd in\n'
                       f'  project) {project_body};;\n'
                       '  glossy-apply) cp "$d/glossy.npy" "$out";;\n'
                       'esac\n')
        for p in sub.iterdir():
            os.chmod(p, 0o755)
        out = tmp_path / f"out-{time.monotonic_ns()}"
        stages, told = [], []
        t0 = time.monotonic()
        run = grade_submission(tmp_path / "empty", out, rubric_path=rubric, student_binary=exe,
                               expected_mode="shipped", expected_dir=exp, jobs=jobs,
                               on_stage=stages.append, on_case=lambda t: told.append(t.name),
                               deadline_s=deadline_s)
        seconds = time.monotonic() - t0
        doc = json.loads((out / "results.json").read_text())
        assert check_gradescope_schema(doc) == []
        return doc, run, seconds, stages, told

    (tmp_path / "empty").mkdir()
    return grade


# The case's answer: its work directory is <number>-<slug>; the script copies <slug>.npy.
CORRECT = 'cp "$d/$(basename "$PWD" | cut -d- -f2-).npy" "$out"'


def test_a_hang_costs_one_timeout_per_part(course):
    doc, run, seconds, stages, told = course("while :; do :; done")
    light = [t for t in run.tests if t.part == "light"]
    assert [t.passed for t in light] == [False, False, False]
    first, *rest = light
    assert "timed out after" in first.output and TIMEOUT_HINT in first.output
    for t in rest:
        assert t.output.startswith("skipped: case \"constant white\" of this part timed out "
                                   f"after {TIMEOUT_S} s"), t.output
        assert TIMEOUT_HINT in t.output and t.details["skipped_after"] == "constant white"
    assert [t.passed for t in run.tests if t.part == "glossy"] == [True]
    # one timeout, not three (each step also pays the sandbox's start-up: ≤ 1 s here)
    assert seconds < 2 * TIMEOUT_S + 2, f"{seconds:.1f} s for one hanging part"
    # told as it happens: the stage line right after the timeout, before the skipped cases
    note = [s for s in stages if "timed out" in s]
    assert len(note) == 1 and "2 other cases" in note[0] and "Part 1: constant white" in note[0], stages
    assert told == [t.name for t in run.tests]  # every case reported, the skipped ones too
    by_name = {t["name"]: t for t in doc["tests"]}
    assert by_name["Part 1: constant blue"]["status"] == "failed"
    assert by_name["Part 1: constant blue"]["score"] == 0
    assert "skipped" in by_name["Part 1: constant blue"]["output"]
    assert len(doc["tests"]) == 4 and doc["score"] == pytest.approx(6)
    # the gradebook's row: every planned case counted, skipped ones at 0 of their points
    assert gradebook.parts_of(run) == {"light": {"score": 0.0, "max": 9.0, "bonus": False},
                                       "glossy": {"score": 6.0, "max": 6.0, "bonus": True}}


def test_two_workers_pay_at_most_two_timeouts(course):
    _, run, seconds, _, _ = course("while :; do :; done", jobs=2)
    light = [t for t in run.tests if t.part == "light"]
    assert not any(t.passed for t in light)
    assert sum("skipped:" in t.output for t in light) >= 1
    assert seconds < 2 * TIMEOUT_S + 3, f"{seconds:.1f} s"


def test_a_slow_correct_submission_skips_nothing(course):
    doc, run, seconds, stages, _ = course(f"sleep {TIMEOUT_S / 2}; " + CORRECT)
    assert all(t.passed for t in run.tests), [t.output for t in run.tests if not t.passed]
    assert not any("timed out" in s for s in stages)
    assert doc["score"] == pytest.approx(9 + 6)


def test_a_wrong_answer_skips_nothing(course):
    """Only a timeout skips: a part that fails fast is graded case by case."""
    _, run, _, _, _ = course("exit 1")
    light = [t for t in run.tests if t.part == "light"]
    assert not any(t.passed for t in light)
    assert not any("skipped" in t.output for t in light)


def test_a_timeout_after_a_case_that_ended_skips_nothing(course):
    """The code ended on the part's first input: a later case that times out (think of a hidden
    case with more samples) costs only itself, and the case after it is still run and passes."""
    _, run, _, stages, _ = course('case "$PWD" in *constant-orange*) while :; do :; done;; '
                                  '*) ' + CORRECT + ';; esac')
    light = {t.name: t for t in run.tests if t.part == "light"}
    assert light["Part 1: constant white"].passed
    assert "timed out after" in light["Part 1: constant orange"].output
    assert light["Part 1: constant blue"].passed, light["Part 1: constant blue"].output
    assert not any("skipped" in t.output for t in light.values())
    assert not any("other case" in s for s in stages)


def test_a_case_that_runs_long_is_told_while_it_runs(course, monkeypatch):
    """The first timeout is not silent: every STILL_RUNNING_S the stage lines say the case
    still runs (before, nothing came until the step's limit)."""
    from prtgrade import grader
    monkeypatch.setattr(grader, "STILL_RUNNING_S", 0.5)
    _, _, _, stages, _ = course("while :; do :; done")
    still = [s for s in stages if "still running after" in s]
    assert still and still[0].startswith("Part 1: constant white: still running after"), stages
    at = stages.index(still[0])
    assert any("timed out" in s for s in stages[at:]), stages  # told before the timeout's line


def test_the_grade_ends_by_its_deadline_and_keeps_what_passed(course, monkeypatch):
    """Nothing bounded the whole grade, only each step: Gradescope's own time limit (600 s by
    default) killed a grade of slow steps, each under its limit, and results.json said "The
    grader failed" with 0, the cases that had passed lost. Now the first case (instant) keeps
    its points, the hanging second is cut at the deadline and says so, and the rest are not
    run; the grade ends in time and results.json is whole."""
    from prtgrade import grader

    monkeypatch.setenv("PRTGRADE_STEP_TIMEOUT", "60")  # each step far under its own limit
    monkeypatch.setattr(grader, "DEADLINE_MIN_CASE_S", 0.5)
    body = ('if [ "$(basename "$PWD" | cut -d- -f2-)" = light-constant-white ]; then ' + CORRECT +
            '; else while :; do :; done; fi')
    doc, run, seconds, _, told = course(body, deadline_s=6)
    assert seconds < 6 + 4, f"{seconds:.1f} s for a deadline of 6 s"
    white, orange, blue = [t for t in run.tests if t.part == "light"]
    (gloss,) = [t for t in run.tests if t.part == "glossy"]
    assert white.passed, white.output
    assert orange.output.startswith("not graded: this case was stopped before it finished"), \
        orange.output
    for t in (blue, gloss):
        assert t.output.startswith("not graded: this case was not run"), t.output
        assert t.details == {"deadline_s": 6}
    assert not any(t.passed for t in (orange, blue, gloss))
    assert doc["score"] == pytest.approx(3) and len(doc["tests"]) == 4
    assert told == [t.name for t in run.tests]
