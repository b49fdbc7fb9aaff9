"""`prtlab bench scale` at toy sizes, and the "cost against size" plot drawn from its JSON.

The 10k/100k/1M run is a benchmark (`make bench-scale`: minutes on an idle machine, an hour on a
loaded one), not a test: here two small sizes, one with a budget so small that the hit records
are spilled, check the JSON's bookkeeping (the raw and the solver's rays are the same rays; the
spill happened and was timed) and that the plot and the report section are drawn from it. No
timing is asserted."""
import json
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(REPO / "tools" / "report"))

import cost_vs_size  # noqa: E402


def bench(exe, *args):
    p = subprocess.run([str(exe), "bench", "scale", "--json", "--sizes", "2k,5k", "--orders", "1",
                        "--samples", "64", "--rounds", "1", "--bounces", "1", *args],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def test_bench_scale_json_and_plot(tmp_path, reference_exe):
    d = bench(reference_exe)
    assert [r["target_vertices"] for r in d["runs"]] == [2000, 5000]
    for r in d["runs"]:
        assert abs(r["vertices"] - r["target_vertices"]) < 0.05 * r["target_vertices"]
        assert r["rays_equal"], "raw Embree must trace the solver's rays"
        assert r["hit_chunks"] == 1 and r["spill_write_seconds"] == 0
        assert 0 < r["occluded"] <= r["rays"] and r["hit_records"] == r["occluded"]
        assert r["peak_rss_bytes"] > 0 and len(r["bounces"]) == 1
    html = cost_vs_size.draw(d, tmp_path)
    assert (tmp_path / "cost_vs_size.png").stat().st_size > 1000
    assert "raw/shadowed" in html


def test_a_small_budget_spills_the_records(reference_exe):
    # 4.8k vertices: fixed arrays ≈ 2.4 MiB, records bounded by 64 × 14 B = 900 B a vertex
    # (4.1 MiB in all): a 4 MiB budget holds ~1,800 vertices' records, so three chunks.
    d = bench(reference_exe, "--memory-budget", "4M")
    big = d["runs"][1]
    assert big["hit_chunks"] > 1, big["memory_plan"]
    assert "spilled" in big["memory_plan"]
    assert big["hit_records"] == big["occluded"]
