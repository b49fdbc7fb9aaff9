"""Tests of the `prtlab` command line (docs/cli.md), run against the built binary.

The binary: $PRTLAB_BIN, else $PRTLAB_BUILD/bin/prtlab, else <repo>/build/bin/prtlab.
For the lesson path of rotate-light: $PRTLAB_REF_BIN, else prtlab-ref beside it (skipped if absent).

Expected values come from closed forms written here in numpy (the real SH of bands 0-2 with the
Condon-Shortley phase, polar axis +Z), from mpmath's complex spherical harmonics for high
degrees, and from published check values at d = (1,2,3)/sqrt(14) -- never from prtlab's output.

Long on purpose: the command-line contract of docs/cli.md in one place (help, usage errors and
exit codes of every subcommand; info, sh-eval, rotate-light), sharing the closed-form numpy
SH and the file builders below.
"""
import json
import math
import os
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]


def _binary(env_name, exe):
    if os.environ.get(env_name):
        return Path(os.environ[env_name])
    build = Path(os.environ.get("PRTLAB_BUILD", REPO / "build"))
    return build / "bin" / exe


PRTLAB = _binary("PRTLAB_BIN", "prtlab")
PRTLAB_REF = (Path(os.environ["PRTLAB_REF_BIN"]) if os.environ.get("PRTLAB_REF_BIN")
              else PRTLAB.parent / "prtlab-ref")


def lesson_is_stub(name):
    """Whether the student's assignments/prt/<name> is still the generated stub (a PRT_TODO)."""
    path = REPO / "assignments" / "prt" / name
    return path.is_file() and "PRT_TODO(" in path.read_text()


def run(*args, binary=None, check=None):
    exe = binary or PRTLAB
    if not exe.exists():
        pytest.fail(f"{exe} not found: build first (make build) or set PRTLAB_BIN")
    p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, timeout=300,
                       cwd=REPO)
    if check is not None:
        assert p.returncode == check, f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


def subcommands():
    p = run("--help", check=0)
    lines = p.stdout.split("commands:")[1].split("\n\n")[0].strip().splitlines()
    return [ln.split()[0] for ln in lines if ln.strip()]


# ---------------------------------------------------------------- help and usage errors

def test_top_level_help_lists_the_contract_commands():
    names = subcommands()
    for required in ("info", "sh-eval", "rotate-light"):
        assert required in names


def test_every_subcommand_has_help():
    for name in subcommands():
        p = run(name, "--help")
        assert p.returncode == 0, f"{name} --help exited {p.returncode}: {p.stderr}"
        assert "usage:" in p.stdout, name


def test_every_subcommand_rejects_unknown_options():
    for name in subcommands():
        p = run(name, "--no-such-option-xyz")
        assert p.returncode == 2, f"{name}: exit {p.returncode}\n{p.stderr}"
        assert "usage:" in p.stderr, name


SPHERE_SCENE = "assignments/scenes/sphere.json"


@pytest.mark.parametrize("args", [
    ["info"],                                   # missing PATH
    ["info", "a.json", "b.json"],               # two PATHs
    ["info", "file.txt"],                       # unknown file type
    ["sh-eval", "--lmax", "2", "--out", "y.npy"],          # missing --dirs
    ["sh-eval", "--lmax", "201", "--dirs", "d.npy", "--out", "y.npy"],
    ["sh-eval", "--lmax", "two", "--dirs", "d.npy", "--out", "y.npy"],
    ["sh-eval", "--lmax"],                      # option without its value
    ["rotate-light", "l.npy", "--rotate-deg", "1,2", "--out", "o.npy"],
    ["rotate-light", "l.npy", "--rotate-deg", "1,x,3", "--out", "o.npy"],
    ["rotate-light", "--rotate-deg", "1,2,3", "--out", "o.npy"],   # missing LIGHT
    ["rotate-light", "l.npy", "--rotate-deg", "0,1e300,0", "--out", "o.npy"],  # was taken
    ["render", SPHERE_SCENE, "--prt", "p", "--out", "o.png", "--light-rotation", "0,0,-361"],
    # the ENVMAP argument (cli/envmap_arg.h, one loader for both commands): a scene names its
    # own layout, and --layout takes latlong or cubemap-cross only
    ["project", "assignments/scenes/sphere.json", "--order", "2", "--out", "l.npy",
     "--layout", "latlong"],
    ["extract-lights", "assignments/scenes/sphere.json", "--out", "d", "--layout", "latlong"],
    ["project", "e.exr", "--order", "2", "--out", "l.npy", "--layout", "sideways"],
    ["extract-lights", "e.exr", "--out", "d", "--layout", "sideways"],
])
def test_bad_arguments_exit_2_with_usage(args):
    p = run(*args)
    assert p.returncode == 2, p.stderr
    assert "usage:" in p.stderr


# An empty argument is never a path or a number (`--out "$OUTDIR"` with the variable unset).
# Before: precompute and extract-lights --out "" exited 3 (std::filesystem "cannot make
# absolute path"), report --out "" ran its whole sweep before failing, demo --out "" wrote
# into the working directory, info DIR --scene "" skipped the scene check it was asked for and
# precompute --inputs-from "" was taken as absent. --error-budget took "1e999" (infinity).
SPHERE = "assignments/scenes/sphere.json"


@pytest.mark.parametrize("args", [
    ["precompute", SPHERE, "--out", ""],
    ["precompute", SPHERE, "--out", "o", "--inputs-from", ""],
    ["precompute", "", "--out", "o"],
    ["extract-lights", SPHERE, "--out", ""],
    ["report", "--out", ""],
    ["report", "--out=", "--quick"],
    ["demo", "sh-basis", "--out", ""],
    ["info", "build", "--scene", ""],
    ["sh-eval", "--lmax", "2", "--dirs", "", "--out", "y.npy"],
    ["project", SPHERE, "--order", "2", "--out", ""],
    ["render", SPHERE, "--prt", "", "--out", "x.png"],
    ["report", "--out", "r", "--error-budget", "1e999"],
    ["precompute", SPHERE, "--out", "o", "--modes", "shadowed,shadowed"],  # the scene refuses it
])
def test_empty_or_non_finite_arguments_exit_2_with_usage(args, tmp_path):
    p = subprocess.run([str(PRTLAB), *args], capture_output=True, text=True, timeout=60,
                       cwd=REPO)
    assert p.returncode == 2, f"exit {p.returncode}\n{p.stderr}"
    assert "usage:" in p.stderr, p.stderr
    assert "internal error" not in p.stderr


# ---------------------------------------------------------------- info

def write_glb(path, positions, indices):
    """A minimal glTF 2.0 binary: one triangle mesh, positions and uint32 indices."""
    pos = np.asarray(positions, np.float32).tobytes()
    idx = np.asarray(indices, np.uint32).tobytes()
    binchunk = pos + idx
    gltf = {
        "asset": {"version": "2.0"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"byteLength": len(binchunk)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
                        {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx)}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(positions), "type": "VEC3",
             "min": np.min(positions, axis=0).tolist(), "max": np.max(positions, axis=0).tolist()},
            {"bufferView": 1, "componentType": 5125, "count": len(indices), "type": "SCALAR"},
        ],
    }
    js = json.dumps(gltf).encode()
    js += b" " * ((4 - len(js) % 4) % 4)
    binchunk += b"\0" * ((4 - len(binchunk) % 4) % 4)
    total = 12 + 8 + len(js) + 8 + len(binchunk)
    data = (struct.pack("<III", 0x46546C67, 2, total) + struct.pack("<II", len(js), 0x4E4F534A) + js
            + struct.pack("<II", len(binchunk), 0x004E4942) + binchunk)
    path.write_bytes(data)
    return data


TRIANGLES = ([[0, 0, 0], [2, 0, 0], [0, 1, 0], [0, 0, 3]], [0, 1, 2, 0, 2, 3])


def test_info_valid_glb(tmp_path):
    glb = tmp_path / "two.glb"
    write_glb(glb, *TRIANGLES)
    p = run("info", glb, "--json", check=0)
    j = json.loads(p.stdout)
    assert j["valid"] and j["type"] == "mesh"
    assert j["vertices"] == 4 and j["triangles"] == 2
    assert j["bounds"]["min"] == [0, 0, 0] and j["bounds"]["max"] == [2, 1, 3]
    # Areas by hand: triangle (0,1,2) is 2·1/2 = 1, triangle (0,2,3) is 1·3/2 = 1.5.
    assert j["surface_area"] == pytest.approx(2.5, rel=1e-6)
    assert j["normals"]["source"] == "area-weighted"  # the file has no NORMAL attribute
    text = run("info", glb, check=0).stdout
    assert "vertices 4" in text and "triangles 2" in text


def test_info_truncated_glb_is_invalid(tmp_path):
    data = write_glb(tmp_path / "whole.glb", *TRIANGLES)
    bad = tmp_path / "truncated.glb"
    bad.write_bytes(data[: len(data) // 2])
    p = run("info", bad)
    assert p.returncode == 1, p.stderr
    assert "truncated.glb" in p.stderr
    p = run("info", bad, "--json")
    assert p.returncode == 1
    assert json.loads(p.stdout)["valid"] is False


def test_info_missing_file_is_invalid(tmp_path):
    p = run("info", tmp_path / "nope.obj")
    assert p.returncode == 1
    assert "nope.obj" in p.stderr


def write_exr(path, rgb):
    import OpenEXR
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    OpenEXR.File(header, {"RGB": np.ascontiguousarray(rgb, np.float32)}).write(str(path))


def test_info_exr(tmp_path):
    rgb = np.ones((16, 32, 3), np.float32)
    rgb[..., 0] = 2.0
    rgb[3, 5] = [7.0, 0.5, 0.25]
    write_exr(tmp_path / "ok.exr", rgb)
    j = json.loads(run("info", tmp_path / "ok.exr", "--json", check=0).stdout)
    assert j["valid"] and j["type"] == "envmap"
    assert (j["width"], j["height"], j["layout"]) == (32, 16, "latlong")
    assert j["max"] == pytest.approx([7.0, 1.0, 1.0])
    assert j["min"] == pytest.approx([2.0, 0.5, 0.25])


def test_info_nan_exr_is_invalid(tmp_path):
    rgb = np.ones((16, 32, 3), np.float32)
    rgb[2, 3, 1] = np.nan
    rgb[4, 4, :] = np.inf
    write_exr(tmp_path / "nan.exr", rgb)
    p = run("info", tmp_path / "nan.exr")
    assert p.returncode == 1, p.stdout + p.stderr
    assert "nan.exr" in p.stderr and "NaN" in p.stderr


def test_info_npy(tmp_path):
    a = np.arange(12, dtype=np.float32).reshape(4, 3)
    a[1, 1] = np.nan
    np.save(tmp_path / "a.npy", a)
    j = json.loads(run("info", tmp_path / "a.npy", "--json", check=0).stdout)
    assert j["shape"] == [4, 3] and j["dtype"] == "float32"
    assert j["nan"] == 1 and j["min"] == 0 and j["max"] == 11
    assert "order 1" in j["looks_like"]  # 4 rows of RGB = an order-1 light


def test_info_npy_float16(tmp_path):
    """<f2 (the glossy matrices' float16 storage) is named, and its values read exactly."""
    a = np.array([[0.1, -2.5], [65504.0, 2.0 ** -24]], dtype=np.float16)
    np.save(tmp_path / "h.npy", a)
    j = json.loads(run("info", tmp_path / "h.npy", "--json", check=0).stdout)
    assert j["dtype"] == "float16" and j["shape"] == [2, 2]
    assert j["min"] == -2.5 and j["max"] == 65504.0


SCENE = {
    "envmap": {"procedural": "constant"},
    "materials": {"white": {"albedo": 0.5}},
    "objects": [{"primitive": "sphere", "params": {"radius": 1, "segments": 8, "rings": 4},
                 "material": "white", "transform": {"translate": [0, 5, 0]}}],
    "prt": {"order": 2, "modes": ["unshadowed"], "samples": 64},
}


def test_info_scene(tmp_path):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(SCENE))
    j = json.loads(run("info", path, "--json", check=0).stdout)
    assert j["type"] == "scene" and j["valid"]
    # UV sphere: 2 + segments·(rings − 1) = 26 vertices, 2·segments·(rings − 1) = 48 triangles.
    assert j["mesh"]["vertices"] == 26 and j["mesh"]["triangles"] == 48
    assert j["mesh"]["bounds"]["min"][1] == pytest.approx(4.0, abs=1e-6)
    assert j["mesh"]["bounds"]["max"][1] == pytest.approx(6.0, abs=1e-6)
    # The precompute driver's own plan: what `precompute` would do now.
    stages = {s["name"]: s for s in j["stages"]}
    assert stages["visibility"]["status"] == "skipped"
    assert stages["transfer_glossy"]["reason"] == "no glossy materials in the scene"
    text = run("info", path, check=0).stdout
    assert "visibility: skipped, no requested mode shoots rays" in text


@pytest.mark.parametrize("text,field", [
    ('{"envmap": {"procedural": "constant"}, "objects": [', "line 1"),     # not JSON
    (json.dumps({**SCENE, "prt": {"order": 31}}), "/prt/order"),
    (json.dumps({**SCENE, "prt": {"modes": ["shadowd"]}}), "/prt/modes/0"),
    (json.dumps({**SCENE, "materials": {"white": {"albedo": 1.0}}}), "/materials/white/albedo"),
    (json.dumps({**SCENE, "objects": [{"mesh": "missing.glb"}]}), "/objects/0/mesh"),
    (json.dumps({**SCENE, "objects": [{"primitive": "sphere", "params": {"radius": -1}}]}),
     "/objects/0/params/radius"),
])
def test_info_bad_scene(tmp_path, text, field):
    path = tmp_path / "bad.json"
    path.write_text(text)
    p = run("info", path)
    assert p.returncode == 1, p.stdout + p.stderr
    assert f"bad.json: {field}" in p.stderr
    err = json.loads(run("info", path, "--json").stdout)
    assert err["valid"] is False and err["error"]["field"].startswith(field)


def test_info_shipped_scenes():
    for scene in sorted((REPO / "assignments" / "scenes").glob("*.json")):
        p = run("info", scene)
        # The real scenes need `make models` / `make envmaps` (Debian packages, not shipped):
        # without them, info names the missing file and the target that brings it.
        missing = [a for a, target in (("models", "make models"), ("envmaps", "make envmaps"))
                   if f"assets/{a}/" in scene.read_text() and not any((REPO / "assets" / a).glob("*"))]
        if missing:
            assert p.returncode == 1 and "file not found" in p.stderr and "(run `make " in p.stderr, \
                f"{scene}: {p.stderr}"
        else:
            assert p.returncode == 0, f"{scene}: {p.stderr}"


# ---------------------------------------------------------------- sh-eval

def sh_bands012(d):
    """Real SH, CS phase, +Z polar axis: Sloan's hard-coded forms of bands 0-2."""
    x, y, z = d[:, 0], d[:, 1], d[:, 2]
    c0 = 0.5 * math.sqrt(1 / math.pi)
    c1 = math.sqrt(3 / (4 * math.pi))
    c2 = 0.5 * math.sqrt(15 / math.pi)
    c20 = 0.25 * math.sqrt(5 / math.pi)
    c22 = 0.25 * math.sqrt(15 / math.pi)
    return np.stack([np.full_like(x, c0), -c1 * y, c1 * z, -c1 * x,
                     c2 * x * y, -c2 * y * z, c20 * (3 * z * z - 1), -c2 * x * z,
                     c22 * (x * x - y * y)], axis=1)


def sh_eval(tmp_path, lmax, dirs, dtype=np.float64):
    np.save(tmp_path / "dirs.npy", np.asarray(dirs, dtype))
    run("sh-eval", "--lmax", lmax, "--dirs", tmp_path / "dirs.npy", "--out", tmp_path / "y.npy",
        check=0)
    return np.load(tmp_path / "y.npy")


# Double closed forms vs double recurrences: both are within a few ulps of the true value.
TOL_F64 = 1e-13


def test_sh_eval_check_values(tmp_path):
    # d = (1,2,3)/sqrt(14), values as published (agree with scipy to 1e-15).
    y = sh_eval(tmp_path, 2, [[1, 2, 3]])  # unnormalised on purpose: normalised inside
    expected = [0.282094791773878,
                -0.261169028265409, 0.391753542398113, -0.130584514132704,
                0.156078347227440, -0.468235041682320, 0.292863596305911,
                -0.234117520841160, -0.117058760420580]
    np.testing.assert_allclose(y[0], expected, rtol=0, atol=1e-14)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_sh_eval_bands012_closed_form(tmp_path, dtype):
    rng = np.random.default_rng(20240611)
    d = rng.normal(size=(500, 3)) * rng.uniform(0.1, 10, size=(500, 1))
    d = np.vstack([d, np.eye(3), -np.eye(3)])  # poles and axis points
    y = sh_eval(tmp_path, 2, d, dtype)
    assert y.dtype == np.float64 and y.shape == (506, 9)
    # Normalising float32 input: the program reads the float32 values exactly and normalises in
    # double, so compare against the same float32 values normalised in double.
    u = np.asarray(d, dtype).astype(np.float64)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    np.testing.assert_allclose(y, sh_bands012(u), rtol=0, atol=TOL_F64)


def real_sh_mpmath(l, m, d):
    import mpmath as mp
    mp.mp.dps = 30
    x, y, z = (mp.mpf(float(v)) for v in d)
    theta = mp.acos(z)
    phi = mp.atan2(y, x)
    c = mp.spherharm(l, abs(m), theta, phi)  # includes the Condon-Shortley phase
    if m == 0:
        return float(mp.re(c))
    return float(mp.sqrt(2) * (mp.re(c) if m > 0 else mp.im(c)))


def test_sh_eval_high_degree_against_mpmath(tmp_path):
    d = np.array([[0.3, -0.5, 0.81], [-0.9, 0.1, -0.2]])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    lmax = 60
    y = sh_eval(tmp_path, lmax, d)
    assert y.shape == (2, 61 * 61)
    for i in range(2):
        for l, m in [(1, 1), (10, -7), (30, 30), (45, -3), (60, 0), (60, -60), (59, 41)]:
            ref = real_sh_mpmath(l, m, d[i])
            # ≤3e-13 absolute in double to l = 200 (normalised recurrences); values are O(1).
            assert abs(y[i, l * (l + 1) + m] - ref) < 1e-12, (i, l, m, y[i, l * (l + 1) + m], ref)


def test_sh_eval_shapes(tmp_path):
    y = sh_eval(tmp_path, 0, np.zeros((0, 3)))
    assert y.shape == (0, 1) and y.dtype == np.float64
    y = sh_eval(tmp_path, 5, [[0, 0, 1]] * 3, np.float32)
    assert y.shape == (3, 36)


@pytest.mark.parametrize("row,bad", [(1, [0, 0, 0]), (2, [np.nan, 1, 0]), (0, [np.inf, 0, 0])])
def test_sh_eval_bad_rows(tmp_path, row, bad):
    d = np.ones((3, 3))
    d[row] = bad
    np.save(tmp_path / "dirs.npy", d)
    p = run("sh-eval", "--lmax", 2, "--dirs", tmp_path / "dirs.npy", "--out", tmp_path / "y.npy")
    assert p.returncode == 2, p.stderr
    assert f"row {row}" in p.stderr
    assert not (tmp_path / "y.npy").exists()


@pytest.mark.parametrize("array", [np.ones((4, 2)), np.ones(3), np.ones((2, 3), np.int32)])
def test_sh_eval_bad_arrays(tmp_path, array):
    np.save(tmp_path / "dirs.npy", array)
    p = run("sh-eval", "--lmax", 2, "--dirs", tmp_path / "dirs.npy", "--out", tmp_path / "y.npy")
    assert p.returncode == 2, p.stderr
    assert "dirs.npy" in p.stderr


# ---------------------------------------------------------------- rotate-light

def euler_xyz_deg(x, y, z):
    """R = Rz(z) · Ry(y) · Rx(x), right-handed, degrees (docs/conventions.md)."""
    a, b, c = np.radians([x, y, z])
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rz = np.array([[np.cos(c), -np.sin(c), 0], [np.sin(c), np.cos(c), 0], [0, 0, 1]])
    return rz @ ry @ rx


def delta_light(tmp_path, lmax, dirs):
    """A light whose channel c is the SH projection of a delta at dirs[c]: L_k = Y_k(dirs[c])."""
    y = sh_eval(tmp_path, lmax, dirs)          # [3, K]
    return np.ascontiguousarray(y.T)           # [K, 3]


def rotate_delta(tmp_path, binary):
    """A delta light at three directions (one per channel) rotated by the binary; returns the
    rotated light, the expected one (Y_k(R·d): rotating the environment by R moves a delta at d
    to R·d) and what the binary printed."""
    lmax = 4
    dirs = np.array([[0.2, 0.9, -0.3], [-0.7, 0.1, 0.7], [0.0, 0.0, 1.0]])
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    np.save(tmp_path / "light.npy", delta_light(tmp_path, lmax, dirs))
    angles = (30.0, -50.0, 110.0)
    R = euler_xyz_deg(*angles)
    expected = delta_light(tmp_path, lmax, dirs @ R.T)
    p = run("rotate-light", tmp_path / "light.npy", "--rotate-deg", ",".join(map(str, angles)),
            "--out", tmp_path / "rot.npy", binary=binary, check=0)
    rot = np.load(tmp_path / "rot.npy")
    assert rot.shape == expected.shape and rot.dtype == np.float64
    return rot, expected, p


def test_rotate_light_turns_a_delta(tmp_path):
    # An independent check of the whole rotation (every band up to lmax), with the reference's
    # bands 1-2 (Part 6) and the framework's others.
    if not PRTLAB_REF.exists():
        pytest.skip("no prtlab-ref in this build (student release)")
    rot, expected, _ = rotate_delta(tmp_path, PRTLAB_REF)
    # Ivanic-Ruedenberg in double at l ≤ 4: ~1e-15 per element; 1e-12 leaves room.
    np.testing.assert_allclose(rot, expected, rtol=0, atol=1e-12)


def test_rotate_light_bands_1_2_are_the_lessons_own(tmp_path):
    # The student binary rotates bands 1-2 with the student's Part 6 only: with the stub they
    # come out zero (and the TODO says so), while band 0 and bands 3-4 are the framework's.
    # There is no option to rotate bands 1-2 by the framework (it would be Part 6's answer).
    stub = lesson_is_stub("sh_rotation.cpp")
    rot, expected, p = rotate_delta(tmp_path, PRTLAB)
    np.testing.assert_allclose(rot[0], expected[0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(rot[9:], expected[9:], rtol=0, atol=1e-12)
    if stub:
        assert "TODO not implemented: rotate_sh_bands12" in p.stderr
        assert np.all(rot[1:9] == 0.0)
    p = run("rotate-light", tmp_path / "light.npy", "--rotate-deg", "0,0,0", "--out",
            tmp_path / "o.npy", "--framework")
    assert p.returncode == 2 and "--framework" in p.stderr


def test_rotate_light_bad_shape(tmp_path):
    np.save(tmp_path / "light.npy", np.ones((5, 3)))
    p = run("rotate-light", tmp_path / "light.npy", "--rotate-deg", "0,0,0",
            "--out", tmp_path / "o.npy")
    assert p.returncode == 2 and "light.npy" in p.stderr


# ---------------------------------------------------------------- precompute --memory-budget

def test_precompute_memory_budget_bad_values(tmp_path):
    scene = REPO / "assignments" / "scenes" / "open_box.json"
    p = run("precompute", str(scene), "--out", str(tmp_path / "d"), "--memory-budget", "lots")
    assert p.returncode == 2 and "--memory-budget" in p.stderr and "usage:" in p.stderr, p.stderr
    p = run("precompute", str(scene), "--out", str(tmp_path / "d"), "--modes", "interreflected",
            "--no-cache", "--memory-budget", "1K")
    assert p.returncode == 2, p.stderr
    assert "--memory-budget" in p.stderr and "needs at least" in p.stderr, p.stderr
    assert not (tmp_path / "d").exists()


def test_precompute_spills_in_chunks_with_the_same_bits(tmp_path):
    """A 5 MiB budget on open_box (4,231 vertices, 64 samples: records bounded by 900 B a
    vertex beside ~3.4 MiB of arrays) works in chunks and spills; the arrays are byte for byte
    those of a run with everything in memory, and nothing is left beside DIR. The reference
    lesson: the stubs' zeros would compare equal whatever the chunks did."""
    if not PRTLAB_REF.exists():
        pytest.skip("no prtlab-ref in this build (student release)")
    scene = REPO / "assignments" / "scenes" / "open_box.json"
    common = ["--modes", "shadowed,interreflected", "--samples", "64", "--bounces", "2", "--no-cache"]
    def ref(*args):
        return subprocess.run([str(PRTLAB_REF), *args], capture_output=True, text=True, timeout=600)
    a = ref("precompute", str(scene), "--out", str(tmp_path / "one"), *common, "--memory-budget", "1G")
    assert a.returncode == 0, a.stderr
    assert "1 chunk, records in memory" in a.stderr, a.stderr
    spill = tmp_path / "spill"
    spill.mkdir()
    b = ref("precompute", str(scene), "--out", str(spill / "many"), *common, "--memory-budget", "5M")
    assert b.returncode == 0, b.stderr
    assert "chunks of" in b.stderr and "spilled" in b.stderr, b.stderr
    assert "chunks, spilled" in b.stdout, b.stdout
    for name in ("transfer_shadowed.npy", "transfer_interreflected.npy"):
        assert (tmp_path / "one" / name).read_bytes() == (spill / "many" / name).read_bytes(), name
    t = np.load(spill / "many" / "transfer_interreflected.npy")
    assert np.abs(t).max() > 0 and np.all(np.isfinite(t))
    assert sorted(p.name for p in spill.iterdir()) == ["many"]
