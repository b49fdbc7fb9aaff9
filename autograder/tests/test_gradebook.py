"""Course operations: the gradebook merges regrades (one row per student, the latest grading
with its time and duration), --parts updates its columns in place, Gradescope's export maps
folders to students, late penalties come from the rubric, and grades go out as Canvas/Moodle
CSV. Fake students are shell scripts (grade_testutil); expected data is NumPy's, so no C++."""
from __future__ import annotations

import csv
import datetime as dt
import functools
import json
import os
import zipfile
from pathlib import Path

import numpy as np
import pytest

import prtgrade.grader as grader
from prtgrade import batch, cases, envmaps, gradebook, late, lms, shmath
from prtgrade.__main__ import main
from prtgrade.parts import glossy
from prtgrade.results import check_gradescope_schema

from grade_testutil import OUT_ARG

RUBRIC = """
[meta]
default_seed = 1
total = 10
[parts.light]
title = "Part 1"
points = 10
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
name = "constant"
envmap = { kind = "constant", rgb = [1.0, 0.5, 0.25] }
order = 2
[[cases.glossy]]
name = "matrices"
kind = "product"
seed = 1
order = 2
count = 2
"""
LATE = """
[late]
deadline = 2027-03-01T23:59:00+01:00
per_day = 2
max_penalty = 3
grace_minutes = 10
extensions = { "s2" = 2027-03-05T23:59:00+01:00 }
"""
# cmd is the first argument; OUT_ARG then finds --out
SCRIPT = ('cmd=$1\n' + OUT_ARG + 'd=$(dirname "$0")\n'
          'case $cmd in project) cp "$d/light.npy" "$out";; glossy-apply) cp "$d/glossy.npy" "$out";; esac\n')


@pytest.fixture
def course(sandbox_dir, tmp_path, monkeypatch):
    """A two-part rubric, its expected data, and make(name, light_ok, glossy_ok) → a fake
    student's assignments/ folder (rewritable: a student who fixes their code)."""
    rubric = tmp_path / "rubric.toml"
    rubric.write_text(RUBRIC)
    exp = tmp_path / "expected"
    r = cases.build_rubric(path=rubric)
    light_case, glossy_case = r.cases
    d = exp / light_case.key()
    d.mkdir(parents=True)
    light = shmath.project_latlong(envmaps.image(light_case.params["envmap"]), 2)
    np.save(d / "light.npy", light)
    (d / ".done").write_text("x")
    g = exp / glossy_case.key()
    g.mkdir(parents=True)
    glossy.prepare(glossy_case, g)
    M, lv = np.load(g / "matrices.npy"), np.load(g / "light.npy")
    prod = glossy.numpy_product(M, lv, 9)
    np.save(g / "expected.npy", prod)
    (g / ".done").write_text("x")
    monkeypatch.setenv("PRTGRADE_STEP_TIMEOUT", "5")
    monkeypatch.setattr(grader, "grade_submission", functools.partial(
        grader.grade_submission, expected_mode="shipped", expected_dir=exp))

    def make(where: Path, light_ok: bool, glossy_ok: bool) -> Path:
        where.mkdir(parents=True, exist_ok=True)
        np.save(where / "light.npy", light if light_ok else np.zeros_like(light))
        np.save(where / "glossy.npy", prod if glossy_ok else np.zeros_like(prod))
        (where / "prtlab").write_text("#!/bin/sh\n" + SCRIPT)
        for p in where.iterdir():
            os.chmod(p, 0o755)
        return where

    return rubric, make, sandbox_dir


def summary(out: Path) -> dict[str, dict]:
    with open(out / "summary.csv", newline="") as f:
        return {r["name"]: r for r in csv.DictReader(f)}


def test_regrade_merges_and_parts_update_columns_in_place(course, capsys):
    rubric, make, base = course
    alice = make(base / "alice/assignments", True, False)
    bob = make(base / "bob/assignments", False, False)
    out = base / "graded"
    batch.grade_batch([alice, bob], out, rubric_path=rubric, student_binary=lambda s: s / "prtlab")
    s1 = summary(out)
    assert {n: (r["score"], r["light"], r["glossy"]) for n, r in s1.items()} == \
        {"alice": ("10", "10", "0"), "bob": ("0", "0", "0")}
    assert s1["alice"]["max_score"] == "10" and s1["alice"]["cases"] == "public"
    assert all(float(r["seconds"]) > 0 and dt.datetime.fromisoformat(r["graded_at"]).tzinfo
               for r in s1.values())

    # Bob fixes Part 1 and is graded alone, into the same folder: his row is replaced,
    # Alice's kept as it was (before: the folder's summary.csv was rewritten with one row,
    # and a single submission went straight into graded/ itself).
    make(bob, True, False)
    assert main(["grade", str(bob), "--out", str(out), "--rubric", str(rubric),
                 "--binary", str(bob / "prtlab")]) == 0
    s2 = summary(out)
    assert list(s2) == ["alice", "bob"] and s2["bob"]["score"] == "10"
    assert s2["alice"] == s1["alice"]
    assert not (out / "results.json").exists() and (out / "bob/results.json").is_file()
    assert "core 10/10, bonus 0/6" in capsys.readouterr().out

    # Everyone's glossy part again (--parts): those columns change, Part 1 stays.
    make(alice, True, True)
    batch.grade_batch([alice, bob], out, rubric_path=rubric, parts=["glossy"],
                      student_binary=lambda s: s / "prtlab")
    s3 = summary(out)
    assert (s3["alice"]["light"], s3["alice"]["glossy"], s3["alice"]["score"]) == ("10", "6", "16")
    assert (s3["bob"]["light"], s3["bob"]["glossy"]) == ("10", "0")
    assert s3["alice"]["max_score"] == "10" and s3["alice"]["bonus"] == "6"
    assert "regraded glossy" in s3["alice"]["note"]
    rec = {r["name"]: r for r in json.loads((out / "summary.json").read_text())}
    assert rec["alice"]["parts"]["light"]["graded_at"] == s1["alice"]["graded_at"]  # kept
    # Alice's results.json holds both parts: Part 1 from before, the glossy test new.
    doc = json.loads((out / "alice/results.json").read_text())
    assert check_gradescope_schema(doc) == []
    assert [(t["tags"][0], t["status"]) for t in doc["tests"]] == \
        [("light", "passed"), ("glossy", "passed")]
    assert doc["score"] == 16 and doc["max_score"] == 10
    assert (out / "alice/regrade-glossy/report.html").is_file()


def test_a_broken_gradebook_is_never_overwritten(course):
    rubric, make, base = course
    out = base / "graded"
    out.mkdir()
    (out / "summary.json").write_text("{not json")
    alice = make(base / "alice/assignments", True, True)
    assert main(["grade", str(alice), "--out", str(out), "--rubric", str(rubric),
                 "--binary", str(alice / "prtlab")]) == 2
    assert (out / "summary.json").read_text() == "{not json"


METADATA = """\
submission_101:
  :submitters:
  - :name: Ada Lovelace
    :sid: 's1'
    :email: ada@example.edu
  :created_at: 2027-03-02 00:05:00.123456000 +01:00
  :score: !ruby/object:BigDecimal 18:0.0
  :status: processed
submission_102:
  :submitters:
  - :name: Ben Bitdiddle
    :sid: 's2'
    :email: ben@example.edu
  - :name: Cy D. Fect
    :sid: 's3'
    :email: cy@example.edu
  :created_at: 2027-03-03 09:00:00.000000000 +01:00
submission_103:
  :submitters:
  - :name: Eve Late
    :sid: 's4'
    :email: eve@example.edu
  :created_at: 2027-03-04 12:00:00.000000000 +01:00
"""


def make_export(base: Path, make) -> Path:
    root = base / "assignment_77_export"
    make(root / "submission_101", True, False)
    make(root / "submission_102", True, True)
    make(root / "submission_103", True, False)
    (root / "submission_metadata.yml").write_text(METADATA)
    z = base / "export.zip"
    with zipfile.ZipFile(z, "w") as zf:
        for p in sorted(root.rglob("*")):
            zf.write(p, p.relative_to(base))
    return z


def test_gradescope_export_names_rows_and_late_penalty_and_lms_csv(course, tmp_path):
    rubric, make, base = course
    rubric.write_text(RUBRIC + LATE)
    z = make_export(base, make)
    subs = lms.read_gradescope_export(z, base / "unpacked")
    assert [s.key for s in subs] == ["s1", "s2", "s4"]
    assert [p.name for p in subs[1].submitters] == ["Ben Bitdiddle", "Cy D. Fect"]
    out = base / "graded"
    for s in subs:  # the unpacked folders' own scripts must be executable by the sandbox
        for p in s.folder.iterdir():
            os.chmod(p, 0o755)
    batch.grade_batch([s.folder for s in subs], out, rubric_path=rubric,
                      identities=[{"key": s.key, **s.identity()} for s in subs],
                      student_binary=lambda f: f / "prtlab")
    s = summary(out)
    assert list(s) == ["s1", "s2", "s4"]
    assert s["s2"]["student"] == "Ben Bitdiddle; Cy D. Fect" and s["s2"]["sid"] == "s2; s3"
    # s1: 6 min late, 10 min grace → on time. s2: after the deadline but within its
    # extension. s4: 2 days 12 h late → 3 days × 2 = 6, capped at 3.
    assert (s["s1"]["late_penalty"], s["s1"]["score"]) == ("0", "10")
    assert (s["s2"]["late_penalty"], s["s2"]["score"]) == ("0", "16")
    assert (s["s4"]["late_penalty"], s["s4"]["score"]) == ("3", "7")
    doc = json.loads((out / "s4/results.json").read_text())
    assert doc["score"] == 7 and doc["extra_data"]["late_penalty"] == 3
    assert "core 10/10, bonus 0/6, late −3 → 7" in doc["output"] and "3 day(s) late" in doc["output"]

    canvas = lms.export_csv(json.loads((out / "summary.json").read_text()), "canvas", "PRT (77)")
    rows = list(csv.reader(canvas.splitlines()))
    assert rows[0] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", "PRT (77)"]
    assert rows[1:] == [["Ada Lovelace", "", "s1", "ada@example.edu", "", "10"],
                        ["Ben Bitdiddle", "", "s2", "ben@example.edu", "", "16"],
                        ["Cy D. Fect", "", "s3", "cy@example.edu", "", "16"],
                        ["Eve Late", "", "s4", "eve@example.edu", "", "7"]]
    assert main(["export", str(out), "--format", "moodle", "--column", "PRT",
                 "--out", str(tmp_path / "m.csv")]) == 0
    m = list(csv.DictReader((tmp_path / "m.csv").read_text().splitlines()))
    assert [(r["ID number"], r["Email address"], r["PRT"]) for r in m][-1] == \
        ("s4", "eve@example.edu", "7")


def test_lms_export_needs_student_ids(course):
    rows = [{"name": "alice", "status": "graded", "score": 5, "parts": {}}]
    with pytest.raises(lms.ExportError, match="no student ID for alice"):
        lms.export_csv(rows, "canvas", "PRT")
    assert "alice" in lms.export_csv(rows, "csv", "PRT")


def test_export_metadata_errors_name_the_file(tmp_path):
    (tmp_path / "submission_metadata.yml").write_text("submission_9:\n  :submitters: []\n")
    with pytest.raises(lms.ExportError, match="submission_9: no such folder"):
        lms.read_gradescope_export(tmp_path)
    with pytest.raises(lms.ExportError, match="no submission_metadata.yml"):
        lms.read_gradescope_export(tmp_path / "nothing-here")


def test_late_penalty_rules():
    rule = {"deadline": dt.datetime(2027, 3, 1, 23, 59, tzinfo=dt.timezone.utc), "per_day": 5,
            "grace_minutes": 0}
    t = lambda h: rule["deadline"] + dt.timedelta(hours=h)  # noqa: E731
    assert late.penalty(rule, t(-1))[0] == 0
    assert late.penalty(rule, t(0.01))[0] == 5      # a started day counts
    assert late.penalty(rule, t(24))[0] == 5
    assert late.penalty(rule, t(24.5))[0] == 10
    assert late.penalty({**rule, "max_penalty": 7}, t(100))[0] == 7
    assert late.penalty(rule, None) == (0.0, "no submission time known: no late penalty applied")
    assert late.penalty(None, t(100)) == (0.0, "")
    assert late.parse_time("2027-03-02 10:15:00.123456000 -08:00") == \
        dt.datetime(2027, 3, 2, 10, 15, 0, 123456, tzinfo=dt.timezone(dt.timedelta(hours=-8)))
    with pytest.raises(ValueError, match="no UTC offset"):
        late.parse_time("2027-03-02T10:15:00")


def test_late_rule_without_a_time_names_the_field():
    """A late table that skipped the rubric check (an empty extension, no deadline) used to
    reach `submitted - None` and die with a TypeError naming neither field."""
    t = dt.datetime(2027, 3, 2, tzinfo=dt.timezone.utc)
    rule = {"deadline": t, "per_day": 5, "extensions": {"s1": ""}}
    with pytest.raises(ValueError, match='late.extensions."s1": no date and time'):
        late.penalty(rule, t, ["s1"])
    with pytest.raises(ValueError, match="late.deadline: no date and time"):
        late.penalty({"deadline": None, "per_day": 5}, t)
    assert late.penalty(rule, t, ["s2"]) == (0.0, "")


def test_late_table_is_validated(tmp_path):
    p = tmp_path / "r.toml"
    p.write_text(RUBRIC + '[late]\ndeadline = "tomorrow"\nper_dya = 2\n')
    with pytest.raises(cases.RubricError) as e:
        cases.build_rubric(path=p)
    errs = dict(e.value.errors)
    assert "UTC offset" in errs["late.deadline"] and 'did you mean "per_day"' in errs["late.per_dya"]


def test_gradescope_route_reads_the_submission_time_beside_the_submission(course):
    """One submission straight into --out, as run_autograder does: the late penalty comes from
    /autograder/submission_metadata.json, the sibling of /autograder/submission."""
    rubric, make, base = course
    rubric.write_text(RUBRIC + LATE)
    ag = base / "autograder"
    sub = make(ag / "submission", True, False)
    (ag / "submission_metadata.json").write_text(json.dumps({
        "created_at": "2027-03-02T23:58:00.000000+01:00",
        "users": [{"name": "Ada", "email": "ada@example.edu", "id": 1}]}))
    res = ag / "results"
    assert main(["grade", str(sub), "--out", str(res), "--rubric", str(rubric),
                 "--binary", str(sub / "prtlab")]) == 0
    doc = json.loads((res / "results.json").read_text())
    assert doc["score"] == 8 and "late −2 → 8" in doc["output"]
    assert not (res / "summary.json").exists()


def test_names_from_bases_are_sanitised_and_distinct():
    assert batch.submission_names([Path("a"), Path("b"), Path("c")], ["s 1", "s 1", "x/y"]) == \
        ["s_1", "s_1-2", "x_y"]
    assert gradebook.cases_label(True, 9) == "hidden seed 9"


def test_a_name_that_is_a_formula_stays_text_in_every_csv(tmp_path):
    """A student's Gradescope name or upload name went into summary.csv and the Canvas/Moodle
    exports as it was: `=HYPERLINK(...)` or `@SUM(...)` became a live formula in the
    instructor's spreadsheet (CSV injection). Text cells that a spreadsheet reads as a formula
    now start with an apostrophe; numbers (a late penalty too) stay numbers."""
    from prtgrade.csvcell import text_cell

    evil = '=HYPERLINK("http://x.example/?"&A1,"grade")'
    row = {"name": "@SUM(A1:A9)", "submission": "+cmd|' /C calc'!A0", "status": "graded",
           "note": "-2+3", "score": 7, "max_score": 10, "core": 7, "bonus": 0,
           "late_penalty": 3, "sid": "s1", "student": evil, "email": "\t=1+1@example.edu",
           "parts": {}}
    cells = gradebook.csv_row(row, [])
    assert cells["name"] == "'@SUM(A1:A9)" and cells["submission"].startswith("'+")
    assert cells["note"] == "'-2+3" and cells["student"] == "'" + evil
    assert cells["email"].startswith("'\t") and cells["sid"] == "s1"
    assert (cells["score"], cells["late_penalty"]) == ("7", "3")
    for fmt in ("canvas", "moodle", "csv"):
        for line in csv.reader(lms.export_csv([row], fmt, "=PRT").splitlines()):
            for cell in line:
                assert not cell.startswith(("=", "+", "-", "@", "\t", "\r")), (fmt, line)
    assert text_cell("-1.5") == "'-1.5" and text_cell(None) == "" and text_cell("Ada") == "Ada"
