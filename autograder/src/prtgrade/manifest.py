"""What a student release shipped, and what a student changed since (a local grade's warning).

The release (release.py, step 6) writes RELEASE_MANIFEST: the sha256 of every file a local
grade builds or runs, in `sha256sum -c` format, the lesson's allowlisted files, the shipped
expected data and the prose left out. `make grade` (workspace.Slot.prepare) compares the working
tree with it and names the files that differ: the local grade builds them, while the course's
grader takes only the allowlisted files from a submission and builds the original framework.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

from .submission import read_allowlist

# Under expected.SHIPPED_DIR (not imported: expected imports workspace, which imports this).
RELEASE_MANIFEST = Path("autograder") / "expected" / "release-files.sha256"
EXCLUDE_ANY = {"__pycache__", ".pytest_cache"}


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _manifest_scope(rel: str, lesson: set[str]) -> bool:
    """Files whose edits change what a local grade builds or runs: not the lesson's own
    files, not the shipped expected data, not the prose."""
    return (rel not in lesson and not rel.startswith(str(RELEASE_MANIFEST.parent) + "/")
            and not rel.endswith(".md") and not rel.startswith("docs/"))


def write_release_manifest(release: Path) -> Path:
    """RELEASE_MANIFEST of a release tree (release.py, step 6): the sha256 of every file in
    _manifest_scope, so that a local grade can name the framework files a student changed."""
    lesson = set(read_allowlist(release)) if (release / "assignments" / "ALLOWLIST").is_file() \
        else set()
    lines = []
    for dirpath, dirs, files in os.walk(release):
        dirs[:] = [d for d in dirs if d not in EXCLUDE_ANY]
        for f in files:
            rel = os.path.relpath(os.path.join(dirpath, f), release)
            if _manifest_scope(rel, lesson) and not os.path.islink(os.path.join(dirpath, f)):
                lines.append(f"{_sha256(release / rel)}  {rel}\n")
    out = release / RELEASE_MANIFEST
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("".join(sorted(lines, key=lambda ln: ln[66:])), encoding="utf-8")
    return out


def framework_changes(root: Path, rels: list[str], lesson: set[str]) -> list[str]:
    """Files of a student release changed since it was made, that a local grade would build
    or run (RELEASE_MANIFEST; [] without one, e.g. the instructor's tree): the shipped ones
    edited or removed, and new ones under framework/ or new CMake files (rels: the slot's)."""
    try:
        text = (root / RELEASE_MANIFEST).read_text(encoding="utf-8")
    except OSError:
        return []
    shipped: dict[str, str] = {}
    for line in text.splitlines():
        digest, _, rel = line.partition("  ")
        if rel:
            shipped[rel] = digest
    changed = []
    for rel, digest in shipped.items():
        p = root / rel
        if _manifest_scope(rel, lesson) and (not p.is_file() or _sha256(p) != digest):
            changed.append(rel)
    for rel in rels:
        if rel not in shipped and _manifest_scope(rel, lesson) and (
                rel.startswith("framework/") or rel.endswith(("CMakeLists.txt", ".cmake"))):
            changed.append(rel)
    return sorted(set(changed))
