"""The student release: nothing secret in it, public expected data complete, and (slow) it
builds on its own and its `prtgrade selfcheck` runs from the shipped data."""
from __future__ import annotations

import os
import subprocess
import tomllib

import pytest

from prtgrade import cases, release
from prtgrade.release import strip_hidden

from grade_testutil import REPO, built_binary, has_command

REF = built_binary("prtlab-ref")
needs_ref = pytest.mark.skipif(not (has_command(REF, "precompute") and has_command(REF, "render")),
                               reason="prtlab-ref with precompute/render not built yet")


def test_release_file_list_has_no_secrets():
    files = release.release_files(REPO)
    assert files, "empty release"
    assert not [f for f in files if f.startswith("reference/")]
    assert not [f for f in files if f.startswith("autograder/mutants/")]
    assert "autograder/tests/test_mutants.py" not in files
    assert "docs/instructor-guide.md" not in files
    assert "assignments/ALLOWLIST" in files and "autograder/src/prtgrade/rubric.toml" in files


def test_strip_hidden():
    text = (REPO / "autograder/src/prtgrade/rubric.toml").read_text()
    doc = tomllib.loads(strip_hidden(text))
    assert all(p.get("hidden_cases", 0) == 0 for p in doc["parts"].values())


@pytest.fixture(scope="module")
def released(tmp_path_factory):
    out = tmp_path_factory.mktemp("release") / "prtlab"
    release.make_release(out, REPO)
    return out


@needs_ref
@pytest.mark.slow
def test_release_ships_public_expected_data(released):
    for c in cases.build_rubric().cases:
        assert (released / "autograder/expected" / c.key() / ".done").is_file(), c.name
    assert not (released / "reference").exists()


@needs_ref
@pytest.mark.slow
def test_release_builds_and_selfchecks(released, tmp_path):
    """The release's own build of the stubs, then its selfcheck from the shipped data: one
    full framework build (the expensive part of the suite)."""
    env = {**os.environ, "PRTGRADE_STATE": str(tmp_path / "state"),
           "PRTGRADE_ROOT": str(released), "PRTGRADE_EXPECTED": "shipped"}
    env.pop("PRTGRADE_REF_BIN", None)
    r = subprocess.run([str(REPO / ".venv/bin/python"), "-m", "prtgrade", "selfcheck",
                        "--out", str(tmp_path / "grade")], env=env, cwd=released,
                       capture_output=True, text=True, timeout=1500)
    assert (tmp_path / "grade/results.json").is_file(), r.stdout + r.stderr
    import json

    doc = json.loads((tmp_path / "grade/results.json").read_text())
    assert doc["tests"] and doc["score"] == 0, r.stdout[-3000:]  # stubs: 0, but graded
    assert not [t for t in doc["tests"] if "grader error" in t["output"]], r.stdout[-3000:]


@needs_ref
@pytest.mark.slow
def test_release_make_demo_and_make_test(released):
    """The release on its own, as a student gets it: the README's two commands in a clean
    environment (its own .venv, its own build/; the stubs warn and render black)."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("PRTLAB_", "PRTGRADE_", "PYTEST", "MAKE", "MFLAGS"))}
    for target, timeout in (("demo", 1800), ("test", 2700)):
        r = subprocess.run(["make", target], cwd=released, env=env, capture_output=True,
                           text=True, timeout=timeout)
        assert r.returncode == 0, f"make {target} in the release:\n" + (r.stdout + r.stderr)[-4000:]
        if target == "demo":
            for m in ("unshadowed", "shadowed", "interreflected", "skybox"):
                assert (released / "out/default" / f"{m}.png").is_file(), m
            assert "TODO not implemented" in r.stdout + r.stderr
