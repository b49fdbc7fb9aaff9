"""The rubric file loaded into cases: public ones from rubric.toml, hidden ones from a seed."""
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

from . import envmaps

PART_ORDER = ("light", "unshadowed", "shadowed", "interreflected", "shader", "rotation", "glossy")


@dataclass
class Part:
    id: str
    title: str
    points: float
    bonus: bool
    settings: dict[str, Any]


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


def load_rubric(path: Path | None = None) -> dict[str, Any]:
    if path is None:
        text = resources.files("prtgrade").joinpath("rubric.toml").read_text(encoding="utf-8")
    else:
        text = Path(path).read_text(encoding="utf-8")
    return tomllib.loads(text)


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
        elif part in ("unshadowed", "shadowed", "interreflected"):
            scene = ["sphere", "torus", "sphere-on-plane", "open-box"][int(rng.integers(0, 4))]
            if part == "unshadowed":
                scene = "torus" if scene in ("sphere-on-plane", "open-box") else scene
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
    doc = load_rubric(path)
    meta = doc.get("meta", {})
    rubric = Rubric(meta.get("title", "prtlab"), int(meta.get("default_seed", 1)), {})
    seed = rubric.default_seed if seed is None else seed
    for pid in PART_ORDER:
        if pid not in doc.get("parts", {}) or (parts and pid not in parts):
            continue
        ps = dict(doc["parts"][pid])
        part = Part(pid, ps.pop("title", pid), float(ps.pop("points", 0)),
                    bool(ps.pop("bonus", False)), ps)
        rubric.parts[pid] = part
        cases = [Case(pid, c["name"], {k: copy.deepcopy(v) for k, v in c.items() if k != "name"})
                 for c in doc.get("cases", {}).get(pid, [])]
        if hidden:
            cases += hidden_cases(pid, int(ps.get("hidden_cases", 0)), seed)
        for c in cases:
            c.points = part.points / len(cases)
        rubric.cases += cases
    for i, c in enumerate(rubric.cases, 1):
        c.number = str(i)
    return rubric
