#!/usr/bin/env python3
"""The "cost against size" plot from `prtlab bench scale --json` (docs/report.md).

Usage: cost_vs_size.py BENCH_SCALE.json [MORE.json ...] OUT_DIR
       → OUT_DIR/cost_vs_size.png, and OUT_DIR/bench_scale.json when several runs are merged
         (e.g. 10k,100k in one process and 1M in another: the checks are recomputed)

make_report.py draws the same section into the report when DIR/bench_scale.json exists (the
benchmark takes minutes at 1M vertices on 2 idle cores, an hour loaded, so the report does not
run it: copy `make bench-scale`'s out/bench_scale.json, or docs/data/bench_scale.json, into DIR).
Three panels against the vertex count, one line per order: (1) wall seconds of each pass —
raw Embree, shadowed, shadowed with hit records, each bounce; (2) nanoseconds of wall time
per traced ray (flat = the cost grows linearly with the mesh) for the shadowed pass and the
whole interreflected pipeline; (3) peak RSS of the interreflected pipeline against the 4 GiB
target. The table adds the ratios (raw/shadowed, bounce/shadowed) and the load average.
"""
from __future__ import annotations

import html
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def _runs(d, order):
    return sorted((r for r in d["runs"] if r["order"] == order), key=lambda r: r["vertices"])


def draw(d, out: Path, name: str = "cost_vs_size.png") -> str:
    """The PNG in out/ and an HTML fragment (image + table) for it."""
    orders = sorted({r["order"] for r in d["runs"]})
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(14, 4.2))
    styles = ["o-", "s--", "^-.", "d:"]
    for oi, order in enumerate(orders):
        rs = _runs(d, order)
        xs = [r["vertices"] for r in rs]
        st = styles[oi % len(styles)]
        a.loglog(xs, [r["raw_embree_seconds"] for r in rs], st, color="0.5", label=f"raw Embree (order {order})")
        a.loglog(xs, [r["shadowed_seconds"] for r in rs], st, color="C0", label=f"shadowed (order {order})")
        a.loglog(xs, [r["shadowed_with_hits_seconds"] for r in rs], st, color="C1",
                 label=f"shadowed + hit records (order {order})")
        a.loglog(xs, [max(bb["seconds"] for bb in r["bounces"]) for r in rs], st, color="C2",
                 label=f"slowest bounce (order {order})")
        b.semilogx(xs, [r["shadowed_ns_per_ray"] for r in rs], st, color="C0", label=f"shadowed (order {order})")
        b.semilogx(xs, [r["interreflected_ns_per_ray"] for r in rs], st, color="C3",
                   label=f"interreflected, {d['bounces']} bounces (order {order})")
        c.loglog(xs, [r["peak_rss_bytes"] / 2**30 for r in rs], st, color="C4", label=f"order {order}")
    a.set(xlabel="vertices", ylabel="wall seconds", title=f"{d['samples']} samples, {d['threads']} threads")
    b.set(xlabel="vertices", ylabel="ns of wall time per traced ray", title="flat = linear in the mesh")
    b.set_ylim(bottom=0)
    c.axhline(4.0, color="k", ls="--", lw=0.8, label="target 4 GiB")
    c.set(xlabel="vertices", ylabel="peak RSS (GiB)",
          title=f"interreflected, budget {d['memory_budget'] / 2**30:.0f} GiB")
    for ax in (a, b, c):
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / name, dpi=110)
    plt.close(fig)
    rows = []
    for r in sorted(d["runs"], key=lambda r: (r["order"], r["vertices"])):
        rows.append("<tr>" + "".join(f"<td>{html.escape(str(x))}</td>" for x in [
            r["vertices"], r["order"], r["rays"], f'{r["ratio"]:.3f}',
            f'{r["shadowed_seconds"]:.2f}', f'{r["shadowed_with_hits_seconds"]:.2f}',
            " / ".join(f'{bb["relative_to_shadowed"]:.2f}' for bb in r["bounces"]),
            f'{r["shadowed_ns_per_ray"]:.0f}', f'{r["interreflected_ns_per_ray"]:.0f}',
            f'{r["peak_rss_bytes"] / 2**20:.0f}', r["hit_chunks"],
            f'{r["spill_write_seconds"]:.2f} / {r["spill_read_seconds"]:.2f}',
            " ".join(f"{x:.1f}" for x in r["load_average_after"])]) + "</tr>")
    head = "".join(f"<th>{h}</th>" for h in [
        "vertices", "order", "rays", "raw/shadowed", "shadowed s", "with hits s", "bounce/shadowed",
        "ns/ray shadowed", "ns/ray interreflected", "peak RSS MiB", "chunks", "spill w/r s", "load after"])
    return (f'<img src="{name}" alt="{name}"><table><tr>{head}</tr>{"".join(rows)}</table>'
            f"<p>checks: {html.escape(json.dumps(d.get('checks', {})))}</p>")


def merge(docs):
    """One bench_scale document from several (same samples and bounces), checks recomputed."""
    d = dict(docs[0])
    for o in docs[1:]:
        for k in ("samples", "bounces", "memory_budget"):
            if o[k] != d[k]:
                raise ValueError(f"cannot merge runs with different {k}: {o[k]} vs {d[k]}")
    d["runs"] = sorted((r for o in docs for r in o["runs"]), key=lambda r: (r["order"], r["vertices"]))
    d["load_average_start"] = docs[0]["load_average_start"]
    d["load_average_end"] = docs[-1]["load_average_end"]
    checks = {}
    for order in sorted({r["order"] for r in d["runs"]}):
        by = {r["target_vertices"]: r for r in d["runs"] if r["order"] == order}
        c = {}
        if 100000 in by and 1000000 in by:
            a, b = by[100000], by[1000000]
            for key in ("shadowed_ns_per_ray", "interreflected_ns_per_ray"):
                c[f"{key}_1M_over_100k"] = b[key] / a[key]
            c["shadowed_cpu_per_ray_1M_over_100k"] = (
                (b["shadowed_cpu_seconds"] / b["rays"]) / (a["shadowed_cpu_seconds"] / a["rays"]))
        if 1000000 in by:
            c["peak_rss_bytes_1M"] = by[1000000]["peak_rss_bytes"]
        checks[f"order_{order}"] = c
    d["checks"] = checks
    return d


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    out = Path(argv[-1])
    out.mkdir(parents=True, exist_ok=True)
    docs = [json.loads(Path(a).read_text()) for a in argv[1:-1]]
    d = merge(docs) if len(docs) > 1 else docs[0]
    if len(docs) > 1:
        (out / "bench_scale.json").write_text(json.dumps(d, indent=1) + "\n")
    draw(d, out)
    print(out / "cost_vs_size.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
