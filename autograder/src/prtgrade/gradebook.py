"""The gradebook of a grading folder: one row per student, the latest grading of each part.

  OUT/summary.json   the record: a list of rows (below); read back and merged on every write
  OUT/summary.csv    derived from it: SUMMARY_FIELDS, then one column per rubric part

A row: name (the folder OUT/<name>/ and the key), submission, sid/student/email (from the
Gradescope export, lms.py), status ("graded", "not graded": the tests never ran, "pending"),
note, graded_at (ISO 8601, local time with its offset), seconds (wall time of that grading, in
ms steps: 0.1 s steps wrote 0.0 for a grading that fails at once), submitted_at and
late_penalty/late_note (late.py), cases ("public" or "hidden seed N") and
parts: {part id: {score, max, bonus, graded_at, cases}}. score, max_score, core and bonus
are recomputed from parts: score = core + bonus − late penalty (not below 0), max_score =
the core parts' maximum (the total set on Gradescope; bonus comes on top).

Merging (record()): a full grading replaces the row; a grading of some parts (--parts) replaces
those parts only, keeps the others and their times, and notes it. Rows of students not in this
grading stay as they are. The record is read, merged and rewritten under a file lock, so two
grading processes on one folder (say a batch and a one-student regrade) do not lose rows.
A summary.json that does not parse is never overwritten: GradebookError (exit 2).
"""
from __future__ import annotations

import csv
import datetime as dt
import io
import json
import math
from pathlib import Path
from typing import Any

from .csvcell import text_cell
from .locks import file_lock
from .results import RunResult, _atomic_write, fmt_points
from .rubric_check import PART_ORDER

SUMMARY_FIELDS = ["name", "submission", "score", "max_score", "status", "note", "core", "bonus",
                  "late_penalty", "sid", "student", "email", "submitted_at", "graded_at",
                  "seconds", "cases"]


class GradebookError(RuntimeError):
    pass


def now_iso() -> str:
    return dt.datetime.now().astimezone().isoformat(timespec="seconds")


def cases_label(hidden: bool, seed: int | None) -> str:
    return f"hidden seed {seed}" if hidden else "public"


def exists(out: Path) -> bool:
    return (Path(out) / "summary.json").is_file()


def parts_of(run: RunResult) -> dict[str, dict[str, Any]]:
    """{part id: {score, max, bonus}} of a run (a test's part is its first tag)."""
    out: dict[str, dict[str, Any]] = {}
    for t in run.tests:
        pid = t.part or (t.tags[0] if t.tags else "")
        p = out.setdefault(pid, {"score": 0.0, "max": 0.0, "bonus": t.bonus})
        p["score"] = round(p["score"] + t.earned, 6)
        p["max"] = round(p["max"] + t.max_score, 6)
    return out


def totals(row: dict[str, Any]) -> None:
    """Recompute score, max_score, core and bonus of row from its parts."""
    parts = row.get("parts", {}).values()
    core = math.fsum(p["score"] for p in parts if not p.get("bonus"))
    bonus = math.fsum(p["score"] for p in parts if p.get("bonus"))
    row["core"] = round(core, 6)
    row["bonus"] = round(bonus, 6)
    row["max_score"] = round(math.fsum(p["max"] for p in parts if not p.get("bonus")), 6)
    row["score"] = round(max(0.0, core + bonus - float(row.get("late_penalty") or 0)), 6)


class Gradebook:
    def __init__(self, out: Path):
        self.out = Path(out)
        self.path = self.out / "summary.json"

    def _lock(self):
        return file_lock(self.out / ".gradebook.lock", what=f"the gradebook {self.path}")

    def load(self) -> list[dict[str, Any]]:
        if not self.path.is_file():
            return []
        try:
            rows = json.loads(self.path.read_text(encoding="utf-8"))
            if not isinstance(rows, list) or not all(isinstance(r, dict) and "name" in r
                                                     for r in rows):
                raise ValueError("expected a list of rows with a name")
        except (ValueError, OSError) as e:
            raise GradebookError(f"{self.path}: not a prtgrade gradebook ({e}); move it away "
                                 "or grade into another folder") from e
        for r in rows:
            r.setdefault("parts", {})
        return rows

    def _write(self, rows: list[dict[str, Any]], part_ids: list[str]) -> None:
        for r in rows:
            totals(r)
        seen = {pid for r in rows for pid in r.get("parts", {})} | set(part_ids)
        cols = [p for p in PART_ORDER if p in seen] + sorted(seen - set(PART_ORDER))
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=SUMMARY_FIELDS + cols, extrasaction="ignore",
                           lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow(csv_row(r, cols))
        _atomic_write(self.out / "summary.csv", buf.getvalue())
        _atomic_write(self.path, json.dumps(rows, indent=2, allow_nan=False) + "\n")

    def add_pending(self, entries: list[dict[str, Any]], part_ids: list[str]) -> None:
        """List students about to be graded; rows that exist keep their grades meanwhile."""
        with self._lock():
            rows = self.load()
            have = {r["name"] for r in rows}
            for e in entries:
                if e["name"] not in have:
                    rows.append({**e, "status": "pending", "note": "", "parts": {}})
            self._write(rows, part_ids)

    def record(self, entry: dict[str, Any], run: RunResult, *, part_ids: list[str],
               partial: bool, cases: str, seconds: float) -> dict[str, Any]:
        """Merge one grading (entry: name, submission, identity fields) and return the row."""
        when = now_iso()
        graded = parts_of(run)
        for p in graded.values():
            p.update(graded_at=when, cases=cases)
        failed = run.meta.get("failed")
        with self._lock():
            rows = self.load()
            old = next((r for r in rows if r["name"] == entry["name"]), None)
            row: dict[str, Any] = {}
            if partial and old is not None:
                row = {k: v for k, v in old.items()}
                row["parts"] = {**old.get("parts", {}), **graded}
                note = f"regraded {', '.join(graded) or ', '.join(part_ids)} at {when}"
            else:
                row["parts"] = graded
                note = ""
            for k in ("sid", "student", "email", "submitted_at"):
                v = entry.get(k) or (old.get(k) if old else None)
                if v:
                    row[k] = v
            row.update(name=entry["name"], submission=entry["submission"], graded_at=when,
                       seconds=round(seconds, 3), output=run.output,
                       late_penalty=run.penalty, late_note=run.penalty_note,
                       status="not graded" if failed else "graded",
                       note=(failed.splitlines()[0][:200] if failed else note))
            labels = sorted({p.get("cases", "") for p in row["parts"].values()} - {""})
            row["cases"] = labels[0] if len(labels) == 1 else "mixed: " + "; ".join(labels)
            totals(row)
            if old is None:
                rows.append(row)
            else:
                rows[rows.index(old)] = row
            self._write(rows, part_ids)
        return row


def csv_row(r: dict[str, Any], cols: list[str]) -> dict[str, str]:
    out = {k: text_cell(r.get(k, "")) for k in SUMMARY_FIELDS}  # the numbers are set below
    if r.get("status") == "pending":
        for k in ("score", "max_score", "core", "bonus", "late_penalty"):
            out[k] = ""
    else:
        for k in ("score", "max_score", "core", "bonus", "late_penalty"):
            out[k] = fmt_points(float(r.get(k) or 0))
    out.update({p: fmt_points(r["parts"][p]["score"]) if p in r.get("parts", {}) else ""
                for p in cols})
    return out


def merge_results_json(old_path: Path, new: dict[str, Any], parts: list[str]) -> dict[str, Any]:
    """A full results.json from the previous one and a grading of some parts: the tests of
    `parts` replaced by new's, the others kept, numbered again in part order; top-level score
    and max_score recomputed (late penalty kept from new)."""
    try:
        old = json.loads(Path(old_path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return new
    keep = [t for t in old.get("tests", []) if (t.get("tags") or [""])[0] not in parts]
    tests = keep + list(new.get("tests", []))
    order = {p: i for i, p in enumerate(PART_ORDER)}
    tests.sort(key=lambda t: (order.get((t.get("tags") or [""])[0], 99),
                              float(t.get("number") or 0)))
    for i, t in enumerate(tests, 1):
        t["number"] = str(i)
    penalty = float(new.get("extra_data", {}).get("late_penalty", 0) or 0)
    total = math.fsum(t["score"] for t in tests)
    merged = dict(new)
    merged.update(tests=tests, score=round(max(0.0, total - penalty), 4),
                  max_score=round(math.fsum(t["max_score"] for t in tests), 4))
    merged["output"] = (new.get("output", "") + f"\n(parts {', '.join(parts)} regraded; the other "
                        "tests are from the previous grading)").strip()
    return merged
