#!/usr/bin/env python3
"""Writes the small mesh assets of the shipped scenes, procedurally and deterministically.

    .venv/bin/python tools/make_mesh_assets.py [--out assignments/scenes/meshes]

Outputs (each well under 1 MB; rerunning gives byte-identical files):
  blob.glb  — an icosphere (4 subdivisions: 2562 vertices, 5120 triangles) displaced radially by
              a smooth sum of a few low-frequency lobes: a closed, star-shaped, non-convex shape
              whose concavities shadow themselves. POSITION (float, with min/max), NORMAL
              (area-weighted, unit), UNSIGNED_SHORT indices, one node with a TRS transform
              (translation (0, 1, 0)) so that it rests on y = 0, as a real exporter would write it.
  knot.obj  — a (2, 3) torus knot swept by a circular tube (192 × 16 = 3072 vertices, 6144
              triangles) with per-vertex `vn`: a closed surface of genus 1 that shadows and
              reflects onto itself; centred at the origin, about 2.2 wide, lowest point y ≈ −0.5.

Both are wound counter-clockwise seen from outside with outward normals; the script asserts it
(every face normal agrees with its vertex normals) and that the knot's tube does not intersect
itself. Only numpy is needed (tools/requirements.txt).
"""
import argparse
import json
import struct
from pathlib import Path

import numpy as np


def icosphere(subdivisions):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
         (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    verts = [np.array(p, float) / np.linalg.norm(p) for p in v]
    for _ in range(subdivisions):
        cache, nf = {}, []

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = verts[a] + verts[b]
                verts.append(m / np.linalg.norm(m))
                cache[key] = len(verts) - 1
            return cache[key]

        for a, b, c in f:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return np.array(verts), np.array(f, dtype=np.int64)


def area_weighted_normals(p, f):
    n = np.zeros_like(p)
    w = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])  # |w| = 2·area
    for k in range(3):
        np.add.at(n, f[:, k], w)
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def check_orientation(p, n, f, name):
    w = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    for k in range(3):
        bad = int(np.sum(np.einsum("ij,ij->i", w, n[f[:, k]]) <= 0))
        assert bad == 0, f"{name}: {bad} faces disagree with their vertex normals"


def make_blob():
    u, f = icosphere(4)
    lobes = [((1, 0.3, 0.2), 0.25), ((-0.4, 0.8, -0.3), 0.2), ((0.1, -0.6, 0.9), 0.22),
             ((-0.7, -0.2, -0.6), 0.18)]
    r = np.full(len(u), 0.8)
    for d, a in lobes:
        d = np.array(d) / np.linalg.norm(d)
        r += a * np.maximum(u @ d, 0.0) ** 3  # smooth bumps
    r += 0.04 * np.sin(5 * u[:, 0]) * np.sin(5 * u[:, 1]) * np.sin(5 * u[:, 2])
    p = u * r[:, None]
    p[:, 1] -= p[:, 1].min() + 1.0  # after the node's +1 translation the lowest point is y = 0
    n = area_weighted_normals(p, f)
    check_orientation(p, n, f, "blob")
    return p.astype(np.float32), n.astype(np.float32), f.astype(np.uint16)


def write_glb(path, p, n, f):
    pos, nrm, idx = p.tobytes(), n.tobytes(), f.reshape(-1).tobytes()
    pad = lambda b, c=b"\0": b + c * (-len(b) % 4)
    bin_ = pad(pos) + pad(nrm) + pad(idx)
    views = [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos), "target": 34962},
             {"buffer": 0, "byteOffset": len(pad(pos)), "byteLength": len(nrm), "target": 34962},
             {"buffer": 0, "byteOffset": len(pad(pos)) + len(pad(nrm)), "byteLength": len(idx),
              "target": 34963}]
    gltf = {
        "asset": {"version": "2.0", "generator": "prtlab tools/make_mesh_assets.py"},
        "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "blob", "mesh": 0, "translation": [0.0, 1.0, 0.0]}],
        "meshes": [{"name": "blob", "primitives": [
            {"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "mode": 4}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(p), "type": "VEC3",
             "min": [float(x) for x in p.min(axis=0)], "max": [float(x) for x in p.max(axis=0)]},
            {"bufferView": 1, "componentType": 5126, "count": len(n), "type": "VEC3"},
            {"bufferView": 2, "componentType": 5123, "count": f.size, "type": "SCALAR"}],
        "bufferViews": views,
        "buffers": [{"byteLength": len(bin_)}],
    }
    js = pad(json.dumps(gltf, separators=(",", ":")).encode(), b" ")
    total = 12 + 8 + len(js) + 8 + len(bin_)
    out = (struct.pack("<4sII", b"glTF", 2, total) + struct.pack("<I4s", len(js), b"JSON") + js +
           struct.pack("<I4s", len(bin_), b"BIN\0") + bin_)
    path.write_bytes(out)


def make_knot(segments=192, sides=16, tube=0.12, scale=0.4):
    # (p, q) = (2, 3) torus knot on a torus of radii (2, 1), scaled.
    t = 2 * np.pi * np.arange(segments) / segments
    c = lambda t: scale * np.stack([(2 + np.cos(3 * t)) * np.cos(2 * t), np.sin(3 * t),
                                    (2 + np.cos(3 * t)) * np.sin(2 * t)], axis=-1)
    h = 1e-4
    d1 = (c(t + h) - c(t - h)) / (2 * h)
    d2 = (c(t + h) - 2 * c(t) + c(t - h)) / h ** 2
    T = d1 / np.linalg.norm(d1, axis=1, keepdims=True)
    N = d2 - np.einsum("ij,ij->i", d2, T)[:, None] * T  # Frenet normal: periodic, no seam twist
    N /= np.linalg.norm(N, axis=1, keepdims=True)
    B = np.cross(T, N)
    # The tube must not cut through itself: strands stay more than 2·tube apart.
    s = c(2 * np.pi * np.arange(4 * segments) / (4 * segments))
    dist = np.linalg.norm(s[:, None] - s[None], axis=-1)
    k = np.arange(len(s))
    gap = np.minimum(np.abs(k[:, None] - k[None]), len(s) - np.abs(k[:, None] - k[None]))
    assert dist[gap > len(s) // 8].min() > 2.2 * tube, "tube self-intersects"
    psi = 2 * np.pi * np.arange(sides) / sides
    n = (np.cos(psi)[None, :, None] * N[:, None] + np.sin(psi)[None, :, None] * B[:, None])
    p = c(t)[:, None] + tube * n
    p, n = p.reshape(-1, 3), n.reshape(-1, 3)
    i, j = np.meshgrid(np.arange(segments), np.arange(sides), indexing="ij")
    at = lambda i, j: (i % segments) * sides + (j % sides)
    a, b, cc, d = at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)
    f = np.concatenate([np.stack([a, b, cc], -1).reshape(-1, 3),
                        np.stack([a, cc, d], -1).reshape(-1, 3)])
    w = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    if np.einsum("ij,ij->i", w, n[f[:, 0]]).mean() < 0:
        f = f[:, [0, 2, 1]]
    check_orientation(p, n, f, "knot")
    return p, n, f


def write_obj(path, p, n, f):
    lines = ["# (2,3) torus knot tube, written by prtlab tools/make_mesh_assets.py",
             "o knot"]
    lines += [f"v {x:.5f} {y:.5f} {z:.5f}" for x, y, z in p]
    lines += [f"vn {x:.5f} {y:.5f} {z:.5f}" for x, y, z in n]
    lines += [f"f {a + 1}//{a + 1} {b + 1}//{b + 1} {c + 1}//{c + 1}" for a, b, c in f]
    path.write_text("\n".join(lines) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent.parent /
                                         "assignments/scenes/meshes"))
    out = Path(ap.parse_args().out)
    out.mkdir(parents=True, exist_ok=True)
    write_glb(out / "blob.glb", *make_blob())
    write_obj(out / "knot.obj", *make_knot())
    for name in ("blob.glb", "knot.obj"):
        size = (out / name).stat().st_size
        assert size < 1 << 20, f"{name} is {size} bytes"
        print(f"{out / name}: {size} bytes")


if __name__ == "__main__":
    main()
