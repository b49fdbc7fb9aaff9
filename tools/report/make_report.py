#!/usr/bin/env python3
"""Draw the plots and DIR/report.html from DIR/data.json (written by `prtlab report`).

Usage: make_report.py DIR

Each section of data.json becomes one or two PNG plots (matplotlib, Agg backend) and a table;
sections that are missing or failed are listed with their error. Only the standard library,
numpy-free matplotlib calls and html.escape are used, so the page builds from data.json alone.
"""
from __future__ import annotations

import html
import json
import sys
from pathlib import Path

import matplotlib

sys.path.insert(0, str(Path(__file__).resolve().parent))
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def fmt(x, digits=3):
    if isinstance(x, (int,)) and not isinstance(x, bool):
        return str(x)
    if isinstance(x, float):
        if x == 0:
            return "0"
        if abs(x) >= 1e4 or abs(x) < 1e-3:
            return f"{x:.{digits}e}"
        return f"{x:.{digits}g}"
    return html.escape(str(x))


def table(headers, rows):
    h = "".join(f"<th>{html.escape(str(c))}</th>" for c in headers)
    body = "".join("<tr>" + "".join(f"<td>{fmt(c)}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{h}</tr>{body}</table>"


def save(fig, out: Path, name: str) -> str:
    fig.tight_layout()
    fig.savefig(out / name, dpi=110)
    plt.close(fig)
    return f'<img src="{name}" alt="{name}">'


def guide(ax, xs, y0, slope, label):
    """A dashed power-law guide through (xs[0], y0)."""
    ax.plot([xs[0], xs[-1]], [y0, y0 * (xs[-1] / xs[0]) ** slope], "k--", lw=0.8, label=label)


def sec_quadrature(d, out):
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    rows = []
    for s in d["series"]:
        xs = [p["res"] for p in s["points"]]
        ys = [p["error"] for p in s["points"]]
        ts = [p["seconds"] for p in s["points"]]
        lab = f'{s["light"]}, {s["layout"]} (slope {s["fit_vs_res"]["slope"]:.2f})'
        a.loglog(xs, ys, "o-", label=lab)
        b.loglog(ts, ys, "o-", label=lab)
        rows.append([s["light"], s["layout"], s["fit_vs_res"]["slope"], ys[-1], ts[-1]])
    xs = [p["res"] for p in d["series"][0]["points"]]
    guide(a, xs, d["series"][0]["points"][0]["error"], -2, "N^-2")
    a.set(xlabel="face resolution N (lat-long: H = 2N, W = 4N)", ylabel="relative RMS coefficient error",
          title=f"texel quadrature, order {d['order']}")
    b.set(xlabel="wall time (s)", ylabel="relative RMS coefficient error", title="error vs run time")
    a.legend(fontsize=7), b.legend(fontsize=7)
    img = save(fig, out, "quadrature.png")
    return img + table(["light", "layout", "fitted slope", "error at finest", "seconds at finest"], rows)


def sec_mc(d, out):
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    rows = []
    for s in d["series"]:
        xs = [p["samples"] for p in s["points"]]
        ys = [p["error"] for p in s["points"]]
        ts = [p["seconds"] for p in s["points"]]
        lab = f'{s["kind"]} (slope {s["fit_vs_samples"]["slope"]:.2f})'
        a.loglog(xs, ys, "o-", label=lab)
        b.loglog(ts, ys, "o-", label=lab)
        rows.append([s["kind"], s["fit_vs_samples"]["slope"], ys[-1], xs[-1], ts[-1]])
    xs = [p["samples"] for p in d["series"][0]["points"]]
    guide(a, xs, d["series"][0]["points"][0]["error"], -0.5, "N^-1/2")
    a.set(xlabel="samples N", ylabel="relative RMS coefficient error",
          title=f"Monte Carlo projection (vMF light, order {d['order']}, {d['seeds']} seeds)")
    b.set(xlabel="wall time per projection (s)", ylabel="relative RMS coefficient error", title="error vs run time")
    a.legend(fontsize=8), b.legend(fontsize=8)
    img = save(fig, out, "monte_carlo.png")
    return img + table(["kind", "fitted slope", "error at largest N", "largest N", "seconds"], rows)


def sec_irradiance(d, out):
    maps = d["maps"]
    fig, ax = plt.subplots(figsize=(max(6, 1.1 * len(maps)), 4))
    width = 0.25
    for i, order in enumerate([0, 1, 2]):
        ys = [100 * m["orders"][order]["rel_rms"] for m in maps]
        ax.bar([j + (i - 1) * width for j in range(len(maps))], ys, width, label=f"order {order}")
    ax.set_xticks(range(len(maps)))
    ax.set_xticklabels([m["name"] for m in maps], rotation=30, ha="right", fontsize=8)
    ax.set_yscale("log")
    ax.set(ylabel="relative RMS irradiance error (%)", title=f"irradiance maps vs exact ({d['normals']} normals)")
    ax.legend()
    img = save(fig, out, "irradiance.png")
    rows = [[m["name"], m["texels"]] + [100 * m["orders"][o]["rel_rms"] for o in range(len(m["orders"]))]
            + [m["order2_min_irradiance"] / m["order2_mean_irradiance"], m["seconds_exact"]] for m in maps]
    norders = len(maps[0]["orders"]) if maps else 0
    return (f"<p>{html.escape(d.get('note', ''))}</p>" + img +
            table(["envmap", "texels"] + [f"order {o} (%)" for o in range(norders)]
                  + ["order-2 min E / mean E", "brute force (s)"], rows))


def sec_ringing(d, out):
    pts = d["points"]
    names = [w["window"] for w in pts[0]["windows"]]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    ratios = [p["ratio"] for p in pts]
    for i, n in enumerate(names):
        a.semilogx(ratios, [p["windows"][i]["min_irradiance_rel"] for p in pts], "o-", label=n)
        b.semilogx(ratios, [p["windows"][i]["irradiance_error"] for p in pts], "o-", label=n)
    a.axhline(0, color="k", lw=0.6)
    a.set(xlabel="sun/sky irradiance ratio", ylabel="min irradiance / exact peak",
          title=f"order-{d['order']} irradiance minimum")
    b.set(xlabel="sun/sky irradiance ratio", ylabel="relative RMS irradiance error", title="error cost of each window")
    a.legend(fontsize=8), b.legend(fontsize=8)
    img = save(fig, out, "ringing.png")
    rows = []
    for p in pts:
        for w in p["windows"]:
            rows.append([p["ratio"], w["window"], w["param_irradiance"], w["min_radiance_rel"],
                         w["min_irradiance_rel"], w["irradiance_error"]])
    return img + table(["ratio", "window", "width/param (irradiance)", "min radiance / peak",
                        "min irradiance / peak", "irradiance error"], rows)


def sec_precision(d, out):
    pts = d["points"]
    fig, ax = plt.subplots(figsize=(6, 4))
    xs = [p["dynamic_range"] for p in pts]
    ax.loglog(xs, [p["float_error"] for p in pts], "o-", label="float accumulator")
    ax.loglog(xs, [max(p["double_error"], 1e-17) for p in pts], "o-", label="double accumulator")
    ax.set(xlabel="sun / sky radiance", ylabel="relative RMS coefficient error vs Kahan long double",
           title=f"accumulation precision ({pts[0]['texels']} texels, order {d['order']})")
    ax.legend()
    img = save(fig, out, "precision.png")
    return img + table(["dynamic range", "texels", "float error", "float max err / |L00|", "double error"],
                       [[p["dynamic_range"], p["texels"], p["float_error"], p["float_max_rel_L00"],
                         p["double_error"]] for p in pts])


def sec_transfer(d, out):
    s, b = d["samples"], d["bounces"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    xs = [p["samples"] for p in s["points"]]
    a1.loglog(xs, [p["error"] for p in s["points"]], "o-",
              label=f'shadowed (slope {s["fit_vs_samples"]["slope"]:.2f})')
    guide(a1, xs, s["points"][0]["error"], -0.5, "N^-1/2")
    a1.set(xlabel="samples per vertex", ylabel="relative RMS transfer error",
           title=f'vs {s["reference_samples"]}-sample reference ({s["vertices"]} vertices)')
    a1.legend(fontsize=8)
    bs = [p["bounces"] for p in b["points"]][:-1]
    a2.semilogy(bs, [p["error"] for p in b["points"]][:-1], "o-", label="error vs max bounces")
    a2.semilogy(bs[1:], [p["increment"] for p in b["points"]][1:-1], "s-", label="increment |T^b|/|sum|")
    a2.set(xlabel="bounces", ylabel="relative", title=f'interreflection, albedo {b["albedo"]}')
    a2.legend(fontsize=8)
    img = save(fig, out, "transfer.png")
    return (img + table(["samples", "error", "seconds", "rays"],
                        [[p["samples"], p["error"], p["seconds"], p["rays"]] for p in s["points"]]) +
            f"<p>Convergence: increment below {b['convergence']['tolerance']} after "
            f"{b['convergence']['bounces']} bounces.</p>" +
            table(["bounces", "error", "increment", "cumulative seconds"],
                  [[p["bounces"], p["error"], p["increment"], p["seconds"]] for p in b["points"]]))


def sec_image(d, out):
    o = d["orders"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    xs = [p["order"] for p in o]
    a.semilogy(xs, [p["error"] for p in o], "o-")
    a.set(xlabel="SH order N", ylabel="relative RMS image error",
          title=f"PRT image vs per-pixel brute force ({d['width']}x{d['height']})")
    b.semilogy(xs, [p["precompute_seconds"] for p in o], "o-", label="precompute (s)")
    b.semilogy(xs, [p["frame_seconds_cpu"] for p in o], "s-", label="frame, CPU (s)")
    vk_ms = [p.get("frame_ms") for p in o]  # headless Vulkan frame (ms); None: no device
    if any(isinstance(m, (int, float)) for m in vk_ms):
        b.semilogy([x for x, m in zip(xs, vk_ms) if m is not None],
                   [m / 1e3 for m in vk_ms if m is not None], "D-", label="frame, Vulkan (s)")
    b.semilogy(xs, [p["transfer_bytes"] / 1e6 for p in o], "^-", label="transfer (MB)")
    b.set(xlabel="SH order N", title="cost per order")
    b.legend(fontsize=8)
    img = save(fig, out, "image_orders.png")
    bv = d["brute_vs_prt"]
    vk = d.get("vulkan", {})
    s = img + table(["order", "coeffs", "error", "precompute s", "transfer MB", "frame s (CPU)",
                     "frame ms (Vulkan)"],
                    [[p["order"], p["coeffs"], p["error"], p["precompute_seconds"], p["transfer_bytes"] / 1e6,
                      p["frame_seconds_cpu"], "n/a" if p.get("frame_ms") is None else p["frame_ms"]] for p in o])
    if vk.get("available"):
        s += (f"<p>Vulkan frame: {html.escape(str(vk.get('device', '')))}, {vk['width']}x{vk['height']}, "
              f"{html.escape(vk.get('note', ''))} ({vk.get('reps')} frames per order).</p>")
    else:
        s += f"<p>Vulkan frame: n/a ({html.escape(vk.get('reason', 'not measured'))}).</p>"
    s += (f"<h3>(d) brute force per frame vs PRT per frame</h3><p>{bv['vertices']} vertices, "
          f"{bv['texels']} texels: brute force {fmt(bv['brute_force_frame_seconds'])} s/frame, PRT (order 2) "
          f"{fmt(bv['prt_frame_seconds_order2'])} s/frame: <b>ratio {bv['ratio']:.0f}x</b> "
          f"(per pixel: {bv['image_ratio']:.0f}x). {html.escape(bv['note'])}</p>")
    if bv.get("ratio_vulkan") is not None:
        s += (f"<p>Against the headless Vulkan PRT frame (order 2, {fmt(bv['vulkan_prt_frame_seconds_order2'])} "
              f"s/frame, sky pass and raster included): <b>ratio {bv['ratio_vulkan']:.0f}x</b>.</p>")
    elif "ratio_vulkan" in bv:
        s += f"<p>Vulkan PRT frame: n/a ({html.escape(bv.get('vulkan_reason', ''))}).</p>"
    if "error_budget" in d:
        eb = d["error_budget"]
        if eb.get("met"):
            s += (f"<p><b>--error-budget {eb['target']}</b>: chose order {eb['order']}, {eb['samples']} "
                  f"samples (error {fmt(eb['error'])}).</p>")
        else:
            s += f"<p><b>--error-budget {eb['target']}</b>: not met: {html.escape(eb.get('note', ''))}</p>"
    return s


def sec_glossy(d, out):
    pts, mem = d["points"], d["memory"]
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(14, 4))
    for s in sorted({p["exponent"] for p in pts}):
        ps = [p for p in pts if p["exponent"] == s]
        xs = [p["order"] for p in ps]
        line, = a.semilogy(xs, [p["error_total_mean"] for p in ps], "o-", label=f"s = {s:g}: total")
        a.semilogy(xs, [p["error_mc_mean"] for p in ps], "x:", color=line.get_color(),
                   label=f"s = {s:g}: Monte Carlo only")
    a.set(xlabel="SH order N", ylabel="relative radiance error (mean over vertices)",
          title=f"glossy matrix path vs brute force ({d['samples']} samples)")
    a.legend(fontsize=7)
    first = [p for p in pts if p["exponent"] == pts[0]["exponent"]]
    xs = [p["order"] for p in first]
    b.semilogy(xs, [p["precompute_seconds_per_vertex"] * 1e6 for p in first], "o-",
               label=f"precompute M ({d['samples']} samples)")
    b.semilogy(xs, [p["apply_seconds_per_vertex"] * 1e6 for p in first], "s-", label="M·l + lobe (run time)")
    b.set(xlabel="SH order N", ylabel="µs per vertex, one thread", title="time per vertex")
    b.legend(fontsize=8)
    rows = mem["rows"]
    mx = [r["order"] for r in rows]
    c.semilogy(mx, [r["bytes_per_vertex_f32"] for r in rows], "o-", label="bytes/vertex, float32")
    c.semilogy(mx, [r["max_vertices_f32"] for r in rows], "s-", label="max vertices in 128 MiB, float32")
    c.semilogy(mx, [r["max_vertices_f16"] for r in rows], "^--", label="max vertices, float16")
    c.set(xlabel="SH order N", title="matrix memory (K² entries per vertex)")
    c.legend(fontsize=8)
    img = save(fig, out, "glossy.png")
    return (f"<p>{html.escape(d['scene'])}; {d['vertices']} vertices, albedo {d['albedo']}, "
            f"{d['envmap']['resolution']}² cube map. Metric: {html.escape(d['metric'])}. "
            "Total = against the true Phong lobe and the full map; Monte Carlo only = against the "
            "order-N lobe and light (what the matrix path estimates).</p>" + img +
            table(["s", "order", "K", "total mean", "total max", "MC mean", "precompute µs/vertex",
                   "M·l+lobe µs/vertex"],
                  [[p["exponent"], p["order"], p["coeffs"], p["error_total_mean"], p["error_total_max"],
                    p["error_mc_mean"], p["precompute_seconds_per_vertex"] * 1e6,
                    p["apply_seconds_per_vertex"] * 1e6] for p in pts]) +
            table(["order", "K", "bytes/vertex f32", "f16", "max vertices in 128 MiB f32", "f16"],
                  [[r["order"], r["coeffs"], r["bytes_per_vertex_f32"], r["bytes_per_vertex_f16"],
                    r["max_vertices_f32"], r["max_vertices_f16"]] for r in rows]))


def sec_hybrid(d, out):
    if "skipped" in d:
        return f"<p>skipped: {html.escape(d['skipped'])} (`make models envmaps` brings the real scene)</p>"
    pts = d["points"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    orders = d["orders"]
    prt = {p["order"]: p["error"] for p in pts if p["mode"] == "prt"}
    a.semilogy(orders, [prt[n] for n in orders], "ko-", label="PRT only")
    for k in sorted({p["k"] for p in pts if p["mode"] == "hybrid" and p["k"] > 0}):
        e = {p["order"]: p["error"] for p in pts if p["mode"] == "hybrid" and p["k"] == k}
        a.semilogy(orders, [e[n] for n in orders], "o--", label=f"hybrid, k = {k}")
    a.set(xlabel="SH order N", ylabel="relative RMS vs brute force", title="error against the truth")
    a.legend(fontsize=8)
    lights = d["lights"]
    ks = [l["k"] for l in lights]
    b.plot(ks, [l["extract_seconds"] + l["residual_projection_seconds"] for l in lights], "s-",
           label="extraction + residual projection (order 8)")
    b.axhline(d["precompute_seconds"]["transfer_shadowed_order8"], color="k", ls=":",
              label="shadowed transfer, order 8 (any k)")
    b.set(xlabel="lights k", ylabel="seconds", title="precompute time")
    b.legend(fontsize=8)
    img = save(fig, out, "hybrid.png")
    t = d["targets"]
    r2, r8 = t["hybrid_k1_order2_vs_prt_order2"], t["hybrid_k1_order2_vs_prt_order8"]
    ft = t["frame_time_k1_vs_prt_1280x720"]
    targets = table(["target (issue 14)", "measured", "met"],
                    [["hybrid k = 1, order 2 at least 2.5x closer than PRT order 2", f"{r2['ratio']:.2f}x", r2["met"]],
                     ["hybrid k = 1, order 2 closer than PRT order 8", f"{r8['hybrid']:.4f} vs {r8['prt8']:.4f}", r8["met"]],
                     ["frame time k = 1 at most 1.5x PRT alone, 1280x720, lavapipe", ft.get("note", ""), ft["met"]]])
    return (f"<p>{html.escape(d['scene'])}, {d['pixels'][0]}x{d['pixels'][1]} pixels, {d['samples']} samples; "
            "truth: per-pixel brute force with visibility (the residual on a 32² cube map + the extracted "
            "texels at full resolution). docs/hybrid.md.</p>" + img + targets +
            table(["mode", "k", "order", "relative RMS", "seconds"],
                  [[p["mode"], p["k"], p["order"], p["error"], p["seconds"]] for p in pts]) +
            table(["k", "found", "extract s", "residual projection s", "note"],
                  [[l["k"], l["found"], l["extract_seconds"], l["residual_projection_seconds"], l["note"]]
                   for l in lights]))


def sec_scenes(d, out):
    s = ""
    for sc in d:
        if "error" in sc:
            s += f"<p>{html.escape(sc['scene'])}: error {html.escape(sc['error'])}</p>"
            continue
        s += (f"<h3>{html.escape(sc['scene'])}</h3><p>modes {', '.join(sc['modes'])}; {sc['vertices']} vertices; "
              f"samples {sc['samples_used']} (reduced for the report)</p>")
        s += table(["stage", "status", "seconds", "reason"],
                   [[st["name"], st["status"], st["seconds"], st["reason"]] for st in sc["stages"]])
    return s


SECTIONS = [
    ("quadrature", "(a) Light projection vs envmap resolution", sec_quadrature),
    ("monte_carlo", "(a) Light projection vs Monte Carlo samples", sec_mc),
    ("irradiance", "Irradiance environment maps: order 0/1/2 vs exact", sec_irradiance),
    ("ringing", "Ringing under a strong sun, and windows", sec_ringing),
    ("precision", "Float vs double accumulation", sec_precision),
    ("transfer", "(b) Transfer vs samples per vertex and vs bounces", sec_transfer),
    ("image", "(c) Final image vs brute force, orders 1..N; (d) brute force vs PRT", sec_image),
    ("glossy", "Glossy PRT: error, time and memory vs order", sec_glossy),
    ("hybrid", "The hybrid: shadow-mapped lights + PRT for the rest, vs PRT alone", sec_hybrid),
    ("scenes", "Leave out what a scene does not need: stages per shipped scene", sec_scenes),
]

CSS = """body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}
table{border-collapse:collapse;font-size:12px;margin:0.5em 0}td,th{border:1px solid #ccc;padding:2px 6px}
img{max-width:100%}.err{color:#b00}"""


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    out = Path(argv[1])
    data = json.loads((out / "data.json").read_text())
    m = data["machine"]
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>prtlab report</title>"
             f"<style>{CSS}</style></head><body><h1>prtlab error-vs-time report</h1>",
             f"<p>Machine: {html.escape(m['cpu'])}, {m['logical_cores']} logical cores, {m['threads_used']} threads "
             f"used; {html.escape(m['os'])}. Lesson: {html.escape(data['lesson'])}. "
             f"{'Quick variant. ' if data['quick'] else ''}Total {data['total_seconds']:.1f} s.</p>"]
    for key, title, fn in SECTIONS:
        parts.append(f"<h2>{html.escape(title)}</h2>")
        if key in data["errors"]:
            parts.append(f"<p class='err'>failed: {html.escape(data['errors'][key])}</p>")
            continue
        if key not in data["sections"]:
            parts.append("<p>not run</p>")
            continue
        try:
            parts.append(fn(data["sections"][key], out))
        except (TypeError, ValueError, KeyError, ZeroDivisionError) as e:
            # Data the plots cannot show (e.g. all-zero results from unwritten student parts,
            # whose fitted slopes are null): say so in the page and keep the other sections.
            parts.append(f"<p class='err'>cannot draw this section from its data "
                         f"({html.escape(type(e).__name__)}: {html.escape(str(e))}); "
                         f"the raw numbers are in data.json</p>")
        parts.append(f"<p><small>section time {data['section_seconds'][key]:.2f} s</small></p>")
    # Cost against size (cost_vs_size.py): from `prtlab bench scale --json`, too slow to run in
    # the report itself; drawn when DIR/bench_scale.json is there.
    scale = out / "bench_scale.json"
    if scale.is_file():
        import cost_vs_size  # noqa: E402 (beside this file)
        parts.append("<h2>Cost against size (prtlab bench scale)</h2>")
        try:
            parts.append(cost_vs_size.draw(json.loads(scale.read_text()), out))
        except (TypeError, ValueError, KeyError, ZeroDivisionError) as e:
            parts.append(f"<p class='err'>cannot draw bench_scale.json ({html.escape(type(e).__name__)}: "
                         f"{html.escape(str(e))})</p>")
    parts.append("<p>Raw numbers: <a href='data.json'>data.json</a>. See docs/report.md.</p></body></html>")
    (out / "report.html").write_text("\n".join(parts))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
