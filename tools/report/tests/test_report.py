"""`prtlab report --quick`: the sweeps run, data.json has every section, and the figures they
measure follow the laws derived independently (docs/report.md): texel quadrature N^-2, plain
Monte Carlo N^-1/2, irradiance error falling with order, order-2 ringing past a sun/sky ratio of
480/19 = 25.3, deringing reaching min >= 0, double accumulation exact to ~1e-15.

The binary: the prtlab_exe fixture of conftest.py ($PRTLAB_BIN, else $PRTLAB_BUILD/bin/prtlab-ref
(or prtlab), else <repo>/build/bin/).
"""
import json
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


def test_report_runs_on_any_lesson(tmp_path, prtlab_exe):
    """Whatever the lesson computes (the stubs return zeros), the report finishes and writes
    its page; sections it cannot draw say so instead of failing."""
    p = subprocess.run([str(prtlab_exe), "report", "--out", str(tmp_path), "--quick"],
                       capture_output=True, text=True, timeout=120, cwd=REPO)
    assert p.returncode in (0, 1), p.stderr
    assert (tmp_path / "data.json").is_file() and (tmp_path / "report.html").is_file(), p.stderr


def section(d, name):
    """data.json's section `name`; a section that failed fails the test with its error (the
    reference lesson must run every section: a skip would hide the failure)."""
    if name not in d["sections"]:
        pytest.fail(f"report section {name!r} failed: {d['errors'].get(name, '(no error recorded)')}")
    return d["sections"][name]


@pytest.fixture(scope="module")
def report(tmp_path_factory, reference_exe):
    out = tmp_path_factory.mktemp("report")
    p = subprocess.run([str(reference_exe), "report", "--out", str(out), "--quick", "--error-budget", "0.5"],
                       capture_output=True, text=True, timeout=120, cwd=REPO)
    assert p.returncode in (0, 1), p.stderr
    return out, json.loads((out / "data.json").read_text()), p


def test_every_section_present(report):
    out, d, p = report
    if "student" in d["lesson"]:
        pytest.skip("student lesson: the precompute sections may hit TODOs")
    assert d["errors"] == {}, d["errors"]
    for key in ["quadrature", "monte_carlo", "irradiance", "ringing", "precision", "transfer", "image", "glossy", "scenes"]:
        assert key in d["sections"], key
    assert d["machine"]["cpu"] and d["machine"]["logical_cores"] >= 1


def test_html_and_plots(report):
    out, d, p = report
    if not (REPO / ".venv" / "bin" / "python").exists():
        pytest.skip("no .venv: report.html is not drawn")
    html = (out / "report.html").read_text()
    for png in ["quadrature.png", "monte_carlo.png", "irradiance.png", "ringing.png", "precision.png"]:
        assert (out / png).stat().st_size > 1000
        assert png in html
    assert "Machine:" in html


def test_quadrature_converges_as_n_minus_2(report):
    # Midpoint rule with exact cell weights on a smooth integrand: O(h^2), h ~ 1/N.
    for s in report[1]["sections"]["quadrature"]["series"]:
        assert -2.2 < s["fit_vs_res"]["slope"] < -1.8, s


def test_monte_carlo_slopes(report):
    series = {s["kind"]: s for s in report[1]["sections"]["monte_carlo"]["series"]}
    # Plain MC: N^-1/2; with 4 seeds per point the fitted slope scatters by ~0.1.
    assert -0.75 < series["plain"]["fit_vs_samples"]["slope"] < -0.3
    # Stratified converges faster (N^-3/4 or better for a smooth integrand).
    assert series["stratified"]["fit_vs_samples"]["slope"] < series["plain"]["fit_vs_samples"]["slope"] - 0.15


def test_irradiance_error_falls_with_order(report):
    maps = report[1]["sections"]["irradiance"]["maps"]
    assert len(maps) >= 3
    for m in maps:
        e = [o["rel_rms"] for o in m["orders"]]
        assert e[0] > e[1] > e[2], m["name"]
        # A_3 = 0 [RH01a]: order 3 adds nothing to order 2.
        assert abs(e[3] - e[2]) < 1e-9 * max(1.0, e[2]), m["name"]
        assert e[2] < 0.1, m["name"]


def test_ringing_threshold_and_deringing(report):
    pts = report[1]["sections"]["ringing"]["points"]
    for p in pts:
        w = {x["window"]: x for x in p["windows"]}
        if p["ratio"] <= 25:
            assert w["none"]["min_irradiance_rel"] >= 0, p["ratio"]
        if p["ratio"] >= 30:
            assert w["none"]["min_irradiance_rel"] < 0, p["ratio"]
        assert w["sloan-dering"]["min_irradiance_rel"] >= -1e-12
    # For a near-delta sun the minimum tends to -19/480 of the peak (E2(t) at t = -8/15).
    big = max(pts, key=lambda p: p["ratio"])
    none = next(x for x in big["windows"] if x["window"] == "none")
    assert abs(none["min_irradiance_rel"] - (-19 / 480)) < 1e-3


def test_float_drifts_double_does_not(report):
    for p in report[1]["sections"]["precision"]["points"]:
        assert p["double_error"] < 1e-12
        assert p["float_error"] > 100 * p["double_error"]


def test_scene_stages_leave_out_unneeded_work(report):
    by = {s["scene"]: s for s in section(report[1], "scenes")}
    st = {x["name"]: x["status"] for x in by["sphere.json"]["stages"]}
    assert st["visibility"] == "skipped"  # unshadowed only: no Embree scene


def test_brute_force_ratio_and_budget(report):
    im = section(report[1], "image")
    assert im["brute_vs_prt"]["ratio"] > 10
    errs = [o["error"] for o in im["orders"]]
    assert errs[-1] < errs[0]
    eb = im["error_budget"]
    assert eb["met"] and eb["error"] <= 0.5
    assert "--error-budget 0.5: order" in report[2].stdout


def test_vulkan_frame_time_or_reason(report):
    # Each order has a headless Vulkan frame time: a positive number of ms, or null with the
    # reason (no device, or a build without the renderer) in the section's "vulkan" entry.
    im = section(report[1], "image")
    vk = im["vulkan"]
    for o in im["orders"]:
        assert "frame_ms" in o, o
        if o["frame_ms"] is None:
            assert vk["frame_ms"] is None and vk["reason"], vk
        else:
            assert o["frame_ms"] > 0, o
    bv = im["brute_vs_prt"]
    assert (bv["ratio_vulkan"] is None and bv["vulkan_reason"]) or bv["ratio_vulkan"] > 0, bv


def test_glossy_section(report):
    g = report[1]["sections"]["glossy"]
    # Memory: K² float32 entries per vertex, K = (N+1)², and lavapipe's 128 MiB buffer range.
    for r in g["memory"]["rows"]:
        k2 = (r["order"] + 1) ** 4
        assert r["bytes_per_vertex_f32"] == 4 * k2 and r["bytes_per_vertex_f16"] == 2 * k2
        assert r["max_vertices_f32"] == (128 << 20) // (4 * k2)
    pts = {p["order"]: p for p in g["points"] if p["exponent"] == g["points"][0]["exponent"]}
    assert sorted(pts) == list(range(2, 9))
    # A Phong lobe with s = 12 needs order ≈ 2√s ≈ 7 (docs/glossy.md): at order 2 the truncation
    # dominates the sampler's error by far, and the truncation error falls with the order.
    assert pts[2]["error_total_mean"] > 10 * pts[2]["error_mc_mean"]
    assert pts[8]["error_total_mean"] < 0.25 * pts[2]["error_total_mean"]
    # Monte Carlo only: 4096 stratified samples; measured ≤ 0.06 mean (it grows with K).
    assert all(p["error_mc_mean"] < 0.15 for p in pts.values())
    # Precompute ∝ K² per sample: order 8 has 81× the entries of order 2.
    assert pts[8]["precompute_seconds_per_vertex"] > 10 * pts[2]["precompute_seconds_per_vertex"]



def test_hybrid_section(report):
    """docs/hybrid.md: on the real scene (when `make models envmaps` has run) the hybrid with the
    sun beats PRT alone at order 2 by the issue's 2.5x and PRT at order 8; without the assets the
    section says why it skipped."""
    d = report[1]["sections"].get("hybrid")
    if d is None:
        pytest.skip("hybrid section not run")
    if "skipped" in d:
        assert "make models" in d["skipped"] or "make envmaps" in d["skipped"], d["skipped"]
        return
    err = {(p["mode"], p["k"], p["order"]): p["error"] for p in d["points"]}
    assert err[("hybrid", 0, 2)] == pytest.approx(err[("prt", 0, 2)], rel=1e-6)  # k = 0 is PRT
    assert err[("prt", 0, 2)] >= 2.5 * err[("hybrid", 1, 2)]
    assert err[("hybrid", 1, 2)] < err[("prt", 0, 8)]
    assert d["targets"]["hybrid_k1_order2_vs_prt_order2"]["met"] is True
    ft = d["frame_time"]  # the renderer's shadow maps (docs/hybrid.md): measured, or why not
    if ft["available"]:
        assert ft["width"] == 1280 and ft["height"] == 720 and ft["prt_ms"] > 0
        assert ft["hybrid_ms"][-1] > ft["hybrid_ms"][0], ft  # k lights cost more than none
        assert d["targets"]["frame_time_k1_vs_prt_1280x720"]["met"] in (True, False)
    else:
        assert ft["reason"]


def test_a_failed_section_fails_its_checks_instead_of_skipping():
    """Regression (issue 15): the image and scenes checks skipped when their section had failed,
    so a reference report with a broken section passed. Seen: on the old file these three calls
    raised Skipped."""
    failed = ({}, {"sections": {}, "errors": {"image": "boom", "scenes": "bang"}}, None)
    for check, error in ((test_brute_force_ratio_and_budget, "boom"),
                         (test_vulkan_frame_time_or_reason, "boom"),
                         (test_scene_stages_leave_out_unneeded_work, "bang")):
        with pytest.raises(pytest.fail.Exception, match=error):
            check(failed)
