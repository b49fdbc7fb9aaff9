"""The precompute DIR as one generation, end to end (prtdir/prt_dir.h, docs/cli.md "The
precompute directory"), against the built binaries.

Each test is a finding of issue 12 that rendered stale or mixed data with exit 0 before:
  * a precompute with fewer modes left the earlier transfer_shadowed.npy, and render used it;
  * a moved object (or a new envmap) with the old DIR rendered the old shadows without a word;
  * a kill or a full disk during precompute left a mix of the old and the new arrays.
The checks read DIR with Python alone (json + hashlib): meta.json lists every file with its
SHA-256, so a test needs no prtlab code to tell a whole generation from a mix.
"""
import hashlib
import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
BUILD = Path(os.environ.get("PRTLAB_BUILD", REPO / "build"))
PRTLAB = Path(os.environ["PRTLAB_BIN"]) if os.environ.get("PRTLAB_BIN") else BUILD / "bin" / "prtlab"
SPHERE = REPO / "assignments" / "scenes" / "sphere.json"
OPEN_BOX = REPO / "assignments" / "scenes" / "open_box.json"


def run(*args, check=None, timeout=300):
    if not PRTLAB.exists():
        pytest.skip(f"{PRTLAB} not built")
    p = subprocess.run([str(PRTLAB), *map(str, args)], capture_output=True, text=True,
                       timeout=timeout, cwd=REPO)
    if check is not None:
        assert p.returncode == check, f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


def scene_copy(tmp_path, src, edit=None, name="scene.json"):
    """The scene with its relative paths made absolute, optionally edited."""
    doc = json.loads(src.read_text())
    for o in doc.get("objects", []):
        if "mesh" in o:
            o["mesh"] = str((src.parent / o["mesh"]).resolve())
    if "file" in doc.get("envmap", {}):
        doc["envmap"]["file"] = str((src.parent / doc["envmap"]["file"]).resolve())
    if edit:
        edit(doc)
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


def generation(d):
    """meta.json's file list, after checking every listed file against its SHA-256; None when
    DIR is not a whole generation."""
    try:
        meta = json.loads((d / "meta.json").read_text())
    except (OSError, ValueError):
        return None
    for name, f in meta["files"].items():
        p = d / name
        if not p.is_file() or hashlib.sha256(p.read_bytes()).hexdigest() != f["sha256"]:
            return None
    return meta["files"]


def precompute(scene, out, *extra):
    return run("precompute", scene, "--out", out, "--no-cache", *extra, check=0)


def test_meta_json_lists_every_array_with_its_sha256(tmp_path):
    out = tmp_path / "prt"
    precompute(SPHERE, out, "--samples", 64)
    files = generation(out)
    assert files is not None and set(files) == {"light.npy", "transfer_unshadowed.npy"}
    assert files["light.npy"]["shape"] == [9, 3] and files["light.npy"]["dtype"] == "<f8"
    p = run("info", out, "--scene", SPHERE, check=0)
    assert "computed for the given scene" in p.stdout


def test_fewer_modes_leave_no_stale_array_to_render(tmp_path):
    scene = scene_copy(tmp_path, SPHERE)
    out = tmp_path / "prt"
    precompute(scene, out, "--samples", 64, "--modes", "unshadowed,shadowed")
    assert (out / "transfer_shadowed.npy").is_file()
    precompute(scene, out, "--samples", 64, "--modes", "unshadowed")
    assert not (out / "transfer_shadowed.npy").exists()
    p = run("render", scene, "--prt", out, "--mode", "shadowed", "--out", tmp_path / "x.png",
            "--width", 16, "--height", 16)
    assert p.returncode == 2, p.stderr
    assert "transfer_shadowed.npy" in p.stderr and "re-run prtlab precompute" in p.stderr, p.stderr


@pytest.mark.parametrize("what,edit,key", [
    ("a moved object", lambda d: d["objects"][0].update(transform={"translate": [0.0, 0.25, 0.0]}), "scene_keys/mesh"),
    ("another albedo", lambda d: d["materials"]["white"].update(albedo=0.5), "scene_keys/albedo"),
    ("another envmap", lambda d: d["envmap"].update(procedural="sky"), "scene_keys/envmap"),
])
def test_arrays_of_another_scene_are_refused(tmp_path, what, edit, key):
    out = tmp_path / "prt"
    precompute(scene_copy(tmp_path, SPHERE), out, "--samples", 64)
    changed = scene_copy(tmp_path, SPHERE, edit, name="changed.json")
    p = run("render", changed, "--prt", out, "--out", tmp_path / "x.png", "--width", 16, "--height", 16)
    assert p.returncode == 2, f"{what} rendered: {p.stderr}"
    assert key in p.stderr and "re-run prtlab precompute" in p.stderr, p.stderr
    assert run("info", out, "--scene", changed).returncode == 1


def test_an_edited_array_or_a_dir_without_meta_is_refused(tmp_path):
    out = tmp_path / "prt"
    precompute(SPHERE, out, "--samples", 64)
    t = out / "transfer_unshadowed.npy"
    data = bytearray(t.read_bytes())
    data[-1] ^= 1  # one bit of the last float
    t.write_bytes(bytes(data))
    p = run("render", SPHERE, "--prt", out, "--out", tmp_path / "x.png", "--width", 16, "--height", 16)
    assert p.returncode == 2 and "sha256" in p.stderr, p.stderr
    (out / "meta.json").unlink()
    p = run("render", SPHERE, "--prt", out, "--out", tmp_path / "x.png", "--width", 16, "--height", 16)
    assert p.returncode == 2 and "meta.json" in p.stderr, p.stderr


@pytest.mark.parametrize("name,field,value,header", [
    ("light.npy", "shape", [16, 3], "[9,3]"),
    ("transfer_unshadowed.npy", "dtype", "<f8", '"<f4"'),
])
def test_info_checks_each_header_against_meta_json(tmp_path, name, field, value, header):
    """meta.json is not hashed: an edited shape or dtype there was printed by `info DIR` as the
    file's, exit 0 ("valid precompute directory"). The header, read here, is the truth."""
    out = tmp_path / "prt"
    precompute(SPHERE, out, "--samples", 64)
    meta = json.loads((out / "meta.json").read_text())
    assert meta["files"]["light.npy"]["shape"] == [9, 3]  # order 2: (2+1)^2 rows of RGB
    assert meta["files"]["transfer_unshadowed.npy"]["dtype"] == "<f4"
    meta["files"][name][field] = value
    (out / "meta.json").write_text(json.dumps(meta))
    p = run("info", out)
    assert p.returncode == 1, p.stdout + p.stderr
    assert "valid precompute directory" not in p.stdout
    err = json.loads(run("info", out, "--json", check=1).stdout)["error"]
    assert err["file"] == str(out / "meta.json")
    assert err["field"] == f"files/{name}/{field}"
    assert str(out / name) in err["what"] and f"header says {header}" in err["what"], err


def test_a_kill_at_any_point_leaves_the_old_or_the_new_generation(tmp_path):
    """Generation A, then runs of generation B killed after 0 … 1.5 T seconds (T: B's own run
    time, measured first), at 12 points: DIR must hold A or B, whole, after every kill. (The
    deterministic version — a write failing after the first file of a generation — is
    prt_dir_test.cpp's AFailedPublishLeavesTheOldGenerationWhole.)"""
    scene = scene_copy(tmp_path, OPEN_BOX)
    a_dir, b_dir, out = tmp_path / "a", tmp_path / "b", tmp_path / "prt"
    precompute(scene, a_dir, "--samples", 16, "--modes", "unshadowed")
    t0 = time.monotonic()
    precompute(scene, b_dir, "--samples", 256, "--modes", "unshadowed,shadowed")
    duration = time.monotonic() - t0
    a, b = generation(a_dir), generation(b_dir)
    assert a is not None and b is not None and a != b
    seen = set()
    for i in range(12):
        shutil.rmtree(out, ignore_errors=True)
        shutil.copytree(a_dir, out)
        p = subprocess.Popen([str(PRTLAB), "precompute", str(scene), "--out", str(out), "--no-cache",
                              "--samples", "256", "--modes", "unshadowed,shadowed"], cwd=REPO,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(duration * i / 11 * 1.5)
        p.send_signal(signal.SIGKILL)
        p.wait()
        now = generation(out)
        assert now in (a, b), f"kill {i} after {duration * i / 11 * 1.5:.2f} s: DIR is a mix"
        seen.add("a" if now == a else "b")
    assert "a" in seen, "no kill came before B was published: the test proves nothing"
    # A run that finishes publishes B; the staging directories of the killed runs are gone.
    precompute(scene, out, "--samples", 256, "--modes", "unshadowed,shadowed")
    assert generation(out) == b
    assert [e.name for e in tmp_path.iterdir() if e.name.startswith(".prt.new-")] == []


def test_a_full_disk_leaves_the_old_generation(tmp_path):
    """A 1 MiB tmpfs holds generation A (a small mesh at order 2); B (order 12: 169 coefficients
    per vertex, 1.3 MB) fails with a clear error, and DIR still holds A, whole."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("needs root to mount a size-limited tmpfs")
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "prtlab-test", str(disk)],
                      capture_output=True).returncode != 0:
        pytest.skip("this machine does not allow mounting a tmpfs here")
    try:
        out = disk / "prt"
        precompute(SPHERE, out, "--samples", 16, "--order", "2")
        a = generation(out)
        assert a is not None
        p = run("precompute", SPHERE, "--out", out, "--no-cache", "--samples", "16", "--order", "12")
        assert p.returncode == 2, p.stderr
        assert "disk full" in p.stderr or "No space" in p.stderr, p.stderr
        assert generation(out) == a
        assert [e.name for e in disk.iterdir()] == ["prt"]
    finally:
        subprocess.run(["umount", str(disk)], capture_output=True)
