"""The live expected-data cache follows the grader's own code (expected.py).

A case's cache key covers its part and parameters, and the directory the reference binary's
hash; but the case's inputs are drawn by the part's prepare() in Python (envmaps.py, scenes.py,
parts/*.py) afresh for every student. Before the code hash was part of the cache's path, an
instructor's edit of that drawing code kept serving the reference's outputs for the OLD inputs,
against which every student's output for the NEW inputs was graded. Checked here: the hash
changes with one edited byte in one part file and not otherwise, and the live cache's directory
changes with it.
"""
import shutil
from pathlib import Path

from prtgrade import expected
from prtgrade.expected import Expected, grader_code_hash

REPO = Path(__file__).resolve().parents[2]


def test_the_code_hash_sees_an_edit_of_one_part_file(tmp_path):
    copy = tmp_path / "prtgrade"
    shutil.copytree(expected.PACKAGE_DIR, copy, ignore=shutil.ignore_patterns("__pycache__"))
    assert grader_code_hash(copy) == grader_code_hash()
    light = copy / "parts" / "lights.py"
    light.write_bytes(light.read_bytes() + b"# the instructor changed the sun discs\n")
    assert grader_code_hash(copy) != grader_code_hash()
    (copy / "parts" / "lights.py").rename(copy / "parts" / "lights_renamed.py")
    assert grader_code_hash(copy) != grader_code_hash()


def test_the_live_cache_moves_with_the_code(tmp_path, monkeypatch):
    ref = tmp_path / "prtlab-ref"
    ref.write_text("#!/bin/sh\nexit 2\n")
    ref.chmod(0o755)
    monkeypatch.setenv("PRTGRADE_REF_BIN", str(ref))
    monkeypatch.setenv("PRTGRADE_STATE", str(tmp_path / "state"))
    before = Expected(REPO, "live").dir
    assert Expected(REPO, "live").dir == before, "the same code: the same cache"
    copy = tmp_path / "prtgrade"
    shutil.copytree(expected.PACKAGE_DIR, copy, ignore=shutil.ignore_patterns("__pycache__"))
    envmaps = copy / "envmaps.py"
    envmaps.write_bytes(envmaps.read_bytes() + b"\n")
    monkeypatch.setattr(expected, "PACKAGE_DIR", copy)
    after = Expected(REPO, "live").dir
    assert after != before and after.parent == before.parent
