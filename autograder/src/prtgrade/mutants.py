"""Mutants: the reference solution with one known mistake, as a student submission.

autograder/mutants/mutants.toml lists them as (file, old, new[, nth]) replacements on
reference/ files. as_submission() writes a student-repository-shaped directory holding,
for every ALLOWLIST entry assignments/X, the (mutated) reference/X.
"""
from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .submission import read_allowlist


@dataclass
class Mutant:
    name: str
    file: str
    old: str
    new: str
    fails: list[str]
    nth: int = 0  # 0: old must occur exactly once
    hint: str = ""
    extra: dict = field(default_factory=dict)


def load_mutants(root: Path) -> list[Mutant]:
    doc = tomllib.loads((root / "autograder" / "mutants" / "mutants.toml").read_text("utf-8"))
    out = []
    for m in doc.get("mutant", []):
        out.append(Mutant(m["name"], m["file"], m["old"], m["new"], list(m["fails"]),
                          int(m.get("nth", 0)), m.get("hint", "")))
    return out


def apply(text: str, m: Mutant) -> str:
    count = text.count(m.old)
    if m.nth == 0:
        if count != 1:
            raise ValueError(f"mutant {m.name}: {m.old!r} occurs {count} times in {m.file}")
        return text.replace(m.old, m.new)
    if count < m.nth:
        raise ValueError(f"mutant {m.name}: occurrence {m.nth} of {m.old!r} not in {m.file}")
    start = -1
    for _ in range(m.nth):
        start = text.index(m.old, start + 1)
    return text[:start] + m.new + text[start + len(m.old):]


def as_submission(root: Path, dest: Path, mutant: Mutant | None = None) -> Path:
    """dest/assignments/... = the reference files (one of them mutated)."""
    for entry in read_allowlist(root):
        ref = root / ("reference/" + entry.split("/", 1)[1])
        if not ref.is_file():
            continue
        text = ref.read_text(encoding="utf-8")
        if mutant is not None and str(Path(mutant.file)) == str(ref.relative_to(root)):
            text = apply(text, mutant)
        out = dest / entry
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8")
    return dest
