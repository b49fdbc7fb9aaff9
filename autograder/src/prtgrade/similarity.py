"""An advisory similarity check over a batch's lesson files (the ALLOWLIST's files only).

    prtgrade similarity subs/*.zip --out sim/ [--with-reference]
    prtgrade similarity --gradescope-export export.zip --out sim/

Fingerprints are copydetect's (a kept PyPI package: pygments tokens with names, strings and
literals normalised, k-grams of k = NOISE characters of that token text, winnowed with a
window of GUARANTEE − NOISE + 1): a copied run of GUARANTEE normalised characters is always
found, one shorter than NOISE never. The stub each student started from is boilerplate: its
fingerprints are removed first, so the handed-out code and an untouched file score 0.

For each pair of students, over the files both changed: a_in_b = the share of a's own
fingerprinted code also found in b's, b_in_a the converse, score = the larger (a student who
copied a little and wrote nothing else still ranks high). The report ranks the pairs:
sim/similarity.csv (every pair with an overlap) and sim/similarity.html (the ranking, and for
the top pairs each file side by side with the shared code highlighted).

It is advisory: correct solutions of a short, tightly specified function resemble each other;
a high score is a reason to read two submissions, never a finding on its own.
"""
from __future__ import annotations

import csv
import html
import io
import itertools
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import workspace
from .csvcell import text_cell
from .results import _atomic_write

NOISE, GUARANTEE = 25, 30  # copydetect's defaults (characters of normalised code)


class SimilarityError(RuntimeError):
    pass


@dataclass
class Pair:
    a: str
    b: str
    a_in_b: float
    b_in_a: float
    files: dict[str, tuple[float, float]] = field(default_factory=dict)

    @property
    def score(self) -> float:
        return max(self.a_in_b, self.b_in_a)


@dataclass
class Report:
    students: list[str]
    pairs: list[Pair]


def _language(path: str) -> str:
    return "glsl" if path.endswith((".glsl", ".vert", ".frag", ".comp")) else "cpp"


def _fingerprint(path: str, text: str, boilerplate, win: int):
    from copydetect import CodeFingerprint

    return CodeFingerprint(path, NOISE, win, boilerplate=boilerplate, fp=io.StringIO(text),
                           language=_language(path))


def _stub_hashes(root: Path, path: str) -> np.ndarray:
    stub = root / path
    if not stub.is_file():
        return np.array([], dtype=np.int64)
    fp = _fingerprint(path, stub.read_text(encoding="utf-8", errors="replace"), None, 1)
    return np.array(sorted(fp.hashes), dtype=np.int64)


def _reference_files(root: Path, allow: list[str]) -> dict[str, str]:
    out = {}
    for rel in allow:
        ref = root / "reference" / rel.removeprefix("assignments/")
        if ref.is_file():
            out[rel] = ref.read_text(encoding="utf-8", errors="replace")
    return out


def compare(texts: dict[str, dict[str, str]], stubs: dict[str, np.ndarray]) -> list[Pair]:
    """texts: student → {path → code}; stubs: path → boilerplate hashes. Pairs with any
    overlap, best first."""
    from copydetect import compare_files

    win = GUARANTEE - NOISE + 1
    fps: dict[str, dict[str, Any]] = {}  # copydetect.CodeFingerprint (copydetect has no types)
    for who, files in texts.items():
        fps[who] = {}
        for path, code in files.items():
            fp = _fingerprint(path, code, stubs.get(path), win)
            if fp.token_coverage > 0:
                fps[who][path] = fp
    pairs = []
    for a, b in itertools.combinations(sorted(fps), 2):
        cov_a = sum(fp.token_coverage for fp in fps[a].values())
        cov_b = sum(fp.token_coverage for fp in fps[b].values())
        ov_a = ov_b = 0.0
        per_file = {}
        for path in sorted(set(fps[a]) & set(fps[b])):
            fa, fb = fps[a][path], fps[b][path]
            if fa.hashes.isdisjoint(fb.hashes):
                continue
            _, (sa, sb), _ = compare_files(fa, fb)
            ov_a += sa * fa.token_coverage
            ov_b += sb * fb.token_coverage
            per_file[path] = (float(sa), float(sb))
        if per_file:
            pairs.append(Pair(a, b, ov_a / cov_a, ov_b / cov_b, per_file))
    pairs.sort(key=lambda p: (-p.score, p.a, p.b))
    return pairs


def _side_by_side(code_a: str, code_b: str, path: str, stubs) -> str:
    from copydetect import compare_files
    from copydetect.utils import highlight_overlap

    win = GUARANTEE - NOISE + 1
    fa = _fingerprint(path, code_a, stubs.get(path), win)
    fb = _fingerprint(path, code_b, stubs.get(path), win)
    _, _, (sl_a, sl_b) = compare_files(fa, fb)
    cols = []
    for code, sl in ((code_a, sl_a), (code_b, sl_b)):
        if sl.size:
            hl, _ = highlight_overlap(code, sl, "<mark>", "</mark>", truncate=6, escape_html=True)
        else:
            hl = html.escape(code)
        cols.append(f"<pre>{hl}</pre>")
    return f"<div class='sbs'>{''.join(cols)}</div>"


CSS = """body{font:14px/1.4 system-ui,sans-serif;margin:2em auto;max-width:1400px;color:#222}
.warn{background:#fff4d6;border:1px solid #e0b84a;padding:.6em 1em;border-radius:6px}
table{border-collapse:collapse} td,th{border:1px solid #ddd;padding:2px 8px;text-align:right}
td.l,th.l{text-align:left} .sbs{display:flex;gap:8px} .sbs pre{flex:1;overflow:auto;
background:#f6f6f6;padding:.4em;font-size:12px;max-height:40em} mark{background:#ffd27a}"""
ADVISORY = ("Advisory only. Correct solutions of short, tightly specified functions look "
            "alike, and the stub's code is already removed. A high score is a reason to read "
            "both submissions, never evidence on its own.")


def write_report(rep: Report, texts, stubs, out: Path, top: int) -> None:
    out.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["rank", "a", "b", "score", "a_in_b", "b_in_a", "files"])
    for i, p in enumerate(rep.pairs, 1):
        files = "; ".join(f"{Path(f).name} {x:.2f}/{y:.2f}" for f, (x, y) in p.files.items())
        w.writerow([i, text_cell(p.a), text_cell(p.b), f"{p.score:.3f}", f"{p.a_in_b:.3f}",
                    f"{p.b_in_a:.3f}", text_cell(files)])
    _atomic_write(out / "similarity.csv", buf.getvalue())
    rows = "".join(f"<tr><td>{i}</td><td class=l><a href='#p{i}'>{html.escape(p.a)} ~ "
                   f"{html.escape(p.b)}</a></td><td>{p.score:.2f}</td><td>{p.a_in_b:.2f}</td>"
                   f"<td>{p.b_in_a:.2f}</td></tr>" for i, p in enumerate(rep.pairs, 1))
    detail = []
    for i, p in enumerate(rep.pairs[:top], 1):
        detail.append(f"<h2 id='p{i}'>{i}. {html.escape(p.a)} ~ {html.escape(p.b)}: "
                      f"{p.score:.2f}</h2>")
        for f, (x, y) in p.files.items():
            detail.append(f"<h3>{html.escape(f)}: {x:.2f} of {html.escape(p.a)}'s, {y:.2f} of "
                          f"{html.escape(p.b)}'s</h3>" +
                          _side_by_side(texts[p.a][f], texts[p.b][f], f, stubs))
    page = (f"<!doctype html><html><head><meta charset='utf-8'><title>similarity</title>"
            f"<style>{CSS}</style></head><body><h1>Similarity of {len(rep.students)} "
            f"submissions</h1><p class='warn'>{ADVISORY}</p><p>score = the larger share of one "
            f"student's own code (stub removed) also found in the other's; copydetect "
            f"fingerprints, k = {NOISE}, guaranteed match length {GUARANTEE}.</p>"
            f"<table><tr><th>#</th><th class=l>pair</th><th>score</th><th>a in b</th>"
            f"<th>b in a</th></tr>{rows}</table>{''.join(detail)}</body></html>\n")
    _atomic_write(out / "similarity.html", page)


def run(subs: list[Path], out: Path, export: Path | None = None, with_reference: bool = False,
        top: int = 20, root: Path | None = None) -> Report:
    from . import batch, lms
    from .submission import SubmissionError, collect, read_allowlist

    root = Path(root or workspace.repo_root()).resolve()
    allow = read_allowlist(root)
    names = None
    if export is not None:
        exported = lms.read_gradescope_export(export, Path(out) / "_export")
        subs = [e.folder for e in exported]
        names = batch.submission_names(subs, [e.key for e in exported])
    if len(subs) + with_reference < 2:
        raise SimilarityError("need at least two submissions to compare")
    names = names or batch.submission_names(subs)
    texts: dict[str, dict[str, str]] = {}
    with tempfile.TemporaryDirectory(prefix="similarity-") as scratch:
        for i, (name, sub) in enumerate(zip(names, subs)):
            try:
                got = collect(Path(sub), allow, Path(scratch) / str(i))
            except SubmissionError as e:
                raise SimilarityError(f"{sub}: {e}") from e
            texts[name] = {p: b.decode("utf-8", errors="replace") for p, b in got.files.items()}
    if with_reference:
        ref = _reference_files(root, allow)
        if not ref:
            raise SimilarityError(f"{root}/reference has no lesson files (a student release?)")
        texts["(reference solution)"] = ref
    stubs = {p: _stub_hashes(root, p) for p in allow}
    rep = Report(sorted(texts), compare(texts, stubs))
    write_report(rep, texts, stubs, Path(out), top)
    return rep
