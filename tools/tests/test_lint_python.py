"""The Python half of `make lint` stays clean: ruff and mypy on autograder/, run the way
tools/lint.sh runs them (from autograder/, with the repository's .venv and the [tool.ruff] and
[tool.mypy] settings of autograder/pyproject.toml), report nothing (issue 15: lint runs as a
test, so the settings are the style, not a wish).

Skipped, with the command that installs them, where the .venv lacks ruff or mypy
(tools/requirements.txt pins both). A test that tools/lint.sh still runs these very commands
keeps the two from drifting apart.
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
LINT_SH = ROOT / "tools" / "lint.sh"
AUTOGRADER = ROOT / "autograder"
PY = ROOT / ".venv" / "bin" / "python"  # lint.sh's $PY
# tools/lint.sh: (cd autograder && "../$PY" -m ruff check src tests), then mypy src/prtgrade.
RUFF_ARGS = ["-m", "ruff", "check", "src", "tests"]
MYPY_ARGS = ["-m", "mypy", "src/prtgrade"]
# mypy's line for a finding: "src/prtgrade/x.py:12: error: ..." (or note:, which exits 0).
MYPY_FINDING = re.compile(r"^\S+\.py:\d+: (error|warning|note):", re.MULTILINE)


def _has(module: str) -> bool:
    if not PY.is_file():
        return False
    r = subprocess.run([str(PY), "-m", module, "--version"], capture_output=True, check=False)
    return r.returncode == 0


def _skip_without(module: str):
    return pytest.mark.skipif(not _has(module), reason=f"{module} not in .venv "
                              "(make setup, or .venv/bin/pip install -r tools/requirements.txt)")


def _run(args: list[str]) -> subprocess.CompletedProcess:
    return subprocess.run([str(PY), *args], cwd=AUTOGRADER, capture_output=True, text=True,
                          timeout=600, check=False)


def test_lint_sh_runs_these_commands():
    text = LINT_SH.read_text(encoding="utf-8")
    assert 'PY=.venv/bin/python' in text
    assert '(cd autograder && "../$PY" ' + " ".join(RUFF_ARGS) + ")" in text
    assert '(cd autograder && "../$PY" ' + " ".join(MYPY_ARGS) + ")" in text


@_skip_without("ruff")
def test_ruff_finds_nothing_in_the_autograder():
    r = _run(RUFF_ARGS)
    out = r.stdout + r.stderr
    assert r.returncode == 0 and "All checks passed!" in out, (
        "ruff on autograder/ (fix it, or a narrow '# noqa: CODE  # why'):\n" + out)


@_skip_without("mypy")
@pytest.mark.skipif(not (AUTOGRADER / "src" / "prtgrade" / "shmath.py").is_file(),
                    reason="student release: it leaves out shmath.py (the instructor's NumPy "
                    "solution, imported by two parts' hints), so mypy is the instructor tree's check")
def test_mypy_finds_nothing_in_the_autograder():
    r = _run(MYPY_ARGS)
    out = r.stdout + r.stderr
    # notes count too: "annotation-unchecked" says a body went unchecked
    assert r.returncode == 0 and not MYPY_FINDING.search(out), (
        "mypy on autograder/src/prtgrade (fix it, or a narrow '# type: ignore[code]  # why'):\n"
        + out)
