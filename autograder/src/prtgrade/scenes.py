"""Small test scenes the grader writes next to its envmaps (docs/scenes schema, scene.h).

Kept small so a precompute takes well under a second: ~10² – 10³ vertices, ≤ 256 samples.
"""
from __future__ import annotations

import json
from pathlib import Path

# name → objects (primitives of framework/mesh/procedural_mesh.h with coarse tessellation)
SCENES: dict[str, list[dict]] = {
    "sphere": [{"primitive": "sphere", "params": {"radius": 1, "segments": 16, "rings": 8},
                "material": "white"}],
    "torus": [{"primitive": "torus", "params": {"major_radius": 1, "minor_radius": 0.4,
                                                "segments": 16, "sides": 8},
               "material": "white",
               "transform": {"rotate_deg": [30, 0, 0]}}],
    "sphere-on-plane": [{"primitive": "sphere-on-plane",
                         "params": {"radius": 1, "plane_size": 6, "plane_divisions": 8,
                                    "segments": 16, "rings": 8},
                         "material": "white"}],
    "open-box": [{"primitive": "open-box",
                  "params": {"size": 2, "divisions": 4, "object_radius": 0.5,
                             "segments": 12, "rings": 6},
                  "material": "white"}],
}
ALBEDO = 0.8


def write_scene(name: str, envmap_file: Path, path: Path, *, order: int, samples: int,
                modes: list[str], bounces: int = 1, seed: int = 1) -> Path:
    doc = {
        "name": f"grader-{name}",
        "envmap": {"file": envmap_file.name, "layout": "latlong"},
        "materials": {"white": {"type": "diffuse", "albedo": ALBEDO}},
        "objects": SCENES[name],
        "prt": {"order": order, "modes": modes, "samples": samples, "bounces": bounces,
                "seed": seed},
        "camera": {"eye": [0, 2.5, 5], "target": [0, 0.3, 0], "up": [0, 1, 0], "fov_deg": 40,
                   "width": 128, "height": 128},
    }
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=2) + "\n")
    return path
