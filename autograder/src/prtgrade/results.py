"""Gradescope results: one TestResult per graded case, one results.json per run.

Format (Gradescope autograder specification): top level score, execution_time, output,
output_format, visibility, stdout_visibility, extra_data, tests; each test name, number,
score, max_score, status ("passed"/"failed"), output, output_format, tags, visibility.
Broken JSON shows students "The autograder failed to execute correctly", so write_results()
is atomic and write_failed_everything() is the last resort used by the top-level handler.

What Gradescope shows of a run (docs/instructor-guide.md § What students see on Gradescope):
- The assignment total is the core total (100): core tests carry their max_score; bonus tests
  carry max_score 0 and add their score on top (Gradescope's extra-credit convention), so the
  tests' max_score add up to the total the guide tells the instructor to set. Top-level
  max_score (not a Gradescope field; our tools read it) is that core total too.
- The top-level score is the tests' sum minus a late penalty (late.py), which Gradescope
  takes as the score ("overrides total of tests").
- Each test's output is HTML (output_format "html"): the message in <pre>, the metrics and
  worst entries as tables, and for a failed image case the reference, the student's image
  and the FLIP map as inline PNGs (data URIs; INLINE_IMAGE_BUDGET bytes per run, then a note).
  report.html keeps everything, passing cases' images included.
"""
from __future__ import annotations

import html
import json
import math
import os
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

VISIBILITIES = ("hidden", "after_due_date", "after_published", "visible")
# Inline images in results.json, all tests together (base64 characters): Gradescope stores the
# file per submission; three 128² PNGs are ≈ 60 kB, a whole failed run stays under this.
INLINE_IMAGE_BUDGET = 600_000


def fmt_points(x: float) -> str:
    """Points as people write them: 75, 83.33, 3.34 (hundredths at most)."""
    return f"{round(x, 2):.2f}".rstrip("0").rstrip(".") if math.isfinite(x) else "0"


@dataclass
class TestResult:
    """One graded case. score ∈ [0, max_score]; output is plain text shown to the student."""

    __test__ = False  # not a pytest class

    name: str
    max_score: float
    score: float = 0.0
    output: str = ""
    number: str = ""
    tags: list[str] = field(default_factory=list)
    visibility: str = "visible"
    part: str = ""  # rubric part id ("light", "shadowed", …); not a Gradescope field
    # Report details: metric table, worst entries, images (label, data URI).
    details: dict[str, Any] = field(default_factory=dict)
    # The check's verdict. None: not graded yet, passed is then read from the score; a
    # 0-point case (a part worth 0) needs it, since 0 ≥ 0 would call every stub a pass.
    ok: bool | None = None

    @property
    def passed(self) -> bool:
        if self.ok is not None:
            return self.ok
        return self.max_score > 0 and self.score >= self.max_score - 1e-9

    @property
    def bonus(self) -> bool:
        return "bonus" in self.tags

    @property
    def earned(self) -> float:
        s = float(self.score) if math.isfinite(self.score) else 0.0
        return max(0.0, min(s, self.max_score))

    def output_html(self, image_budget: list[int] | None = None) -> str:
        """The test's feedback for Gradescope's "html" format: the message, metrics, worst
        entries and (failed image cases, within image_budget[0] characters) the images."""
        d = self.details or {}
        out = [f"<pre>{html.escape(self.output)}</pre>"]
        if d.get("metrics"):
            out.append(_html_table([{"metric": k, "value": v} for k, v in d["metrics"].items()]))
        if d.get("worst") and not self.passed:
            out.append("<p>Worst entries:</p>" + _html_table(d["worst"][:8]))
        imgs = d.get("images") or []
        if imgs and not self.passed:
            size = sum(len(uri) for _, uri in imgs)
            if image_budget is not None and size <= image_budget[0]:
                image_budget[0] -= size
                out.append("<p>" + " ".join(
                    f'<img src="{uri}" alt="{html.escape(label)}" title="{html.escape(label)}">'
                    for label, uri in imgs) + "</p><p>Images, left to right: " +
                    html.escape(", ".join(label for label, _ in imgs)) + "</p>")
            else:
                out.append("<p>(images left out of this page to keep it small: "
                           + html.escape(", ".join(label for label, _ in imgs))
                           + " are in report.html)</p>")
        return "".join(out)

    def to_gradescope(self, image_budget: list[int] | None = None) -> dict[str, Any]:
        name = self.name
        if self.bonus:
            name += f" (bonus, up to {fmt_points(self.max_score)})"
        return {
            "name": name,
            "number": self.number,
            "score": round(self.earned, 4),
            # bonus: extra credit on top of the core total (see the module comment)
            "max_score": 0.0 if self.bonus else round(float(self.max_score), 4),
            "status": "passed" if self.passed else "failed",
            "output": self.output_html(image_budget),
            "output_format": "html",
            "tags": list(self.tags),
            "visibility": self.visibility,
        }


def _cell(v) -> str:
    return f"{v:.9g}" if isinstance(v, float) else html.escape(str(v))


def _html_table(rows: list[dict]) -> str:
    cols = list(rows[0].keys()) if rows else []
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in cols)
    body = "".join("<tr>" + "".join(f"<td>{_cell(r.get(c, ''))}</td>" for c in cols) + "</tr>"
                   for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


@dataclass
class RunResult:
    """A whole grading run: the tests plus a top-level message."""

    tests: list[TestResult] = field(default_factory=list)
    output: str = ""
    started: float = field(default_factory=time.time)
    visibility: str = "visible"
    stdout_visibility: str = "hidden"
    meta: dict[str, Any] = field(default_factory=dict)
    # Points taken off for lateness (late.py), with its explanation; never below 0 in total.
    penalty: float = 0.0
    penalty_note: str = ""

    @property
    def core(self) -> float:
        return round(math.fsum(t.earned for t in self.tests if not t.bonus), 6)

    @property
    def core_max(self) -> float:
        return round(math.fsum(t.max_score for t in self.tests if not t.bonus), 6)

    @property
    def bonus(self) -> float:
        return round(math.fsum(t.earned for t in self.tests if t.bonus), 6)

    @property
    def bonus_max(self) -> float:
        return round(math.fsum(t.max_score for t in self.tests if t.bonus), 6)

    @property
    def score(self) -> float:
        """What the student gets: core + bonus − late penalty, not below 0."""
        return round(max(0.0, self.core + self.bonus - self.penalty), 6)

    @property
    def max_score(self) -> float:
        """Every test's points, bonus included (140). results.json's max_score is core_max:
        the total set on Gradescope, with the bonus on top."""
        return round(self.core_max + self.bonus_max, 6)

    def score_line(self) -> str:
        """ "core 75/100, bonus 0/40" (+ ", late −10 → 65" when a penalty applies)."""
        line = f"core {fmt_points(self.core)}/{fmt_points(self.core_max)}"
        if self.bonus_max:
            line += f", bonus {fmt_points(self.bonus)}/{fmt_points(self.bonus_max)}"
        if self.penalty:
            line += f", late −{fmt_points(self.penalty)} → {fmt_points(self.score)}"
        return line

    def to_gradescope(self) -> dict[str, Any]:
        for i, t in enumerate(self.tests, 1):
            if not t.number:
                t.number = str(i)
        budget = [INLINE_IMAGE_BUDGET]
        return {
            "score": round(self.score, 4),
            "max_score": round(self.core_max, 4),
            "execution_time": round(time.time() - self.started, 2),
            "output": self.output,
            "output_format": "text",
            "visibility": self.visibility,
            "stdout_visibility": self.stdout_visibility,
            "extra_data": {"core": self.core, "core_max": self.core_max, "bonus": self.bonus,
                           "bonus_max": self.bonus_max, "late_penalty": self.penalty,
                           "sandbox": self.meta.get("sandbox")},  # which mechanism graded
            "tests": [t.to_gradescope(budget) for t in self.tests],
        }


def _valid_text(obj: Any) -> Any:
    """obj with every string valid Unicode: a name that is not UTF-8 (a student's file, from
    os.walk) holds lone surrogates, which JSON parsers other than Python's refuse."""
    if isinstance(obj, str):
        return obj.encode("utf-8", "replace").decode("utf-8")
    if isinstance(obj, dict):
        return {_valid_text(k): _valid_text(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_valid_text(v) for v in obj]
    return obj


def _atomic_write(path: Path, text: str) -> None:
    """path holds text, UTF-8 (a lone surrogate as "?": writing report.html raised on one,
    and the whole submission became "could not write the results")."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", errors="replace") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_results(run: RunResult, out_dir: Path) -> Path:
    """DIR/results.json, atomically. Returns its path."""
    path = Path(out_dir) / "results.json"
    _atomic_write(path, json.dumps(_valid_text(run.to_gradescope()), indent=2,
                                   allow_nan=False) + "\n")
    return path


def failed_everything(reason: str, planned: list[TestResult] | None = None) -> RunResult:
    """A result where every planned test (or one placeholder test) failed with `reason`."""
    run = RunResult(output=f"Grading failed: {reason}", meta={"failed": reason})
    tests = planned or [TestResult(name="Grading", max_score=100.0)]
    for t in tests:
        t.score, t.ok = 0.0, False
        t.output = (t.output + "\n" if t.output else "") + f"Not graded: {reason}"
    run.tests = tests
    return run


def write_failed_everything(out_dir: Path, reason: str,
                            planned: list[TestResult] | None = None) -> Path:
    """Last resort: never raises for a writable out_dir."""
    return write_results(failed_everything(reason, planned), out_dir)


def check_gradescope_schema(doc: dict[str, Any]) -> list[str]:
    """Problems in a results.json document (empty list: valid). Used by the tests."""
    errs = []
    for key, typ in (("score", (int, float)), ("tests", list), ("output", str)):
        if not isinstance(doc.get(key), typ):
            errs.append(f"top-level {key!r} missing or not {typ}")
    if doc.get("visibility", "visible") not in VISIBILITIES:
        errs.append("bad top-level visibility")
    tests = doc.get("tests")
    for i, t in enumerate(tests if isinstance(tests, list) else []):
        if not isinstance(t, dict):
            errs.append(f"tests[{i}] is not an object")
            continue
        for key in ("name", "score", "max_score", "status", "output", "visibility"):
            if key not in t:
                errs.append(f"tests[{i}] lacks {key}")
        if "status" in t and t["status"] not in ("passed", "failed"):
            errs.append(f"tests[{i}] bad status {t['status']!r}")
        if "visibility" in t and t["visibility"] not in VISIBILITIES:
            errs.append(f"tests[{i}] bad visibility {t['visibility']!r}")
        if t.get("output_format", "text") not in ("text", "html", "simple_format", "md", "ansi"):
            errs.append(f"tests[{i}] bad output_format")
        if isinstance(t.get("score"), (int, float)) and isinstance(t.get("max_score"), (int, float)):
            bonus = "bonus" in t.get("tags", []) and t["max_score"] == 0  # extra credit
            if not 0 <= t["score"] <= (math.inf if bonus else t["max_score"] + 1e-9):
                errs.append(f"tests[{i}] score out of range")
    return errs
