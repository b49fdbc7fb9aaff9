"""`prtgrade release OUT`: the student repository.

What is left out: reference/ (the solution), autograder/mutants/, the grader's own tests
that need the reference (tests/test_mutants.py, test_hostile.py, test_release.py,
test_gradescope.py), docs/instructor-guide.md, and the hidden cases (rubric.toml's
hidden_cases are set to 0). What is added: autograder/expected/<case-key>/ with the inputs
and the reference's outputs of every PUBLIC case, so `make grade` (selfcheck) works with no
reference binary (expected.py "shipped" mode).
"""
from __future__ import annotations

import re
import shutil
from pathlib import Path

from . import cases as cases_mod
from . import workspace
from .expected import SHIPPED_DIR, Expected

EXCLUDE_PREFIXES = ("reference/", "autograder/mutants/", "autograder/expected/",
                    "docs/instructor-guide.md", "shared/")
EXCLUDE_FILES = {"autograder/tests/test_mutants.py", "autograder/tests/test_hostile.py",
                 "autograder/tests/test_release.py", "autograder/tests/test_gradescope.py",
                 "autograder/tests/mutants_util.py"}


def release_files(root: Path) -> list[str]:
    rels = []
    for r in workspace.trusted_files(root) + _autograder_files(root):
        if r in EXCLUDE_FILES or r.startswith(EXCLUDE_PREFIXES):
            continue
        rels.append(r)
    return sorted(set(rels))


def _autograder_files(root: Path) -> list[str]:
    out = []
    base = root / "autograder"
    for p in base.rglob("*"):
        if p.is_file() and "__pycache__" not in p.parts and ".egg-info" not in str(p):
            out.append(str(p.relative_to(root)))
    return out


def strip_hidden(rubric_text: str) -> str:
    return re.sub(r"(?m)^hidden_cases\s*=\s*\d+", "hidden_cases = 0", rubric_text)


def make_release(out: Path, root: Path | None = None) -> Path:
    root = Path(root or workspace.repo_root()).resolve()
    out = Path(out).resolve()
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    for rel in release_files(root):
        dst = out / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(root / rel, dst)
    rubric = out / "autograder/src/prtgrade/rubric.toml"
    rubric.write_text(strip_hidden(rubric.read_text(encoding="utf-8")), encoding="utf-8")
    # Public expected data from the reference, case by case.
    exp = Expected(root, "live")
    ship = out / SHIPPED_DIR
    ship.mkdir(parents=True, exist_ok=True)
    for case in cases_mod.build_rubric(hidden=False).cases:
        src = exp.get(case)
        shutil.copytree(src, ship / case.key())
    (ship / "README.md").write_text(
        "Expected results of the public grading cases, computed by the reference solution.\n"
        "`make grade` compares your build with them. Hidden cases are graded on Gradescope.\n")
    return out
