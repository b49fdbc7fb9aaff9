"""`prtgrade grade --binary PATH` (instructor debugging): the path as the instructor typed it.

A relative path was handed to each step as it was, and steps run in their case folders: every
case failed "`prtlab render` exit status 127 … prlimit: failed to execute build/bin/prtlab-ref"
— read as the student's failure. The path is resolved first, and one that is not an executable
file is a usage error."""
from __future__ import annotations

import json
import os

import pytest

from prtgrade.__main__ import main

from grade_testutil import built_binary

REF = built_binary("prtlab-ref")


def test_a_binary_that_is_not_there_is_a_usage_error(tmp_path, capsys):
    (tmp_path / "sub").mkdir()
    rc = main(["grade", str(tmp_path / "sub"), "--binary", str(tmp_path / "no-such"),
               "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert rc == 2 and "--binary:" in err and "not an executable file" in err, err
    assert not (tmp_path / "out" / "results.json").exists()


@pytest.mark.skipif(REF is None, reason="prtlab-ref not built")
def test_a_relative_binary_grades_from_any_case_folder(tmp_path, monkeypatch):
    (tmp_path / "sub").mkdir()
    monkeypatch.chdir(REF.parent.parent)  # the build folder: "bin/prtlab-ref"
    rc = main(["grade", str(tmp_path / "sub"), "--binary", os.path.join("bin", REF.name),
               "--parts", "light", "--out", str(tmp_path / "out")])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert rc == 0, doc
    light = [t for t in doc["tests"] if "Part 1" in t["name"]]
    assert light and all(t["score"] == t["max_score"] for t in light), light[0]["output"]
