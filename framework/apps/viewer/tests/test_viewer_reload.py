"""Shader hot reload in `prtlab view` (docs/cli.md, "view details"), run against the built binary.

The viewer runs in the background under xvfb-run with the lesson shader directory pointed at a
copy ($PRTLAB_SHADER_DIR). After its --frames screenshot the test saves a prt_diffuse.glsl that
does not compile, then one that returns pure red; --screenshot-after-reload captures the first
frame drawn after a reload compiles.

What is checked: --screenshot-after-reload without a first screenshot is a usage error; the
compile error is printed once and the viewer keeps running; the first
screenshot shows the PRT shading (grey: a white sphere under the achromatic studio light) and the
second the red shader on exactly the pixels inside the sphere's silhouette, derived from the
camera below, with the background unchanged. Binaries and build dir as in
framework/render/tests/test_render_cli.py.
"""
import ctypes
import hashlib
import json
import math
import os
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

REPO = Path(__file__).resolve().parents[4]
BUILD = Path(os.environ.get("PRTLAB_BUILD", REPO / "build"))
PRTLAB = Path(os.environ.get("PRTLAB_BIN") or BUILD / "bin" / "prtlab")
PRTLAB_REF = PRTLAB.parent / "prtlab-ref"
SCENE = REPO / "assignments" / "scenes" / "sphere.json"
# sphere.json's camera and object: eye (0, 0.5, 3.6) looking at the unit sphere's centre, fov 40°.
EYE_DISTANCE = math.hypot(0.5, 3.6)
SPHERE_RADIUS = 1.0
FOV_DEG = 40.0

BROKEN_SHADER = "vec3 prt_shade_diffuse(uint vertex, uint coeffs) {\n  return vec3(oops);\n}\n"
# 64 saturates the sRGB swapchain for any exposure above −6 stops (sphere.json has 0): R = 255.
RED_SHADER = "vec3 prt_shade_diffuse(uint vertex, uint coeffs) {\n  return vec3(64, 0, 0);\n}\n"

# Longest wait for one step of the viewer (start-up to the first screenshot, a reload): generous
# for lavapipe on a loaded 2-core machine; the viewer itself gives up on a reload after 60 s.
STEP_TIMEOUT_S = 120

@pytest.fixture(scope="module")
def prt_dir(tmp_path_factory):
    if not PRTLAB_REF.exists():
        pytest.skip(f"{PRTLAB_REF} not built")
    out = tmp_path_factory.mktemp("prt") / "sphere"
    subprocess.run([str(PRTLAB_REF), "precompute", str(SCENE), "--out", str(out), "--modes",
                    "unshadowed", "--no-cache"], check=True, capture_output=True, cwd=REPO)
    return out


def save_shader(path, text, after_ns):
    """Replaces `path` atomically (the viewer never compiles half a file) with an mtime well past
    `after_ns`, so that the viewer's mtime poll sees a change whatever the file system's
    timestamp granularity. Returns the new mtime."""
    tmp = path.with_suffix(".tmp")
    tmp.write_text(text)
    mtime_ns = after_ns + 10 * 10**9
    os.utime(tmp, ns=(mtime_ns, mtime_ns))
    os.replace(tmp, path)
    return mtime_ns


def wait_for(proc, log, needle):
    """Waits until the viewer's stderr (`log`) contains `needle`; fails if it exits first."""
    deadline = time.monotonic() + STEP_TIMEOUT_S
    while needle not in log.read_text():
        if proc.poll() is not None:
            pytest.fail(f"viewer exited {proc.returncode} before printing {needle!r}:\n"
                        f"{log.read_text()}")
        if time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"no {needle!r} after {STEP_TIMEOUT_S} s:\n{log.read_text()}")
        time.sleep(0.1)


def silhouette_masks(h, w, margin_px):
    """(inside, outside) pixel masks of the sphere's silhouette, each `margin_px` away from it.
    The camera looks at the sphere's centre, so the silhouette is a circle about the image centre
    whose radius is f·tan α, sin α = radius / distance, f = (h/2) / tan(fov/2) (vertical fov)."""
    alpha = math.asin(SPHERE_RADIUS / EYE_DISTANCE)
    radius_px = (h / 2) * math.tan(alpha) / math.tan(math.radians(FOV_DEG) / 2)
    y, x = np.mgrid[0:h, 0:w] + 0.5  # pixel centres
    r = np.hypot(x - w / 2, y - h / 2)
    return r < radius_px - margin_px, r > radius_px + margin_px


def view_and_edit(prt, tmp_path, edit, env=None):
    """Runs the viewer on sphere.json with --prt `prt` under xvfb-run (--validate), calls
    edit(proc, stderr_log) once the --frames screenshot is written, and waits for the viewer to
    write the --screenshot-after-reload one and exit 0. Returns (before, after, stderr) with
    the screenshots as int arrays."""
    before, after, log = tmp_path / "before.png", tmp_path / "after.png", tmp_path / "stderr.txt"
    with open(log, "w") as err:
        proc = subprocess.Popen(
            ["xvfb-run", "-a", str(PRTLAB_REF), "view", str(SCENE), "--prt", str(prt),
             "--frames", "3", "--screenshot", str(before), "--screenshot-after-reload", str(after),
             "--validate"], cwd=REPO, env=env, stdout=subprocess.DEVNULL, stderr=err)
    try:
        wait_for(proc, log, f"wrote {before}")
        edit(proc, log)
        rc = proc.wait(timeout=STEP_TIMEOUT_S)
    finally:
        if proc.poll() is None:
            proc.kill()
    stderr = log.read_text()
    assert rc == 0, f"exit {rc}\n{stderr}"
    return (np.asarray(Image.open(before)).astype(int), np.asarray(Image.open(after)).astype(int),
            stderr)


def masks_below_panel(h, w):
    """silhouette_masks 3 px from the analytic circle — the 64×32 tessellation's silhouette lies
    at most 1 − cos(π/64) ≈ 0.1 % (0.2 px) inside it, plus a pixel of rasterisation — restricted
    to the rows below the ImGui panel (top left, its height set by its text), which ends above
    the lower 3/8 of the window (the same assumption as test_render_cli.py's viewer test)."""
    inside, outside = silhouette_masks(h, w, margin_px=3)
    below_panel = np.zeros((h, w), bool)
    below_panel[h // 2 + h // 8:] = True
    return inside & below_panel, outside & below_panel


@pytest.mark.vulkan
@pytest.mark.display
def test_shader_hot_reload_survives_a_compile_error_and_shows_the_new_shader(prt_dir, tmp_path):
    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run not installed (apt install xvfb)")
    lesson = REPO / "reference" / "shaders"
    shaders = tmp_path / "shaders"
    shutil.copytree(lesson, shaders)
    shader = shaders / "prt_diffuse.glsl"
    error = f"prtlab view: {shader}:2: error:"  # one report (glslang's log has two lines)

    def edit(proc, log):
        mtime = save_shader(shader, BROKEN_SHADER, shader.stat().st_mtime_ns)
        wait_for(proc, log, error)
        # Let the viewer draw frames in the error state: a viewer that retried the compile every
        # frame would print the error again meanwhile.
        time.sleep(1.0)
        save_shader(shader, RED_SHADER, mtime)

    a, b, stderr = view_and_edit(prt_dir, tmp_path, edit,
                                 env=dict(os.environ, PRTLAB_SHADER_DIR=str(shaders)))
    assert stderr.count(error) == 1, stderr
    assert "oops" in stderr

    assert a.shape == b.shape and a.shape[2] == 3
    h, w = a.shape[:2]
    inside, outside = masks_below_panel(h, w)
    assert inside.sum() > 1000 and outside.sum() > 1000

    sphere_a, sphere_b = a[inside], b[inside]
    # Before: PRT shading of a white sphere under the achromatic studio light — grey (the three
    # channels share T and the light is equal per channel; 1 for sRGB rounding) and lit.
    assert np.abs(sphere_a - sphere_a[:, :1]).max() <= 1, "PRT shading of a grey scene is grey"
    assert sphere_a.mean() > 20, "the sphere should be lit before the reload"
    # After: the red shader on every sphere pixel; the sky outside the silhouette is unchanged.
    assert (sphere_b == [255, 0, 0]).all(), np.unique(sphere_b.reshape(-1, 3), axis=0)[:8]
    assert (b[outside] == a[outside]).all(), "only the mesh should change with the shader"


def test_screenshot_after_reload_needs_the_first_screenshot(tmp_path):
    if not PRTLAB_REF.exists():
        pytest.skip(f"{PRTLAB_REF} not built")
    p = subprocess.run([str(PRTLAB_REF), "view", str(SCENE), "--frames", "3",
                        "--screenshot-after-reload", str(tmp_path / "after.png")],
                       capture_output=True, text=True, cwd=REPO, timeout=60)
    assert p.returncode == 2, p.stderr
    assert "--screenshot-after-reload FILE2.png needs --frames N --screenshot FILE.png" in p.stderr


def save_npy(path, array, after_ns):
    """np.save into a temporary file, then one rename, with an mtime well past `after_ns` as in
    save_shader. Not a new generation: meta.json still records the old file's SHA-256."""
    tmp = path.with_name(path.stem + ".tmp.npy")
    np.save(tmp, array)
    mtime_ns = after_ns + 10 * 10**9
    os.utime(tmp, ns=(mtime_ns, mtime_ns))
    os.replace(tmp, path)
    return mtime_ns


def publish_generation(prt, name, array, after_ns):
    """What precompute does (prtdir/prt_dir.h), from Python: DIR with `name` replaced by `array`
    and meta.json listing its SHA-256, built beside DIR and swapped in with one
    renameat2(RENAME_EXCHANGE) — the viewer never sees half of it. mtimes well past after_ns."""
    staging = prt.with_name("." + prt.name + ".new-test")
    shutil.rmtree(staging, ignore_errors=True)
    shutil.copytree(prt, staging)
    np.save(staging / name, array)
    meta = json.loads((staging / "meta.json").read_text())
    data = (staging / name).read_bytes()
    meta["files"][name].update({"sha256": hashlib.sha256(data).hexdigest(), "bytes": len(data),
                                "shape": list(array.shape)})
    (staging / "meta.json").write_text(json.dumps(meta, indent=2))
    mtime_ns = after_ns + 10 * 10**9
    for f in staging.iterdir():
        os.utime(f, ns=(mtime_ns, mtime_ns))
    libc = ctypes.CDLL(None, use_errno=True)
    AT_FDCWD, RENAME_EXCHANGE = -100, 2
    if libc.renameat2(AT_FDCWD, bytes(staging), AT_FDCWD, bytes(prt), RENAME_EXCHANGE) != 0:
        raise OSError(ctypes.get_errno(), "renameat2")
    shutil.rmtree(staging)
    return mtime_ns


@pytest.mark.vulkan
@pytest.mark.display
def test_new_prt_arrays_are_picked_up_and_bad_ones_reported_once(prt_dir, tmp_path):
    """A new precompute run into --prt shows up without a key press. Arrays that are not the
    published generation (here: a transfer one vertex short written over the old one, which
    meta.json does not record) are reported once and the old ones stay on screen; a new
    generation with a zero transfer then renders the sphere exactly black (B = Σ T·L = 0) with
    the sky unchanged."""
    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run not installed (apt install xvfb)")
    prt = tmp_path / "prt"
    shutil.copytree(prt_dir, prt)
    transfer = prt / "transfer_unshadowed.npy"
    t = np.load(transfer)

    def edit(proc, log):
        mtime = save_npy(transfer, t[:-1], transfer.stat().st_mtime_ns)
        wait_for(proc, log, f"prtlab view: {transfer}")
        time.sleep(1.0)  # frames in the error state: a viewer re-reading every frame would repeat it
        publish_generation(prt, transfer.name, np.zeros_like(t), mtime)

    a, b, stderr = view_and_edit(prt, tmp_path, edit)
    assert stderr.count(f"prtlab view: {transfer}") == 1, stderr
    h, w = a.shape[:2]
    inside, outside = masks_below_panel(h, w)
    assert a[inside].mean() > 20, "the sphere should be lit before the new arrays"
    assert (b[inside] == 0).all(), np.unique(b[inside].reshape(-1, 3), axis=0)[:8]
    assert (b[outside] == a[outside]).all(), "only the mesh should change with the transfer"


@pytest.mark.vulkan
@pytest.mark.display
def test_a_frame_that_never_ends_stops_the_viewer_naming_the_shader(prt_dir, tmp_path):
    """The viewer waited for each frame without a bound (vkWaitForFences(UINT64_MAX)): a saved
    shader whose loop never ends froze its window for good. Now it stops after
    PRTLAB_GPU_TIMEOUT_S with exit 3 naming the shader, as `prtlab render` does
    (render/tests/test_render_cli.py: the same frame of hours stands in for the hang, since
    lavapipe ends a loop without ++k after 65 535 rounds)."""
    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run not installed (apt install xvfb)")
    shaders = tmp_path / "shaders"
    shutil.copytree(REPO / "reference" / "shaders", shaders)
    body = "".join(f"    x = fract(sin(x) * 43758.5453 + {i}.0);\n" for i in range(400))
    (shaders / "prt_diffuse.glsl").write_text(
        "vec3 prt_shade_diffuse(uint vertex, uint coeffs) {\n"
        "  float x = prt_transfer(vertex, 0u);\n"
        "  for (uint i = 0u; i < 60000u; ++i) {\n" + body + "  }\n  return vec3(x);\n}\n")
    env = dict(os.environ, PRTLAB_SHADER_DIR=str(shaders), PRTLAB_GPU_TIMEOUT_S="2")
    try:
        p = subprocess.run(["xvfb-run", "-a", str(PRTLAB_REF), "view", str(SCENE), "--prt",
                            str(prt_dir), "--frames", "3", "--screenshot",
                            str(tmp_path / "shot.png")], capture_output=True, text=True,
                           cwd=REPO, env=env, timeout=STEP_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        pytest.fail("prtlab view did not stop a frame that never ends")
    assert p.returncode == 3, p.stderr
    assert "the GPU did not finish a frame within 2 s (PRTLAB_GPU_TIMEOUT_S)" in p.stderr, p.stderr
    assert f"{shaders}/prt_diffuse.glsl" in p.stderr, p.stderr
