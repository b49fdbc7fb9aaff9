"""The fuzz corpus: named reproducers (issue 12) and seeded generators, one per input class.

A Case is one `prtlab` command line over files written into a work directory. The contract
every case is held to (fuzz_run.py): the run ends within its time limit and memory limit in
exit 0 with finite outputs, or in a refusal — exit 2 (exit 1 for `info`, whose "invalid" is a
check result) with a message naming one of the case's input files (or its output path). No
crash, no sanitizer report, no other status. A named case also pins its exit status and the
words its message must contain.

Classes (GENERATORS): scene JSON, EXR, OBJ, glTF/GLB, .npy, sh-eval directions, output
paths. Each generator is `gen(work: Path, rng: random.Random, n: int) -> list[Case]`, seeded
by (seed, class), so a failure is reproduced by its name and seed alone:
    tools/fuzz/run_fuzz.py --binary build-asan/bin/prtlab-ref --seed 7 --only exr/random-0012
A new input class is one more generator in GENERATORS (precompute DIRs, issue 12 item 4:
`prt_dir`, to add when meta.json lists the arrays, their hashes and the scene keys).
"""
from __future__ import annotations

import base64
import json
import math
import os
import random
import stat
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

import fuzz_files as ff
from prtgrade.parts.common import list_arrays  # the DIR listing render checks

Y00 = 0.5 / math.sqrt(math.pi)  # 1/(2√π), the constant real SH


@dataclass
class Case:
    name: str                          # "<class>/<what>", unique
    argv: list[str]                    # after the binary
    inputs: list[str]                  # a refusal must name one of these
    outputs: list[str] = field(default_factory=list)  # .npy/.exr files or dirs: finite on exit 0
    ok_codes: tuple[int, ...] = (0, 2)
    expect_code: int | None = None     # named cases: exactly this status
    expect_text: tuple[str, ...] = ()  # named cases: in stderr
    max_seconds: float | None = None   # named cases: wall-clock bound (the hangs of issue 12)
    needs_render: bool = False         # only with a build that has the Vulkan renderer
    env: dict = field(default_factory=dict)
    check: Callable[[int], str] | None = None  # after the run: "" or what is wrong
    stdout_to: str | None = None       # the run's stdout is written here (for check)


def info_case(name, path, **kw) -> Case:
    """`prtlab info PATH`: 0 valid, 1 invalid (its refusal)."""
    return Case(name, ["info", str(path)], [str(path)], ok_codes=(0, 1), **kw)


# ---------------------------------------------------------------- small valid inputs

def sphere_scene(work: Path, **over) -> dict:
    s = {"envmap": {"procedural": "sky", "resolution": 8},
         "materials": {"white": {"albedo": 0.5}},
         "objects": [{"primitive": "sphere", "params": {"radius": 1, "segments": 12, "rings": 6},
                      "material": "white"}],
         "prt": {"order": 1, "modes": ["unshadowed"], "samples": 16, "seed": 1},
         "camera": {"width": 32, "height": 24}}
    s.update(over)
    return s


def small_exr(path: Path, rng: random.Random | None = None, w=16, h=8, codec="ZIP_COMPRESSION",
              dtype=np.float32, value=None, **kw) -> Path:
    g = np.random.default_rng(rng.getrandbits(32) if rng else 1)
    px = (g.random((h, w, 3)) * 2 + 0.1).astype(dtype) if value is None else np.full((h, w, 3), value, dtype)
    return ff.write_exr(path, px, codec, **kw)


def mkfifo(path: Path) -> Path:
    if path.exists() or path.is_symlink():
        path.unlink()
    os.mkfifo(path)
    return path


def node_kind(path: Path) -> str:
    try:
        m = os.lstat(path).st_mode
    except FileNotFoundError:
        return "missing"
    for test, kind in ((stat.S_ISLNK, "symlink"), (stat.S_ISFIFO, "fifo"), (stat.S_ISCHR, "chardev"),
                       (stat.S_ISDIR, "dir"), (stat.S_ISREG, "file")):
        if test(m):
            return kind
    return "other"


def private_null_device(path: Path) -> Path | None:
    """A character device node 1:3 (what /dev/null is) of our own, so that a regression that
    replaces the node replaces only this copy. None unless we may mknod (root)."""
    try:
        if path.exists():
            path.unlink()
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, 3))
        return path
    except (PermissionError, OSError):
        return None


def stays(path: Path, kind: str) -> Callable[[int], str]:
    return lambda code: "" if node_kind(path) == kind else f"{path} was a {kind}, now {node_kind(path)}"


def sh_rows_ok(y_path: Path, dirs: np.ndarray) -> Callable[[int], str]:
    """On exit 0: Y is finite, Y_00 = 1/(2√π) on every row, and band 1 is √(3/4π)·(−y, z, −x)
    of the normalised direction (z-up, CS phase), the direction normalised here in extended
    precision by scaling first (independent of prtlab)."""
    def check(code: int) -> str:
        if code != 0:
            return ""
        y = np.load(y_path)
        if y.shape[0] != len(dirs):
            return f"{len(dirs)} directions, {y.shape[0]} rows"
        if abs(y[:, 0] - Y00).max() > 1e-12:
            return f"Y_00 off by {abs(y[:, 0] - Y00).max():.3g}"
        if y.shape[1] >= 4:
            d = dirs.astype(np.float64)
            d = d / np.abs(d).max(axis=1, keepdims=True)
            d = d / np.sqrt((d * d).sum(axis=1, keepdims=True))
            c1 = math.sqrt(3 / (4 * math.pi))
            want = np.stack([-c1 * d[:, 1], c1 * d[:, 2], -c1 * d[:, 0]], 1)
            err = abs(y[:, 1:4] - want).max()
            if err > 1e-9:
                return f"band 1 off by {err:.3g}"
        return ""
    return check


# ---------------------------------------------------------------- named reproducers

def named_cases(work: Path) -> list[Case]:
    """Every reproducer of issue 12 that runs without a GPU, as a named case."""
    w = work / "named"
    w.mkdir(parents=True, exist_ok=True)
    cases: list[Case] = []
    env_exr = small_exr(w / "env.exr")

    # JSON nesting: tinygltf overflowed the stack at 20,000 levels (SIGSEGV).
    d = 20000
    p = w / "extras_nested_20000.gltf"
    p.write_text('{"asset":{"version":"2.0"},"extras":' + "[" * d + "]" * d + "}")
    cases.append(info_case("gltf/extras_nested_20000", p, expect_code=1,
                           expect_text=("nested deeper than 256",)))
    p = w / "scene_nested_20000.json"
    p.write_text('{"name":' + "[" * d + "]" * d + "}")
    cases.append(info_case("scene/nested_20000", p, expect_code=1, expect_text=("nested deeper",)))

    # EXR sizes: 459 KB claiming 16384² (30 s, 3 GB); 469 B whose comment claims 2³¹−1 bytes.
    tall = small_exr(w / "tall.exr", w=1, h=16384, codec="NO_COMPRESSION")
    b = tall.read_bytes()
    for n in ("dataWindow", "displayWindow"):
        b = ff.set_box(b, n, (0, 0, 16383, 16383))
    p = w / "lie_16384sq.exr"
    p.write_bytes(b)
    cases.append(Case("exr/lie_16384sq_459KB", ["project", str(p), "--order", "1", "--out", str(w / "l1.npy")],
                      [str(p)], expect_code=2, expect_text=("dataWindow", "PRTLAB_MAX_IMAGE_PIXELS"),
                      max_seconds=10))
    small = small_exr(w / "small.exr", w=2, h=2, codec="NO_COMPRESSION", extra={"comment": "hello"})
    p = w / "comment_2g.exr"
    p.write_bytes(ff.set_attribute_size(small.read_bytes(), "comment", 2**31 - 1))
    cases.append(Case("exr/comment_2g", ["project", str(p), "--order", "1", "--out", str(w / "l2.npy")],
                      [str(p)], expect_code=2, expect_text=("comment",), max_seconds=10))
    # Data window wider than the data: garbage (NONE) and uninitialised reads (ZIP).
    for codec, tag in (("NO_COMPRESSION", "none"), ("ZIP_COMPRESSION", "zip")):
        b = small_exr(w / f"w64_{tag}.exr", w=64, h=64, codec=codec).read_bytes()
        for n in ("dataWindow", "displayWindow"):
            b = ff.set_box(b, n, (0, 0, 127, 63))
        p = w / f"width_lie_128x64_{tag}.exr"
        p.write_bytes(b)
        cases.append(Case(f"exr/width_lie_128x64_{tag}",
                          ["project", str(p), "--order", "1", "--out", str(w / f"l_{tag}.npy")],
                          [str(p)], expect_code=2, expect_text=("pixel data",)))
    p = small_exr(w / "texels_3.4e38.exr", value=3.4e38)
    cases.append(Case("exr/texels_3.4e38", ["project", str(p), "--order", "1", "--out", str(w / "l3.npy")],
                      [str(p)], expect_code=2, expect_text=("too large",)))

    # OBJ: a 200,000-corner face (hang); nan/inf coordinates and a 20-digit index (misread).
    p = w / "face_200000.obj"
    p.write_text(ff.ring_obj(200000))
    cases.append(info_case("obj/face_200000_corners", p, expect_code=1,
                           expect_text=("200000 corners", "PRTLAB_MAX_FACE_CORNERS"), max_seconds=30))
    for tag, tok in (("nan", "nan"), ("inf", "inf")):
        p = w / f"v_{tag}.obj"
        p.write_text(f"v 0 0 0\nv {tok} 0 0\nv 0 1 0\nf 1 2 3\n")
        cases.append(info_case(f"obj/v_{tag}", p, expect_code=1, expect_text=("v 2", "not a finite number")))
    p = w / "index_1e20.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n")
    cases.append(info_case("obj/face_index_99999999999999999999", p, expect_code=1,
                           expect_text=("face 1", "out of range")))

    # glTF: 20,000 nodes instancing one mesh (memory); an accessor of 2^26 − 1 zeros (bad_alloc).
    g = ff.Gltf()
    pos, tri = ff.grid_mesh(33)
    g.mesh([{"attributes": {"POSITION": g.vec3(pos)}, "indices": g.indices(tri)}])
    g.scene([g.node(mesh=0, translation=[0, 0, float(i)]) for i in range(20000)])
    p = w / "nodes_20000.glb"
    p.write_bytes(g.glb())
    cases.append(info_case("gltf/nodes_20000_instancing_one_mesh", p, expect_code=1,
                           expect_text=("20000 mesh instances", "PRTLAB_MAX_VERTICES"), max_seconds=20))
    g = ff.Gltf()
    a = g.accessor(-1, ff.FLOAT, 2**26 - 1, "VEC3")
    g.mesh([{"attributes": {"POSITION": a}}])
    g.scene([g.node(mesh=0)])
    p = g.write_embedded(w / "accessor_2e26.gltf")
    cases.append(info_case("gltf/accessor_2e26_without_bufferview", p, expect_code=1,
                           expect_text=("67108863 vertices", "PRTLAB_MAX_VERTICES"), max_seconds=20))
    g.j["accessors"][a]["count"] = 2**20  # under the vertex limit: the accessor rule itself
    p = g.write_embedded(w / "accessor_2e20.gltf")
    cases.append(info_case("gltf/accessor_2e20_without_bufferview", p, expect_code=1,
                           expect_text=("without a bufferView",), max_seconds=20))

    # Regular files only: a FIFO must not block, a symlink to /dev/zero must not be read.
    fifo_scene = mkfifo(w / "fifo_scene.json")
    cases.append(info_case("io/fifo_scene", fifo_scene, expect_code=1, expect_text=("FIFO",), max_seconds=10))
    fifo_light = mkfifo(w / "fifo_light.npy")
    cases.append(Case("io/fifo_light_npy", ["rotate-light", str(fifo_light), "--rotate-deg", "0,0,0",
                                            "--out", str(w / "r.npy")],
                      [str(fifo_light)], expect_code=2, expect_text=("FIFO",), max_seconds=10))
    zero = w / "zero.npy"
    if not zero.is_symlink():
        zero.symlink_to("/dev/zero")
    cases.append(Case("io/symlink_to_dev_zero", ["sh-eval", "--lmax", "1", "--dirs", str(zero),
                                                 "--out", str(w / "y0.npy")],
                      [str(zero)], expect_code=2, expect_text=("character device",), max_seconds=10))
    dev = private_null_device(w / "null_device")
    target = dev if dev else mkfifo(w / "out_fifo.npy")
    cases.append(Case("io/project_out_onto_" + ("char_device" if dev else "fifo"),
                      ["project", str(env_exr), "--order", "1", "--out", str(target)],
                      [str(target)], expect_code=2, expect_text=("an output must be a regular file",),
                      max_seconds=20, check=stays(target, "chardev" if dev else "fifo")))

    # sh-eval sizes and directions.
    p = w / "dirs_wrap.npy"  # 2^61 · 3 · 8 bytes ≡ 0 (mod 2^64): an empty payload "matched"
    p.write_bytes(ff.npy_bytes(ff.npy_header("<f8", (2**61, 3)), b""))
    cases.append(Case("sheval/shape_product_wraps", ["sh-eval", "--lmax", "2", "--dirs", str(p),
                                                     "--out", str(w / "y1.npy")],
                      [str(p)], expect_code=2, expect_text=("64 bits",)))
    p = w / "dirs_20000.npy"
    np.save(p, np.tile([[0.0, 0.0, 1.0]], (20000, 1)))
    cases.append(Case("sheval/20000_dirs_lmax_200", ["sh-eval", "--lmax", "200", "--dirs", str(p),
                                                     "--out", str(w / "y2.npy")],
                      [str(p)], expect_code=2, expect_text=("PRTLAB_MAX_ARRAY_BYTES",), max_seconds=20))
    dirs = np.array([[1e200, 1e200, 1e200], [1e-310, 0, 0], [-3e307, 1e307, 2e307]])
    p = w / "dirs_extreme.npy"
    np.save(p, dirs)
    cases.append(Case("sheval/dir_1e200_and_subnormal", ["sh-eval", "--lmax", "2", "--dirs", str(p),
                                                         "--out", str(w / "y3.npy")],
                      [str(p)], outputs=[str(w / "y3.npy")], expect_code=0,
                      check=sh_rows_ok(w / "y3.npy", dirs)))
    for tag, row in (("zero", [0.0, 0.0, 0.0]), ("nan", [float("nan"), 0, 1])):
        p = w / f"dirs_{tag}.npy"
        np.save(p, np.array([[0.0, 0.0, 1.0], row]))
        cases.append(Case(f"sheval/{tag}_direction", ["sh-eval", "--lmax", "1", "--dirs", str(p),
                                                      "--out", str(w / f"y_{tag}.npy")],
                          [str(p)], expect_code=2, expect_text=("row 1",)))

    # Light magnitudes: 1e308 and 1e39 (float overflow in the sums).
    for tag, v in (("1e308", 1e308), ("1e39", 1e39)):
        p = w / f"light_{tag}.npy"
        np.save(p, np.full((9, 3), v))
        cases.append(Case(f"npy/light_{tag}", ["rotate-light", str(p), "--rotate-deg", "10,20,30",
                                               "--out", str(w / f"rot_{tag}.npy")],
                          [str(p)], expect_code=2, expect_text=("exceeds 1e+16",)))

    # Scene: "albedo": 1e400 was "internal error: number overflow" (exit 3).
    s = sphere_scene(w)
    text = json.dumps(s).replace('"albedo": 0.5', '"albedo": 1e400')
    p = w / "albedo_1e400.json"
    p.write_text(text)
    cases.append(info_case("scene/albedo_1e400", p, expect_code=1,
                           expect_text=("/materials/white/albedo", "out of range")))
    # samples × coefficients: a sample table of 10^6 × 961 doubles (7.7 GB).
    p = w / "samples_1e6_order_30.json"
    p.write_text(json.dumps(sphere_scene(w, prt={"order": 30, "modes": ["unshadowed"], "samples": 1000000})))
    cases.append(Case("scene/precompute_samples_x_coefficients",
                      ["precompute", str(p), "--out", str(w / "prt_big"), "--no-cache"],
                      [str(p)], expect_code=2, expect_text=("PRTLAB_MAX_ARRAY_BYTES",), max_seconds=60))
    # samples × vertices: interreflection keeps a 16-byte hit record per blocked ray; inside a
    # closed room every ray above the horizon is blocked: 6,534 vertices × 20,001 rays here,
    # 2 GB (on main: traced for half a minute, then the records outgrow a 2 GB limit).
    s = sphere_scene(w, prt={"order": 1, "modes": ["interreflected"], "samples": 40000, "bounces": 1})
    s["objects"] = [{"primitive": "closed-box", "params": {"size": 2, "divisions": 32}, "material": "white"}]
    p = w / "hits_closed_box.json"
    p.write_text(json.dumps(s))
    cases.append(Case("scene/precompute_vertices_x_samples",
                      ["precompute", str(p), "--out", str(w / "prt_hits"), "--no-cache"],
                      [str(p)], expect_code=2, expect_text=("hit records", "PRTLAB_MAX_ARRAY_BYTES"),
                      max_seconds=60))

    # The "garbage" pass (docs/cli.md#limits). A key twice: the parser kept the last silently.
    p = w / "duplicate_samples.json"
    p.write_text(json.dumps(sphere_scene(w)).replace('"samples": 16', '"samples": 16, "samples": 64'))
    cases.append(info_case("scene/duplicate_key", p, expect_code=1,
                           expect_text=("/prt/samples", "duplicate key")))
    # A box of 4096 divisions: 6·4097² vertices built (> 3 GB) before the vertex limit.
    p = w / "box_4096.json"
    p.write_text(json.dumps(sphere_scene(w, objects=[{"primitive": "box", "params": {"divisions": 4096}}])))
    cases.append(info_case("scene/primitive_box_4096_divisions", p, expect_code=1,
                           expect_text=("/objects/0/params", "PRTLAB_MAX_VERTICES"), max_seconds=20))
    # Scale 1e-120: the sphere collapsed to a point, every normal the +Y fallback, exit 0.
    p = w / "scale_1e-120.json"
    s = sphere_scene(w)
    s["objects"][0]["transform"] = {"scale": 1e-120}
    p.write_text(json.dumps(s))
    cases.append(info_case("scene/scale_1e-120", p, expect_code=1,
                           expect_text=("/objects/0/transform/scale",)))
    # Every triangle zero-area: loaded with a warning, +Y normals everywhere.
    p = w / "collinear.obj"
    p.write_text("v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n")
    cases.append(info_case("obj/every_triangle_zero_area", p, expect_code=1,
                           expect_text=("zero area",)))
    # --out "": exit 3 (std::filesystem "cannot make absolute path").
    p = w / "empty_out.json"
    p.write_text(json.dumps(sphere_scene(w)))
    cases.append(Case("io/precompute_out_empty", ["precompute", str(p), "--out", ""], ["--out"],
                      expect_code=2, expect_text=("--out needs a value",), max_seconds=10))
    # meta.json edited: "format": 2 was nlohmann's type_error.302 (exit 3).
    d = w / "meta_format_2"
    d.mkdir(exist_ok=True)
    (d / "meta.json").write_text(json.dumps({"format": 2, "files": {}}))
    cases.append(info_case("npy/meta_json_format_number", d, expect_code=1,
                           expect_text=("meta.json", "format")))
    from fuzz_structured import named_cases_garbage3
    cases += named_cases_garbage3(w)
    return cases


def render_cases(work: Path, prt_dir: Path, scene: Path, shader_dir_nan: Path) -> list[Case]:
    """Reproducers that need `render` (the Release build): magnitudes the renderer's float
    sums cannot take, its own output check, --out onto a device. prt_dir: a precompute of
    `scene` (unshadowed)."""
    import shutil
    w = work / "render"
    w.mkdir(parents=True, exist_ok=True)
    cases = []
    out = lambda tag: str(w / f"{tag}.exr")  # noqa: E731
    light = np.load(prt_dir / "light.npy")
    transfer = np.load(prt_dir / "transfer_unshadowed.npy")
    for tag, lt, tt in (("light_1e308", np.full_like(light, 1e308), transfer),
                        ("light_1e39", np.full_like(light, 1e39), transfer),
                        ("transfer_3e38", light, np.full(transfer.shape, 3e38, np.float32))):
        d = w / tag
        shutil.copytree(prt_dir, d, dirs_exist_ok=True)
        np.save(d / "light.npy", lt)
        np.save(d / "transfer_unshadowed.npy", tt)
        list_arrays(d, ["light.npy", "transfer_unshadowed.npy"])  # past the DIR's hash check
        bad = d / ("light.npy" if "light" in tag else "transfer_unshadowed.npy")
        cases.append(Case(f"render/{tag}", ["render", str(scene), "--prt", str(d), "--mode", "unshadowed",
                                            "--out", out(tag), "--width", "32", "--height", "24"],
                          [str(bad)], expect_code=2, expect_text=("beyond 1e+16",), needs_render=True))
    d = w / "fifo"
    shutil.copytree(prt_dir, d, dirs_exist_ok=True)
    mkfifo(d / "light.npy")
    cases.append(Case("render/fifo_light_npy", ["render", str(scene), "--prt", str(d), "--mode", "unshadowed",
                                                "--out", out("fifo")],
                      [str(d / "light.npy")], expect_code=2, expect_text=("FIFO",), max_seconds=60,
                      needs_render=True))
    cases.append(Case("render/nan_from_the_lesson_shader",
                      ["render", str(scene), "--prt", str(prt_dir), "--mode", "unshadowed",
                       "--out", out("nan"), "--width", "32", "--height", "24"],
                      [out("nan")], expect_code=5, expect_text=("render: pixel (", "is NaN"),
                      env={"PRTLAB_SHADER_DIR": str(shader_dir_nan)}, needs_render=True,
                      check=lambda code: "" if not Path(out("nan")).exists() else "the NaN image was written"))
    dev = private_null_device(w / "null_device.png")
    target = dev if dev else mkfifo(w / "out_fifo.png")
    cases.append(Case("render/out_onto_" + ("char_device" if dev else "fifo"),
                      ["render", str(scene), "--prt", str(prt_dir), "--mode", "unshadowed",
                       "--out", str(target)],
                      [str(target)], expect_code=2, expect_text=("an output must be a regular file",),
                      needs_render=True, check=stays(target, "chardev" if dev else "fifo")))
    return cases


# ---------------------------------------------------------------- generators

def _pick(rng, xs):
    return xs[rng.randrange(len(xs))]


WEIRD_NUMBERS = ["1e400", "-1e400", "1e308", "-0", "0", "1e-400", "99999999999999999999",
                 "-99999999999999999999", "3.4e38", "1e16", "nan", "NaN", "inf", "-1", "0.5",
                 "2147483648", "4294967296", "18446744073709551616"]


def _parses(b: bytes) -> bool:
    try:
        ff.exr_attribute(bytes(b), "dataWindow")
        return True
    except (ValueError, StopIteration, struct.error):
        return False


def gen_exr(work: Path, rng: random.Random, n: int) -> list[Case]:
    """Real EXRs (every codec, scanline and tiled, float/half, RGB or Y, offset windows),
    then one to three edits of their bytes: windows, attribute sizes, chunk offsets, flipped
    or cut bytes, texel values."""
    w = work / "exr"
    w.mkdir(parents=True, exist_ok=True)
    cases = []
    for i in range(n):
        codec = _pick(rng, ff.EXR_CODECS)
        ww, hh = rng.randint(1, 40), rng.randint(1, 24)
        dtype = _pick(rng, [np.float32, np.float16])
        g = np.random.default_rng(rng.getrandbits(32))
        px = (g.random((hh, ww, 3)) * 3).astype(dtype)
        if rng.random() < 0.15:
            with np.errstate(over="ignore"):  # 3.4e38 in a half channel: Inf, on purpose
                px.flat[rng.randrange(px.size)] = _pick(rng, [np.nan, np.inf, -np.inf, 3.4e38, -5.0, 1e15, 1e16])
        if rng.random() < 0.1:
            px = px[..., 0].copy()  # Y only
        tiled = (rng.randint(1, 16), rng.randint(1, 16)) if rng.random() < 0.25 else None
        origin = (rng.randint(-50, 50), rng.randint(-50, 50)) if rng.random() < 0.3 else (0, 0)
        base = w / f"base-{i:04d}.exr"
        try:
            ff.write_exr(base, px, codec, tiled=tiled, origin=origin)
        except Exception:  # a combination the writer refuses (e.g. B44 on a tiny tile)
            ff.write_exr(base, px.astype(np.float32), "ZIP_COMPRESSION")
        b = bytearray(base.read_bytes())
        attrs, header_end = ff.exr_attributes(bytes(b))
        for _ in range(rng.randint(1, 3)):
            m = rng.randrange(7)
            if len(b) < 16:
                break
            if m in (0, 1) and not _parses(b):
                m = 3  # an earlier edit broke the header: flip bytes instead
            if m == 0:  # windows
                box = tuple(rng.choice([0, 1, -1, 63, 127, 16383, 2**31 - 1, -2**31, rng.randint(-100, 100)])
                            for _ in range(4))
                for name in _pick(rng, [("dataWindow",), ("dataWindow", "displayWindow"), ("displayWindow",)]):
                    try:
                        b = bytearray(ff.set_box(bytes(b), name, box))
                    except (ValueError, StopIteration, struct.error):
                        pass  # an earlier edit hid this attribute
            elif m == 1 and attrs:  # an attribute's declared size
                a = _pick(rng, attrs)
                size = _pick(rng, [0, -1, 2**31 - 1, a["size"] + 1, a["size"] - 1, len(b), 1 << 20])
                b[a["size_at"]:a["size_at"] + 4] = struct.pack("<i", size)
            elif m == 2 and len(b) > header_end + 8:  # a chunk offset
                k = header_end + 8 * rng.randrange(max(1, min(64, (len(b) - header_end) // 8)))
                b[k:k + 8] = struct.pack("<q", _pick(rng, [0, -1, 2**62, len(b), len(b) - 4, rng.randrange(len(b))]))
            elif m == 3:  # flip bytes
                for _ in range(rng.randint(1, 8)):
                    k = rng.randrange(len(b))
                    b[k] ^= 1 << rng.randrange(8)
            elif m == 4:  # cut
                b = b[:rng.randrange(len(b))]
            elif m == 5 and len(b) > header_end + 16:  # a chunk's stored size (scanline: y, size)
                k = rng.randrange(header_end, len(b) - 8)
                b[k:k + 4] = struct.pack("<i", _pick(rng, [0, -1, 2**31 - 1, 7, 1 << 24]))
            else:  # trailing garbage
                b += bytes(rng.getrandbits(8) for _ in range(rng.randint(1, 64)))
        p = w / f"case-{i:04d}.exr"
        p.write_bytes(bytes(b))
        out = w / f"light-{i:04d}.npy"
        argv = ["project", str(p), "--order", str(rng.randint(0, 3)), "--out", str(out)]
        if rng.random() < 0.2:
            argv.append("--clamp-invalid")
        if rng.random() < 0.1:
            argv += ["--layout", "cubemap-cross"]
        cases.append(Case(f"exr/random-{i:04d}", argv, [str(p)], outputs=[str(out)]))
    return cases


def gen_obj(work: Path, rng: random.Random, n: int) -> list[Case]:
    w = work / "obj"
    w.mkdir(parents=True, exist_ok=True)
    cases = []
    for i in range(n):
        kind = rng.randrange(3)
        text = (ff.cube_obj(rng.random() < 0.5) if kind == 0 else
                ff.ring_obj(rng.randint(3, 300)) if kind == 1 else
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n")
        lines = text.splitlines()
        for _ in range(rng.randint(1, 3)):
            m = rng.randrange(7)
            k = rng.randrange(len(lines))
            toks = lines[k].split()
            if m == 0 and len(toks) > 1:  # a coordinate or index → a weird number
                j = rng.randrange(1, len(toks))
                toks[j] = _pick(rng, WEIRD_NUMBERS + ["", "/", "1//", "//1", "1/2/3/4", "-0", "+1"])
                lines[k] = " ".join(toks)
            elif m == 1:
                del lines[k]
                if not lines:
                    lines = ["f 1 2 3"]
            elif m == 2:
                lines.insert(k, _pick(rng, ["vn nan 0 1", "vn 0 0 0", "v 1e16 0 0", "f", "f 1",
                                            "f 1 2", "vt 0.5", "o x", "g", "s off", "usemtl m",
                                            "mtllib nope.mtl", "l 1 2", "p 1", "# comment", "\t",
                                            "v 1 2", "f 1 1 1"]))
            elif m == 3:  # a long face (past the corner limit sometimes)
                nv = sum(1 for ln in lines if ln.startswith("v "))
                if nv:
                    lines.append("f " + " ".join(str(rng.randint(1, nv)) for _ in range(rng.choice([4, 50, 4097]))))
            elif m == 4:
                lines[k] = lines[k].replace(" ", "\t") + "\r"
            elif m == 5:
                lines[k] = lines[k][: rng.randrange(len(lines[k]) + 1)]
            else:
                lines.insert(k, "".join(chr(rng.randrange(1, 256)) for _ in range(rng.randint(1, 20))))
        p = w / f"case-{i:04d}.obj"
        p.write_bytes(("\n".join(lines) + "\n").encode("latin-1", "replace"))
        cases.append(info_case(f"obj/random-{i:04d}", p))
    return cases


def _mutate_json(rng: random.Random, doc, depth=0):
    """One random edit somewhere in a JSON document (in place); returns the document."""
    if isinstance(doc, dict) and doc:
        k = _pick(rng, list(doc))
        r = rng.random()
        if r < 0.15:
            del doc[k]
        elif r < 0.25:
            doc["unknown_" + str(rng.randrange(100))] = 1
        elif r < 0.6 and isinstance(doc[k], (dict, list)) and depth < 8:
            _mutate_json(rng, doc[k], depth + 1)
        else:
            doc[k] = _random_value(rng)
    elif isinstance(doc, list) and doc:
        j = rng.randrange(len(doc))
        if rng.random() < 0.5 and isinstance(doc[j], (dict, list)) and depth < 8:
            _mutate_json(rng, doc[j], depth + 1)
        else:
            doc[j] = _random_value(rng)
    return doc


class Raw(str):
    """A number token written as is (1e400 is no Python float)."""


def _random_value(rng: random.Random):
    return _pick(rng, [None, True, "x", "", -1, 0, 1, 2**31, 2**53 + 1, 2**64, -2**63, 0.5, 1e300,
                       Raw("1e400"), Raw("-1e400"), [], [0, 0], [1, 2, 3], {}, {"a": 1},
                       [[[[[]]]]], 4096, 1e6, -0.0, 65535, 65536])


def dump_json(doc) -> str:
    """json.dumps, with Raw tokens written unquoted."""
    marks = {}

    def enc(x):
        if isinstance(x, Raw):
            key = f"__RAW{len(marks)}__"
            marks[key] = str(x)
            return key
        if isinstance(x, dict):
            return {k: enc(v) for k, v in x.items()}
        if isinstance(x, list):
            return [enc(v) for v in x]
        return x
    text = json.dumps(enc(doc))
    for key, raw in marks.items():
        text = text.replace(f'"{key}"', raw)
    return text


WEIRD_INTS = [0, 1, -1, 2, 3, 4, 7, 12, 255, 256, 65535, 65536, 2**26 - 1, 2**26, 2**31 - 1,
              2**31, 2**32, 2**53, 2**63 - 1]


def _gltf_field_edit(rng: random.Random, doc: dict) -> None:
    """One edit of a field the loader reads (accessor, bufferView, node, primitive), with a
    value at an edge: sizes past their buffer, strides, component types, sparse substitutions,
    node cycles, singular or non-finite transforms, unsupported extensions."""
    def items(key):
        x = doc.get(key)
        return x if isinstance(x, list) and x else [{}]
    acc, views, nodes = items("accessors"), items("bufferViews"), items("nodes")
    a, v, nd = _pick(rng, acc), _pick(rng, views), _pick(rng, nodes)
    if not all(isinstance(x, dict) for x in (a, v, nd)):
        return
    k = rng.randrange(12)
    if k == 0:
        a["count"] = _pick(rng, WEIRD_INTS)
    elif k == 1:
        a["byteOffset"] = _pick(rng, WEIRD_INTS)
    elif k == 2:
        a["componentType"] = _pick(rng, [5120, 5121, 5122, 5123, 5125, 5126, 5130, 0, 5124])
        a["normalized"] = rng.random() < 0.3
    elif k == 3:
        a["type"] = _pick(rng, ["SCALAR", "VEC2", "VEC3", "VEC4", "MAT4", "BAD"])
    elif k == 4:
        a["sparse"] = {"count": _pick(rng, WEIRD_INTS),
                       "indices": {"bufferView": rng.randrange(-1, len(views) + 1),
                                   "componentType": _pick(rng, [5121, 5123, 5125, 5126]),
                                   "byteOffset": _pick(rng, [0, 4, 2**31])},
                       "values": {"bufferView": rng.randrange(-1, len(views) + 1),
                                  "byteOffset": _pick(rng, [0, 1, 2**40])}}
    elif k == 5:
        v["byteStride"] = _pick(rng, [0, 1, 3, 4, 12, 16, 252, 256, 2**31])
    elif k == 6:
        v[_pick(rng, ["byteLength", "byteOffset"])] = _pick(rng, WEIRD_INTS)
    elif k == 7:
        nd["children"] = [rng.randrange(-1, len(nodes) + 1) for _ in range(rng.randint(1, 3))]
    elif k == 8:
        nd.pop("translation", None)
        nd["matrix"] = [_pick(rng, [0, 1, -1, 1e30, 1e-30, 0.5, Raw("1e400")]) for _ in range(16)]
    elif k == 9:
        nd[_pick(rng, ["scale", "rotation"])] = _pick(rng, [[0, 0, 0], [0, 0, 0, 0], [1e200, 1, 1], [-1, 1, 1]])
    elif k == 10 and isinstance(doc.get("meshes"), list) and doc["meshes"]:
        prims = doc["meshes"][0].get("primitives") if isinstance(doc["meshes"][0], dict) else None
        if isinstance(prims, list) and prims and isinstance(prims[0], dict):
            prims[0]["mode"] = rng.randrange(0, 8)
    else:
        doc["extensionsRequired"] = [_pick(rng, ["KHR_draco_mesh_compression", "EXT_meshopt_compression",
                                                 "KHR_mesh_quantization", "KHR_materials_unlit", 7])]


def gen_gltf(work: Path, rng: random.Random, n: int) -> list[Case]:
    w = work / "gltf"
    w.mkdir(parents=True, exist_ok=True)
    cases = []
    for i in range(n):
        g = ff.Gltf()
        pos, tri = ff.grid_mesh(rng.randint(2, 6))
        prim = {"attributes": {"POSITION": g.vec3(pos)}}
        if rng.random() < 0.7:
            ctype = _pick(rng, [ff.UBYTE, ff.USHORT, ff.UINT])
            prim["indices"] = g.indices(tri, ctype)
        else:
            prim["attributes"]["POSITION"] = g.vec3(pos[tri])
        if rng.random() < 0.5:
            nn = np.tile([0, 0, 1], (len(pos) if "indices" in prim else len(tri), 1)).astype(np.float32)
            prim["attributes"]["NORMAL"] = g.vec3(nn)
        g.mesh([prim])
        roots = [g.node(mesh=0, translation=[float(k), 0, 0]) for k in range(rng.randint(1, 3))]
        if rng.random() < 0.3:
            roots.append(g.node(children=[g.node(mesh=0, scale=[1, 2, 1])], rotation=[0, 0, 0.7071, 0.7071]))
        g.scene(roots)
        form = rng.randrange(3)
        doc = g.document(None if form == 2 else "x")
        for _ in range(rng.randint(1, 3)):
            if rng.random() < 0.6:
                _gltf_field_edit(rng, doc)
            else:
                _mutate_json(rng, doc)
        if rng.random() < 0.1:
            doc["extras"] = json.loads("[" * 300 + "]" * 300)
        if form == 0:
            if "buffers" in doc and isinstance(doc["buffers"], list) and doc["buffers"] and isinstance(doc["buffers"][0], dict) and doc["buffers"][0].get("uri") == "x":
                doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + \
                    base64.b64encode(bytes(g.bin)).decode()
            p = w / f"case-{i:04d}.gltf"
            p.write_text(dump_json(doc))
        elif form == 1:
            p = w / f"case-{i:04d}.gltf"
            if "buffers" in doc and isinstance(doc["buffers"], list) and doc["buffers"] and isinstance(doc["buffers"][0], dict) and doc["buffers"][0].get("uri") == "x":
                doc["buffers"][0]["uri"] = f"case-{i:04d}.bin"
            bin_bytes = bytes(g.bin)
            if rng.random() < 0.3:
                bin_bytes = bin_bytes[: rng.randrange(len(bin_bytes) + 1)]
            (w / f"case-{i:04d}.bin").write_bytes(bin_bytes)
            p.write_text(dump_json(doc))
        else:
            glb = bytearray(g.glb(text=dump_json(doc).encode()))
            if rng.random() < 0.4:
                for _ in range(rng.randint(1, 6)):
                    k = rng.randrange(len(glb))
                    glb[k] ^= 1 << rng.randrange(8)
            if rng.random() < 0.2:
                glb = glb[: rng.randrange(len(glb))]
            p = w / f"case-{i:04d}.glb"
            p.write_bytes(bytes(glb))
        cases.append(info_case(f"gltf/random-{i:04d}", p))
    return cases


def gen_scene(work: Path, rng: random.Random, n: int) -> list[Case]:
    """Valid small scenes, edited: wrong types and ranges, 1e400, unknown and missing keys,
    references to FIFOs, directories and broken files; `info` most of the time, a cheap
    `precompute` (unshadowed, 16 samples, order ≤ 1) one time in five."""
    w = work / "scene"
    w.mkdir(parents=True, exist_ok=True)
    (w / "meshes").mkdir(exist_ok=True)
    (w / "meshes" / "cube.obj").write_text(ff.cube_obj(False))
    mkfifo(w / "meshes" / "fifo.obj")
    (w / "meshes" / "dir.obj").mkdir(exist_ok=True)
    small_exr(w / "env.exr")
    (w / "broken.exr").write_bytes(b"v/1\x01\x02\x00\x00" + b"\0" * 20)
    cases = []
    for i in range(n):
        s = sphere_scene(w)
        if rng.random() < 0.4:
            s["objects"].append({"mesh": _pick(rng, ["meshes/cube.obj", "meshes/fifo.obj", "meshes/dir.obj",
                                                     "meshes/missing.obj", "/dev/zero", "env.exr"]),
                                 "material": "white"})
        if rng.random() < 0.3:
            s["envmap"] = {"file": _pick(rng, ["env.exr", "broken.exr", "meshes/fifo.obj", "meshes", "/dev/null"])}
        for _ in range(rng.randint(0, 3)):
            _mutate_json(rng, s)
        text = dump_json(s)
        if rng.random() < 0.1:
            text = text[: rng.randrange(len(text) + 1)]
        p = w / f"case-{i:04d}.json"
        p.write_text(text)
        inputs = [str(p), str(w / "meshes"), str(w / "env.exr"), str(w / "broken.exr"), "/dev/zero", "/dev/null"]
        if rng.random() < 0.2:
            out = w / f"prt-{i:04d}"
            cases.append(Case(f"scene/random-{i:04d}", ["precompute", str(p), "--out", str(out), "--no-cache",
                                                        "--modes", "unshadowed", "--samples", "16", "--order", "1"],
                              inputs, outputs=[str(out)]))
        else:
            cases.append(info_case(f"scene/random-{i:04d}", p))
            cases[-1].inputs = inputs
    return cases


def gen_npy(work: Path, rng: random.Random, n: int) -> list[Case]:
    """Real .npy arrays, then header edits (shape, descr, order, version, lengths), cut or
    padded payloads and extreme values, fed to sh-eval, rotate-light and info."""
    w = work / "npy"
    w.mkdir(parents=True, exist_ok=True)
    cases = []
    for i in range(n):
        rows = _pick(rng, [1, 4, 9, 16, 5])
        dt = _pick(rng, ["<f8", "<f4"])
        a = np.random.default_rng(rng.getrandbits(32)).normal(size=(rows, 3)).astype(dt)
        if rng.random() < 0.2:
            a.flat[rng.randrange(a.size)] = _pick(rng, [np.nan, np.inf, 1e308 if dt == "<f8" else 3e38, 1e17, 0.0])
        shape, descr, fortran, payload, version = a.shape, dt, False, a.tobytes(), 1
        m = rng.randrange(6)
        if m == 0:
            shape = _pick(rng, [(2**61, 3), (2**64 - 1, 3), (10**25, 3), (-1, 3), (rows,), (rows, 3, 1),
                                (0, 3), (rows * 3,), (3, rows), (2**32, 2**32, 0)])
        elif m == 1:
            descr = _pick(rng, ["<f2", ">f8", "<i8", "|b1", "<c16", "O", "<u4", "|u1", "", "<f8'"])
        elif m == 2:
            fortran = True
        elif m == 3:
            payload = payload[: rng.randrange(len(payload) + 1)] if rng.random() < 0.5 else payload + b"\0" * rng.randint(1, 16)
        elif m == 4:
            version = _pick(rng, [2, 3, 4, 0])
        header = ff.npy_header(descr, shape, fortran)
        if rng.random() < 0.1:
            header = header[: rng.randrange(len(header))]
        b = bytearray(ff.npy_bytes(header, payload, version if version in (1, 2, 3) else 1))
        if version not in (1, 2, 3):
            b[6] = version
        if rng.random() < 0.1:
            b[8] = rng.randrange(256)  # header length
        p = w / f"case-{i:04d}.npy"
        p.write_bytes(bytes(b))
        out = w / f"out-{i:04d}.npy"
        cmd = rng.randrange(3)
        if cmd == 0:
            cases.append(Case(f"npy/random-{i:04d}", ["sh-eval", "--lmax", str(rng.randint(0, 4)), "--dirs", str(p),
                                                      "--out", str(out)], [str(p)], outputs=[str(out)]))
        elif cmd == 1:
            # Within the ±360 the CLI takes (an angle outside it is a usage error naming the
            # option, not the file: the case is about the .npy).
            deg = ",".join(str(rng.uniform(-360, 360)) for _ in range(3))
            cases.append(Case(f"npy/random-{i:04d}", ["rotate-light", str(p), "--rotate-deg", deg,
                                                      "--out", str(out)], [str(p)], outputs=[str(out)]))
        else:
            cases.append(info_case(f"npy/random-{i:04d}", p))
    return cases


def gen_dirs(work: Path, rng: random.Random, n: int) -> list[Case]:
    """sh-eval on directions of every magnitude float64 holds (1e-320 … 1e308, subnormal,
    mixed), with zero and non-finite rows sometimes: exit 0 with Y_00 = 1/(2√π) and the right
    band 1, or exit 2 naming the row."""
    w = work / "dirs"
    w.mkdir(parents=True, exist_ok=True)
    cases = []
    for i in range(n):
        rows = rng.randint(1, 40)
        g = np.random.default_rng(rng.getrandbits(32))
        d = g.normal(size=(rows, 3)) * 10.0 ** g.uniform(-300, 300, size=(rows, 1))
        if rng.random() < 0.3:
            d[rng.randrange(rows), rng.randrange(3)] = _pick(rng, [1e-320, 5e-324, 1.7e308, -1.7e308, 0.0])
        bad = rng.random() < 0.15
        if bad:
            d[rng.randrange(rows)] = _pick(rng, [[0, 0, 0], [np.nan, 0, 0], [np.inf, 1, 1], [-0.0, 0, -0.0]])
        if rng.random() < 0.2:
            with np.errstate(over="ignore"):
                d = d.astype(np.float32)  # beyond 3.4e38 → Inf, then refused
        p = w / f"case-{i:04d}.npy"
        np.save(p, d)
        out = w / f"y-{i:04d}.npy"
        lmax = rng.choice([0, 1, 2, 8, 30, 200]) if rows <= 10 else rng.randint(0, 8)
        cases.append(Case(f"dirs/random-{i:04d}", ["sh-eval", "--lmax", str(lmax), "--dirs", str(p),
                                                   "--out", str(out)],
                          [str(p)], outputs=[str(out)], check=sh_rows_ok(out, np.load(p))))
    return cases


def gen_out(work: Path, rng: random.Random, n: int) -> list[Case]:
    """--out onto every kind of path: new, regular, through a symlink, into a new directory
    (exit 0); a directory, a FIFO, a device node, a dangling symlink, below a regular file
    (refused, and the node left as it was)."""
    w = work / "out"
    w.mkdir(parents=True, exist_ok=True)
    env = small_exr(w / "env.exr")
    dirs = w / "dirs.npy"
    np.save(dirs, np.array([[0.0, 0.0, 1.0], [1.0, 2.0, 3.0]]))
    cases = []
    for i in range(n):
        kind = _pick(rng, ["new", "regular", "link_regular", "new_dir", "dir", "fifo", "device",
                           "dangling", "under_file", "link_fifo"])
        t = w / f"t-{i:04d}"
        expect, check = 0, None
        if kind == "new":
            target = t.with_suffix(".npy")
        elif kind == "regular":
            target = t.with_suffix(".npy")
            target.write_bytes(b"old")
        elif kind == "link_regular":
            real = w / f"real-{i:04d}.npy"
            real.write_bytes(b"old")
            target = t.with_suffix(".npy")
            target.symlink_to(real.name)
            check = stays(target, "symlink")
        elif kind == "new_dir":
            target = t / "deeper" / "x.npy"
        elif kind == "dir":
            target = t
            target.mkdir()
            expect, check = 2, stays(target, "dir")
        elif kind == "fifo":
            target = mkfifo(t.with_suffix(".npy"))
            expect, check = 2, stays(target, "fifo")
        elif kind == "device":
            dev = private_null_device(t.with_suffix(".npy"))
            target = dev if dev else mkfifo(t.with_suffix(".npy"))
            expect, check = 2, stays(target, "chardev" if dev else "fifo")
        elif kind == "dangling":
            target = t.with_suffix(".npy")
            target.symlink_to(f"missing-{i:04d}.npy")
            expect, check = 2, stays(target, "symlink")
        elif kind == "under_file":
            f = t.with_suffix(".file")
            f.write_bytes(b"x")
            target = f / "x.npy"
            expect = 2
        else:  # link_fifo
            fifo = mkfifo(w / f"fifo-{i:04d}")
            target = t.with_suffix(".npy")
            target.symlink_to(fifo.name)
            expect, check = 2, stays(fifo, "fifo")
        if rng.random() < 0.5:
            argv = ["project", str(env), "--order", "1", "--out", str(target)]
        else:
            argv = ["sh-eval", "--lmax", "2", "--dirs", str(dirs), "--out", str(target)]
        cases.append(Case(f"out/random-{i:04d}-{kind}", argv, [str(target), str(target.parent)],
                          outputs=[str(target)] if expect == 0 else [], ok_codes=(expect,), check=check))
    return cases


GENERATORS: dict[str, Callable[[Path, random.Random, int], list[Case]]] = {
    "scene": gen_scene,
    "exr": gen_exr,
    "obj": gen_obj,
    "gltf": gen_gltf,
    "npy": gen_npy,
    "dirs": gen_dirs,
    "out": gen_out,
    # "prt_dir": gen_prt_dir — precompute DIRs (issue 12 item 4), when meta.json lists them
}


# Generators with an oracle (accepted files are checked for being read as written).
from fuzz_structured import STRUCTURED  # (it imports Case and helpers from here)

GENERATORS.update(STRUCTURED)


def random_cases(work: Path, seed: int, per_class: int, classes=None) -> list[Case]:
    cases = []
    for cls, gen in GENERATORS.items():
        if classes and cls not in classes:
            continue
        rng = random.Random(f"{seed}:{cls}")
        cases += gen(work / "random", rng, per_class)
    return cases
