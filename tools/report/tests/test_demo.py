"""`prtlab demo`: --list, two cheap demos, the gallery, and a colour check of the SH basis
figure derived from conventions.md (lat-long centre looks down -Z; Y_1^0 = 0.4886 z, so the
centre of the l = 1, m = 0 tile is negative = blue and its left/right edges (+Z) are red).

The scene demos (shadowing, brute-vs-prt, light-rotation) are drawn by the headless Vulkan
renderer where a device opens (lavapipe is enough): their captions must say so, the shadowing
images are checked against the scene's geometry (contact shadow, unoccluded floor), and every
Vulkan image is compared with the CPU rasteriser's image of the same data (the demo run again
with PRTLAB_VK_DEVICE matching no device, which is also the fallback's test)."""
import json
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]
NAMES = ["sh-basis", "envmap-orders", "irradiance", "filtering", "shadowing", "brute-vs-prt", "light-rotation",
         "hybrid-shadow", "shadow-map-cost"]
SCENE = REPO / "assignments" / "scenes" / "default.json"
NO_DEVICE = "no-such-vulkan-device"  # PRTLAB_VK_DEVICE that matches nothing: the CPU fallback


@pytest.fixture
def run(prtlab_exe):
    """run(*args, env=None): `prtlab demo ARGS` (the binary from conftest.py), output captured;
    env: extra environment variables."""
    def _run(*args, env=None):
        return subprocess.run([str(prtlab_exe), "demo", *map(str, args)], capture_output=True, text=True,
                              timeout=120, cwd=REPO, env={**os.environ, **(env or {})})
    return _run


def test_list(run):
    p = run("--list")
    assert p.returncode == 0
    assert [line.split()[0] for line in p.stdout.splitlines()] == NAMES


def test_unknown_demo_is_bad_input(run, tmp_path):
    p = run("nope", "--out", tmp_path)
    assert p.returncode == 2
    assert "unknown demo" in p.stderr and "sh-basis" in p.stderr


def test_sh_basis_and_irradiance(run, tmp_path):
    p = run("sh-basis", "--out", tmp_path)
    assert p.returncode == 0, p.stderr
    p = run("irradiance", "--out", tmp_path)
    assert p.returncode == 0, p.stderr
    html = (tmp_path / "index.html").read_text()
    assert "irradiance_order2.png" in html and "relative RMS error" in html
    for f in ["irradiance_exact.png", "irradiance_order0.png", "irradiance_order1.png", "irradiance_order2.png"]:
        assert (tmp_path / f).stat().st_size > 100
    Image = pytest.importorskip("PIL.Image")
    img = Image.open(tmp_path / "sh_basis.png").convert("RGB")
    tw, th, pad, L = 96, 48, 4, 4
    x0, y0 = (0 + L) * (tw + pad) + pad // 2, 1 * (th + pad) + pad // 2  # tile l = 1, m = 0
    r, g, b = img.getpixel((x0 + tw // 2, y0 + th // 2))
    assert b > r + 40, (r, g, b)  # -Z: negative, blue
    r, g, b = img.getpixel((x0 + 1, y0 + th // 2))
    assert r > b + 40, (r, g, b)  # +Z: positive, red
    r, g, b = img.getpixel((L * (tw + pad) + pad // 2 + 5, pad // 2 + 5))  # Y00 > 0 everywhere
    assert r > b + 40


# ---- scene demos: Vulkan vs CPU rasteriser -------------------------------------------------

@pytest.fixture(scope="module")
def vulkan_device(prtlab_exe, tmp_path_factory):
    """The device name `prtlab render` opens (a background-only 8x8 frame, as
    framework/render/tests/test_render_cli.py renders: no --prt needed); skip with its error
    when it cannot open one."""
    out = tmp_path_factory.mktemp("probe") / "bg.png"
    p = subprocess.run([str(prtlab_exe), "render", str(SCENE), "--background-only", "--out", str(out),
                        "--width", "8", "--height", "8"], capture_output=True, text=True, timeout=120, cwd=REPO)
    if p.returncode != 0:
        pytest.skip(f"`prtlab render` opens no Vulkan device: {p.stderr.strip()}")
    m = re.search(r"\(\d+x\d+, (.*)\)\s*$", p.stderr)  # "wrote OUT (8x8, DEVICE)", cmd_render.cpp
    assert m, p.stderr
    return m.group(1)


def caption(stdout, name):
    line = next(line for line in stdout.splitlines() if line.startswith(name + " "))
    return line


def linear(path):
    """PNG -> linear RGB in [0, 1] (inverse of the sRGB encoding of image/tonemap.h)."""
    from PIL import Image
    c = np.asarray(Image.open(path).convert("RGB"), dtype=np.float64) / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


class DefaultView:
    """The demo camera (default.json, pixel centres as render/camera.h states) and the scene's
    analytic geometry: the ball (sphere, centre and radius from the scene) and the floor
    (square plane y = 0 of side `size`)."""

    def __init__(self, width, height):
        s = json.loads(SCENE.read_text())
        cam = s["camera"]
        self.eye, target, up = (np.array(cam[k], float) for k in ("eye", "target", "up"))
        self.f = (target - self.eye) / np.linalg.norm(target - self.eye)
        self.r = np.cross(self.f, up) / np.linalg.norm(np.cross(self.f, up))
        self.u = np.cross(self.r, self.f)
        self.th, self.W, self.H = np.tan(np.radians(cam["fov_deg"] / 2)), width, height
        objs = {o["name"]: o for o in s["objects"]}
        self.centre = np.array(objs["ball"]["transform"]["translate"], float)
        self.radius = objs["ball"]["params"]["radius"]
        self.half = objs["floor"]["params"]["size"] / 2

    def pixel(self, p):
        """(x, y) pixel of world point p (floats; pixel centres at integers)."""
        d = np.asarray(p, float) - self.eye
        z = d @ self.f
        return ((d @ self.r) / z / (self.th * self.W / self.H) + 1) / 2 * self.W - 0.5, \
               (1 - (d @ self.u) / z / self.th) / 2 * self.H - 0.5

    def ball_t(self, origin, d):
        """Distance along the unit rays d (..., 3) from origin to the ball, inf where they miss."""
        oc = origin - self.centre
        b, c = d @ oc, oc @ oc - self.radius ** 2
        disc = b * b - c
        t = -b - np.sqrt(np.maximum(disc, 0))
        return np.where((disc > 0) & (t > 0), t, np.inf)

    def visible(self, p):
        """The camera sees world point p: the ball is not in front of it."""
        t = np.linalg.norm(p - self.eye)
        return bool(self.ball_t(self.eye, (p - self.eye) / t) >= t)

    def labels(self):
        """Per pixel centre: 0 background, 1 floor, 2 ball (first hit)."""
        x, y = np.meshgrid(np.arange(self.W) + 0.5, np.arange(self.H) + 0.5)
        sx = (2 * x / self.W - 1) * self.th * self.W / self.H
        sy = (1 - 2 * y / self.H) * self.th
        d = self.f + sx[..., None] * self.r + sy[..., None] * self.u
        d /= np.linalg.norm(d, axis=-1, keepdims=True)
        with np.errstate(divide="ignore"):
            t_floor = np.where(d[..., 1] < 0, -self.eye[1] / d[..., 1], np.inf)
        q = self.eye + np.where(np.isfinite(t_floor), t_floor, 0)[..., None] * d
        on_floor = np.isfinite(t_floor) & (np.abs(q[..., 0]) <= self.half) & (np.abs(q[..., 2]) <= self.half)
        t_ball = self.ball_t(self.eye, d)
        return np.where(t_ball < np.where(on_floor, t_floor, np.inf), 2, np.where(on_floor, 1, 0))


def interior(lab):
    """Pixels whose 3x3 neighbourhood has one label: away from every silhouette (ball/floor,
    floor/sky), where the tessellated sphere (64x32, sag r(1 - cos(pi/64)) = 0.1% of r: well
    under a pixel) and the pixel-centre rules of rasteriser and ray tracer cannot disagree."""
    H, W = lab.shape
    same = np.ones_like(lab, bool)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            sh = np.full_like(lab, -1)
            sh[max(dy, 0):H + min(dy, 0), max(dx, 0):W + min(dx, 0)] = \
                lab[max(-dy, 0):H + min(-dy, 0), max(-dx, 0):W + min(-dx, 0)]
            same &= sh == lab
    return same


def assert_same_image(vk_png, cpu_png, mask):
    """Vulkan vs CPU rasteriser of the same data, in 8-bit codes over `mask` (covered pixels).
    Both evaluate B = sum_k T_k L_k with T interpolated at the same pixel centres (Gouraud
    interpolation of the per-vertex dot product is the same sum: it is linear in T) and are
    written with the same exposure, so they differ only by float32 vs double rounding (~1e-6
    relative): at most 1 code where a value straddles a rounding boundary. The median is the
    robust statistic (a pixel-centre tie on an edge cannot move it); the tail bound allows 1% of
    the pixels more than 2 codes apart for such ties."""
    from PIL import Image
    a = np.asarray(Image.open(vk_png).convert("RGB"), dtype=int)
    b = np.asarray(Image.open(cpu_png).convert("RGB"), dtype=int)
    assert a.shape == b.shape
    d = np.abs(a - b).max(axis=2)[mask]
    assert mask.sum() > 0.3 * mask.size, "the mask should cover most of the view"
    assert np.median(d) <= 1, (vk_png, np.median(d))
    assert (d > 2).mean() <= 0.01, (vk_png, (d > 2).mean())


@pytest.fixture(scope="module")
def scene_demos(prtlab_exe, vulkan_device, tmp_path_factory):
    """The three scene demos run twice: drawn by Vulkan ("vk") and, with PRTLAB_VK_DEVICE matching
    no device, by the CPU rasteriser ("cpu"). {key: (dir, stdout)}."""
    out = {}
    for key, env in (("vk", {}), ("cpu", {"PRTLAB_VK_DEVICE": NO_DEVICE})):
        d, stdout = tmp_path_factory.mktemp(key), ""
        for name in ("shadowing", "brute-vs-prt", "light-rotation"):
            p = subprocess.run([str(prtlab_exe), "demo", name, "--out", str(d)], capture_output=True, text=True,
                               timeout=120, cwd=REPO, env={**os.environ, **env})
            assert p.returncode == 0, p.stderr
            stdout += p.stdout
        out[key] = (d, stdout)
    return out


@pytest.mark.vulkan
def test_scene_demo_captions_say_who_drew(scene_demos, vulkan_device):
    vk, cpu = scene_demos["vk"][1], scene_demos["cpu"][1]
    for name in ("shadowing", "brute-vs-prt", "light-rotation"):
        assert f"drawn by: Vulkan ({vulkan_device}" in caption(vk, name), caption(vk, name)
        c = caption(cpu, name)
        assert "drawn by: CPU rasteriser" in c, c
        assert NO_DEVICE in c, c  # the reason names why no device opened
    bvp = caption(vk, "brute-vs-prt")
    assert "ms per frame" in bvp and "CPU rasteriser: the brute force's pixels" in bvp, bvp
    assert (scene_demos["vk"][0] / "prt_vulkan.png").exists()
    assert not (scene_demos["cpu"][0] / "prt_vulkan.png").exists()


@pytest.mark.vulkan
def test_shadowing_contact_shadow_and_open_floor(scene_demos, reference_exe):
    """Independent of the renderer: where the scene's geometry says the ball blocks much of the
    sky, the shadowed image is darker than the unshadowed one; far from the ball, equal.
    Unshadowed and shadowed transfer use the same 256 samples (diffuse_transfer.cpp), so they
    differ only by the samples whose ray meets the ball. From a floor point the ball (radius r,
    centre at distance D, zenith angle theta_c) covers the fraction sin^2(a) cos(theta_c) of the
    cosine-weighted hemisphere, sin a = r / D (a cap's projected solid angle over pi).
    Needs the reference lesson (reference_exe): a student tree's stubs render black."""
    d = scene_demos["vk"][0]
    U, S = (linear(d / f).mean(axis=2) for f in ("render_unshadowed.png", "render_shadowed.png"))
    H, W = U.shape
    v = DefaultView(W, H)

    def patch(img, p):
        x, y = (int(round(c)) for c in v.pixel(p))
        assert 2 <= x < W - 2 and 2 <= y < H - 2, (p, x, y)
        return float(np.median(img[y - 2:y + 3, x - 2:x + 3]))

    def blocked_fraction(p):
        oc = v.centre - p
        D = np.linalg.norm(oc)
        return (v.radius / D) ** 2 * (oc[1] / D)

    # Just in front of the contact point (0, 0, 0), which the ball itself hides from the camera.
    near = v.centre * [1, 0, 1] + [0, 0, 1.2 * v.radius]
    assert v.visible(near) and not v.visible(v.centre * [1, 0, 1])
    f_near = blocked_fraction(near)  # 26%
    # Half of it at least: the margin covers a sky dimmer near the horizon than on average (the
    # sun, at 50 deg elevation, only adds to the shadow where the ball hides it).
    assert patch(S, near) < (1 - 0.5 * f_near) * patch(U, near), (patch(S, near), patch(U, near), f_near)
    # Far from the ball, off its shadow (the sun's azimuth puts the shadow towards the camera's left).
    far = v.centre * [1, 0, 1] + [2.5, 0, -2.5]
    assert v.visible(far)
    f_far = blocked_fraction(far)  # 2.0%
    # Tolerance: the blocked fraction twice over (about 5 of the 256 samples meet the ball from
    # here, so a Poisson fluctuation of 2 sigma doubles it) plus 1% for one 8-bit code at this
    # brightness (linear 0.83: one code of 255 is 0.9% of the value).
    tol = 2 * f_far + 0.01
    assert abs(patch(S, far) / patch(U, far) - 1) <= tol, (patch(S, far), patch(U, far), tol)
    # The unshadowed floor is flat: its transfer depends only on the normal, so it is one colour.
    assert abs(patch(U, near) / patch(U, far) - 1) <= 0.01


@pytest.mark.vulkan
def test_vulkan_images_match_cpu_rasteriser(scene_demos):
    vk, cpu = scene_demos["vk"][0], scene_demos["cpu"][0]
    masks = {}

    def mask(png):
        from PIL import Image
        W, H = Image.open(png).size
        if (W, H) not in masks:
            lab = DefaultView(W, H).labels()
            masks[(W, H)] = interior(lab) & (lab > 0)
        return masks[(W, H)]

    files = ["render_unshadowed.png", "render_shadowed.png", "render_interreflected.png"] + \
            [f"rotation_{i:02d}.png" for i in range(8)]
    for f in files:
        assert_same_image(vk / f, cpu / f, mask(vk / f))
    # brute-vs-prt: the Vulkan frame beside the CPU PRT image of the same transfer and light.
    assert_same_image(vk / "prt_vulkan.png", cpu / "prt.png", mask(vk / "prt.png"))
