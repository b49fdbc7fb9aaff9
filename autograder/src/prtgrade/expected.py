"""Where expected results come from.

live     the reference binary (prtlab-ref, built from the trusted repo) runs each case at
         grading time; results are cached under <state>/expected/<ref-binary-hash>/<case-key>,
         a 0700 directory the sandboxed student process cannot enter.
shipped  a student release has no reference: `release` runs the public cases once and ships
         their inputs and outputs in autograder/expected/<case-key>/ (public cases only).

A case's directory holds what its part's `expected()` wrote: the reference's outputs and, for
parts whose hints need the instructor-only NumPy solution (light, rotation), the hints'
alternative arrays (alternatives.npz, hints.save_alternatives). LAYOUT names what a directory
holds; it is part of the live cache's path, so a cache written before a change of layout is
recomputed rather than read without its alternatives. So is grader_code_hash(), the hash of the
grader's own Python: a case's key covers its part and parameters, but its inputs are drawn by
the part's prepare() (envmaps.py, scenes.py, …), run afresh for every student; an edit of that
code with an old cache would grade every student's output for the new inputs against the
reference's output for the old ones.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
from pathlib import Path

from . import sandbox, workspace
from .locks import file_lock
from .parts import MODULES
from .runner import Binary, GraderError

SHIPPED_DIR = Path("autograder") / "expected"
LAYOUT = "v2"  # v2: alternatives.npz beside the reference outputs (light, rotation)


PACKAGE_DIR = Path(__file__).resolve().parent


def grader_code_hash(package: Path | None = None) -> str:
    """SHA-256 (16 hex digits) over every .py file of the prtgrade package: relative path and
    bytes, in sorted order. Any edit, a comment included, starts a new live cache."""
    root = Path(package) if package else PACKAGE_DIR
    h = hashlib.sha256()
    for f in sorted(root.rglob("*.py")):
        h.update(f.relative_to(root).as_posix().encode() + b"\0")
        h.update(f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def file_hash(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()[:16]


class Expected:
    def __init__(self, root: Path, mode: str | None = None, shipped_dir: Path | None = None,
                 ref_binary: Path | None = None):
        """ref_binary (live mode): this prtlab-ref instead of the one built from root (a
        release of another commit builds its own)."""
        self.root = root
        self.mode = mode or os.environ.get("PRTGRADE_EXPECTED") or (
            "live" if (root / "reference" / "CMakeLists.txt").is_file() else "shipped")
        self.ref: Binary | None = None
        if self.mode == "live":
            self.ref = Binary(Path(ref_binary) if ref_binary else workspace.reference_binary(root),
                              trusted=True, lesson="reference")
            base = workspace.state_dir(root) / "expected"
            sandbox.protect(base)
            self.dir = base / f"{file_hash(self.ref.path)}-{LAYOUT}-{grader_code_hash()}"
            self.dir.mkdir(exist_ok=True)
        else:
            self.dir = Path(shipped_dir) if shipped_dir else root / SHIPPED_DIR

    def get(self, case) -> Path:
        d = self.dir / case.key()
        if (d / ".done").is_file():
            return d
        if self.mode != "live":
            raise GraderError(f"no shipped expected data for {case.name!r} in {self.dir} "
                              "(hidden cases need the reference: grade with the instructor repo)")
        tmp = Path(tempfile.mkdtemp(prefix=".tmp-", dir=self.dir))
        try:
            mod = MODULES[case.part]
            mod.prepare(case, tmp)
            mod.expected(case, self.ref, tmp)
            (tmp / ".done").write_text(case.name + "\n")
            # A file lock, not a thread lock: two graders (or two Expected objects of one
            # batch) may finish the same case at once; the loser drops its copy.
            with file_lock(self.dir / ".lock", what="the expected-data cache"):
                if (d / ".done").is_file():
                    shutil.rmtree(tmp)
                else:
                    if d.exists():
                        shutil.rmtree(d)
                    os.replace(tmp, d)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        return d
