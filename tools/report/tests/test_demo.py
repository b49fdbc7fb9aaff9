"""`prtlab demo`: --list, two cheap demos, the gallery, and a colour check of the SH basis
figure derived from conventions.md (lat-long centre looks down -Z; Y_1^0 = 0.4886 z, so the
centre of the l = 1, m = 0 tile is negative = blue and its left/right edges (+Z) are red)."""
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
NAMES = ["sh-basis", "envmap-orders", "irradiance", "filtering", "shadowing", "brute-vs-prt", "light-rotation"]


@pytest.fixture
def run(prtlab_exe):
    """run(*args): `prtlab demo ARGS` (the binary from conftest.py), output captured."""
    def _run(*args):
        return subprocess.run([str(prtlab_exe), "demo", *map(str, args)], capture_output=True, text=True,
                              timeout=120, cwd=REPO)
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
