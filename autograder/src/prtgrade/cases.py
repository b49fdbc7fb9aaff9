"""The rubric file loaded into cases: public ones from rubric.toml, hidden ones from a seed.

Cases of a run: the public [[cases.X]] tables; with hidden=True (grade --hidden) also the
instructor's fixed hidden tables (`hidden = true`) and hidden_cases random ones per part.
A part with `enabled = false` has no cases at all. A part's points are split over the cases
of the run in whole hundredths that add up exactly (split_points).
The release ships public_rubric_text(): the fixed hidden tables removed, hidden_cases = 0.
"""
from __future__ import annotations

import copy
import hashlib
import json
import re
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from . import envmaps, rubric_check
from .rubric_check import PART_ORDER, RubricError

__all__ = ["Case", "Part", "Rubric", "RubricError", "build_rubric", "public_rubric_text"]


@dataclass
class Part:
    id: str
    title: str
    points: float
    bonus: bool
    settings: dict[str, Any]
    enabled: bool = True


@dataclass
class Case:
    part: str
    name: str
    params: dict[str, Any]
    hidden: bool = False
    points: float = 0.0
    number: str = ""

    @property
    def slug(self) -> str:
        s = re.sub(r"[^a-z0-9]+", "-", self.name.lower()).strip("-")
        return f"{self.part}-{s[:48]}"

    def key(self) -> str:
        """Stable hash of what the case computes (for the expected-data cache)."""
        blob = json.dumps({"part": self.part, "params": self.params}, sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]


@dataclass
class Rubric:
    title: str
    default_seed: int
    parts: dict[str, Part]
    cases: list[Case] = field(default_factory=list)
    total: float = rubric_check.DEFAULT_TOTAL  # meta.total: what the core parts add up to
    late: dict[str, Any] | None = None         # the [late] table (late.py), None: no penalty
    source: str = "rubric.toml"                # the file it was read from (for messages)

    @property
    def bonus_total(self) -> float:
        return sum(p.points for p in self.parts.values() if p.bonus)


def rubric_source(path: Path | None = None) -> tuple[str, str]:
    """(text, name) of the rubric: path, or the packaged rubric.toml."""
    if path is None:
        res = resources.files("prtgrade").joinpath("rubric.toml")
        return res.read_text(encoding="utf-8"), str(res)
    try:
        return Path(path).read_text(encoding="utf-8"), str(path)
    except OSError as e:
        raise RubricError(str(path), [("", f"cannot read the rubric: {e.strerror or e}")]) from e


def parse_rubric(text: str, name: str = "rubric.toml") -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise RubricError(name, [("", f"not valid TOML: {e}")]) from e


def load_rubric(path: Path | None = None) -> dict[str, Any]:
    """The parsed, validated rubric document (RubricError names the file and key)."""
    text, name = rubric_source(path)
    doc = parse_rubric(text, name)
    rubric_check.check(doc, name)
    return doc


def split_points(points: float, n: int) -> list[float]:
    """points over n cases in whole hundredths that add up exactly (largest remainder: the
    first cases get the extra hundredth): 10 over 3 → 3.34, 3.33, 3.33."""
    cents = round(points * 100)
    base, extra = divmod(cents, n)
    return [(base + (i < extra)) / 100 for i in range(n)]
# The scenes a hidden transfer case draws from. A lone sphere is convex: no ray from its surface
# above the horizon hits it again, so its shadowed transfer is the unshadowed one and it has no
# interreflection. Drawn for shadowed or interreflected, it gave free points: the stub's bounce
# (bounce-0 input passed through) and an unshadowed loop submitted as Part 3 are exact there.
# Unshadowed gets the scenes whose unshadowed transfer needs no occluder (one object each).
HIDDEN_SCENES = {"unshadowed": ("sphere", "torus"),
                 "shadowed": ("torus", "sphere-on-plane", "open-box"),
                 "interreflected": ("torus", "sphere-on-plane", "open-box")}


def hidden_cases(part: str, count: int, seed: int) -> list[Case]:
    """Random lights and rotations drawn from (seed, part): reproducible, unseen by students."""
    rng = np.random.default_rng([seed, PART_ORDER.index(part)])
    out = []
    for i in range(count):
        light_seed = int(rng.integers(1, 2**31))
        rot = envmaps.random_rotation_deg(rng)
        env = {"kind": "lobes", "seed": light_seed, "count": int(rng.integers(2, 6)),
               "rotate_deg": rot}
        if part == "light":
            order = int(rng.choice([2, 3, 5, 8]))
            p = {"envmap": env, "order": order}
            name = f"hidden: random light #{i + 1}, order {order}"
        elif part == "rotation":
            order = int(rng.choice([2, 3]))
            p = {"envmap": env, "order": order, "rotate_deg": envmaps.random_rotation_deg(rng)}
            name = f"hidden: random rotation #{i + 1}, order {order}"
        elif part == "glossy":  # the C++ product on random matrices (parts/glossy.py)
            order = int(rng.choice([2, 3, 4]))
            p = {"kind": "product", "seed": light_seed, "order": order,
                 "count": int(rng.integers(3, 9))}
            name = f"hidden: random matrices #{i + 1}, order {order}"
        elif part == "lights":  # sun discs on a constant sky (parts/lights.py)
            suns: dict = envmaps.random_suns(rng)
            p = {"envmap": suns, "lights": "auto"}
            n = len(suns["suns"])
            name = f"hidden: {n} random sun{'s' if n > 1 else ''} #{i + 1}"
        elif part in ("unshadowed", "shadowed", "interreflected"):
            scenes = HIDDEN_SCENES[part]
            scene = scenes[int(rng.integers(0, len(scenes)))]
            p = {"scene": scene, "order": int(rng.choice([2, 3])), "samples": 196,
                 "seed": int(rng.integers(1, 1000))}
            if part == "interreflected":
                p["bounces"] = int(rng.integers(1, 3))
            name = f"hidden: {scene}, order {p['order']}, seed {p['seed']}"
        else:
            continue
        out.append(Case(part, name, p, hidden=True))
    return out


def build_rubric(hidden: bool = False, seed: int | None = None, path: Path | None = None,
                 parts: list[str] | None = None) -> Rubric:
    """The cases of one run. parts: only these part ids (an unknown or disabled one is a
    RubricError: a typo in --parts must not grade nothing)."""
    text, name = rubric_source(path)
    doc = parse_rubric(text, name)
    rubric_check.check(doc, name)
    meta = doc.get("meta", {})
    rubric = Rubric(meta.get("title", "prtlab"), int(meta.get("default_seed", 1)), {},
                    total=float(meta.get("total", rubric_check.DEFAULT_TOTAL)),
                    late=doc.get("late"), source=name)
    seed = rubric.default_seed if seed is None else seed
    enabled = [pid for pid in PART_ORDER if pid in doc.get("parts", {})
               and doc["parts"][pid].get("enabled", True)]
    for want in parts or []:
        if want not in enabled:
            why = "disabled (enabled = false)" if want in doc.get("parts", {}) else "unknown"
            raise RubricError(name, [("--parts", f'part "{want}" is {why} (enabled parts: '
                                                 f'{", ".join(enabled)})')])
    for pid in enabled:
        if parts and pid not in parts:
            continue
        ps = dict(doc["parts"][pid])
        part = Part(pid, ps.pop("title", pid), float(ps.pop("points", 0)),
                    bool(ps.pop("bonus", False)), ps, bool(ps.pop("enabled", True)))
        rubric.parts[pid] = part
        cases = []
        for c in doc.get("cases", {}).get(pid, []):
            is_hidden = bool(c.get("hidden", False))
            if is_hidden and not hidden:
                continue
            cases.append(Case(pid, c["name"], {k: copy.deepcopy(v) for k, v in c.items()
                                               if k not in ("name", "hidden")}, hidden=is_hidden))
        if hidden:
            cases += hidden_cases(pid, int(ps.get("hidden_cases", 0)), seed)
        for c, pts in zip(cases, split_points(part.points, len(cases)) if cases else []):
            c.points = pts
        rubric.cases += cases
    for i, c in enumerate(rubric.cases, 1):
        c.number = str(i)
    return rubric


_HEADER = re.compile(r"^\s*\[\[?\s*([A-Za-z0-9_.\"' -]+?)\s*\]\]?\s*(#.*)?$")


def public_rubric_text(text: str, name: str = "rubric.toml") -> str:
    """The rubric as a student release may ship it: every [[cases.X]] table with
    hidden = true removed (with the comment lines right above it, which may describe it),
    and every hidden_cases = 0. Comments and layout elsewhere are kept. Checked by parsing
    the result: the public cases must be exactly the original's, in order; a rubric written
    so that the tables cannot be cut by lines (e.g. inline arrays of cases) is a RubricError."""
    doc = parse_rubric(text, name)
    lines = text.splitlines(keepends=True)
    heads = [(i, m.group(1)) for i, ln in enumerate(lines) if (m := _HEADER.match(ln))]
    ends = [i for i, _ in heads[1:]] + [len(lines)]
    keep = [True] * len(lines)
    for (a, raw), b in zip(heads, ends):
        header = raw.replace(" ", "")
        if not (lines[a].lstrip().startswith("[[") and header.startswith("cases.")):
            continue
        block = parse_rubric("".join(lines[a:b]), name)
        part = header.split(".", 1)[1]
        table = (block.get("cases", {}).get(part) or [{}])[0]
        if table.get("hidden", False) is True:
            j = a
            while j > 0 and lines[j - 1].lstrip().startswith("#"):
                j -= 1
            for k in range(j, b):
                keep[k] = False
    out = "".join(ln for ln, k in zip(lines, keep) if k)
    out = re.sub(r"(?m)^(\s*hidden_cases\s*=\s*)\d+", r"\g<1>0", out)
    pub = parse_rubric(out, name)

    def public(d):
        kept = {pid: [c for c in cs if not c.get("hidden", False)]
                for pid, cs in d.get("cases", {}).items()}
        return {pid: cs for pid, cs in kept.items() if cs}
    if public(pub) != public(doc) or any(c.get("hidden") for cs in pub.get("cases", {}).values()
                                         for c in cs) or \
            any(p.get("hidden_cases", 0) for p in pub.get("parts", {}).values()):
        raise RubricError(name, [("cases", "cannot remove the hidden cases line by line: write "
                                           "each case as its own [[cases.<part>]] table")])
    try:
        rubric_check.check(pub, name)
    except RubricError as e:  # e.g. a part whose cases are all hidden: nothing left to ship
        raise RubricError(name, [(k, f"{w} (in the student release, once the hidden cases "
                                     "are removed: give the part a public case)")
                                 for k, w in e.errors]) from e
    return out
