"""Find the student's files in a submission and nothing else.

A submission is a student repository, its assignments/ directory, a zip of either (possibly
with one top-level folder), or Gradescope's flat upload of the files themselves. Only the
paths in the TRUSTED tree's assignments/ALLOWLIST are taken (one repo-relative path a line,
'#' comments); everything else in the submission is ignored. An allowlisted path is refused,
with a note naming it (its stub is graded instead), when any component of it is a symbolic
link (a file or a directory: assignments/prt -> ../reference/prt), or the file is a hard link,
a device, a FIFO or a socket, or larger than 1 MiB; zip entries that are links or special
files or leave the extraction directory are refused the same way. The notes name what the
student named, for terminals and results.json: control characters come back as U+FFFD, and
the zip's refusals after the first MAX_REFUSED_NOTES as one count.
"""
from __future__ import annotations

import os
import shutil
import stat
import zipfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from .sandbox import printable

MAX_FILE_BYTES = 1 << 20
MAX_ZIP_BYTES = 64 << 20
MAX_ZIP_ENTRIES = 5000
MAX_REFUSED_NOTES = 20  # a zip of thousands of refused entries is one count after these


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


def safe_extract(zip_path: Path, dest: Path) -> list[str]:
    """Unpack regular files and directories into dest. Returns a note for each entry refused:
    a symbolic link, a device, FIFO or socket, or a name leaving dest."""
    try:
        zf = zipfile.ZipFile(zip_path)
    except zipfile.BadZipFile as e:
        raise SubmissionError(f"{zip_path.name} is not a valid zip file ({e})") from e
    refused: list[str] = []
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
                refused.append(f"{info.filename}: leaves the zip's folder: refused")
                continue
            mode = (info.external_attr >> 16) & 0o170000
            if mode not in (0, stat.S_IFREG, stat.S_IFDIR):
                refused.append(f"{info.filename}: {_kind(mode)}: refused (submit regular files)")
                continue
            target = (root / name).resolve()
            if root not in target.parents and target != root:
                refused.append(f"{info.filename}: leaves the zip's folder: refused")
                continue
            try:  # a name too long for the file system, a file where a folder must go…
                if info.is_dir():
                    target.mkdir(parents=True, exist_ok=True)
                    continue
                target.parent.mkdir(parents=True, exist_ok=True)
                with zf.open(info) as src, open(target, "wb") as out:
                    shutil.copyfileobj(src, out, length=1 << 16)
            except OSError as e:
                refused.append(f"{info.filename}: cannot be unpacked ({e.strerror}): refused")
    notes = [printable(n) for n in refused[:MAX_REFUSED_NOTES]]
    if len(refused) > MAX_REFUSED_NOTES:
        notes.append(f"… and {len(refused) - MAX_REFUSED_NOTES} more entries refused")
    return notes


def _kind(mode: int) -> str:
    return {stat.S_IFLNK: "a symbolic link", stat.S_IFCHR: "a character device",
            stat.S_IFBLK: "a block device", stat.S_IFIFO: "a FIFO",
            stat.S_IFSOCK: "a socket"}.get(stat.S_IFMT(mode), "not a regular file")


def safe_file(base: Path, rel: str) -> tuple[Path | None, str]:
    """base/rel when every component below base is a real directory (no symbolic link at any
    depth) and the file is a regular file with one name (no hard link, device, FIFO,
    socket). Otherwise (None, a note naming the path and what it is); (None, "") when absent."""
    path = Path(base)
    parts = PurePosixPath(rel).parts
    for i, part in enumerate(parts):
        path = path / part
        shown = "/".join(parts[:i + 1])
        try:
            st = os.lstat(path)
        except OSError:
            return None, ""
        if stat.S_ISLNK(st.st_mode):
            try:
                to = f" (to {os.readlink(path)})"
            except OSError:
                to = ""
            what = "the file" if i == len(parts) - 1 else "the directory"
            return None, f"{shown}: {what} is a symbolic link{to}: refused"
        if i < len(parts) - 1:
            if not stat.S_ISDIR(st.st_mode):
                return None, ""
            continue
        if stat.S_ISDIR(st.st_mode):
            return None, ""
        if not stat.S_ISREG(st.st_mode):
            return None, f"{shown}: {_kind(st.st_mode)}: refused (submit regular files)"
        if st.st_nlink > 1:
            return None, f"{shown}: a hard link ({st.st_nlink} names for one file): refused"
    return path, ""


def _candidate_roots(base: Path) -> list[Path]:
    roots = [base]
    try:
        kids = [p for p in base.iterdir() if p.is_dir() and not p.is_symlink()
                and not p.name.startswith((".", "__"))]
    except OSError:
        kids = []
    if len(kids) == 1:
        roots.append(kids[0])
    return roots


def _read_regular(base: Path, rel: str) -> tuple[bytes | None, str]:
    path, note = safe_file(base, rel)
    if path is None:
        return None, note
    if path.stat().st_size > MAX_FILE_BYTES:
        return None, f"{rel} is larger than 1 MiB: ignored"
    return path.read_bytes(), ""


def collect(submission: Path, allowlist: list[str], scratch: Path) -> Collected:
    """Read the allowlisted files out of submission (dir or zip); scratch is for unzipping."""
    submission = Path(submission)
    if not submission.exists():
        raise SubmissionError(f"{submission} does not exist")
    base = submission
    out = Collected(source=str(submission))
    if submission.is_file():
        if not zipfile.is_zipfile(submission):
            raise SubmissionError(f"{submission.name} is neither a directory nor a zip file")
        base = scratch / "unzipped"
        base.mkdir(parents=True, exist_ok=True)
        out.notes += safe_extract(submission, base)

    def rel_in(e: str, strip: str) -> str:
        return e[len(strip):] if strip and e.startswith(strip) else e

    # Which layout? Try each candidate root as a repo root, then as its assignments/ dir. A
    # path that exists only through a symbolic link counts too (so that it is refused, named).
    best: tuple[int, Path, str] | None = None
    for root in _candidate_roots(base):
        for strip in ("", "assignments/"):
            hits = sum(1 for e in allowlist if os.path.lexists(root / rel_in(e, strip)))
            if hits and (best is None or hits > best[0]):
                best = (hits, root, strip)
    flat: dict[str, str] = {}
    if best is None:  # Gradescope flat upload: match by file name when names are unique
        names = [PurePosixPath(e).name for e in allowlist]
        if len(set(names)) == len(names):
            for e in allowlist:
                if os.path.lexists(base / PurePosixPath(e).name):
                    flat[e] = PurePosixPath(e).name
        if flat:
            out.notes.append("files matched by name (flat upload)")
    for e in allowlist:
        if best is not None:
            _, root, strip = best
            data, note = _read_regular(root, rel_in(e, strip))
        elif e in flat:
            data, note = _read_regular(base, flat[e])
        else:
            data, note = None, ""
        note = printable(note)
        if note and note not in out.notes:  # a directory link refuses each file below it once
            out.notes.append(note)
        if data is None:
            out.missing.append(e)
        else:
            out.files[e] = data
    return out
