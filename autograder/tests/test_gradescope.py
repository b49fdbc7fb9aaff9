"""The Gradescope bundle: layout, and (slow) run_autograder end to end with the paths
redirected by environment variables."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import zipfile

import pytest

from prtgrade import gradescope, mutants

from grade_testutil import REPO, built_binary, has_command

REF = built_binary("prtlab-ref")


def test_zip_layout(tmp_path):
    z = gradescope.make_gradescope_zip(tmp_path / "ag.zip", hidden=True, seed=7, root=REPO)
    with zipfile.ZipFile(z) as zf:
        names = zf.namelist()
        assert "setup.sh" in names and "run_autograder" in names
        assert (zf.getinfo("run_autograder").external_attr >> 16) & 0o111
        run = zf.read("run_autograder").decode()
        assert "--hidden" in run and "--seed 7" in run and "/autograder/submission" in run
        assert "source/assignments/ALLOWLIST" in names
        assert any(n.startswith("source/reference/") for n in names)
        assert "source/autograder/src/prtgrade/grader.py" in names
        assert not any(n.startswith("source/.git/") or "/__pycache__/" in n for n in names)


@pytest.mark.slow
@pytest.mark.skipif(not (has_command(REF, "precompute") and has_command(REF, "render")),
                    reason="prtlab-ref with precompute/render not built yet")
def test_run_autograder_end_to_end(tmp_path):
    z = gradescope.make_gradescope_zip(tmp_path / "ag.zip", root=REPO)
    ag = tmp_path / "autograder"
    with zipfile.ZipFile(z) as zf:
        zf.extractall(ag)
    for f in ("setup.sh", "run_autograder"):
        os.chmod(ag / f, 0o755)
    sub = ag / "submission"
    mutants.as_submission(REPO, sub, mutants.load_mutants(REPO)[0])
    env = {**os.environ, "PRTGRADE_SOURCE": str(ag / "source"), "PRTGRADE_SUBMISSION": str(sub),
           "PRTGRADE_RESULTS": str(ag / "results"), "PRTGRADE_PYTHON": str(REPO / ".venv/bin/python"),
           "PRTGRADE_STATE": str(REPO / ".cache" / "prtgrade")}
    r = subprocess.run(["bash", str(ag / "run_autograder")], env=env, capture_output=True,
                       text=True, timeout=1500)
    doc = json.loads((ag / "results" / "results.json").read_text())
    assert doc["tests"], r.stdout + r.stderr
    light = [t for t in doc["tests"] if "light" in t["tags"]]
    assert light and not all(t["status"] == "passed" for t in light)
    others = [t for t in doc["tests"] if "light" not in t["tags"]]
    assert all(t["status"] == "passed" for t in others), [t["output"] for t in others if t["status"] != "passed"]
    shutil.rmtree(ag, ignore_errors=True)
