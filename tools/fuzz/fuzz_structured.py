"""Generators with an oracle (the garbage3 pass): inputs whose meaning the generator knows, so
that an accepted file is also checked for being read as written, not only for not crashing.

* obj_text — OBJ text through the edits a real file meets: "\\r", "\\r\\n" or mixed line endings,
  a BOM, tabs and odd whitespace, NUL bytes, number spellings (hex, exponents, signs, leading
  dots, non-ASCII digits), relative and out-of-range indices, polygons. On exit 0 the bounds
  `prtlab info --json` reports must be those of the vertices the faces reference, read by a
  strict reader here (lines split as tinyobjloader splits them, numbers as decimal literals):
  a file this reader refuses must not be accepted.
* gltf_sem — glTF/GLB whose node transforms (TRS with quaternions of any scale, matrices,
  mirrored), accessors (byteStride, normalised integers, sparse substitution, no bufferView)
  and primitives (several, with and without normals) are varied without breaking them: exit 0
  with the bounds numpy computes from what was written. A few edits that make the file invalid
  (a row-major matrix, a projective row) must be refused.
* scene_text — scene JSON edited as text: a BOM, invalid UTF-8, NaN / Infinity literals,
  comments, trailing commas, duplicate keys, 1e400, deep nesting: exit 0 or a refusal naming
  the scene file.

Each is `gen(work, rng, n) -> list[Case]` like the generators of fuzz_cases.py, which lists
them in GENERATORS.
"""
from __future__ import annotations

import json
import math
import random
import re
from pathlib import Path

import fuzz_files as ff
import numpy as np
from fuzz_cases import Case, _pick, dump_json, sphere_scene

DECIMAL = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\Z")


# ---------------------------------------------------------------- obj_text

def strict_obj_bounds(data: bytes):
    """(lo, hi) of the vertices the faces reference, or a string saying why a strict reader
    refuses the file. Lines end at \\r, \\n or \\r\\n; tokens are separated by spaces and tabs;
    v needs three decimal coordinates; face indices are non-zero integers naming a vertex
    (negative: counted back from the vertices so far)."""
    text = data.decode("latin-1")
    verts: list[tuple[float, float, float]] = []
    used: list[int] = []
    lines = [[t for t in re.split(r"[ \t]+", line.split("\0", 1)[0]) if t]
             for line in re.split(r"\r\n|\r|\n", text)]
    total = sum(1 for toks in lines if toks and toks[0] == "v")
    for toks in lines:
        line = " ".join(toks)
        if not toks or toks[0].startswith("#"):
            continue
        if toks[0] == "v":
            if len(toks) < 4 or not all(DECIMAL.match(t) for t in toks[1:4]):
                return f"bad v line {line[:40]!r}"
            xyz = tuple(float(t) for t in toks[1:4])
            if not all(math.isfinite(x) and abs(x) <= 1e16 for x in xyz):
                return f"coordinate out of range {line[:40]!r}"
            verts.append(xyz)
        elif toks[0] == "f":
            corners = []
            for c in toks[1:]:
                s = c.split("/")[0].lstrip("\v\f")  # atoi and strtoll skip leading whitespace
                if not re.fullmatch(r"[+-]?\d+", s):
                    return f"bad index {c!r}"
                i = int(s)
                k = i - 1 if i > 0 else len(verts) + i  # positive: into the whole file's list
                if i == 0 or not 0 <= k < (total if i > 0 else len(verts)):
                    return f"index out of range {c!r}"
                corners.append(k)
            if len(corners) >= 3:
                used += corners
    if any(k >= len(verts) for k in used):
        return "a face names a vertex that is never defined"
    if not used:
        return "no faces"
    v = np.array([verts[k] for k in used], np.float32)
    return v.min(0), v.max(0)


def _bounds_check(expected, info_json: Path):
    """A check: on exit 0 the bounds in the --json summary (stdout, kept by the runner in
    info_json) are `expected` (lo, hi) to float precision; a string `expected` means the
    strict reader refused the file, so exit 0 is wrong."""
    def check(code: int) -> str:
        if code != 0:
            return ""
        if isinstance(expected, str):
            return f"accepted a file a strict reader refuses ({expected})"
        try:
            j = json.loads(info_json.read_text())
        except (OSError, ValueError) as e:
            return f"no --json summary: {e}"
        lo, hi = np.array(j["bounds"]["min"]), np.array(j["bounds"]["max"])
        scale = max(1.0, float(np.abs(np.concatenate([expected[0], expected[1]])).max()))
        err = max(abs(lo - expected[0]).max(), abs(hi - expected[1]).max()) / scale
        if err > 1e-5:
            return f"bounds {lo.tolist()}..{hi.tolist()}, written {expected[0].tolist()}..{expected[1].tolist()}"
        return ""
    return check


NUMBER_SPELLINGS = ["0x10", "0x1p3", "-0X2", "1e308", "1e-400", "+.5", "5.", "1e+2", "1E2", "-0",
                    "00012", "1d3", "\u0661", "nan(0x1)", "1,5", "1_0", ".", "-", "+", "1e", "e5",
                    "infinity", "0.5f", "１"]


def gen_obj_text(work: Path, rng: random.Random, n: int) -> list[Case]:
    w = work / "obj_text"
    w.mkdir(parents=True, exist_ok=True)
    cases = []
    for i in range(n):
        g = np.random.default_rng(rng.getrandbits(32))
        nv = rng.randint(3, 12)
        pos = g.uniform(-10, 10, size=(nv, 3)).round(3)
        lines = [f"v {x:g} {y:g} {z:g}" for x, y, z in pos]
        if rng.random() < 0.3:
            lines += ["vn 0 0 1", "vt 0.5 0.5"]
        for _ in range(rng.randint(1, 6)):
            k = rng.randint(3, min(nv, 8))
            idx = rng.sample(range(1, nv + 1), k)
            if rng.random() < 0.3:  # relative indices
                idx = [j - nv - 1 for j in idx]
            lines.append("f " + " ".join(str(j) for j in idx))
        for _ in range(rng.randint(0, 3)):
            m = rng.randrange(6)
            k = rng.randrange(len(lines))
            toks = lines[k].split(" ")
            if m == 0 and len(toks) > 1:
                toks[rng.randrange(1, len(toks))] = _pick(rng, NUMBER_SPELLINGS)
            elif m == 1 and toks[0] == "f":
                toks.append(_pick(rng, ["0", str(nv + 1), str(-nv - 1), "99999999999999999999",
                                        "-1", "1/1", "1//1", "1/1/1/1", "+2", "0x1"]))
            elif m == 2:
                toks = [toks[0]] + [(_pick(rng, ["\t", " \t ", "  ", "\f", "\v", "\xa0"]) + t) for t in toks[1:]]
            elif m == 3:
                j = rng.randrange(len(lines[k]) + 1)
                lines[k] = lines[k][:j] + "\0" + lines[k][j:]
                continue
            elif m == 4:
                lines.insert(k, _pick(rng, ["# c\\", "v 1 2", "f", "f 1", "o \u00e9", "s 1", "g a b",
                                            "vp 0 0", "l 1 2", "usemtl x", "\\"]))
                continue
            else:
                lines[k] += _pick(rng, [" # tail", " 1.0", "\\", " \t"])
            lines[k] = " ".join(toks)
        ending = _pick(rng, ["\n", "\r", "\r\n", "mixed"])
        if ending == "mixed":
            text = "".join(ln + _pick(rng, ["\n", "\r", "\r\n"]) for ln in lines)
        else:
            text = ending.join(lines) + (ending if rng.random() < 0.8 else "")
        data = text.encode("utf-8")
        if rng.random() < 0.1:
            data = b"\xef\xbb\xbf" + data
        p = w / f"case-{i:04d}.obj"
        p.write_bytes(data)
        out = w / f"info-{i:04d}.json"
        cases.append(Case(f"obj_text/random-{i:04d}", ["info", str(p), "--json"], [str(p)],
                          ok_codes=(0, 1), stdout_to=str(out),
                          check=_bounds_check(strict_obj_bounds(data), out)))
    return cases


# ---------------------------------------------------------------- gltf_sem

def quat_matrix(q) -> np.ndarray:
    """3x3 rotation of the quaternion (x, y, z, w), any non-zero scale."""
    x, y, z, w_ = np.asarray(q, np.float64) / np.abs(q).max()
    n = math.sqrt(x * x + y * y + z * z + w_ * w_)
    x, y, z, w_ = x / n, y / n, z / n, w_ / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w_), 2 * (x * z + y * w_)],
                     [2 * (x * y + z * w_), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w_)],
                     [2 * (x * z - y * w_), 2 * (y * z + x * w_), 1 - 2 * (x * x + y * y)]])


def _uses(g: ff.Gltf, ext: str) -> None:
    used = g.j.setdefault("extensionsUsed", [])
    if ext not in used:
        used.append(ext)


def _encode_positions(g: ff.Gltf, rng: random.Random, pos: np.ndarray) -> tuple[int, np.ndarray]:
    """POSITION written in one of several legal ways; returns (accessor, the positions a
    reader must get back)."""
    k = rng.randrange(5)
    if k == 0:  # plain float
        return g.vec3(pos), pos
    if k == 1:  # interleaved with a dummy vec3, byteStride 24 or 28
        stride = _pick(rng, [24, 28])
        buf = bytearray()
        for p in pos.astype(np.float32):
            buf += p.tobytes() + b"\x7f" * (stride - 12)  # garbage between elements
        a = g.accessor(g.view(bytes(buf), stride=stride), ff.FLOAT, len(pos), "VEC3")
        return a, pos
    if k == 2:  # normalised SHORT (KHR_mesh_quantization): value / 32767
        q = np.clip(np.round(pos / 10 * 32767), -32767, 32767).astype(np.int16)
        data = b"".join(r.tobytes() + b"\0\0" for r in q)  # each element padded to 8 bytes
        a = g.accessor(g.view(data, stride=8), ff.SHORT, len(pos), "VEC3", normalized=True)
        _uses(g, "KHR_mesh_quantization")
        return a, q.astype(np.float64) / 32767
    if k == 3:  # sparse substitution of the last vertex over a float base
        base = pos.copy()
        base[-1] = [99, 99, 99]
        a = g.vec3(base)
        ib = g.view(np.array([len(pos) - 1], np.uint32).tobytes())
        vb = g.view(pos[-1:].astype(np.float32).tobytes())
        g.j["accessors"][a]["sparse"] = {"count": 1, "indices": {"bufferView": ib, "componentType": ff.UINT},
                                         "values": {"bufferView": vb}}
        g.j["accessors"][a].pop("min", None)
        g.j["accessors"][a].pop("max", None)
        return a, pos
    # unsigned BYTE, not normalised (quantized integer positions)
    q = np.clip(np.round(pos + 10), 0, 255).astype(np.uint8)
    data = b"".join(r.tobytes() + b"\0" for r in q)
    a = g.accessor(g.view(data, stride=4), ff.UBYTE, len(pos), "VEC3")
    g.j.setdefault("extensionsUsed", []).append("KHR_mesh_quantization")
    return a, q.astype(np.float64)


def _random_trs(rng: random.Random):
    """A node dict and its 4x4 matrix."""
    t = [rng.uniform(-5, 5) for _ in range(3)]
    s = [_pick(rng, [1, 2, 0.5, -1, 3]) for _ in range(3)]
    q = [rng.uniform(-1, 1) for _ in range(4)]
    q = [x * _pick(rng, [1, 1, 1e200, 1e-200, 1e-30, 1e30]) for x in q]
    m = np.eye(4)
    m[:3, :3] = quat_matrix(q) @ np.diag(s)
    m[:3, 3] = t
    if rng.random() < 0.3:
        return {"matrix": m.T.ravel().tolist()}, m  # column-major
    node = {"translation": t, "rotation": q, "scale": s}
    for key in ("translation", "rotation", "scale"):
        if rng.random() < 0.2:
            node.pop(key)
            if key == "translation":
                m[:3, 3] = 0
    if "rotation" not in node or "scale" not in node:
        r = quat_matrix(q) if "rotation" in node else np.eye(3)
        m[:3, :3] = r @ np.diag(s if "scale" in node else [1, 1, 1])
    return node, m


def gen_gltf_sem(work: Path, rng: random.Random, n: int) -> list[Case]:
    w = work / "gltf_sem"
    w.mkdir(parents=True, exist_ok=True)
    cases = []
    for i in range(n):
        g = ff.Gltf()
        prims, expect_pts = [], []
        for _ in range(rng.randint(1, 3)):
            pos, tri = ff.grid_mesh(rng.randint(2, 4))
            pos = pos.astype(np.float64) * rng.uniform(0.5, 2) - 1
            pos[:, 2] = np.random.default_rng(rng.getrandbits(32)).uniform(-1, 1, len(pos))
            acc, read_back = _encode_positions(g, rng, pos)
            prim = {"attributes": {"POSITION": acc}, "indices": g.indices(tri, _pick(rng, [ff.UBYTE, ff.USHORT, ff.UINT]))}
            if rng.random() < 0.4:
                nb = np.tile(np.array([0, 0, 127, 0], np.int8), (len(pos), 1))
                if rng.random() < 0.3:
                    nb[0] = 0  # one zero normal: replaced by the area-weighted one
                prim["attributes"]["NORMAL"] = g.accessor(g.view(nb.tobytes(), stride=4), ff.BYTE, len(pos),
                                                          "VEC3", normalized=True)
            prims.append(prim)
            expect_pts.append(read_back)
        g.mesh(prims)
        node, m = _random_trs(rng)
        child = g.node(mesh=0, **node)
        parent_node, pm = _random_trs(rng)
        root = g.node(children=[child], **parent_node)
        g.scene([root])
        world = pm @ m
        pts = np.concatenate(expect_pts)
        wp = (world[:3, :3] @ pts.T).T + world[:3, 3]
        expected = (wp.min(0).astype(np.float32).astype(np.float64), wp.max(0).astype(np.float32).astype(np.float64))
        if abs(np.linalg.det(world[:3, :3])) < 1e-9:
            expected = None  # singular: skipped by the loader, any refusal is fine
        refuse = rng.random() < 0.15
        if refuse:  # a row-major matrix or a projective bottom row: must be refused
            bad = np.eye(4)
            bad[3, :3] = [rng.uniform(1, 5), 0, 0]
            g.j["nodes"][child] = {"mesh": 0, "matrix": bad.T.ravel().tolist()}
        form = rng.randrange(3)
        if form == 0:
            p = g.write_embedded(w / f"case-{i:04d}.gltf")
        elif form == 1:
            p = g.write_with_bin(w / f"case-{i:04d}.gltf")
        else:
            p = w / f"case-{i:04d}.glb"
            p.write_bytes(g.glb())
        out = w / f"info-{i:04d}.json"
        if refuse:
            check = _bounds_check("a node matrix with bottom row (x, 0, 0, 1)", out)
        elif expected is None:
            check = None
        else:
            check = _bounds_check(expected, out)
        cases.append(Case(f"gltf_sem/random-{i:04d}", ["info", str(p), "--json"], [str(p)],
                          ok_codes=(1,) if refuse else (0, 1) if expected is None else (0,),
                          stdout_to=str(out), check=check))
    return cases


# ---------------------------------------------------------------- scene_text

def gen_scene_text(work: Path, rng: random.Random, n: int) -> list[Case]:
    w = work / "scene_text"
    w.mkdir(parents=True, exist_ok=True)
    cases = []
    for i in range(n):
        text = dump_json(sphere_scene(w))
        for _ in range(rng.randint(1, 2)):
            m = rng.randrange(10)
            if m == 0:
                text = "\ufeff" + text
            elif m == 1:
                text = text.replace('"white"', '"wh\udcffite"', 1)
            elif m == 2:
                text = text.replace('"albedo": 0.5', '"albedo": ' + _pick(rng, ["NaN", "Infinity", "-Infinity", "nan"]))
            elif m == 3:
                text = text.replace('"samples": 16', '"samples": 16 /* c */')
            elif m == 4:
                text = text.replace('"seed": 1}', '"seed": 1,}')
            elif m == 5:
                text = text.replace('"order": 1', '"order": 1, "order": ' + _pick(rng, ["1", "2", '"x"']))
            elif m == 6:
                text = text.replace('"radius": 1', '"radius": ' + _pick(rng, ["1e400", "1e-400", "1e308", "-0", "0",
                                                                             "1e-320", "4.9e-324", "1e16", "1e17"]))
            elif m == 7:
                d = rng.choice([200, 256, 257, 5000])
                text = text.replace('"name"', '"name"', 1)[:-1] + ', "description": ' + "[" * d + "]" * d + "}"
            elif m == 8:
                text = text.replace('"fov_deg"', '"fov_deg"') .replace('"width": 32', '"width": 32, "fov_deg": '
                                                                        + _pick(rng, ["1e-300", "1e-45", "179.9999999", "1e-7"]))
            else:
                text = text.replace('"segments": 12', '"segments": ' + _pick(rng, ["3", "2", "1", "0", "1e9", "12.5", "65536"]))
        p = w / f"case-{i:04d}.json"
        p.write_bytes(text.encode("utf-8", "surrogateescape"))
        cases.append(Case(f"scene_text/random-{i:04d}", ["info", str(p)], [str(p)], ok_codes=(0, 1)))
    return cases


STRUCTURED = {"obj_text": gen_obj_text, "gltf_sem": gen_gltf_sem, "scene_text": gen_scene_text}


# ---------------------------------------------------------------- named reproducers

def named_cases_garbage3(w: Path) -> list[Case]:
    """The garbage3 pass's reproducers, each seen failing on the binary before its fix."""
    from fuzz_cases import info_case
    cases = []
    # OBJ with lone-\r line endings: nan read as 0 (exit 0); a 200,000-corner face hung.
    p = w / "cr_nan.obj"
    p.write_bytes(b"v 0 0 0\rv nan 0 5\rv 0 1 0\rf 1 2 3\r")
    cases.append(info_case("obj/cr_line_endings_nan", p, expect_code=1, expect_text=("v 2", "not a finite number")))
    n = 200000
    p = w / "cr_face_200000.obj"
    p.write_text("".join(f"v {i % 2} {i % 3} 0\r" for i in range(n)) + "f " + " ".join(map(str, range(1, n + 1))) + "\r",
                 newline="")
    cases.append(info_case("obj/cr_line_endings_face_200000_corners", p, expect_code=1,
                           expect_text=("200000 corners",), max_seconds=30))
    p = w / "hex.obj"
    p.write_text("v 0 0 0\nv 0x10 0 5\nv 0 1 0\nf 1 2 3\n")
    cases.append(info_case("obj/hex_coordinate", p, expect_code=1, expect_text=("'0x10'",)))
    p = w / "nul.obj"
    p.write_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1\x00 3\nf 1 2 3\n")
    cases.append(info_case("obj/nul_byte", p, expect_code=1, expect_text=("line 3", "NUL byte")))
    p = w / "nonplanar_hexagon.obj"
    p.write_text("v 5.702 3.523 -6.425\nv 5.733 -4.189 -5.312\nv -9.709 -8.915 -0.557\nv 7.138 7.844 -1.124\n"
                 "v 0.531 -0.453 -5.59\nv -6.436 8.631 6.503\nv 5.295 -2.421 -4.097\nv -7.807 -6.701 -3.492\n"
                 "v 1.096 -7.825 8.52\nv 9.758 2.884 2.593\nf 7 5 10 1 2 6\n")
    cases.append(info_case("obj/polygon_ear_clipping_cannot_cut", p, expect_code=1,
                           expect_text=("face 1", "triangulates into")))
    # A byte that is not UTF-8 in a message or a path: info --json and precompute's meta.json
    # threw nlohmann's type_error.316 (exit 3; precompute after all its work).
    p = w / "latin1_token.obj"
    p.write_bytes(b"v 0 0 0\nv \xff 0 0\nv 0 1 0\nf 1 2 3\n")
    cases.append(Case("obj/latin1_token_info_json", ["info", str(p), "--json"], [str(p)], expect_code=1,
                      expect_text=("v 2",)))
    scene = w / b"sc\xff.json".decode("utf-8", "surrogateescape")
    scene.write_text(json.dumps(sphere_scene(w)))
    cases.append(Case("scene/latin1_path_precompute", ["precompute", str(scene), "--out", str(w / "prt_latin1"),
                                                       "--no-cache"], [str(w)], outputs=[str(w / "prt_latin1")],
                      expect_code=0))
    # glTF: a quaternion of 1e200 components dropped its rotation; a row-major matrix its
    # translation; a weighted morph target was ignored; a bad data URI was echoed whole.
    def tri(g):
        g.mesh([{"attributes": {"POSITION": g.vec3(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32))}}])
    g = ff.Gltf()
    tri(g)
    g.scene([g.node(mesh=0, rotation=[1e200, 0, 0, 1e200])])
    p = g.write_embedded(w / "quat_1e200.gltf")
    out = w / "quat_1e200.json"
    cases.append(Case("gltf/quaternion_1e200", ["info", str(p), "--json"], [str(p)], expect_code=0,
                      stdout_to=str(out),
                      check=_bounds_check((np.array([0.0, 0, 0]), np.array([1.0, 0, 1])), out)))
    g = ff.Gltf()
    tri(g)
    g.scene([g.node(mesh=0, matrix=[1, 0, 0, 5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1])])
    p = g.write_embedded(w / "row_major.gltf")
    cases.append(info_case("gltf/row_major_matrix", p, expect_code=1, expect_text=("nodes[0].matrix", "bottom row")))
    g = ff.Gltf()
    pa = g.vec3(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32))
    ta = g.vec3(np.full((3, 3), [0, 0, 5], np.float32))
    g.j["meshes"] = [{"primitives": [{"attributes": {"POSITION": pa}, "targets": [{"POSITION": ta}]}], "weights": [1]}]
    g.scene([g.node(mesh=0)])
    p = g.write_embedded(w / "morph.gltf")
    cases.append(info_case("gltf/weighted_morph_target", p, expect_code=1, expect_text=("meshes[0].weights",)))
    g = ff.Gltf()
    g.mesh([{"attributes": {"POSITION": g.vec3(np.zeros((3 * 40000, 3), np.float32) + [[0, 0, 0], [1, 0, 0], [0, 1, 0]] * 40000)}}])
    g.scene([g.node(mesh=0)])
    doc = g.document("data:application/octet-stream;base64," + __import__("base64").b64encode(bytes(g.bin)).decode())
    doc["buffers"][0]["byteLength"] += 1
    p = g.write_embedded(w / "data_uri_length.gltf", doc)
    cases.append(info_case("gltf/data_uri_length_not_echoed", p, expect_code=1,
                           expect_text=("buffers[0].uri", "byteLength says")))
    # Scenes of many objects: Mesh::append copied every index per object (1,000 spheres: 55 s
    # in info); info built every object before the scene's vertex limit (1,000 spheres of 2M
    # vertices in a 100 KB file: 8.4 GB and > 120 s; here 500k-vertex spheres, the limit 1M).
    base = sphere_scene(w)
    base["objects"] = [{"primitive": "sphere", "params": {"segments": 32, "rings": 16}}] * 1000
    p = w / "spheres_1000.json"
    p.write_text(json.dumps(base))
    cases.append(info_case("scene/objects_1000_spheres", p, expect_code=0, max_seconds=20))
    base["objects"] = [{"primitive": "sphere", "params": {"segments": 1000, "rings": 500}}] * 1000
    p = w / "spheres_1000_of_500k_vertices.json"
    p.write_text(json.dumps(base))
    cases.append(info_case("scene/objects_past_the_vertex_limit", p, expect_code=1,
                           expect_text=("/objects/2", "PRTLAB_MAX_VERTICES"), max_seconds=60,
                           env={"PRTLAB_MAX_VERTICES": "1000000"}))
    return cases
