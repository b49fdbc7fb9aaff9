"""Students in and grades out: Gradescope's submission export → who submitted what, and the
gradebook → a CSV that Canvas or Moodle imports.

Gradescope's "Export Submissions" (an assignment's Review Grades page) is a zip holding one
folder per submission, submission_<id>/ with the files as uploaded, and submission_metadata.yml
mapping each folder to its submitters and time (Ruby-flavoured YAML: symbol keys, sometimes
Ruby tags):

  submission_123456:
    :submitters:
    - :name: Ada Lovelace
      :sid: '2027001'
      :email: ada@example.edu
    :created_at: 2027-03-02 10:15:00.123456000 -08:00
    :score: 84.0
    ...

read_gradescope_export() returns one ExportedSubmission per folder named in the metadata,
named for the gradebook by the first submitter's sid (else email, else the folder), so a
regrade from a later export lands on the same row. A group submission lists every member;
the LMS export writes one line per member.
"""
from __future__ import annotations

import csv
import io
import shutil
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import late
from .csvcell import text_cell
from .results import _atomic_write, fmt_points

METADATA = "submission_metadata.yml"


class ExportError(ValueError):
    pass


@dataclass
class Submitter:
    name: str = ""
    sid: str = ""
    email: str = ""


@dataclass
class ExportedSubmission:
    folder: Path
    submitters: list[Submitter] = field(default_factory=list)
    submitted_at: Any = None  # aware datetime or None

    @property
    def key(self) -> str:
        first = self.submitters[0] if self.submitters else Submitter()
        return first.sid or first.email or self.folder.name

    def identity(self) -> dict[str, str]:
        return {"sid": "; ".join(s.sid for s in self.submitters if s.sid),
                "student": "; ".join(s.name for s in self.submitters if s.name),
                "email": "; ".join(s.email for s in self.submitters if s.email),
                "submitted_at": self.submitted_at.isoformat() if self.submitted_at else ""}

    def who(self) -> list[str]:
        return [v for s in self.submitters for v in (s.sid, s.email, s.name) if v]


def _yaml_load(text: str):
    import yaml

    class Loader(yaml.SafeLoader):
        pass

    def any_tag(loader, suffix, node):  # Ruby tags (!ruby/object:BigDecimal …): plain values
        if isinstance(node, yaml.MappingNode):
            return loader.construct_mapping(node, deep=True)
        if isinstance(node, yaml.SequenceNode):
            return loader.construct_sequence(node, deep=True)
        return loader.construct_scalar(node)

    Loader.add_multi_constructor("!", any_tag)
    return yaml.load(text, Loader=Loader)


def _get(d: dict, key: str):
    """Gradescope writes Ruby symbol keys (":name"); accept "name" too."""
    return d.get(":" + key, d.get(key)) if isinstance(d, dict) else None


def _unpack(zip_path: Path, dest: Path) -> Path:
    dest.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(zip_path) as zf:
        for info in zf.infolist():
            target = (dest / info.filename).resolve()
            if not target.is_relative_to(dest.resolve()):
                raise ExportError(f"{zip_path}: entry {info.filename!r} leaves the folder")
        zf.extractall(dest)
    return dest


def find_metadata(root: Path) -> Path:
    hits = sorted(Path(root).rglob(METADATA), key=lambda p: len(p.parts))
    if not hits:
        raise ExportError(f"{root}: no {METADATA} (is this Gradescope's submission export?)")
    return hits[0]


def read_gradescope_export(path: Path, unpack_to: Path | None = None) -> list[ExportedSubmission]:
    """The submissions of an export folder, or of its zip unpacked into unpack_to."""
    path = Path(path)
    if path.is_file() and zipfile.is_zipfile(path):
        if unpack_to is None:
            raise ExportError(f"{path}: a zip needs a folder to unpack into")
        if Path(unpack_to).exists():
            shutil.rmtree(unpack_to)
        path = _unpack(path, Path(unpack_to))
    meta = find_metadata(path)
    try:
        doc = _yaml_load(meta.read_text(encoding="utf-8"))
    except Exception as e:  # noqa: BLE001 — yaml's errors carry the line
        raise ExportError(f"{meta}: not readable YAML: {e}") from e
    if not isinstance(doc, dict):
        raise ExportError(f"{meta}: expected a mapping of submission folders")
    out = []
    for folder, rec in doc.items():
        sub = meta.parent / str(folder)
        if not sub.is_dir():
            raise ExportError(f"{meta}: {folder}: no such folder beside it")
        people = []
        for i, s in enumerate(_get(rec, "submitters") or []):
            if not isinstance(s, dict):
                raise ExportError(f"{meta}: {folder}: submitters[{i}] is not a mapping")
            people.append(Submitter(str(_get(s, "name") or ""), str(_get(s, "sid") or ""),
                                    str(_get(s, "email") or "")))
        try:
            when = late.parse_time(_get(rec, "created_at"))
        except ValueError as e:
            raise ExportError(f"{meta}: {folder}: created_at: {e}") from e
        out.append(ExportedSubmission(sub, people, when))
    keys = [s.key for s in out]
    dup = sorted({k for k in keys if keys.count(k) > 1})
    if dup:
        raise ExportError(f"{meta}: several submissions for {', '.join(dup)} (export the "
                          "active submissions only)")
    return out


# ---- grades out -------------------------------------------------------------------------------
FORMATS = ("canvas", "moodle", "csv")


def _nth(xs: list[str], i: int) -> str:
    """xs[i], or "" where a group row lists fewer ids, names or e-mails than members."""
    return xs[i] if i < len(xs) else ""


def export_rows(rows: list[dict[str, Any]]) -> list[dict[str, str]]:
    """One line per student (a group row gives one per member) of the graded rows."""
    out = []
    for r in rows:
        if r.get("status") != "graded":
            continue
        sids = (r.get("sid") or "").split("; ")
        names = (r.get("student") or "").split("; ")
        emails = (r.get("email") or "").split("; ")
        n = max(len(sids), len(names), len(emails))
        for i in range(n):
            out.append({"sid": _nth(sids, i), "student": _nth(names, i), "email": _nth(emails, i),
                        "name": r["name"], "score": fmt_points(float(r.get("score") or 0)),
                        "core": fmt_points(float(r.get("core") or 0)),
                        "bonus": fmt_points(float(r.get("bonus") or 0)),
                        "late_penalty": fmt_points(float(r.get("late_penalty") or 0))})
    return out


def export_csv(rows: list[dict[str, Any]], fmt: str, column: str) -> str:
    """canvas: Student, ID, SIS User ID, SIS Login ID, Section, <column>: Canvas's gradebook
    import matches on SIS User ID (our sid); `column` must be the assignment's header as
    Canvas exports it ("PRT (123456)"). moodle: ID number, Email address, Full name, <column>:
    Moodle's CSV grade import maps "ID number" (or the email) to the user and <column> to a
    grade item. csv: every field."""
    lines = export_rows(rows)
    missing = [x["name"] for x in lines if not x["sid"]]
    if fmt in ("canvas", "moodle") and missing:
        raise ExportError(f"no student ID for {', '.join(missing[:5])}"
                          + (" …" if len(missing) > 5 else "") + ": grade from Gradescope's "
                          "export (grade --gradescope-export) so rows carry their sid")
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    t = text_cell  # the students' names, IDs and e-mails: never a formula
    if fmt == "canvas":
        w.writerow(["Student", "ID", "SIS User ID", "SIS Login ID", "Section", t(column)])
        for x in lines:
            w.writerow([t(x["student"]), "", t(x["sid"]), t(x["email"]), "", x["score"]])
    elif fmt == "moodle":
        w.writerow(["ID number", "Email address", "Full name", t(column)])
        for x in lines:
            w.writerow([t(x["sid"]), t(x["email"]), t(x["student"]), x["score"]])
    elif fmt == "csv":
        keys = ["sid", "student", "email", "name", "score", "core", "bonus", "late_penalty"]
        w.writerow(keys)
        for x in lines:
            w.writerow([t(x[k]) if k in ("sid", "student", "email", "name") else x[k]
                        for k in keys])
    else:
        raise ExportError(f"unknown format {fmt!r} (expected one of: {', '.join(FORMATS)})")
    return buf.getvalue()


def write_export(gradebook_dir: Path, out: Path, fmt: str, column: str) -> Path:
    from .gradebook import Gradebook

    rows = Gradebook(gradebook_dir).load()
    if not rows:
        raise ExportError(f"{gradebook_dir}: no gradebook (summary.json) to export")
    _atomic_write(Path(out), export_csv(rows, fmt, column))
    return Path(out)
