"""Tests of `prtlab render` and `prtlab view` (docs/cli.md), run against the built binaries.

Binaries: $PRTLAB_BIN (student, default <build>/bin/prtlab) and prtlab-ref beside it (the
reference; tests needing it skip when it is absent, as in a student release). <build> is
$PRTLAB_BUILD, else <repo>/build. The transfer arrays come from `prtlab-ref precompute` of the
convex sphere scene (unshadowed only, no ray tracing: a second or two).

What is checked: byte-identical output for identical inputs; a clean run under the validation
layer; the student stub renders a black sphere with exactly one TODO warning; a vertex-count
the arrays of another scene are a clear input error (exit 2); the viewer draws frames and writes a screenshot
under xvfb-run, and draws float16 glossy matrices like float32 ones.
"""
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

REPO = Path(__file__).resolve().parents[3]
BUILD = Path(os.environ.get("PRTLAB_BUILD", REPO / "build"))
PRTLAB = Path(os.environ["PRTLAB_BIN"]) if os.environ.get("PRTLAB_BIN") else BUILD / "bin" / "prtlab"
PRTLAB_REF = PRTLAB.parent / "prtlab-ref"
SCENE = REPO / "assignments" / "scenes" / "sphere.json"

pytestmark = pytest.mark.vulkan


def run(exe, *args, check=None, env=None, prefix=()):
    if not exe.exists():
        pytest.skip(f"{exe} not built")
    p = subprocess.run([*prefix, str(exe), *map(str, args)], capture_output=True, text=True,
                       timeout=300, cwd=REPO, env=env)
    if check is not None:
        assert p.returncode == check, f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


@pytest.fixture(scope="module")
def prt_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("prt") / "sphere"
    run(PRTLAB_REF, "precompute", SCENE, "--out", out, "--modes", "unshadowed", "--no-cache", check=0)
    return out


def test_render_is_deterministic_and_validation_clean(prt_dir, tmp_path):
    for name in ("a", "b"):
        for ext in ("png", "exr"):
            run(PRTLAB_REF, "render", SCENE, "--prt", prt_dir, "--out", tmp_path / f"{name}.{ext}",
                "--width", 96, "--height", 64, "--light-rotation", "10,40,0", "--validate", check=0)
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    assert (tmp_path / "a.exr").read_bytes() == (tmp_path / "b.exr").read_bytes()
    img = np.asarray(Image.open(tmp_path / "a.png"))
    assert img.shape == (64, 96, 3)
    assert img[32, 48].max() > 40, "the sphere's centre should be lit"


def test_student_stub_renders_black_with_one_warning(prt_dir, tmp_path):
    stub = (REPO / "assignments" / "shaders" / "prt_diffuse.glsl").read_text()
    if "TODO(" not in stub:
        pytest.skip("assignments/shaders/prt_diffuse.glsl is already implemented")
    p = run(PRTLAB, "render", SCENE, "--prt", prt_dir, "--out", tmp_path / "s.png",
            "--width", 64, "--height", 64, check=0)
    assert p.stderr.count("TODO not implemented: prt_shade_diffuse") == 1, p.stderr
    assert "docs/handout.md#part-5" in p.stderr
    img = np.asarray(Image.open(tmp_path / "s.png"))
    assert img[32, 32].tolist() == [0, 0, 0]


def test_shader_dir_override_and_compile_error_location(prt_dir, tmp_path):
    bad = tmp_path / "shaders"
    bad.mkdir()
    (bad / "prt_diffuse.glsl").write_text(
        "vec3 prt_shade_diffuse(uint vertex, uint coeffs) {\n  return vec3(oops);\n}\n")
    env = dict(os.environ, PRTLAB_SHADER_DIR=str(bad))
    p = run(PRTLAB_REF, "render", SCENE, "--prt", prt_dir, "--out", tmp_path / "x.png", env=env)
    assert p.returncode == 2, p.stderr
    assert f"{bad}/prt_diffuse.glsl:2: error:" in p.stderr, p.stderr
    assert "oops" in p.stderr


def test_a_frame_that_never_ends_is_stopped_and_names_the_shader(prt_dir, tmp_path):
    # A GPU runs a loop whose counter never advances for ever. Before, every frame waited on
    # vkWaitForFences(UINT64_MAX), so `prtlab render` (and `make demo`) hung until killed and the
    # grader saw its step timeout only. Now the wait is bounded (render/gpu_wait.h): exit 3
    # naming the lesson's shader. lavapipe's compiler stops loops (the ++k forgotten ends after
    # 65 535 iterations, parts/shader.py's TEXT_STUCK; two nested loops of 60 000 finished in
    # 2 s too), so a frame of hours stands in for the hang: 60 000 iterations of 400 sin each
    # per vertex, ~1e11 for the sphere's 1 986 vertices. The subprocess limit only keeps a
    # regression from hanging the test run.
    bad = tmp_path / "shaders"
    bad.mkdir()
    body = "".join(f"    x = fract(sin(x) * 43758.5453 + {i}.0);\n" for i in range(400))
    (bad / "prt_diffuse.glsl").write_text(
        "vec3 prt_shade_diffuse(uint vertex, uint coeffs) {\n"
        "  float x = prt_transfer(vertex, 0u);\n"
        "  for (uint i = 0u; i < 60000u; ++i) {\n" + body + "  }\n  return vec3(x);\n}\n")
    env = dict(os.environ, PRTLAB_SHADER_DIR=str(bad), PRTLAB_GPU_TIMEOUT_S="2")
    if not PRTLAB_REF.exists():
        pytest.skip(f"{PRTLAB_REF} not built")
    try:
        p = subprocess.run([str(PRTLAB_REF), "render", str(SCENE), "--prt", str(prt_dir),
                            "--out", str(tmp_path / "x.png"), "--width", "32", "--height", "32"],
                           capture_output=True, text=True, timeout=120, cwd=REPO, env=env)
    except subprocess.TimeoutExpired:
        pytest.fail("prtlab render did not stop a frame that never ends")
    assert p.returncode == 3, p.stderr
    assert "the GPU did not finish a frame within 2 s (PRTLAB_GPU_TIMEOUT_S)" in p.stderr, p.stderr
    assert f"{bad}/prt_diffuse.glsl" in p.stderr and "++k" in p.stderr, p.stderr
    assert not (tmp_path / "x.png").exists()
    bad_env = dict(env, PRTLAB_GPU_TIMEOUT_S="soon")
    p = run(PRTLAB_REF, "render", SCENE, "--prt", prt_dir, "--out", tmp_path / "y.png", env=bad_env)
    assert p.returncode == 2 and "PRTLAB_GPU_TIMEOUT_S" in p.stderr, p.stderr


def test_another_scenes_arrays_are_an_input_error(prt_dir, tmp_path):
    # The DIR's meta.json records what it was computed from (prtdir/prt_dir.h): arrays of the
    # sphere are refused for the default scene before a vertex is compared.
    other = REPO / "assignments" / "scenes" / "default.json"
    p = run(PRTLAB_REF, "render", other, "--prt", prt_dir, "--out", tmp_path / "x.png")
    assert p.returncode == 2, p.stderr
    assert "scene_keys/mesh" in p.stderr and "another geometry" in p.stderr, p.stderr


def test_order_above_the_data_is_an_input_error(prt_dir, tmp_path):
    p = run(PRTLAB_REF, "render", SCENE, "--prt", prt_dir, "--out", tmp_path / "x.png",
            "--order", 5)
    assert p.returncode == 2 and "--order" in p.stderr, p.stderr


def test_an_image_larger_than_the_pixel_limit_is_a_usage_error(prt_dir, tmp_path):
    # Each side within 16384, the image not: before, lavapipe ran out of memory (exit 3).
    p = run(PRTLAB_REF, "render", SCENE, "--prt", prt_dir, "--out", tmp_path / "x.exr",
            "--width", 16384, "--height", 16384)
    assert p.returncode == 2, p.stderr
    assert "268435456 pixels" in p.stderr and "PRTLAB_MAX_IMAGE_PIXELS" in p.stderr, p.stderr
    assert not (tmp_path / "x.exr").exists()


@pytest.mark.display
def test_viewer_frames_and_screenshot(prt_dir, tmp_path):
    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run not installed (apt install xvfb)")
    shot = tmp_path / "view.png"
    run(PRTLAB_REF, "view", SCENE, "--prt", prt_dir, "--prt-ref", prt_dir, "--frames", 3,
        "--screenshot", shot, "--validate", check=0, prefix=("xvfb-run", "-a"))
    img = np.asarray(Image.open(shot))
    assert img.shape[2] == 3 and img.shape[0] > 0
    h, w = img.shape[:2]
    assert img[h // 2 + h // 8, w // 2].max() > 40, "the sphere should be visible below the panel"


@pytest.mark.display
def test_viewer_draws_float16_glossy_like_float32(tmp_path):
    """glossy.json with "glossy_precision": "float16" (docs/glossy.md#float16) in the viewer: the
    same picture as float32 below the panel. Tolerance 2 sRGB levels: the rounding bound measured
    for this scene is 2.9e-4 of the brightest pixel, about 1/14 of a level at full scale; the
    sRGB curve's slope near black (12.92) and one rounding step per image can make that 1–2."""
    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run not installed (apt install xvfb)")
    import json

    scene = json.loads((REPO / "assignments" / "scenes" / "glossy.json").read_text())
    shots = {}
    for precision in ("float32", "float16"):
        scene.setdefault("prt", {})["glossy_precision"] = precision
        path = tmp_path / f"glossy_{precision}.json"
        path.write_text(json.dumps(scene))
        prt = tmp_path / precision
        run(PRTLAB_REF, "precompute", path, "--out", prt, "--modes", "unshadowed", "--no-cache",
            check=0)
        dtype = np.load(prt / "transfer_glossy_unshadowed.npy").dtype
        assert dtype == (np.float16 if precision == "float16" else np.float32)
        shots[precision] = tmp_path / f"{precision}.png"
        run(PRTLAB_REF, "view", path, "--prt", prt, "--frames", 3, "--screenshot",
            shots[precision], "--validate", check=0, prefix=("xvfb-run", "-a"))
    a, b = (np.asarray(Image.open(shots[p])).astype(int) for p in ("float32", "float16"))
    h = a.shape[0]
    below_panel = slice(h // 2 + h // 8, None)  # as in the other viewer tests
    assert a[below_panel].max() > 40, "the glossy sphere should be lit"
    assert np.abs(a[below_panel] - b[below_panel]).max() <= 2


@pytest.fixture(scope="module")
def sun_scene(tmp_path_factory):
    """The sphere scene under the default scene's procedural sky with its 4° sun, with
    "lights": 1 (docs/hybrid.md): precompute writes lights.npy and light_residual.npy; and with
    "lights": 0: plain PRT, no such files. Returns (scene with lights, scene without, DIR with
    lights, DIR without)."""
    import json

    d = tmp_path_factory.mktemp("sun")
    scene = json.loads(SCENE.read_text())
    scene["envmap"] = json.loads((REPO / "assignments" / "scenes" / "default.json").read_text())["envmap"]
    scene["prt"]["lights"] = 0
    plain = d / "sun_plain.json"
    plain.write_text(json.dumps(scene))
    scene["prt"]["lights"] = 1
    lit = d / "sun_lights.json"
    lit.write_text(json.dumps(scene))
    for path, out in ((plain, d / "plain"), (lit, d / "lit")):
        run(PRTLAB_REF, "precompute", path, "--out", out, "--modes", "unshadowed", "--no-cache",
            check=0)
    assert (d / "lit" / "lights.npy").exists() and not (d / "plain" / "lights.npy").exists()
    return lit, plain, d / "lit", d / "plain"


def test_prt_render_is_the_same_bytes_with_or_without_lights(sun_scene, tmp_path):
    """A DIR with lights renders --shading prt (the default) exactly as one without: the
    hybrid's pass is not drawn and changes nothing (cmp)."""
    lit, plain, lit_dir, plain_dir = sun_scene
    run(PRTLAB_REF, "render", plain, "--prt", plain_dir, "--out", tmp_path / "plain.exr",
        "--width", 96, "--height", 64, "--validate", check=0)
    run(PRTLAB_REF, "render", lit, "--prt", lit_dir, "--out", tmp_path / "lit.exr",
        "--width", 96, "--height", 64, "--validate", check=0)
    assert (tmp_path / "plain.exr").read_bytes() == (tmp_path / "lit.exr").read_bytes()


def test_hybrid_and_lights_render_validation_clean(sun_scene, tmp_path):
    lit, _, lit_dir, _ = sun_scene
    imgs = {}
    for shading in ("prt", "hybrid", "lights"):
        out = tmp_path / f"{shading}.png"
        run(PRTLAB_REF, "render", lit, "--prt", lit_dir, "--out", out, "--shading", shading,
            "--width", 96, "--height", 64, "--light-rotation", "0,180,0", "--validate", check=0)
        imgs[shading] = np.asarray(Image.open(out)).astype(int)
    centre = (32, 48)
    # The sun (lights.npy: z < 0, behind the sphere) turned by 180° about +Y to face the camera.
    assert imgs["lights"][centre].max() > 20, "the sun lights the sphere's front"
    assert np.abs(imgs["hybrid"] - imgs["prt"]).max() > 0, "the hybrid is another image"
    # Lights only has no environment term: darker than the hybrid on the lit sphere.
    assert imgs["lights"][centre].sum() <= imgs["hybrid"][centre].sum()


def test_hybrid_without_lights_is_an_input_error(prt_dir, tmp_path):
    p = run(PRTLAB_REF, "render", SCENE, "--prt", prt_dir, "--out", tmp_path / "x.png",
            "--shading", "hybrid", check=2)
    assert "lights.npy" in p.stderr and "no lights extracted" in p.stderr
    p = run(PRTLAB_REF, "render", SCENE, "--prt", prt_dir, "--out", tmp_path / "x.png",
            "--shading", "shadowmap", check=None)
    assert p.returncode != 0 and "prt, hybrid or lights" in p.stderr


def test_viewer_hybrid_frames_validation_clean(sun_scene, tmp_path):
    """The viewer's toggle started from --shading: hybrid and lights-only frames draw under the
    validation layer, and lights-only is another picture than PRT only (the sun turned to face
    the camera by the scene's light rotation)."""
    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run not installed (apt install xvfb)")
    import json

    lit, _, lit_dir, _ = sun_scene
    scene = json.loads(lit.read_text())
    scene["render"] = {"light_rotation_deg": [0, 180, 0]}
    turned = tmp_path / "turned.json"
    turned.write_text(json.dumps(scene))
    shots = {}
    for shading in ("prt", "hybrid", "lights"):
        shots[shading] = tmp_path / f"{shading}.png"
        run(PRTLAB_REF, "view", turned, "--prt", lit_dir, "--shading", shading, "--frames", 3,
            "--screenshot", shots[shading], "--validate", check=0, prefix=("xvfb-run", "-a"))
    img = {k: np.asarray(Image.open(v)).astype(int) for k, v in shots.items()}
    h, w = img["hybrid"].shape[:2]
    below = (h // 2 + h // 8, w // 2)
    assert img["hybrid"][below].max() > 40, "the sphere should be visible below the panel"
    assert np.abs(img["lights"][h // 2:] - img["prt"][h // 2:]).max() > 20


def test_viewer_picks_up_lights_from_a_new_precompute_run(sun_scene, tmp_path):
    """The viewer re-reads the lights with the rest of --prt (hybrid_lights.h): started on a DIR
    without lights (lights-only shading falls back to PRT only), then a precompute run with the
    sun swapped in while it runs, the first frame after the reload is the lights-only picture a
    viewer started on that DIR draws. Before the fix the lights were read once, at the first
    load, and the frame after the reload stayed PRT only."""
    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run not installed (apt install xvfb)")
    import ctypes
    import json
    import time

    lit, _, lit_dir, plain_dir = sun_scene
    scene = json.loads(lit.read_text())
    scene["render"] = {"light_rotation_deg": [0, 180, 0]}  # the sun faces the camera
    turned = tmp_path / "turned.json"
    turned.write_text(json.dumps(scene))
    fresh = tmp_path / "fresh.png"
    run(PRTLAB_REF, "view", turned, "--prt", lit_dir, "--shading", "lights", "--frames", 3,
        "--screenshot", fresh, "--validate", check=0, prefix=("xvfb-run", "-a"))

    prt = tmp_path / "prt"
    shutil.copytree(plain_dir, prt)
    before, after, log = tmp_path / "before.png", tmp_path / "after.png", tmp_path / "stderr.txt"
    with open(log, "w") as err:
        proc = subprocess.Popen(
            ["xvfb-run", "-a", str(PRTLAB_REF), "view", str(turned), "--prt", str(prt),
             "--shading", "lights", "--frames", "3", "--screenshot", str(before),
             "--screenshot-after-reload", str(after), "--validate"],
            cwd=REPO, stdout=subprocess.DEVNULL, stderr=err)
    try:
        deadline = time.monotonic() + 120
        while not before.exists() or f"wrote {before}" not in log.read_text():
            assert proc.poll() is None, f"viewer exited {proc.returncode}:\n{log.read_text()}"
            assert time.monotonic() < deadline, log.read_text()
            time.sleep(0.1)
        # What precompute does (prtdir/prt_dir.h): the new DIR built beside the old one, mtimes
        # past the old ones, swapped in with one renameat2(RENAME_EXCHANGE).
        staging = tmp_path / ".prt.new"
        shutil.copytree(lit_dir, staging)
        mtime_ns = time.time_ns() + 10 * 10**9
        for f in staging.iterdir():
            os.utime(f, ns=(mtime_ns, mtime_ns))
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.renameat2(-100, bytes(staging), -100, bytes(prt), 2) != 0:  # AT_FDCWD, EXCHANGE
            raise OSError(ctypes.get_errno(), "renameat2")
        rc = proc.wait(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert rc == 0, log.read_text()
    a, b, c = (np.asarray(Image.open(p)).astype(int) for p in (before, after, fresh))
    h = a.shape[0]
    below = slice(h // 2 + h // 8, None)  # below the panel, as in the other viewer tests
    assert np.abs(c[below] - a[below]).max() > 20, "before the run: PRT only, not the lights"
    assert np.abs(b[below] - c[below]).max() <= 2, "after it: the new DIR's lights"
