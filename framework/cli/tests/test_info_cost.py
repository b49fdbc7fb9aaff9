"""What `prtlab info SCENE` costs for a large procedural envmap (docs/cli.md, info).

info prints the envmap's facts (min, max, mean, power: those of the texels) and the plan of
`precompute` (whose cache keys hash the texels), so a procedural map is baked in full — once.
Before, info baked it twice (its own facts, then the plan's inputs): two maps in memory, twice
the time; at "resolution": 4096 that was 2.7 GB and several minutes.

The bound is derived, not measured from prtlab: one cubemap of float RGB is 6 * res^2 * 12
bytes; the peak memory of info may exceed that of the same scene at resolution 64 by 1.5 maps
(one map and slack for the stats), not by two. Resolution 1024 (72 MiB a map) keeps the test
to a few seconds while the difference (one map) stays far above the noise of the baseline.
"""
import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
BUILD = Path(os.environ.get("PRTLAB_BUILD", REPO / "build"))
PRTLAB = Path(os.environ["PRTLAB_BIN"]) if os.environ.get("PRTLAB_BIN") else BUILD / "bin" / "prtlab"
SPHERE = REPO / "assignments" / "scenes" / "sphere.json"


def info_peak_bytes(scene):
    """Peak resident memory of `prtlab info SCENE` (os.wait4's ru_maxrss, in KiB on Linux)."""
    if not PRTLAB.exists():
        pytest.skip(f"{PRTLAB} not built")
    p = subprocess.Popen([str(PRTLAB), "info", str(scene)], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, cwd=REPO)
    _, status, usage = os.wait4(p.pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0, p.stderr.read()
    return usage.ru_maxrss * 1024


def scene_at(tmp_path, res):
    doc = json.loads(SPHERE.read_text())
    doc["envmap"]["resolution"] = res
    path = tmp_path / f"sphere_{res}.json"
    path.write_text(json.dumps(doc))
    return path


def test_info_bakes_a_procedural_envmap_once(tmp_path):
    res = 1024
    one_map = 6 * res * res * 3 * 4
    base = info_peak_bytes(scene_at(tmp_path, 64))
    peak = info_peak_bytes(scene_at(tmp_path, res))
    assert peak - base < 1.5 * one_map, (
        f"info at resolution {res} peaked {(peak - base) / 2**20:.0f} MiB above resolution 64; "
        f"one map is {one_map / 2**20:.0f} MiB")
