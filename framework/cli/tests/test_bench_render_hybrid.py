"""`prtlab bench render --hybrid` (docs/cli.md, docs/hybrid.md): PRT alone vs the hybrid with
k = 0..K shadow-mapped lights, same mesh, same process. Checked: the JSON has the figures the
report and docs quote, every frame time is positive, the cost grows with k (each light adds
its taps on the triangles in or near its shadow and a term everywhere: on this scene measured
k = 0..4 at 28 / 33 / 36 / 38 / 43 ms, so k = 4 against k = 0, not neighbours, whose +3 ms is
within a loaded machine's noise), and drawing the triangles that need no taps without them is
faster than tapping every triangle (measured 1.14 vs 1.28-1.35× PRT; render/shadow_pass.h).
The default scene is used (procedural, no `make models` needed) so the test runs anywhere; its
lights come from its sky's 4° sun and synthetic 0.5° suns beyond it."""
import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
BUILD = Path(os.environ.get("PRTLAB_BUILD", REPO / "build"))
PRTLAB = Path(os.environ["PRTLAB_BIN"]) if os.environ.get("PRTLAB_BIN") else BUILD / "bin" / "prtlab"

pytestmark = pytest.mark.vulkan


def test_bench_render_hybrid_reports_frame_time_against_k():
    if not PRTLAB.exists():
        pytest.skip(f"{PRTLAB} not built")
    p = subprocess.run([str(PRTLAB), "bench", "render", "--hybrid", "--frames", "2", "--lights",
                        "4", "--scene", "assignments/scenes/default.json", "--json"],
                       capture_output=True, text=True, timeout=600, cwd=REPO)
    assert p.returncode == 0, p.stderr
    j = json.loads(p.stdout)
    assert j["bench"] == "render --hybrid" and j["width"] == 1280 and j["height"] == 720
    assert j["scene"].endswith("default.json")
    assert len(j["hybrid_ms"]) == 5 and all(t > 0 for t in j["hybrid_ms"]) and j["prt_ms"] > 0
    assert j["ratio_k1"] > 0 and j["target_ratio_k1"] == 1.5 and isinstance(j["met"], bool)
    assert j["hybrid_ms"][4] > j["hybrid_ms"][0], j
    assert j["k1_triangles_with_taps"] > 0 and j["k1_triangles_without_taps"] > 0, j
    assert j["ratio_k1"] < j["ratio_k1_all_taps"], j
    assert j["hybrid_k1_all_taps_ms"] > 0, j
    assert j["hybrid_k1_redrawn_ms"] > 0 and len(j["load_average_start"]) == 3
