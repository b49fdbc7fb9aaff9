"""No file in framework/ over ~400 lines without a reason written at its top (issue 15).

Most files are 100–250 lines, one concept each (CONTRIBUTING.md); a longer one must
say why in its first lines, after the marker "Long on purpose:", so the next reader knows
whether to split it or not. Counted: the C++, GLSL and Python files git tracks under framework/ (all of them there,
outside a git checkout).
"""
from __future__ import annotations

import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
LIMIT = 400       # lines
HEAD_LINES = 30   # the marker must be within this many lines of the top
MARKER = "Long on purpose:"
SUFFIXES = {".cpp", ".h", ".glsl", ".vert", ".frag", ".py"}


def tracked_framework_files() -> list[Path]:
    """The files git tracks under framework/; outside a git checkout (a student release
    unpacked from its archive, as `make release-check` runs it) every file there."""
    r = subprocess.run(["git", "ls-files", "framework"], cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0 or not (ROOT / ".git").exists():
        return sorted(p for p in (ROOT / "framework").rglob("*") if p.suffix in SUFFIXES)
    return [ROOT / p for p in r.stdout.split() if Path(p).suffix in SUFFIXES]


def test_long_framework_files_say_why_at_the_top():
    unexplained = []
    for path in tracked_framework_files():
        if not path.exists():  # deleted in the work tree, not yet in git
            continue
        lines = path.read_text(encoding="utf-8").splitlines()
        if len(lines) > LIMIT and not any(MARKER in l for l in lines[:HEAD_LINES]):
            unexplained.append(f"{path.relative_to(ROOT)}: {len(lines)} lines")
    assert not unexplained, (
        f"over {LIMIT} lines with no '{MARKER} <reason>' in the first {HEAD_LINES} lines "
        "(split the file, or say why it is one):\n  " + "\n  ".join(unexplained))
