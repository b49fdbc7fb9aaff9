"""Find the student's files in a submission and nothing else.

A submission is a student repository, its assignments/ directory, a zip of either (possibly
with one top-level folder), or Gradescope's flat upload of the files themselves. Only the
paths in the TRUSTED tree's assignments/ALLOWLIST are taken (one repo-relative path a line,
'#' comments); everything else in the submission is ignored. Symlinks, oversized files and
zip entries escaping the extraction directory are refused.
"""
from __future__ import annotations

import os
import shutil
import stat
import zipfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

MAX_FILE_BYTES = 1 << 20
MAX_ZIP_BYTES = 64 << 20
MAX_ZIP_ENTRIES = 5000


class SubmissionError(Exception):
    """The submission cannot be graded at all (shown to the student)."""


@dataclass
class Collected:
    files: dict[str, bytes] = field(default_factory=dict)  # allowlisted path → content
    missing: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    source: str = ""


def read_allowlist(trusted_root: Path) -> list[str]:
    path = Path(trusted_root) / "assignments" / "ALLOWLIST"
    if not path.is_file():
        raise SubmissionError(f"the grader's tree has no {path} (run the stub generator)")
    entries = []
    for line in path.read_text(encoding="utf-8").splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        p = PurePosixPath(line)
        if p.is_absolute() or ".." in p.parts:
            raise SubmissionError(f"ALLOWLIST entry {line!r} is not a safe relative path")
        entries.append(str(p))
    return entries


def safe_extract(zip_path: Path, dest: Path) -> None:
    try:
        zf = zipfile.ZipFile(zip_path)
    except zipfile.BadZipFile as e:
        raise SubmissionError(f"{zip_path.name} is not a valid zip file ({e})") from e
    with zf:
        infos = zf.infolist()
        if len(infos) > MAX_ZIP_ENTRIES:
            raise SubmissionError(f"the zip has {len(infos)} entries (limit {MAX_ZIP_ENTRIES})")
        if sum(i.file_size for i in infos) > MAX_ZIP_BYTES:
            raise SubmissionError("the zip unpacks to more than 64 MiB")
        root = dest.resolve()
        for info in infos:
            name = PurePosixPath(info.filename)
            if name.is_absolute() or ".." in name.parts:
                continue  # refuse entries escaping dest
            mode = (info.external_attr >> 16) & 0o170000
            if mode == stat.S_IFLNK:
                continue
            target = (root / name).resolve()
            if root not in target.parents and target != root:
                continue
            if info.is_dir():
                target.mkdir(parents=True, exist_ok=True)
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            with zf.open(info) as src, open(target, "wb") as out:
                shutil.copyfileobj(src, out, length=1 << 16)


def _candidate_roots(base: Path) -> list[Path]:
    roots = [base]
    try:
        kids = [p for p in base.iterdir() if p.is_dir() and not p.name.startswith((".", "__"))]
    except OSError:
        kids = []
    if len(kids) == 1:
        roots.append(kids[0])
    return roots


def _read_regular(path: Path) -> tuple[bytes | None, str]:
    try:
        st = os.lstat(path)
    except OSError:
        return None, ""
    if stat.S_ISLNK(st.st_mode):
        return None, f"{path.name} is a symbolic link: ignored"
    if not stat.S_ISREG(st.st_mode):
        return None, ""
    if st.st_size > MAX_FILE_BYTES:
        return None, f"{path.name} is larger than 1 MiB: ignored"
    return path.read_bytes(), ""


def collect(submission: Path, allowlist: list[str], scratch: Path) -> Collected:
    """Read the allowlisted files out of submission (dir or zip); scratch is for unzipping."""
    submission = Path(submission)
    if not submission.exists():
        raise SubmissionError(f"{submission} does not exist")
    base = submission
    if submission.is_file():
        if not zipfile.is_zipfile(submission):
            raise SubmissionError(f"{submission.name} is neither a directory nor a zip file")
        base = scratch / "unzipped"
        base.mkdir(parents=True, exist_ok=True)
        safe_extract(submission, base)
    out = Collected(source=str(submission))
    # Which layout? Try each candidate root as a repo root, then as its assignments/ dir.
    best: tuple[int, Path, str] | None = None
    for root in _candidate_roots(base):
        for strip in ("", "assignments/"):
            hits = sum(1 for e in allowlist
                       if (root / (e[len(strip):] if strip and e.startswith(strip) else e)).is_file())
            if hits and (best is None or hits > best[0]):
                best = (hits, root, strip)
    flat: dict[str, Path] = {}
    if best is None:  # Gradescope flat upload: match by file name when names are unique
        names = [PurePosixPath(e).name for e in allowlist]
        if len(set(names)) == len(names):
            for e in allowlist:
                p = base / PurePosixPath(e).name
                if p.is_file():
                    flat[e] = p
        if flat:
            out.notes.append("files matched by name (flat upload)")
    for e in allowlist:
        if best is not None:
            _, root, strip = best
            rel = e[len(strip):] if strip and e.startswith(strip) else e
            path = root / rel
        else:
            path = flat.get(e)
        data, note = _read_regular(path) if path is not None else (None, "")
        if note:
            out.notes.append(note)
        if data is None:
            out.missing.append(e)
        else:
            out.files[e] = data
    return out
